"""The k method (classical V-g method with artificial structural damping).

Harmonic motion :math:`q = \\hat q e^{i\\omega t}` is imposed at every reduced frequency
:math:`k = \\omega b_{ref}/U` [-] of a grid, and an artificial hysteretic structural damping g
[-] is introduced so that it is always possible (Theodorsen & Garrick, NACA TR 685, 1940;
Smilg & Wasserman, AAF TR 4798, 1942):

.. math::

    \\left[-\\omega^2 M + (1 + ig) K - \\tfrac12\\rho U^2 Q(k)\\right]\\hat q = 0,
    \\qquad U = \\omega b_{ref}/k.

Dividing by :math:`\\omega^2` gives the complex generalised eigenvalue problem

.. math::

    \\left[M + \\frac{\\rho b_{ref}^2}{2k^2} Q(k)\\right]\\hat q = Z K\\hat q,
    \\qquad Z = \\frac{1 + ig}{\\omega^2},

so that :math:`\\omega = 1/\\sqrt{\\operatorname{Re} Z}` [rad/s],
:math:`g = \\operatorname{Im} Z / \\operatorname{Re} Z` and :math:`U = \\omega b_{ref}/k` [m/s].
g is the structural damping the motion would need to be neutral; g > 0 means the real structure
(g = 0) is unstable, the convention of :mod:`wingflutter.numerics.eigen_sweep`. Only g = 0 has physical
meaning: there the k and p-k equations coincide, so both give the same flutter point. The branch
g(k) of each mode is tracked by continuation in k (:mod:`wingflutter.numerics.continuation`), and
each sign change of g is refined by Brent's method in k. A viscous structural damping matrix D is not part of the formulation and is
ignored (a note says so).

A structural damping (NASTRAN's complex stiffness K + iG, :mod:`wingflutter.structure.damping`)
takes the place of K, as in NASTRAN's K method: the artificial damping multiplies the damped
stiffness, :math:`-\\omega^2 M + (1 + ig)(K + iG) - \\tfrac12\\rho U^2 Q(k)`, and the eigenproblem
stays linear, :math:`[M + \\rho b_{ref}^2 Q/(2k^2)]\\hat q = Z (K + iG)\\hat q`. With one
:math:`g_s` for the whole structure (G = :math:`g_s` K) the eigenvectors are those without
damping and :math:`Z = Z_0 / (1 + ig_s)`, so at every k

.. math::

    g = \\frac{g_0 - g_s}{1 + g_0 g_s}, \\qquad
    \\omega^2 = \\omega_0^2 \\frac{1 + g_s^2}{1 + g_0 g_s}

(the phase angles subtract: :math:`\\arctan g = \\arctan g_0 - \\arctan g_s`). The damped
flutter point (g = 0) is the point of the undamped V-g curve where :math:`g_0 = g_s`, at the same
k, :math:`\\omega` and U: the classical reading of a V-g diagram against the available damping.

The V-g data come in a :class:`KSweep`: the raw per-mode curves against k, and the same curves
interpolated onto the flow's speed grid (with :math:`\\sigma = g\\omega/2`, so that
``Sweep.damping_g`` is g) for plots and CSV files.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from wingflutter.core.tolerances import Tolerances
from wingflutter.core.model import require_method
from wingflutter.core.validate import InputError, positive_int
from wingflutter.flutter.detection import LEVEL_KIND, Crossing, first_above_level
from wingflutter.flutter.result import FlutterResult, Reference, interpret, reference_of
from wingflutter.core.frequency_domain import FrequencyDomainSystem
from wingflutter.flutter.pk import (coalescence_on, divergence_from_static, growth_from_rest, in_vacuo, rest_roots,
                                    still_air_modes)
from wingflutter.core.sweep import Sweep
from wingflutter.numerics.boundary import bracketed_root
from wingflutter.numerics.continuation import continue_branches, eigenvalue_slopes

# Relative step of the central difference for dQ/dk: eps^(1/3) balances its truncation error
# O(step^2) against its round-off O(eps/step), both about eps^(2/3).
DIFF_STEP = float(np.finfo(float).eps ** (1.0 / 3.0))
# Largest speed change between neighbouring k points of any branch, relative to the speed range:
# where a branch moves faster (it turns, or its frequency falls), the grid is refined, so that
# the V-g curve interpolated onto the speed grid is resolved to 1/400 of the range or better.
SPEED_RESOLUTION = 1.0 / 400.0
# Grid adaptation passes (each extends or refines, then re-tracks) and the largest grid size,
# which also bounds the starting grid a user may ask for: the refinement, not the starting grid,
# resolves the branches (a 10-point start gives the Theodorsen section's flutter speed to 1e-14),
# and memory grows with the points (a starting grid of 1e8 points needed about 57 GB).
GRID_PASSES = 12
MAX_K_POINTS = 20_000
# The k grid is never extended below this fraction of its first lowest k: a branch whose speed
# still falls short of the envelope there has a frequency that vanishes (Re Z <= 0).
K_EXTENSION_FLOOR = 1e-6


@dataclass(frozen=True)
class KSweep(Sweep):
    """V-g data of the k method on the speed grid, plus the raw curves against k.

    Attributes
    ----------
    reduced_frequencies : ndarray (n_k,)
        The k grid [-], decreasing (so U increases).
    raw_speeds, raw_frequency, raw_g : ndarray (n_k, n_modes)
        U [m/s], omega [rad/s] and g [-] of every mode at every k.
    """

    reduced_frequencies: np.ndarray = field(default=None, repr=False)
    raw_speeds: np.ndarray = field(default=None, repr=False)
    raw_frequency: np.ndarray = field(default=None, repr=False)
    raw_g: np.ndarray = field(default=None, repr=False)


def _solve_z(fd: FrequencyDomainSystem, k: np.ndarray):
    """Z and eigenvectors of ``(M + rho b^2 Q(k) / (2 k^2)) q = Z (K + iG) q`` for every k: (n_k, n), (n_k, n, n)."""
    q = fd.aero(k)
    lhs = fd.mass + (0.5 * fd.density * fd.reference_length**2 / (k * k))[:, None, None] * q
    return np.linalg.eig(np.linalg.solve(fd.complex_stiffness, lhs))


def _z_and_slopes(fd: FrequencyDomainSystem, k: np.ndarray):
    """Z (n_k, n) with dZ/dk (n_k, n) by first-order perturbation, the branches' continuation data."""
    z, vec = _solve_z(fd, k)
    step = DIFF_STEP * k
    c = 0.5 * fd.density * fd.reference_length**2
    # Overflow at extreme k only makes a slope unusable, which the continuation allows for.
    with np.errstate(all="ignore"):
        dq = (fd.aero(k + step) - fd.aero(k - step)) / (2.0 * step)[:, None, None]
        rate = c * (dq / (k * k)[:, None, None] - 2.0 * fd.aero(k) / (k**3)[:, None, None])
        return z, eigenvalue_slopes(vec, np.linalg.solve(fd.complex_stiffness, rate)), vec


@dataclass(frozen=True, kw_only=True)
class KMethod:
    """Classical V-g (k) method.

    Parameters
    ----------
    points : int
        Number of reduced frequencies of the starting logarithmic k grid (default 600), from 10 to
        :data:`MAX_K_POINTS`, the size the adaptive grid never exceeds.
    tolerances : Tolerances
        The engine's tolerances: the refinement of crossings.
    """

    points: int = 600
    tolerances: Tolerances = field(default_factory=Tolerances)
    name = "k"

    def __post_init__(self) -> None:
        if not 10 <= positive_int("points", self.points) <= MAX_K_POINTS:
            raise InputError(f"points must lie in [10, {MAX_K_POINTS:,}] (the adaptive k grid's largest size), "
                             f"got {self.points!r}")

    def describe(self) -> dict:
        """Method options for output files."""
        return {"method": self.name, "points": self.points}

    def analyze(self, structure, aero, flow, classifier) -> FlutterResult:
        """V-g analysis of ``structure`` with the frequency-domain model ``aero`` in ``flow``."""
        require_method(aero, self.name)
        fd = aero.frequency_domain(structure, flow.density)
        result = self.analyze_system(fd, flow, classifier, reference_of(structure))
        return replace(result, model={**aero.describe(), **result.model})

    def k_grid(self, fd: FrequencyDomainSystem, flow) -> np.ndarray:
        """Decreasing logarithmic k grid covering the flow's speed range for every mode."""
        lam0 = in_vacuo(fd)[0]
        speeds = flow.grid.speeds()
        u_hi = float(speeds[-1])
        u_lo = max(float(speeds[0]), 1e-3 * u_hi)
        b = fd.reference_length
        k_hi = 3.0 * float(np.max(lam0.imag)) * b / u_lo
        k_lo = 0.1 * float(np.min(lam0.imag)) * b / u_hi
        return np.geomspace(k_hi, k_lo, self.points)

    def analyze_system(self, fd: FrequencyDomainSystem, flow, classifier, reference: Reference) -> FlutterResult:
        """k-method flutter analysis of any :class:`FrequencyDomainSystem`.

        Parameters
        ----------
        fd : FrequencyDomainSystem
        flow : Flow
            Speed range [m/s] of the interpolated V-g data and of the reported flutter speed.
        classifier : Classifier
        reference : Reference
        """
        _, _, names = still_air_modes(fd)
        speeds = flow.grid.speeds()
        ks = self.k_grid(fd, flow)
        floor = K_EXTENSION_FLOOR * ks[-1]
        for _ in range(GRID_PASSES):
            z, vec = _tracked(fd, ks)
            omega, g, u = _vg(z, ks, fd.reference_length)
            extra = _grid_additions(ks, u, speeds, floor)
            if extra.size == 0 or ks.size + extra.size > MAX_K_POINTS:
                break
            ks = np.unique(np.concatenate([ks, extra]))[::-1]
        crossings = _crossings(fd, ks, z, vec, g, u, names, speeds, self.tolerances)
        flutter = [c for c in crossings if c.direction > 0]
        first = flutter[0] if flutter else None
        sweep = _on_grid(speeds, u, omega, g, vec, names, fd, ks)
        coal = coalescence_on(sweep, None if first is None else first.mode)
        # The k method's V-g curves start at its highest k, not at rest: whether a mode grows from
        # U -> 0+ is the p-k rule on the roots at rest, the same for both methods.
        start = growth_from_rest(*rest_roots(fd, float(speeds[-1])), speeds, names, self.tolerances)
        notes = [] if start is None else [start[3]]
        if start is not None:
            speed, frequency, mode_name = start[:3]
        elif first is not None:
            speed, frequency, mode_name = first.speed, first.frequency, first.mode_name
        else:
            speed = frequency = mode_name = None
        if np.any(fd.damping):
            notes.append("the k method ignores the viscous structural damping matrix D; only the artificial damping g is modelled")
        notes += _coverage_notes(u, speeds, names)
        required, level_notes = _required_damping(fd, ks, z, vec, g, u, names, speeds, sweep, classifier.required_damping,
                                                  self.tolerances)
        notes += level_notes
        return interpret(
            sweep=sweep, crossings=crossings, speed=speed, frequency=frequency, mode_name=mode_name,
            coalescence=coal, divergence_speed=divergence_from_static(fd),
            unstable_from_zero=start is not None, reference=reference, classifier=classifier,
            model=self.describe(), notes=notes, flow=flow, required=required,
        )


def _tracked(fd, ks):
    """Z and eigenvectors of every branch at every k, tracked by continuation in k, lowest frequency first."""
    z, slopes, vec = _z_and_slopes(fd, ks)
    order = continue_branches(ks, z, slopes, lambda k: _z_and_slopes(fd, k)[:2])
    z = np.take_along_axis(z, order, axis=1)
    vec = np.take_along_axis(vec, order[:, None, :], axis=2)
    start = np.argsort(z[0].real)[::-1]  # largest Re Z = lowest frequency first
    return z[:, start], vec[:, :, start]


def _low_end(speeds) -> float:
    """The lowest speed [m/s] a k grid must reach: the grid's first speed, or 1e-3 of its top (U -> 0+)."""
    return max(float(speeds[0]), 1e-3 * float(speeds[-1]))


def _grid_additions(ks, u, speeds, floor) -> np.ndarray:
    """Reduced frequencies to add: beyond the ends where a branch does not yet span the envelope,
    and between neighbours where a branch moves by more than ``SPEED_RESOLUTION`` of the range."""
    lo, hi = _low_end(speeds), float(speeds[-1])
    density = (ks.size - 1) / np.log(ks[0] / ks[-1])
    extra = []
    short = np.isfinite(u[-1]) & (u[-1] < hi)
    if short.any() and ks[-1] > floor:
        target = max(ks[-1] * 0.5 * float(np.min(u[-1][short])) / hi, floor)
        extra.append(np.geomspace(ks[-1], target, max(int(density * np.log(ks[-1] / target)), 2) + 1)[1:])
    early = np.isfinite(u[0]) & (u[0] > lo)
    if early.any():
        target = ks[0] * 2.0 * float(np.max(u[0][early])) / lo
        extra.append(np.geomspace(ks[0], target, max(int(density * np.log(target / ks[0])), 2) + 1)[1:])
    du = np.abs(np.diff(u, axis=0))
    coarse = np.any(np.where(np.isfinite(du), du, 0.0) > SPEED_RESOLUTION * (hi - lo), axis=1)
    # Where a branch's frequency vanishes (Re Z <= 0 begins), refine to find where it ends.
    ends = np.any(np.isfinite(u[:-1]) != np.isfinite(u[1:]), axis=1) & (ks[:-1] / ks[1:] > 1.0 + SPEED_RESOLUTION)
    pick = np.flatnonzero(coarse | ends)
    if pick.size:
        extra.append(np.sqrt(ks[pick] * ks[pick + 1]))
    return np.concatenate(extra) if extra else np.zeros(0)


def _coverage_notes(u, speeds, names) -> list[str]:
    """Where a branch has no harmonic solution inside the envelope (its Re Z <= 0: no real frequency)."""
    lo, hi = _low_end(speeds), float(speeds[-1])
    notes = []
    for j, name in enumerate(names):
        x = u[:, j][np.isfinite(u[:, j])]
        if x.size and (x.max() < hi or x.min() > lo):
            notes.append(f"{name} has a k-method (harmonic) solution only for U = {x.min():.6g}-{x.max():.6g} m/s: "
                         "beyond, Re Z <= 0 (no real frequency: the mode is aperiodic), so its V-g curve ends there")
    return notes


def _vg(z, k, b):
    """omega [rad/s], g [-] and U [m/s] from Z = (1 + ig)/omega^2; NaN where Re Z <= 0."""
    re = np.where(z.real > 0.0, z.real, np.nan)
    omega = 1.0 / np.sqrt(re)
    g = z.imag / re
    return omega, g, omega * b / k[:, None]


def _crossings(fd, ks, z, vec, g, u, names, speeds, tolerances, level: float = 0.0, kind: str = "flutter") -> list[Crossing]:
    """Every crossing of the artificial damping g through ``level`` [-] (0: flutter) in the envelope, refined in k."""
    out = []
    lo, hi = float(speeds[0]), float(speeds[-1])
    for j in range(g.shape[1]):
        valid = np.isfinite(g[:, j])
        for i in np.flatnonzero(valid[:-1] & valid[1:] & (np.sign(g[1:, j] - level) != np.sign(g[:-1, j] - level))):
            k_root, zr = _refine(fd, ks[i], ks[i + 1], z[i, j], z[i + 1, j], vec[i, :, j], tolerances, level)
            omega = 1.0 / np.sqrt(zr.real)
            speed = omega * fd.reference_length / k_root
            if lo <= speed <= hi:
                direction = 1 if g[i + 1, j] > g[i, j] else -1
                out.append(Crossing(float(speed), float(omega), j, names[j], direction, kind))
    out.sort(key=lambda c: (c.speed, c.mode))
    return out


def _required_damping(fd, ks, z, vec, g, u, names, speeds, sweep, level, tolerances):
    """Where a mode's artificial damping g first rises above ``level`` [-] (None: not asked), and notes.

    The crossings of g(k) through the level on the raw k grid, refined in k like the flutter
    crossings (:func:`_crossings`); a mode already above it at the lowest speed of the V-g data
    gives that speed (:func:`~wingflutter.flutter.detection.first_above_level`).
    """
    if level is None:
        return None, []
    return first_above_level(sweep, level, lambda: _crossings(fd, ks, z, vec, g, u, names, speeds, tolerances, level,
                                                              LEVEL_KIND), tolerances)


def _refine(fd, k0, k1, z0, z1, v0, tolerances, level: float = 0.0):
    """Root in k of g(k) - level of the branch through (k0, z0) and (k1, z1)."""

    def branch(k):
        t = (np.log(k) - np.log(k0)) / (np.log(k1) - np.log(k0))
        guess = z0 + t * (z1 - z0)
        values, vectors = _solve_z(fd, np.array([k]))
        mac = np.abs(vectors[0].conj().T @ v0) ** 2 / np.maximum(np.sum(np.abs(vectors[0]) ** 2, axis=0), 1e-300)
        score = mac / max(np.linalg.norm(v0) ** 2, 1e-300) - 0.5 * np.abs(values[0] - guess) / max(abs(guess), 1e-300)
        return values[0][int(np.argmax(score))]

    def g(k):
        zk = branch(k)
        return zk.imag / zk.real - level

    root = bracketed_root(g, k1, k0, tolerances)
    return float(root), branch(root)


def _on_grid(speeds, u, omega, g, vec, names, fd, ks) -> KSweep:
    """Interpolate each mode's (U, omega, g) curve onto the speed grid (NaN outside its range)."""
    n_modes = g.shape[1]
    lam = np.full((speeds.size, n_modes), complex(np.nan, np.nan))
    shapes = np.full((speeds.size, fd.n_dof, n_modes), complex(np.nan, np.nan))
    for j in range(n_modes):
        idx = np.flatnonzero(np.isfinite(u[:, j]) & np.isfinite(g[:, j]))
        idx = idx[_increasing(u[idx, j])]
        x = u[idx, j]
        if x.size < 2:
            continue
        inside = (speeds >= x[0]) & (speeds <= x[-1])
        w = np.interp(speeds[inside], x, omega[idx, j])
        gg = np.interp(speeds[inside], x, g[idx, j])
        lam[inside, j] = 0.5 * gg * w + 1j * w
        near = idx[np.clip(np.searchsorted(x, speeds[inside]), 0, x.size - 1)]
        v = vec[near, :, j]
        shapes[inside, :, j] = v / np.linalg.norm(v, axis=-1, keepdims=True)
    return KSweep(
        speeds=speeds, eigenvalues=lam, shapes=shapes, modes=np.arange(n_modes), mode_names=names, dof_names=fd.dof_names,
        reduced_frequencies=ks, raw_speeds=u, raw_frequency=omega, raw_g=g,
    )


def _increasing(x: np.ndarray) -> np.ndarray:
    """Mask of the points of ``x`` that extend its running maximum (a monotone subsequence)."""
    if x.size == 0:
        return np.zeros(0, bool)
    running = np.maximum.accumulate(x)
    return np.concatenate([[True], x[1:] > running[:-1]])
