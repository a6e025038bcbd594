"""The p-k method (Hassig, J. Aircraft 8(11), 1971; MSC Nastran SOL 145 "PK").

At each airspeed U [m/s] every mode's root :math:`p = \\sigma + i\\omega` satisfies the p-k
equation, the structure with the aerodynamic matrix frozen at the root's own reduced frequency
:math:`k = \\omega b_{ref}/U` and split as :math:`Q(k) = Q_R + i Q_I`:

.. math::

    \\left[p^2 M + p\\left(D - \\tfrac12\\rho U b_{ref}\\frac{Q_I}{k}\\right)
        + K + iG - \\tfrac12\\rho U^2 Q_R\\right]\\hat q = 0,

with the structural damping of NASTRAN's complex stiffness K + iG (K(1 + ig) for one g; zero
without structural damping) as it is, for the oscillatory roots (omega > 0); the aperiodic roots
carry none. The damping is exact only where :math:`\\sigma = 0`, which is where the flutter
point lies: there the p-k equation is the harmonic (k-method) equation.

The roots are not found by a fixed-point iteration on a fixed grid but by continuation in U
(:mod:`wingflutter.numerics.pk_continuation`): each root is predicted along its tangent and
corrected by Newton on the p-k equation itself (:mod:`wingflutter.numerics.pk_equation`), with a
step that halves where a correction fails; the grid speeds are then corrected in one batch. A mode
whose oscillatory root ceases to exist (its frequency tends to zero, or its fixed point vanishes)
continues, as in NASTRAN, as the pair of real roots of the p-k equation at k -> 0+: its
*aperiodic roots*, reported beside the modes; at a static divergence one of them crosses zero.

The flutter point is not read off the sweep: at :math:`\\sigma = 0` the p-k equation is the
harmonic flutter equation :math:`F(U, k)\\hat q = 0`,
:math:`F = -\\omega^2 M + i\\omega D + K + iG - \\tfrac12\\rho U^2 Q(k)`, :math:`\\omega = kU/b_{ref}`,
two real equations in the two real unknowns (U, k), solved by Newton (:func:`flutter_point`)
from the crossing bracket of the sweep. Its result depends on neither the grid nor any other
mode. Only if Newton fails is the crossing refined by Brent's method on the p-k damping.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
import scipy

from wingflutter.core.model import require_method
from wingflutter.core.validate import InputError, positive, positive_int
from wingflutter.core.tolerances import EPS, Tolerances, is_unstable
from wingflutter.flutter.detection import (LEVEL_KIND, Crossing, closest_approach, first_above_level, growing_at_rest,
                                          level_steps)
from wingflutter.flutter.result import FlutterResult, Reference, interpret, reference_of
from wingflutter.core.frequency_domain import FrequencyDomainSystem
from wingflutter.core.state_space import first_order_matrix
from wingflutter.core.sweep import Sweep
from wingflutter.numerics.boundary import bracketed_root
from wingflutter.numerics.pk_continuation import MAX_ITERATIONS, continue_pk, newton, start_roots
from wingflutter.numerics.pk_equation import K_STEP, K_ZERO, PKEquation

# U = 0 is replaced by this fraction of the top speed (the limit U -> 0+).
ZERO_SPEED = 1e-7
# Newton iterations of the flutter equation; from the p-k bracket it converges quadratically in
# a handful, so reaching this limit means it is not converging to that crossing.
NEWTON_LIMIT = 30


@dataclass(frozen=True)
class PKSweep(Sweep):
    """A :class:`~wingflutter.core.sweep.Sweep` of p-k roots with the solution record per point.

    Columns ``0..m-1`` of ``eigenvalues`` are the modes, ``m..2m-1`` their partners: the mirror
    root where the mode is oscillatory, its second real root where it is aperiodic.

    Attributes
    ----------
    reduced_frequency : ndarray (N, n_modes)
        k = omega b_ref / U [-] (0 where aperiodic, NaN at U = 0 and where unconverged).
    converged : ndarray (N, n_modes) of bool
        False only where a mode has neither an oscillatory root nor a real one.
    iterations : ndarray (N, n_modes) of int
        Newton iterations of the grid correction.
    aperiodic_points : ndarray (N, n_modes) of bool
        Where each mode is aperiodic (its root in ``eigenvalues`` is then real).
    failures : tuple of str
        Per mode, why and from where it is unconverged ("" if never).
    rest_roots, rest_slopes : ndarray (n_modes,) complex
        Each mode's root [1/s] and its tangent dp/dU [1/m] at U -> 0+, where the continuation
        starts: whether a mode grows from rest (NaN where none converged there).
    """

    reduced_frequency: np.ndarray = field(default=None, repr=False)
    converged: np.ndarray = field(default=None, repr=False)
    iterations: np.ndarray = field(default=None, repr=False)
    aperiodic_points: np.ndarray = field(default=None, repr=False)
    failures: tuple = ()
    rest_roots: np.ndarray = field(default=None, repr=False)
    rest_slopes: np.ndarray = field(default=None, repr=False)


def in_vacuo(fd: FrequencyDomainSystem):
    """Oscillatory in-vacuo roots of ``M qdd + D qd + K q = 0``, sorted by frequency.

    Returns
    -------
    values : ndarray (n,) complex
        lambda [1/s] with omega > 0.
    vectors : ndarray (2n, n) complex
        State eigenvectors [q, qdot].
    names : tuple of str
        ``"mode i (dominant coordinate)"``.
    """
    n = fd.n_dof
    minv = np.linalg.inv(fd.mass)
    a = first_order_matrix(-minv @ fd.stiffness, -minv @ fd.damping)
    values, vectors = np.linalg.eig(a)
    keep = np.flatnonzero(values.imag > 1e-9 * max(float(np.max(np.abs(values))), 1e-300))
    if keep.size < n:
        raise InputError(
            f"the p-k and k methods need {n} oscillatory in-vacuo modes, found {keep.size}: "
            "every structural stiffness must be positive"
        )
    keep = keep[np.argsort(values[keep].imag)][:n]
    values, vectors = values[keep], vectors[:, keep]
    names = []
    for rank, j in enumerate(range(n), start=1):
        dominant = fd.dof_names[int(np.argmax(np.abs(vectors[:n, j]) * fd.dof_scale))]
        names.append(f"mode {rank} ({dominant})")
    return values, vectors, tuple(names)


def still_air_modes(fd: FrequencyDomainSystem):
    """The modes at U -> 0+: the structure with the aerodynamic apparent mass, sorted by frequency.

    As U -> 0+ at a fixed frequency, k = omega b / U -> infinity and
    :math:`\\tfrac12\\rho U^2 Q(k) \\to \\tfrac12\\rho b^2 \\omega^2 A` with
    :math:`A = \\lim \\operatorname{Re} Q(k)/k^2`, so the p-k roots start at the natural frequencies of
    :math:`(M + \\tfrac12\\rho b^2 A, K)`, not of (M, K): the apparent mass lowers them, by
    about 5 % on a light wing, more than the spacing of close modes. A is read at
    ``k = 1 / K_ZERO``, where the neglected terms are O(K_ZERO) of it.

    Returns
    -------
    values : ndarray (m,) complex
        i omega [1/s] of the undamped still-air modes.
    shapes : ndarray (m, n) complex
        Unit mode shapes.
    names : tuple of str
        ``"mode i (dominant coordinate)"``.
    """
    values, _, names = in_vacuo(fd)
    k_inf = 1.0 / K_ZERO
    apparent = np.real(np.asarray(fd.aero(np.array([k_inf])))[0]) / (k_inf * k_inf)
    b = float(fd.reference_length)
    w2, vec = scipy.linalg.eig(fd.stiffness, fd.mass + 0.5 * fd.density * b * b * apparent)
    w2, vec = w2.real, vec.real
    order = np.argsort(w2)[: values.size]
    vec = vec[:, order]
    vec = vec / np.linalg.norm(vec, axis=0, keepdims=True)
    names = tuple(f"mode {rank} ({fd.dof_names[int(np.argmax(np.abs(vec[:, j]) * fd.dof_scale))]})"
                  for rank, j in enumerate(range(vec.shape[1]), start=1))
    return 1j * np.sqrt(np.maximum(w2[order], 0.0)), vec.T.astype(complex), names


def divergence_from_static(fd: FrequencyDomainSystem) -> float | None:
    """Lowest U [m/s] with ``det(K - 0.5 rho U^2 Re Q(0)) = 0`` (static divergence), or None."""
    speeds = static_divergence_speeds(fd)
    return float(speeds[0]) if speeds.size else None


def coalescence_on(sweep: Sweep, mode: int | None, valid: np.ndarray | None = None):
    """:func:`~wingflutter.flutter.detection.closest_approach` over the speeds where every mode is valid.

    ``valid`` (N, n_modes) marks trustworthy points (default: finite eigenvalues); rows with any
    invalid point are left out, so that an unconverged or missing root is never taken for a
    coalescence.
    """
    ok = np.all(np.isfinite(sweep.eigenvalues), axis=1)
    if valid is not None:
        ok &= np.all(valid, axis=1)
    if ok.sum() < 2:
        return None
    rows = np.flatnonzero(ok)
    part = Sweep(
        speeds=sweep.speeds[rows], eigenvalues=sweep.eigenvalues[rows], shapes=sweep.shapes[rows],
        modes=sweep.modes, mode_names=sweep.mode_names, dof_names=sweep.dof_names,
    )
    return closest_approach(part, mode)


@dataclass(frozen=True, kw_only=True)
class PK:
    """The p-k method on a frequency-domain aerodynamic model.

    Parameters
    ----------
    tolerance : float
        Relative convergence tolerance of each Newton correction of a root, ``|dp| <= tolerance |p|`` [-].
    max_iterations : int
        Newton iterations per correction; a correction that needs more makes the continuation
        step halve (never a failure in itself). At most
        :data:`~wingflutter.numerics.pk_continuation.MAX_ITERATIONS` (52): each accepted step
        contracts by half, so more iterations can never be needed.
    tolerances : Tolerances
        The engine's tolerances: the instability test and the refinement of crossings.
    """

    tolerance: float = 1e-9
    max_iterations: int = 8
    tolerances: Tolerances = field(default_factory=Tolerances)
    name = "pk"

    def __post_init__(self) -> None:
        tol = positive("tolerance", self.tolerance)
        if tol >= 0.1:
            raise InputError(f"tolerance must be below 0.1, got {self.tolerance!r}")
        if positive_int("max_iterations", self.max_iterations) > MAX_ITERATIONS:
            raise InputError(f"max_iterations must be at most {MAX_ITERATIONS} (each Newton step contracts by half, "
                             f"so {MAX_ITERATIONS} reach machine precision), got {self.max_iterations!r}")

    def describe(self) -> dict:
        """Method options for output files."""
        return {"method": self.name, "tolerance": self.tolerance, "max_iterations": self.max_iterations}

    def analyze(self, structure, aero, flow, classifier) -> FlutterResult:
        """Flutter analysis of ``structure`` with the frequency-domain model ``aero`` in ``flow``.

        ``aero`` must declare ``"pk"`` among its methods (it then has
        ``frequency_domain(structure, density) -> FrequencyDomainSystem``).
        """
        require_method(aero, self.name)
        fd = aero.frequency_domain(structure, flow.density)
        result = self.analyze_system(fd, flow, classifier, reference_of(structure))
        return replace(result, model={**aero.describe(), **result.model})

    def sweep(self, fd: FrequencyDomainSystem, speeds) -> PKSweep:
        """p-k roots of every mode, and the aperiodic roots, at every speed [m/s] (increasing, >= 0)."""
        speeds = np.asarray(speeds, dtype=float)
        lam0, shapes0, names = still_air_modes(fd)
        m = lam0.size
        # The continuation starts from the still-air roots at U -> 0+, whatever the first grid speed.
        first = ZERO_SPEED * max(float(speeds[-1]), 1.0)
        roots = continue_pk(PKEquation(fd), speeds, lam0, shapes0, first, self.tolerance, self.max_iterations)
        ever = np.flatnonzero(roots.aperiodic.any(axis=0))
        with np.errstate(divide="ignore", invalid="ignore"):
            k = np.where(roots.aperiodic, 0.0, roots.roots.imag * float(fd.reference_length) / speeds[:, None])
        k[speeds == 0.0] = np.nan
        return PKSweep(
            speeds=speeds,
            eigenvalues=np.concatenate([roots.roots, roots.partners], axis=1),
            shapes=np.concatenate([roots.shapes, roots.partner_shapes], axis=2),
            modes=np.arange(m), mode_names=names, dof_names=fd.dof_names,
            aperiodic=m + ever, aperiodic_names=tuple(f"{names[j]}, aperiodic" for j in ever), aperiodic_of=ever,
            reduced_frequency=k, converged=roots.converged, iterations=roots.iterations,
            aperiodic_points=roots.aperiodic, failures=roots.failures, rest_roots=roots.rest, rest_slopes=roots.rest_slopes,
        )

    def analyze_system(self, fd: FrequencyDomainSystem, flow, classifier, reference: Reference) -> FlutterResult:
        """p-k flutter analysis of any :class:`FrequencyDomainSystem` (section or spanwise wing).

        Parameters
        ----------
        fd : FrequencyDomainSystem
        flow : Flow
            Density (must match ``fd.density``) and speed grid [m/s].
        classifier : Classifier
        reference : Reference
            Scales of the reduced outputs.
        """
        sweep = self.sweep(fd, flow.grid.speeds())
        crossings, refine_failed = _crossings(fd, sweep, self.tolerance, self.max_iterations, self.tolerances)
        start = growth_from_rest(sweep.rest_roots, sweep.rest_slopes, sweep.speeds, sweep.mode_names, self.tolerances)
        from_zero = start is not None
        flutter = [c for c in crossings if c.direction > 0 and c.kind == "flutter"]
        first = flutter[0] if flutter else None
        notes = []
        speed = frequency = mode_name = None
        if from_zero:
            speed, frequency, mode_name, note = start
            notes.append(note)
        elif first is not None:
            speed, frequency, mode_name = first.speed, first.frequency, first.mode_name
        if sweep.aperiodic.size:
            notes.append(_aperiodic_note(sweep))
        bad = ~sweep.converged
        if bad.any() or refine_failed:
            note, withheld = self._convergence_note(sweep, None if from_zero else first, refine_failed)
            notes.append(note)
            if withheld:
                speed = frequency = mode_name = None
        coal = coalescence_on(sweep, None if first is None else first.mode, sweep.converged & ~sweep.aperiodic_points)
        required, level_notes = _required_damping(fd, sweep, classifier.required_damping, self.tolerance,
                                                  self.max_iterations, self.tolerances)
        notes += level_notes
        return interpret(
            sweep=sweep, crossings=crossings, speed=speed, frequency=frequency, mode_name=mode_name, coalescence=coal,
            divergence_speed=divergence_from_static(fd), unstable_from_zero=from_zero, reference=reference,
            classifier=classifier, notes=notes, required=required,
            model={**self.describe(), "converged": bool(sweep.converged.all()) and not refine_failed,
                   "unconverged_points": int(bad.sum()), "aperiodic_points": int(sweep.aperiodic_points.sum())},
            flow=flow,
        )

    def _convergence_note(self, sweep: PKSweep, first: Crossing | None, refine_failed: set) -> tuple[str, bool]:
        """The note on unconverged points (which mode, where, why), and whether no speed is reported.

        A crossing solved from the flutter equation stands whatever other modes do; the speed is
        withheld only when its own refinement failed, or when there is no crossing and some mode
        was lost below the top of the envelope (a crossing could hide there).
        """
        bad = ~sweep.converged
        why = "; ".join(f"{sweep.mode_names[j]}: {sweep.failures[j]}" for j in range(len(sweep.mode_names))
                        if bad[:, j].any() and sweep.failures[j])
        where = f"p-k roots unconverged at {int(bad.sum())} mode-points" + (f" ({why})" if why else "")
        if first is not None and first in refine_failed:
            return f"{where}; the flutter crossing could not be refined: no flutter speed is reported", True
        if first is None:
            if bad.any():
                return f"{where}: no flutter crossing among the converged roots, none is reported", True
            return "the flutter crossing could not be refined: no flutter speed is reported", True
        lost_below = bad[sweep.speeds < first.speed].any()
        if lost_below:
            return (f"{where}; the flutter point is solved from the flutter equation at a crossing where its mode "
                    "converged, so it stands, but a crossing of an unconverged mode at a lower speed would not be seen"), False
        return f"{where}, all above the flutter speed", False


def rest_roots(fd: FrequencyDomainSystem, top_speed: float, tolerance: float = PK.tolerance,
               max_iterations: int = PK.max_iterations) -> tuple[np.ndarray, np.ndarray]:
    """The p-k roots p [1/s] of the still-air modes at U -> 0+ and their slopes dp/dU [1/m] (NaN where
    Newton fails): the start of the p-k continuation (:meth:`PK.sweep`), for the methods that do not
    continue from rest (the k method)."""
    lam0, shapes0, _ = still_air_modes(fd)
    first = ZERO_SPEED * max(float(top_speed), 1.0)
    p, _, _, dp, conv = start_roots(PKEquation(fd), first, lam0, shapes0, tolerance, max_iterations)
    return np.where(conv, p, np.nan), np.where(conv, dp, np.nan)


def growth_from_rest(roots: np.ndarray, slopes: np.ndarray, speeds: np.ndarray, names, tolerances: Tolerances):
    """``(speed, omega, mode name, note)`` if a mode grows from rest and the sweep starts at U = 0, else None.

    Unstable from U -> 0+ only if a mode grows from rest (its root or its growth rate at U -> 0+,
    :func:`~wingflutter.flutter.detection.growing_at_rest`), never because of what it does at the
    first grid speed, which may already lie past a crossing at a positive speed. One rule for the
    p-k and k methods: ``roots`` and ``slopes`` [1/s, 1/m] are the p-k roots at rest (:func:`rest_roots`).
    """
    rest = np.isfinite(roots)
    growing = np.zeros(rest.size, dtype=bool)
    if rest.any():
        growing[rest] = growing_at_rest(roots[rest], slopes[rest], tolerances)
    if not (speeds[0] == 0.0 and growing.any()):
        return None
    j = int(np.flatnonzero(growing)[0])
    note = (f"unstable from U -> 0+: {names[j]} grows from rest (d sigma/dU = {slopes[j].real:.3g} 1/m at U -> 0+)")
    return float(speeds[0]), float(roots[j].imag), names[j], note


def _aperiodic_note(sweep: PKSweep) -> str:
    """Which modes become aperiodic, from which speed."""
    parts = []
    for j in sweep.aperiodic_of:
        u = sweep.speeds[sweep.aperiodic_points[:, j]]
        parts.append(f"{sweep.mode_names[j]} from U = {u.min():.6g} m/s")
    return ("aperiodic roots (the real roots of the p-k equation at k -> 0, where a mode has no oscillatory "
            "root): " + "; ".join(parts))


def _finite(lam: np.ndarray) -> np.ndarray:
    """``lam`` with NaN (unconverged) roots set to zero, so they neither count nor spoil a row's scale."""
    return np.where(np.isfinite(lam), lam, 0.0)


def _crossings(fd, sweep: PKSweep, tolerance, max_iterations, tolerances: Tolerances) -> tuple[list[Crossing], set]:
    """Refined damping sign changes of every mode, and the crossings whose refinement failed.

    A sign change between two converged oscillatory points is a flutter crossing, solved from the
    flutter equation (:func:`flutter_point`), else by Brent on the p-k damping. A sign change of
    an aperiodic (real) root is a divergence, at the static divergence speed in the bracket.
    """
    lam = _finite(sweep.mode_eigenvalues)
    unstable = is_unstable(lam, tolerances)
    aper = sweep.aperiodic_points
    statics = static_divergence_speeds(fd)
    out: list[Crossing] = []
    failed: set = set()
    for j in range(lam.shape[1]):
        for i in np.flatnonzero(unstable[1:, j] != unstable[:-1, j]):
            if not (sweep.converged[i, j] and sweep.converged[i + 1, j]):
                continue
            direction = 1 if unstable[i + 1, j] else -1
            if aper[i, j] or aper[i + 1, j]:
                speed = _divergence_in(statics, sweep.speeds[i], sweep.speeds[i + 1])
                out.append(Crossing(speed, 0.0, j, sweep.mode_names[j], direction, "divergence"))
                continue
            point = _harmonic_point(fd, sweep, i, j)
            ok = True
            if point is None:
                # Brent on the p-k damping brackets the crossing whatever the grid step; the
                # flutter equation started from its point then gives the exact flutter point.
                speed, value, ok = _refine(fd, sweep, i, j, tolerance, max_iterations, tolerances)
                point = _harmonic_from(fd, sweep, i, j, speed, abs(value.imag))
                ok = ok or point is not None
            if point is not None:
                speed, frequency = point
            else:
                frequency = abs(value.imag)
            crossing = Crossing(speed, frequency, j, sweep.mode_names[j], direction, "flutter")
            if not ok:
                failed.add(crossing)
            out.append(crossing)
    out.sort(key=lambda c: (c.speed, c.mode))
    return out, failed


def static_divergence_speeds(fd: FrequencyDomainSystem) -> np.ndarray:
    """Every U [m/s] > 0 with ``det(K - 0.5 rho U^2 Re Q(0)) = 0``, ascending."""
    q0 = 0.5 * fd.density * np.real(np.asarray(fd.aero(np.zeros(())))).reshape(fd.n_dof, fd.n_dof)
    z = scipy.linalg.eigvals(fd.stiffness, q0)
    z = z[np.isfinite(z)]
    scale = max(float(np.max(np.abs(z))) if z.size else 0.0, 1e-300)
    z = z.real[(np.abs(z.imag) <= 1e-9 * scale) & (z.real > 0.0)]
    return np.sort(np.sqrt(z))


def _divergence_in(statics: np.ndarray, u0: float, u1: float) -> float:
    """The static divergence speed in the bracket (widened by one bracket), else its midpoint."""
    du = u1 - u0
    inside = statics[(statics >= u0 - du) & (statics <= u1 + du)]
    return float(inside[np.argmin(np.abs(inside - 0.5 * (u0 + u1)))]) if inside.size else 0.5 * (u0 + u1)


def _harmonic_point(fd: FrequencyDomainSystem, sweep: PKSweep, i: int, j: int):
    """:func:`flutter_point` of mode j between grid speeds i and i + 1, if it lies in that interval.

    Started from the linear interpolation of the bracket to sigma = 0, in U and in 1/k = U/(omega b)
    (linear in U at a constant frequency, and 0 at U = 0, where k is infinite). The flutter
    equation has a root for every branch of the k method; one outside the grid interval (widened
    by one grid step, since the sign test has a threshold) or at a reduced frequency outside the
    bracket's range (widened by half of it) is another branch's, and is refused. Returns
    ``(U, omega)`` or None.
    """
    u0, u1 = float(sweep.speeds[i]), float(sweep.speeds[i + 1])
    l0, l1 = sweep.eigenvalues[i, j], sweep.eigenvalues[i + 1, j]
    t = float(np.clip(l0.real / (l0.real - l1.real), 0.0, 1.0)) if l0.real != l1.real else 0.5
    return _harmonic_from(fd, sweep, i, j, u0 + t * (u1 - u0), l0.imag + t * (l1.imag - l0.imag))


def _harmonic_from(fd: FrequencyDomainSystem, sweep: PKSweep, i: int, j: int, speed: float, omega: float):
    """:func:`flutter_point` started from ``speed`` [m/s] and ``omega`` [rad/s], accepted if it lies
    in the bracket of grid speeds i, i + 1 of mode j (see :func:`_harmonic_point`); ``(U, omega)`` or None."""
    u0, u1 = float(sweep.speeds[i]), float(sweep.speeds[i + 1])
    l0, l1 = sweep.eigenvalues[i, j], sweep.eigenvalues[i + 1, j]
    b = float(fd.reference_length)
    if not (speed > 0.0 and omega > 0.0):
        return None
    point = flutter_point(fd, speed, omega * b / speed)
    if point is None:
        return None
    u, k = point
    du = u1 - u0
    inv0, inv1 = u0 / (l0.imag * b), u1 / (l1.imag * b)
    inv_lo, inv_hi = min(inv0, inv1), max(inv0, inv1)
    if not (u0 - du <= u <= u1 + du and inv_lo / 1.5 <= 1.0 / k <= inv_hi / 0.5):
        return None
    return u, k * u / b


def flutter_matrix(fd: FrequencyDomainSystem, speed: float, k: float, q=None) -> np.ndarray:
    """Harmonic flutter matrix ``F = -omega^2 M + i omega D + K + iG - rho U^2 Q(k) / 2``, omega = k U / b_ref.

    Parameters
    ----------
    fd : FrequencyDomainSystem
    speed : float
        U [m/s].
    k : float
        Reduced frequency [-].
    q : ndarray (n, n), optional
        Q(k), if already evaluated.

    Returns
    -------
    ndarray (n, n) complex
        The p-k matrix at ``s = i omega``, which is singular at a flutter point.
    """
    omega = k * speed / float(fd.reference_length)
    q = np.asarray(fd.aero(np.array([k])))[0] if q is None else q
    return -omega * omega * fd.mass + 1j * omega * fd.damping + fd.complex_stiffness - 0.5 * fd.density * speed * speed * q


def _residual_and_jacobian(fd: FrequencyDomainSystem, speed: float, k: float, left, right):
    """Bordered residual ``r = 1 / (left^H F^-1 right)`` at (U, k) and its derivatives (dr/dU, dr/dk).

    r vanishes exactly where F is singular (for ``left``, ``right`` not orthogonal to its null
    vectors) and is smooth there, unlike det F, whose size depends on every other mode.
    ``dr = r^2 left^H F^-1 dF F^-1 right``; dF/dU is analytic, dF/dk needs dQ/dk by a central
    difference of relative step ``K_STEP``.
    """
    b = float(fd.reference_length)
    h = K_STEP * k
    q = np.asarray(fd.aero(np.array([k - h, k, k + h])))
    f = flutter_matrix(fd, speed, k, q[1])
    omega = k * speed / b
    inertia = -2.0 * omega * fd.mass + 1j * fd.damping
    df_du = (k / b) * inertia - fd.density * speed * q[1]
    df_dk = (speed / b) * inertia - 0.5 * fd.density * speed * speed * (q[2] - q[0]) / (2.0 * h)
    x = np.linalg.solve(f, right)
    w = np.linalg.solve(f.conj().T, left)
    r = 1.0 / np.vdot(left, x)
    return r, r * r * np.vdot(w, df_du @ x), r * r * np.vdot(w, df_dk @ x)


def flutter_point(fd: FrequencyDomainSystem, speed: float, k: float):
    """The flutter point (U, k) nearest ``(speed, k)``: F(U, k) singular, by Newton in two real unknowns.

    The bordering vectors are the singular vectors of the smallest singular value of F at the
    start, which approximate the flutter mode's left and right null vectors. Newton stops when
    both relative steps are below ``8 eps^(1/2)``; the error after that step is of order the
    square of it, i.e. round-off.

    Parameters
    ----------
    fd : FrequencyDomainSystem
    speed : float
        Starting U [m/s].
    k : float
        Starting reduced frequency [-] (positive).

    Returns
    -------
    tuple (U [m/s], k [-]) or None
        None if Newton does not converge within ``NEWTON_LIMIT`` steps or leaves U, k > 0.
    """
    u_svd, _, vh = np.linalg.svd(flutter_matrix(fd, speed, k))
    left, right = u_svd[:, -1], vh[-1].conj()
    stop = 8.0 * np.sqrt(EPS)
    for _ in range(NEWTON_LIMIT):
        if not (speed > 0.0 and k > 0.0 and np.isfinite(speed) and np.isfinite(k)):
            return None
        try:
            r, r_u, r_k = _residual_and_jacobian(fd, speed, k, left, right)
            jac = np.array([[r_u.real, r_k.real], [r_u.imag, r_k.imag]])
            du, dk = np.linalg.solve(jac, [-r.real, -r.imag])
        except np.linalg.LinAlgError:
            return None
        speed, k = speed + du, k + dk
        if abs(du) <= stop * abs(speed) and abs(dk) <= stop * abs(k):
            return (float(speed), float(k)) if speed > 0.0 and k > 0.0 else None
    return None


def _refine(fd, sweep: PKSweep, i: int, j: int, tolerance, max_iterations, tolerances: Tolerances,
            level: float | None = None):
    """Brent on the p-k damping of mode j between grid speeds i and i + 1: ``(U, root, ok)``.

    The damping is sigma [1/s], or with a ``level`` [-] g - level (g = 2 sigma / omega); an end
    already past the level, to round-off, is then the crossing. The sweep flags a root unstable
    only above a round-off threshold (:func:`~wingflutter.core.tolerances.is_unstable`), so the
    flagged step may hold no sign change of sigma itself, whose zero is the flutter point: Brent
    then brackets the sign change of mode j nearest to it (:func:`_sign_change_near`).
    """
    if level is None:
        i = _sign_change_near(sweep.mode_eigenvalues[:, j].real, i)
    u0, u1 = float(sweep.speeds[i]), float(sweep.speeds[i + 1])
    l0, l1 = sweep.mode_eigenvalues[i, j], sweep.mode_eigenvalues[i + 1, j]
    shape = sweep.shapes[i, :, j][None]
    eq = PKEquation(fd)
    state = {"ok": True}

    def root(u):
        if u == u0:
            return l0
        if u == u1:
            return l1
        guess = l0 + (u - u0) / (u1 - u0) * (l1 - l0)
        p, _, _, _, conv, _ = newton(eq, np.array([u]), np.array([guess]), shape.conj(), shape, tolerance, 4 * max_iterations)
        state["ok"] &= bool(conv[0])
        return p[0]

    def damping(u):
        p = root(u)
        return p.real if level is None else 2.0 * p.real / p.imag - level

    if level is not None and (damping(u0) >= 0.0 or damping(u1) <= 0.0):
        u = u0 if damping(u0) >= 0.0 else u1
    else:
        u = bracketed_root(damping, u0, u1, tolerances)
    return float(u), root(u), state["ok"]


def _sign_change_near(sigma: np.ndarray, i: int) -> int:
    """The grid step k nearest to step i (k itself on a tie: the lower) over which ``sigma`` [1/s]
    changes sign or reaches zero; i where it has none (unconverged points, NaN, count as none)."""
    changes = np.flatnonzero(sigma[1:] * sigma[:-1] <= 0.0)
    return i if changes.size == 0 else int(changes[np.argmin(np.abs(changes - i))])


def _required_damping(fd, sweep: PKSweep, level, tolerance, max_iterations, tolerances: Tolerances):
    """Where a mode's p-k damping g = 2 sigma / omega first rises above ``level`` [-] (None: not asked), and notes.

    Each grid step where a converged oscillatory root rises above it is refined by Brent on the
    p-k roots (:func:`_refine`).
    """
    if level is None:
        return None, []

    def crossings():
        out = []
        for i, j in level_steps(sweep, level, tolerances):
            u, p, _ = _refine(fd, sweep, i, j, tolerance, max_iterations, tolerances, level)
            out.append(Crossing(u, float(abs(p.imag)), j, sweep.mode_names[j], 1, LEVEL_KIND, u))
        return out

    return first_above_level(sweep, level, crossings, tolerances)
