"""Exact flutter of many typical sections with Theodorsen aerodynamics at once: the p-k answer, batched.

The designs are arrays of the :class:`~wingflutter.structure.section.TypicalSection` fields, as
for the steady batch (:mod:`wingflutter.campaign.batch`), assembled by the per-design path's
functions (:func:`~wingflutter.structure.section.section_mass_matrix`,
:func:`~wingflutter.structure.section.section_stiffness_matrix`,
:func:`~wingflutter.aero.theodorsen.section_aero_terms`) and solved by
:func:`wingflutter.numerics.harmonic_batch.harmonic_flutter`: the lowest speed in the envelope where
a p-k root crosses to growth, the flutter point of ``analyze(section, aero=Theodorsen(),
method=PK())`` (and of ``KMethod``).

**Instability from U -> 0+** follows the p-k method: with an envelope from ``speed_min = 0``, a
design whose root at rest grows (:func:`~wingflutter.flutter.detection.growing_at_rest` of the
roots at the p-k method's first speed, :data:`~wingflutter.flutter.pk.ZERO_SPEED` times the top
speed) has U_F = 0 at that root's frequency (k_F infinite).

**Divergence**: the lowest U > 0 with :math:`\\det(K - \\tfrac12\\rho U^2 \\operatorname{Re} Q(0)) = 0`,
a quadratic in :math:`U^2` (:func:`~wingflutter.flutter.pk.divergence_from_static`).

**Status** by :func:`~wingflutter.campaign.status.status_codes`; a design the batch cannot decide
(:class:`~wingflutter.numerics.harmonic_batch.HarmonicFlutter` ``decided``) is ``not converged``.

**Mechanism** by the rule of :mod:`wingflutter.flutter.classify` as the p-k method applies it:
the closest relative separation of the p-k frequencies of the two structural modes from
``speed_min`` up to U_F (at ``speed_min`` alone for U_F = 0), hard if it is at most
``coalescence_tolerance``. The batch reads it on the continuous range, as the steady batch does
(:mod:`wingflutter.campaign.batch`), not on a user's grid: the roots of both branches are
continued from rest in all designs at once (:mod:`wingflutter.numerics.pk_batch`) over
:data:`MECHANISM_POINTS` speeds graded towards U_F (where the frequencies of a hard flutter close
fastest), then over :data:`FINE_POINTS` speeds about the grid minimum, and last at the closest
approach of the frequencies' Hermite interpolants there. The roots are followed by the p-k
continuation's own rule (:mod:`~wingflutter.numerics.pk_batch`): where a heavily damped root
ceases to exist below U_F (its fixed point meets another and vanishes: a fold, on about 3 % of
the flutter designs of the benchmark's ranges), the step that fails is bisected down to that
continuation's smallest step, never stepped over. There the root curve is followed through the
fold (:mod:`wingflutter.numerics.pk_fold`): where the fixed points form an S the branch continues
on its upper branch, as the per-design continuation's does; elsewhere it is lost there as the p-k
method turns it aperiodic, and the minimum is over the speeds where both branches oscillate, as
the rule takes it (:func:`~wingflutter.numerics.pk_batch.closest_separation`). Every design is so
decided in the batch; only one without two oscillatory roots at rest would be
``mechanism_ambiguous``, its label left to the per-design analysis
(:mod:`wingflutter.campaign.section_batch`), as in the Jones / Peters batch. Near a fold the
frequencies close like the square root of the distance to it, faster than a 1 m/s grid resolves:
the per-design label there is that of its grid, the batch's that of the continuous range (the
tests compare them within the grid's resolution).

**Kernels.** With numba installed (the ``fast`` extra) the classification's search (the roots at
rest, their tracking over the three grids, the separations and the Hermite closest approach) can
run as one compiled loop over designs (:func:`wingflutter.campaign.theodorsen_fused.search`), the
same operations as :func:`_search` with :func:`~wingflutter.numerics.pk_batch.track_roots`, which
remains the path without numba (``solve_theodorsen_batch(kernel=...)``); both give the same labels
and separations up to round-off. By default the compiled loop runs where it pays for numba's start
in the process: batches of :data:`FUSED_MIN_DESIGNS` designs or more, and any batch once it is
loaded (:func:`prepare_kernel`, which the sweep runner calls before its workers fork). On the
benchmark's 100,000 random designs (``benchmarks/bench_theodorsen_batch.py``, one process,
processor time, a shared loaded machine) the batch with the classification runs at 53,700
designs/s compiled against 8,200 with numpy (the boundary alone: 225,000), and at 110,600
designs/s end to end on two processes, none left to the per-design classifier: the tracking's
evaluations of det F (24 steps of two roots, ~1.3 Newton iterations each, the bisection of the
folds of ~3 % of the flutter designs and the arclength search past each) dominate, at ~160 ns
each compiled (C(k) ~70 ns of it).

Designs are solved in blocks of :data:`BLOCK`; no Python loop runs over designs outside the
compiled kernel.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import numpy as np

from wingflutter.aero.theodorsen import section_aero_terms
from wingflutter.campaign.status import status_codes
from wingflutter.core.tolerances import DEFAULT_TOLERANCES
from wingflutter.flutter.detection import growing_at_rest
from wingflutter.flutter.pk import ZERO_SPEED
from wingflutter.numerics.harmonic_batch import SectionArrays, harmonic_flutter, mixed_determinant, rest_roots
from wingflutter.numerics.hurwitz import quadratic_roots
from wingflutter.numerics.pk_batch import closest_separation, hermite_minimum, step_floor, track_roots
from wingflutter.structure.section import section_mass_matrix, section_stiffness_matrix

KERNELS = ("auto", "fused", "numpy")
# numba's start in a process (its import and the load of the cached kernel, under a second) pays for
# itself from about this many designs: the compiled search saves ~50 us per design on one core
# (benchmarks/bench_theodorsen_batch.py), so 0.8 s from about 16,000 designs.
FUSED_MIN_DESIGNS = 20_000
# Designs per block: the scan runs in chunks of harmonic_batch.SCAN_ROWS designs, so a block's
# memory is that of its brackets (a few MB); 16384, as the steady batch, keeps numpy's per-call
# overhead small beside the arithmetic (benchmarks/bench_theodorsen_batch.py).
BLOCK = 16384
# A still-air root damped by more than this many times the p-k method's neutral band
# (core.tolerances.unstable |p|_max) cannot grow at rest: at the p-k method's first speed,
# ZERO_SPEED U_max, its aerodynamic growth is a fraction ZERO_SPEED U_max |dp/dU| / |p| of order
# 1e-7 U_max / (b omega), which would have to exceed 2^10 x 2^-20 = 1e-3.
REST_MARGIN = 2.0**10
# Speeds of the mechanism's coarse search on [speed_min, U_F]: at the fractions GRADED of the range,
# steps from 12 % of it at speed_min down to 0.4 % at U_F, where the frequencies of a hard flutter
# close like sqrt(U_F - U) and the heavily damped root turns fastest (a uniform grid missed such
# minima by up to 0.03 in the separation on the tests' designs); the steps are halved where a
# correction fails (numerics.pk_batch.track_roots), so they only need to be right for most designs.
MECHANISM_POINTS = 17
GRADED = 1.0 - (1.0 - np.linspace(0.0, 1.0, MECHANISM_POINTS)) ** 2
# Speeds of the fine search between the two neighbours of the coarse minimum: 4 steps of half a
# coarse step, followed by one more to the closest approach of the frequencies' cubic Hermite
# interpolants (numerics.pk_batch.hermite_minimum) about the fine minimum, within 1/16 of a fine
# step. On 20,000 of the benchmark's designs that misses a 97-point fine search's minimum by more
# than 1e-3 on 413 designs where 8 steps of a quarter of a coarse step miss it on 494, at 5 of
# their 8 corrections.
FINE_POINTS = 5
# Speeds of the continuation from rest up to a speed_min > 0, which the p-k method also starts from
# rest: four steps of a quarter of speed_min, halved where needed.
APPROACH_POINTS = 4
FIELDS = ("semichord", "mass_per_span", "pitch_inertia", "elastic_axis", "cg_offset", "plunge_stiffness",
          "pitch_stiffness", "structural_damping", "density", "lift_slope", "speed_min", "speed_max",
          "coalescence_tolerance")


@dataclass(frozen=True)
class TheodorsenBatchResult:
    """Per-design results, arrays of shape (n,).

    Attributes
    ----------
    flutter_speed : float array
        U_F [m/s]: NaN where there is none in the envelope or the design is not decided, 0.0 when
        unstable from U -> 0+.
    flutter_frequency : float array
        omega_F [rad/s] (NaN where U_F is).
    reduced_frequency : float array
        k_F = omega_F b / U_F [-] (infinite when unstable from U -> 0+).
    divergence_speed : float array
        Lowest U_D [m/s] at any speed, NaN where there is none.
    status : int8 array
        Index into :data:`wingflutter.campaign.status.STATUSES`.
    unstable_from_zero : bool array
    mechanism : int8 array
        Index into :data:`wingflutter.campaign.batch.MECHANISMS` (``none``, ``soft``, ``hard``):
        ``none`` where U_F is NaN, and where ``mechanism_ambiguous``.
    closest_separation : float array
        The closest relative separation of the two branch frequencies on [speed_min, U_F] [-]
        (module docstring); NaN where U_F is, where ``mechanism_ambiguous``, and where the two
        branches never both oscillate on that range (then ``soft``, as the per-design classifier says).
    mechanism_ambiguous : bool array
        A design with a flutter speed whose mechanism the batch leaves to the per-design classifier:
        one without two oscillatory roots at rest (as in
        :class:`~wingflutter.campaign.batch_state.StateBatchResult`), and every design that flutters
        when the batch is asked not to classify (``mechanism=False``).
    """

    flutter_speed: np.ndarray
    flutter_frequency: np.ndarray
    reduced_frequency: np.ndarray
    divergence_speed: np.ndarray
    status: np.ndarray
    unstable_from_zero: np.ndarray
    mechanism: np.ndarray
    closest_separation: np.ndarray
    mechanism_ambiguous: np.ndarray


def section_arrays(*, semichord, mass_per_span, pitch_inertia, elastic_axis, cg_offset, plunge_stiffness,
                   pitch_stiffness, structural_damping, density, lift_slope) -> SectionArrays:
    """The :class:`~wingflutter.numerics.harmonic_batch.SectionArrays` of arrays of designs (n,)."""
    b, m, i_a, a, x_a, kh, ka, g, rho, cla = np.broadcast_arrays(*(np.atleast_1d(np.asarray(v, dtype=float)) for v in (
        semichord, mass_per_span, pitch_inertia, elastic_axis, cg_offset, plunge_stiffness, pitch_stiffness,
        structural_damping, density, lift_slope)))
    return SectionArrays(mass=section_mass_matrix(m, i_a, b, x_a), stiffness=section_stiffness_matrix(kh, ka),
                         structural_damping=g, aero=section_aero_terms(b, a, rho, cla), density=rho, semichord=b)


def solve_theodorsen_batch(*, semichord, mass_per_span, pitch_inertia, elastic_axis, cg_offset, plunge_stiffness,
                           pitch_stiffness, density, structural_damping=0.0, lift_slope=2.0 * math.pi, speed_min=0.0,
                           speed_max=250.0, coalescence_tolerance=0.1, mechanism=True,
                           kernel="auto") -> TheodorsenBatchResult:
    """Flutter (the p-k method's first onset) and divergence of every design, vectorised.

    Parameters
    ----------
    semichord, mass_per_span, pitch_inertia, elastic_axis, cg_offset, plunge_stiffness, pitch_stiffness : array_like
        The :class:`~wingflutter.structure.section.TypicalSection` fields per design
        (b [m], m [kg/m], I_alpha [kg m^2/m], a [-], x_alpha [-], k_h [N/m/m], k_alpha [N m/rad/m]).
    density : array_like
        rho [kg/m^3].
    structural_damping : array_like
        g [-] (stiffness K(1 + ig)).
    lift_slope : array_like
        C_L_alpha [1/rad] of the circulatory terms.
    speed_min, speed_max : array_like
        The envelope [m/s].
    coalescence_tolerance : array_like
        epsilon_c [-] of :class:`~wingflutter.flutter.classify.Classifier`.
    mechanism : bool
        Classify hard / soft (False marks every flutter design ``mechanism_ambiguous``, for benchmarks of the
        boundary alone).
    kernel : {"auto", "fused", "numpy"}
        The root tracking of the classification: ``"fused"`` the compiled loop of
        :mod:`wingflutter.campaign.theodorsen_fused` (needs numba, the ``fast`` extra); ``"numpy"``
        array operations (:func:`~wingflutter.numerics.pk_batch.track_roots`); ``"auto"`` fused
        where numba is installed and there are at least :data:`FUSED_MIN_DESIGNS` designs.

    Returns
    -------
    TheodorsenBatchResult

    Raises
    ------
    ValueError
        If a plunge stiffness is not positive: the p-k and k methods need every mode oscillatory
        in vacuo, and so does this solver. Other fields are assumed valid (see
        :mod:`wingflutter.campaign.sweep_def`).
    """
    values = dict(semichord=semichord, mass_per_span=mass_per_span, pitch_inertia=pitch_inertia,
                  elastic_axis=elastic_axis, cg_offset=cg_offset, plunge_stiffness=plunge_stiffness,
                  pitch_stiffness=pitch_stiffness, structural_damping=structural_damping, density=density,
                  lift_slope=lift_slope, speed_min=speed_min, speed_max=speed_max,
                  coalescence_tolerance=coalescence_tolerance)
    inputs = dict(zip(FIELDS, np.broadcast_arrays(*(np.atleast_1d(np.asarray(values[f], dtype=float)) for f in FIELDS))))
    bad = ~(inputs["plunge_stiffness"] > 0.0)
    if bad.any():
        raise ValueError(f"plunge_stiffness must be positive for the Theodorsen batch (every mode oscillatory in vacuo), "
                         f"got {inputs['plunge_stiffness'][bad][0]!r}")
    n = inputs["semichord"].shape[0]
    track = _tracker(kernel, n)
    parts = [_solve_block({f: x[s:s + BLOCK] for f, x in inputs.items()}, mechanism, track) for s in range(0, n, BLOCK)]
    return TheodorsenBatchResult(**{name: np.concatenate([p[name] for p in parts]) for name in parts[0]})


def prepare_kernel(designs: int) -> None:
    """Load the compiled tracking in this process now, if numba is installed and a sweep of ``designs``
    designs would run it (at least :data:`FUSED_MIN_DESIGNS`): ``"auto"`` then runs it on any number
    of designs. The runner calls this before the embedded engine forks its workers, which so start
    with it loaded rather than each paying numba's start."""
    if designs < FUSED_MIN_DESIGNS:
        return
    from wingflutter.campaign import theodorsen_fused

    if theodorsen_fused.AVAILABLE:
        solve_theodorsen_batch(**PROBE, kernel="fused")


# One flutter design (the Hodges & Pierce section): the compiled tracking's first call.
PROBE = dict(semichord=1.0, mass_per_span=77.0, pitch_inertia=18.5, elastic_axis=-0.2, cg_offset=0.1,
             plunge_stiffness=3.1e4, pitch_stiffness=4.6e4, density=1.225)


def _tracker(kernel: str, n: int):
    """The root tracking that ``kernel`` picks for n designs (:func:`solve_theodorsen_batch`)."""
    if kernel not in KERNELS:
        raise ValueError(f"kernel must be one of {KERNELS}, got {kernel!r}")
    if kernel == "auto" and n < FUSED_MIN_DESIGNS:
        # Not worth numba's start: only where the kernel is loaded already (numba is not even imported).
        fused = sys.modules.get("wingflutter.campaign.theodorsen_fused")
        return fused.track_roots if fused is not None and fused.loaded() else track_roots
    if kernel == "numpy":
        return track_roots
    from wingflutter.campaign import theodorsen_fused

    if kernel == "fused" and not theodorsen_fused.AVAILABLE:
        raise ValueError('kernel "fused" needs numba: pip install "wingflutter[fast]"')
    return theodorsen_fused.track_roots if theodorsen_fused.AVAILABLE else track_roots


def _solve_block(x: dict, classify: bool, track) -> dict:
    lo, hi, tol = x.pop("speed_min"), x.pop("speed_max"), x.pop("coalescence_tolerance")
    sections = section_arrays(**x)
    onset = harmonic_flutter(sections, lo, hi)
    speed, omega, k = onset.speed.copy(), onset.frequency.copy(), onset.reduced_frequency.copy()
    from_zero, omega_rest = _unstable_from_rest(sections, onset.still_air, lo, hi)
    speed[from_zero] = 0.0
    omega[from_zero] = omega_rest[from_zero]
    k[from_zero] = np.inf
    decided = onset.decided | from_zero
    divergence = _divergence(sections)
    flutters = ~np.isnan(speed)
    if classify:
        separation = _closest_separation(sections, onset.still_air, speed, lo, hi, track)
        # As the Jones / Peters batch: only a design without two oscillatory roots at rest is left open.
        oscillatory = np.all(np.isfinite(onset.still_air) & (onset.still_air.imag > 0.0), axis=1)
        ambiguous = flutters & ~oscillatory
    else:
        separation, ambiguous = np.full(speed.shape, np.nan), flutters
    # The rule of wingflutter.flutter.classify: hard where the closest separation is within the tolerance, soft
    # otherwise (also where the two branches never both oscillate on the range: no separation).
    mechanism = np.where(~flutters | ambiguous, 0, np.where(separation <= tol, 2, 1)).astype(np.int8)
    separation = np.where(ambiguous, np.nan, separation)
    return {"flutter_speed": speed, "flutter_frequency": omega, "reduced_frequency": k, "divergence_speed": divergence,
            "status": status_codes(speed, divergence, hi, from_zero, decided), "unstable_from_zero": from_zero,
            "mechanism": mechanism, "closest_separation": separation, "mechanism_ambiguous": ambiguous}


def _closest_separation(sections: SectionArrays, p0, speed, lo, hi, track):
    """The closest relative separation of the branch frequencies on [lo, U_F] per design (NaN where none).

    On :data:`MECHANISM_POINTS` speeds from lo to U_F (:data:`GRADED`; at lo alone where U_F = lo,
    which includes U_F = 0), preceded where lo > 0 by :data:`APPROACH_POINTS` from rest, the roots
    are continued from rest (:func:`~wingflutter.numerics.pk_batch.track_roots`) and their closest
    separation taken (:func:`~wingflutter.numerics.pk_batch.closest_separation`); then again on
    :data:`FINE_POINTS` equally spaced speeds between the neighbours of that grid minimum,
    continued from the lower one, and last at the closest approach of the frequencies' Hermite
    interpolants about the fine minimum (:func:`~wingflutter.numerics.pk_batch.hermite_minimum`),
    continued from the fine speed below it. ``track`` is :func:`~wingflutter.numerics.pk_batch.track_roots`
    or its compiled twin (:func:`_tracker`), which runs the whole search compiled (:func:`_compiled_search`).
    """
    n = speed.size
    out = np.full(n, np.nan)
    rows = np.flatnonzero(~np.isnan(speed))
    if rows.size == 0:
        return out
    rest = ZERO_SPEED * np.maximum(hi[rows], 1.0)
    floor = step_floor(hi[rows])
    search = _search if track is track_roots else _compiled_search
    top = np.maximum(speed[rows], lo[rows])
    for group, before in ((lo[rows] == 0.0, 0), (lo[rows] > 0.0, APPROACH_POINTS)):
        at = np.flatnonzero(group)
        if at.size == 0:
            continue
        i = rows[at]
        part = sections.take(i)
        grid = lo[i, None] + (top[at] - lo[i])[:, None] * GRADED
        if before:
            grid = np.hstack([lo[i, None] * np.linspace(0.0, 1.0, before, endpoint=False), grid])
        grid = np.maximum(grid, rest[at, None])
        out[i] = search(part, p0[i], rest[at], grid, before, floor[at])
    return out


def _search(part: SectionArrays, still_air, rest, grid, before: int, floor):
    """The closest separation from column ``before`` of ``grid`` (N, S) on, (N,), with numpy
    (:func:`_closest_separation`): the still-air roots ``still_air`` (N, 2) carried to the speeds ``rest``
    (N,) (:func:`~wingflutter.numerics.harmonic_batch.rest_roots`) and tracked over the grid with the
    smallest steps ``floor`` (N,), then over :data:`FINE_POINTS` speeds between the neighbours of its minimum,
    then to the closest approach of the frequencies' Hermite interpolants about the fine minimum. Its compiled
    twin is :func:`wingflutter.campaign.theodorsen_fused.search`."""
    start, slopes = rest_roots(part, still_air, rest)
    tracked = track_roots(part, start, slopes, grid, floor)
    coarse, best = closest_separation(grid, tracked, before)
    r = np.flatnonzero(np.isfinite(coarse))
    a, b = np.maximum(best[r] - 1, before), np.minimum(best[r] + 1, grid.shape[1] - 1)
    # Up to the last speed reached where the design was lost before the upper neighbour: the roots exist there.
    top = np.minimum(grid[r, b], tracked.last_speed[r])
    fine = grid[r, a, None] + (top - grid[r, a])[:, None] * _FINE_T
    sub = part.take(r)
    fine_tracked = track_roots(sub, tracked.roots[r, a], tracked.slopes[r, a], fine, floor[r])
    refined, fine_best = closest_separation(fine, fine_tracked, 0)
    f = np.flatnonzero(np.isfinite(refined))
    closest, a = hermite_minimum(fine, fine_tracked, f, fine_best[f], 0)
    last = np.stack([fine[f, a], closest], axis=1)
    final, _ = closest_separation(
        last, track_roots(sub.take(f), fine_tracked.roots[f, a], fine_tracked.slopes[f, a], last, floor[r[f]]), 0)
    refined[f] = np.fmin(refined[f], final)
    coarse[r] = np.fmin(coarse[r], refined)
    return coarse


def _compiled_search(part: SectionArrays, still_air, rest, grid, before: int, floor):
    """:func:`_search` in the compiled loop over designs (:func:`wingflutter.campaign.theodorsen_fused.search`)."""
    from wingflutter.campaign import theodorsen_fused

    return theodorsen_fused.search(part, still_air, rest, grid, before, _FINE_T, floor)


# The fine search's speeds, as fractions of the span between the coarse minimum's neighbours.
_FINE_T = np.linspace(0.0, 1.0, FINE_POINTS)


def _unstable_from_rest(sections: SectionArrays, p0, lo, hi):
    """The p-k method's instability from U -> 0+ per design, and the growing root's frequency [rad/s] (NaN if none).

    Only an envelope from ``speed_min = 0`` can be, and only a design with a still-air root within
    :data:`REST_MARGIN` times the p-k method's neutral band of the axis (a damped root lies
    :math:`g\\omega/2` below it) is solved for its tangent; the others cannot grow at rest.
    """
    omega = np.full(lo.shape, np.nan)
    near = np.abs(p0.real) <= REST_MARGIN * DEFAULT_TOLERANCES.unstable * np.max(np.abs(p0), axis=1, keepdims=True)
    rows = np.flatnonzero((lo == 0.0) & near.any(axis=1))
    from_zero = np.zeros(lo.shape, bool)
    if rows.size:
        roots, slopes = rest_roots(sections.take(rows), p0[rows], ZERO_SPEED * np.maximum(hi[rows], 1.0))
        growing = growing_at_rest(roots, slopes, DEFAULT_TOLERANCES)
        grows = growing.any(axis=1)
        from_zero[rows] = grows
        omega[rows[grows]] = roots[grows, np.argmax(growing[grows], axis=1)].imag
    return from_zero, omega


def _divergence(sections: SectionArrays) -> np.ndarray:
    """Lowest U > 0 [m/s] with det(K - 0.5 rho U^2 Re Q(0)) = 0, NaN where there is none; Re Q(0) = Q_cs (C(0) = 1)."""
    k = sections.stiffness
    q0 = 0.5 * sections.density[:, None, None] * sections.aero[3]
    mixed = mixed_determinant
    roots, _ = quadratic_roots(0.5 * mixed(k, k), -mixed(k, q0), 0.5 * mixed(q0, q0))
    with np.errstate(invalid="ignore"):
        return np.sqrt(np.fmin(*(np.where(w > 0.0, w, np.nan) for w in roots)))


__all__ = ["TheodorsenBatchResult", "section_arrays", "solve_theodorsen_batch"]
