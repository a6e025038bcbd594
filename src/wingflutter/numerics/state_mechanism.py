r"""The closest approach of the two structural frequencies of many finite-state systems at once.

The hard / soft rule of :mod:`wingflutter.flutter.classify` compares the smallest relative
separation

.. math::

    s(U) = \frac{|\omega_1(U) - \omega_2(U)|}{(\omega_1(U) + \omega_2(U))/2}

of the two structural branches (plunge and pitch of a typical section; the aerodynamic lag or
inflow roots are not reported branches) over the speeds from speed_min up to the flutter speed
U_F with a tolerance. This module computes that minimum as a continuous minimum on [lo, hi]
(the caller passes lo = speed_min and hi = max(U_F, speed_min), so [speed_min, speed_min] for
U_F = 0) for D systems :math:`A(U) = A_0 + U A_1 + U^2 A_2` of one layout, with array operations
over the designs and no per-design tracker:

1. **Branches from rest.** At U = 0 the lag roots sit at zero and the structural roots are the
   two roots of largest positive frequency (the in-vacuo modes with apparent mass); a design
   without two of them above ``real_root`` is ambiguous. The systems have two structural
   coordinates (the pair is the whole set of reported branches).
2. **Coarse grid.** Each structural root is continued over :data:`COARSE_STEPS` + 1 equally
   spaced speeds of [lo, hi] (and :data:`REST_STEPS` + 1 of [0, lo] when lo > 0, to carry the
   branches from rest) from a prediction: the first-order step from rest with the exact slope
   d lambda / dU at U = 0, the linear extrapolation of the last two speeds after that (both miss
   by O(h^2 lambda'')). At each speed the pair is found by Newton's method on the 2 x 2
   structural determinant with the lag states eliminated from the predictions
   (:func:`_pair_near`), without the whole spectrum: the acceptance below needs of the other roots
   only their distances to the pair, and those are bounded from below in closed form. The pair's
   eigenvectors follow from the determinant's null vectors; the similarity they make deflates the
   pair and leaves the N lag roots as the eigenvalues of an N x N block, the lag poles
   :math:`U\Lambda` plus a rank-two coupling in the eigenvector basis of the lag matrix. Two
   lower bounds of a root's distance to them hold for any matrix: :math:`1/\|(M - s)^{-1}\|_F`
   (:math:`\sigma_{min}(M - s I)` is at most the distance of s to every eigenvalue of M; the
   resolvent by Woodbury's identity, one 2 x 2 inverse), and Gershgorin's discs of the block's rows
   and of its columns; the larger of the two, less the deflation's round-off
   :math:`\epsilon\kappa(T)\|A\|_1`, is the bound (at least half the exact distance for 80 % of
   the roots of random sections, median 0.999). A step these bounds do not decide, or whose pair
   Newton's method does not give, is matched on the whole spectrum (``eigvals``) with the exact
   distances at both ends, as without the bounds.
3. **Acceptance**, the rule of :mod:`wingflutter.numerics.continuation`: the two predictions
   are assigned to two distinct upper roots (the optimal assignment), and every match must miss
   its prediction by less than ``ACCEPT`` = 1/4 of its root's distance to every root outside
   the pair at both ends of the step, so that no other pairing is close. With the bounds of step
   2, a step is decided where each miss is below 1/4 of its root's bounded distance at both ends
   and of its distance to the other root of the pair: then each prediction's nearest root is its
   own by more than three times its miss, the assignment on the whole spectrum would pick the same
   two, and its exact distances, at least the bounds, would accept them (:func:`_step`); other
   steps take the whole spectrum and the rule as it stands. s depends on the pair as a set, so
   the two structural roots may come close to each other (a near coalescence, or a frequency
   crossing) without making the step ambiguous, and which of them continues which is
   never needed: at a veering of the two a first-order prediction cannot tell an exact crossing
   from a near one, so no crossing is claimed; the refinement below finds the minimum.

   A rejected step whose end has one oscillatory pair fewer than its start, with the other
   mode's match accepted on its own, is the pair of the mode nearer the real axis meeting it
   (an exceptional point, where no prediction is accurate): s is infinite from there. Which real
   root continues that mode through the real axis is decided by round-off, so any later
   oscillatory pair may be that mode again: the other mode is continued alone (the same
   acceptance, against its distance to every other root), and the smallest relative separation
   of its frequency from that of any other oscillatory root at the later grid speeds bounds s
   there from below (``bound``).

   A design with any other rejected step is tracked again on a grid twice as fine, up to
   :data:`MAX_DOUBLINGS` times; then it is ambiguous. The caller continues such a design, and
   one whose bound leaves its label open, by :func:`continued_separation`: the per-design
   sweep's rule on every root, which decides what this tracking cannot (the step before a
   mode's exceptional point, where its root nears its own mirror image faster than a
   prediction can follow; a mode whose real root later pairs with a lag root, which then is
   that mode, :meth:`wingflutter.core.sweep.Sweep.mode_eigenvalues`).
4. **The minimum** of s about the two lowest local minima of the grid: the bracket of an
   interior one's two neighbours (of an end one's neighbour and their midpoint, since the
   minimum may lie inside the end step) is halved :data:`HALVINGS` times (two new speeds a
   time, each root found by Newton's method on the 2 x 2 structural determinant with the lag
   states eliminated, :func:`_newton_roots`, from the quadratic interpolation of the bracket's,
   and accepted by the rule of step 3 with the gaps known at the bracket's speeds; where Newton
   fails or that is not met, the whole spectrum (``eigvals``) and the rule of step 3 decide),
   then refined by a parabola through s^2 (smooth at a frequency crossing and at a veering
   alike, where s itself has a corner), as the steady batch
   (:func:`wingflutter.campaign.batch.closest_relative_separation`) and the p-method's sweep do.

**Resolution.** Like any sampling, the coarse grid sees a dip of s only where it samples it:
one narrower than a grid step whose neighbours both lie above the minimum elsewhere is missed
(as the per-design sweep misses one narrower than its own step). And where two roots are about
to coalesce, s falls like a square root, no parabola fits, and the minimum is that of the final
bracket's samples, to a few 1e-3 at such sharp minima (always far below the default tolerance).

**Cost.** Per design with a flutter speed, 16 coarse speeds of Newton's method on the 2 x 2
determinant and the closed-form bounds (``eigvals`` of A(U) only at the few steps the bounds do
not decide: 3 to 4 % of them on random Peters-6 sections), and about 10 Newton solves of the
halvings and end-step midpoints, both compiled with the ``fast`` extra (numba), one loop over
designs (:mod:`~wingflutter.numerics.state_mechanism_fused`, equal to the numpy form to
round-off): the classification costs 56 instead of 124 us per Jones design and 111 instead of 281
per Peters-6 design against the 16 coarse ``eigvals`` of the whole spectrum, the same labels,
the separations equal to 1e-10 but at sharp minima (``benchmarks/bench_state_batch.py``). In
numpy the pair and its bounds cost more than ``eigvals`` (8 against 6 us per Jones design and
speed): without the extra every coarse step takes the whole spectrum, the halvings Newton's
method in numpy.

A branch oscillates where its frequency exceeds ``floor`` times the largest frequency of the two
branches on the grid (the classifier's ``OSCILLATORY_FLOOR``); elsewhere s is infinite.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wingflutter.core.sweep import shown_pair
from wingflutter.core.tolerances import DEFAULT_TOLERANCES, EPS, Tolerances, eigenvalue_scale
from wingflutter.numerics import state_mechanism_fused as fused
from wingflutter.numerics.hopf_pencil import regular_solve
from wingflutter.numerics.continuation import (ACCEPT, CONVERGENCE, DOUBLE_ROOT, ROUND_OFF_STEP, decide, eigenvalue_slopes,
                                               root_gaps)

# Grid steps of [lo, hi]. The grid must sample every dip of s that matters (module docstring,
# "Resolution"): on 10,000 random Jones and Peters sections, 16 steps put 99 % of the separations
# within 2.5e-4 of those of 32 steps (and five halvings), the largest differences (up to 8e-3) at
# the sharp minima of coalescing designs (hard either way); 8 steps missed dips by up to 0.03.
# A rejected matching is rare enough at 16 that the doubling below seldom runs.
COARSE_STEPS = 16
# Grid steps of [0, lo] when the envelope starts above rest: only carry the branches to lo.
REST_STEPS = 4
# A rejected step means the grid is too coarse for the branches' curvature (or two roots are
# close); three doublings (64 steps) resolve curvature 64 times sharper, and a design still
# rejected then has roots that nearly meet (an exceptional point, a branch going real): ambiguous.
MAX_DOUBLINGS = 3
# Halvings of the bracket of a minimum before the parabola: the bracket shrinks to 2 / 2**HALVINGS
# grid steps, 1/128 of [lo, hi], where the parabola through three points of a smooth minimum errs
# by O(h^3) of the bracket width h.
HALVINGS = 4
# Newton on the structural determinant (:func:`_newton_roots`) from the quadratic prediction of a
# halving, which misses by O(h^3): quadratic convergence reaches round-off (a step below 1e-13 of
# |s|, a few hundred times the unit round-off, the determinant's own) in three to five steps; more
# than NEWTON_STEPS means the prediction is outside the root's basin, and eigvals decide instead.
NEWTON_STEPS = 8
NEWTON_TOLERANCE = 1e-13
# The roots of the deflated lag block (:func:`_spectrum_near`) carry the round-off eps kappa(T) |A(U)| of the
# similarity T that deflates the structural pair. At kappa(T) <= 2**20 that is below 2**-32 |A(U)|, 4,096
# times below the ``real_root`` threshold at which a root counts as oscillatory and far below the gaps the
# acceptance compares misses with, so that spectrum decides every step as that of ``eigvals`` does; a pair
# worse conditioned (two roots nearly one, a root nearly real) is left to ``eigvals`` of A(U).
DEFLATION_CONDITION = 2.0**20


@dataclass(frozen=True)
class StructuralSeparation:
    """The closest relative separation of the two structural frequencies of each of D systems.

    Attributes
    ----------
    separation : ndarray (D,)
        min over [lo, hi] of s(U) [-] (module docstring); inf where the branches never both
        oscillate there, NaN where ambiguous.
    at_speed : ndarray (D,)
        The speed of that minimum [m/s] (NaN: none, or ambiguous).
    bound : ndarray (D,)
        Where a structural mode goes real below hi, the smallest relative separation of the other
        mode's frequency from any other oscillatory root at the grid speeds from there to hi [-],
        a lower bound of s there
        (module docstring, step 3); inf where no mode goes real.
    ambiguous : ndarray (D,) bool
        The branches could not be continued safely (module docstring, steps 1 and 3).
    """

    separation: np.ndarray
    at_speed: np.ndarray
    bound: np.ndarray
    ambiguous: np.ndarray


def structural_separation(a0, a1, a2, rest_values, rest_slopes, lo, hi, *, floor: float,
                          tolerances: Tolerances = DEFAULT_TOLERANCES) -> StructuralSeparation:
    """The closest approach of the structural frequencies on [lo, hi] of D systems (module docstring).

    Parameters
    ----------
    a0, a1, a2 : ndarray (D, n, n)
        Coefficient matrices [1/s], [1/m], [s/m^2] of A(U).
    rest_values, rest_slopes : ndarray (D, n) complex
        Eigenvalues of A(0) [1/s] and their derivatives d lambda / dU [1/m]
        (:class:`~wingflutter.numerics.state_batch.StateBoundary`).
    lo, hi : ndarray (D,)
        The speed range [m/s], 0 <= lo <= hi.
    floor : float
        A branch oscillates where omega > floor * the largest omega of the two on the grid [-].
    tolerances : Tolerances
        ``real_root`` decides the structural roots at rest.

    Returns
    -------
    StructuralSeparation
    """
    count = a0.shape[0]
    system = (a0, a1, a2) + _lag_form(a0, a1, a2)
    start, start_slope, ambiguous = _structural_at_rest(rest_values, rest_slopes, tolerances)
    separation, at_speed, below = np.full(count, np.nan), np.full(count, np.nan), np.full(count, np.inf)
    for rest_part in (False, True):
        for main_part in (False, True):
            idx = np.flatnonzero(~ambiguous & ((lo > 0.0) == rest_part) & ((hi > lo) == main_part))
            rest_steps, steps = REST_STEPS * rest_part, COARSE_STEPS * main_part
            for _ in range(MAX_DOUBLINGS + 1):
                if not idx.size:
                    break
                grid = _grid(lo[idx], hi[idx], rest_steps, steps)
                roots, outside, bound, ok = _track(_subset(system, idx), rest_values[idx], start[idx],
                                                   start_slope[idx], grid, tolerances)
                tracked = np.flatnonzero(ok)
                first = rest_steps
                below[idx[tracked]] = np.min(bound[tracked, first:], axis=1)
                value, speed, refined = _minimum(_subset(system, idx[tracked]), grid[tracked, first:],
                                                 roots[tracked, first:], outside[tracked, first:], floor)
                ok[tracked] = refined
                done = idx[tracked[refined]]
                separation[done], at_speed[done] = value[refined], speed[refined]
                idx = idx[~ok]
                rest_steps, steps = 2 * rest_steps, 2 * steps
            ambiguous[idx] = True
    return StructuralSeparation(separation=np.where(ambiguous, np.nan, separation),
                                at_speed=np.where(ambiguous, np.nan, at_speed),
                                bound=np.where(ambiguous, np.nan, below), ambiguous=ambiguous)


def _structural_at_rest(values, slopes, tolerances: Tolerances):
    """The two roots of A(0) of largest positive frequency (D, 2), in ascending frequency, their slopes,
    and where fewer than two oscillate (ambiguous)."""
    order = np.argsort(values.imag, axis=-1)[:, -2:]
    start = np.take_along_axis(values, order, axis=-1)
    oscillating = start.imag > tolerances.real_root * eigenvalue_scale(values)
    return start, np.take_along_axis(slopes, order, axis=-1), ~np.all(oscillating, axis=-1)


def _grid(lo, hi, rest_steps: int, steps: int):
    """Speeds (D, N) [m/s]: 0, rest_steps steps to lo (when rest_steps > 0), then steps steps to hi."""
    parts = [np.zeros((lo.size, 1))]
    if rest_steps:
        parts.append(lo[:, None] * np.linspace(0.0, 1.0, rest_steps + 1)[1:])
    if steps:
        parts.append(lo[:, None] + (hi - lo)[:, None] * np.linspace(0.0, 1.0, steps + 1)[1:])
    return np.concatenate(parts, axis=1)


def _eigenvalues(a0, a1, a2, u):
    """Eigenvalues (D, K, n) of A(u) at speeds u (D, K) [m/s]: one ``eigvals`` call."""
    w = u[:, :, None, None]
    return np.linalg.eigvals(a0[:, None] + w * a1[:, None] + (w * w) * a2[:, None])


@dataclass(frozen=True)
class _Pair:
    """The two structural roots (K, 2) at one speed of K designs, the distance of each to the nearest
    other root (K, 2) and their distance to each other (K,); ``exact`` (K,): whether those distances are
    exact (from the whole spectrum) or lower bounds (:func:`_pair_near`)."""

    roots: np.ndarray
    outside: np.ndarray
    apart: np.ndarray
    exact: np.ndarray | None = None


def _pair_of(values, j):
    """:class:`_Pair` of the roots j (K, 2) of ``values`` (K, n)."""
    rows = np.arange(values.shape[0])
    roots = np.take_along_axis(values, j, axis=-1)
    distance = np.abs(values[:, None, :] - roots[:, :, None])
    for m in range(2):
        distance[rows, :, j[:, m]] = np.inf
    return _Pair(roots, np.min(distance, axis=-1), np.abs(roots[:, 0] - roots[:, 1]), np.ones(roots.shape[0], bool))


def _matched(values, prediction, previous: _Pair):
    """The pair of ``values`` (K, n) matched to the predictions (K, 2), and whether it is accepted as a
    set (module docstring, step 3).

    The matching is the optimal assignment of the two predictions to two distinct roots. The set
    is accepted where each miss is below ACCEPT times its root's distance to every root outside
    the pair, at both ends of the step: the separation needs the set only.
    """
    distance = np.abs(values[:, None, :] - prediction[:, :, None])
    nearest = np.argsort(distance, axis=-1)[:, :, :2]
    # near[:, m, i]: the distance of prediction m to its (i+1)-th nearest root.
    near = np.take_along_axis(distance, nearest, axis=-1)
    keep_first = near[:, 0, 0] + near[:, 1, 1] <= near[:, 0, 1] + near[:, 1, 0]
    clash = nearest[:, 0, 0] == nearest[:, 1, 0]
    j = np.stack([np.where(clash & ~keep_first, nearest[:, 0, 1], nearest[:, 0, 0]),
                  np.where(clash & keep_first, nearest[:, 1, 1], nearest[:, 1, 0])], axis=-1)
    pair = _pair_of(values, j)
    miss = np.abs(pair.roots - prediction)
    # Both must be upper members: a root and its own conjugate are one mode, not the pair.
    upper = np.all(pair.roots.imag > 0.0, axis=-1)
    return pair, upper & np.all(miss < ACCEPT * np.minimum(pair.outside, previous.outside), axis=-1)


def _track(system, rest_values, start, start_slope, grid, tolerances: Tolerances):
    """The structural roots (D, N, 2) on ``grid`` (D, N) from rest (NaN from the speed where one of them
    has gone real; the other alone from there), their distances to the other roots (D, N, 2), the lower
    bound of s where a mode has gone real (D, N; inf elsewhere) and whether every step is decided (D,)
    (module docstring, step 3)."""
    count, points = grid.shape
    known_values = rest_values.astype(complex)
    roots = np.full((count, points, 2), np.nan, dtype=complex)
    outside = np.full(roots.shape, np.nan)
    bound = np.full((count, points), np.inf)
    rows = np.arange(count)
    keep = np.zeros(count, dtype=int)
    survivor_gap = np.full(count, np.inf)
    pair = _pair_of(rest_values, np.argmin(np.abs(rest_values[:, None, :] - start[:, :, None]), axis=-1))
    roots[:, 0], outside[:, 0] = pair.roots, pair.outside
    ok = np.ones(count, dtype=bool)
    alive = np.ones(count, dtype=bool)
    for k in range(1, points):
        h = (grid[:, k] - grid[:, k - 1])[:, None]
        if k == 1:
            slope = start_slope
        else:
            with np.errstate(invalid="ignore", divide="ignore"):
                slope = (roots[:, k - 1] - roots[:, k - 2]) / (grid[:, k - 1] - grid[:, k - 2])[:, None]
        with np.errstate(invalid="ignore", over="ignore"):
            prediction = roots[:, k - 1] + h * slope
        matched, set_ok, values = _step(system, grid[:, k], prediction, pair, grid[:, k - 1], known_values, alive,
                                        tolerances)
        # A rejected step with one oscillatory pair fewer at its end: the pair of the mode nearer the real
        # axis has met it (an exceptional point, where no prediction is accurate), if the other mode's
        # match is accepted on its own. s is infinite from there; the other mode is continued alone.
        # (A rejected step has the spectrum at its end; that at its start is found again where not known.)
        unknown = np.flatnonzero(~set_ok & np.isnan(known_values[:, 0]))
        if unknown.size:
            known_values[unknown] = _eigenvalues(*(x[unknown] for x in system[:3]), grid[unknown, k - 1, None])[:, 0]
        gone = np.zeros(count, dtype=bool)
        rejected = np.flatnonzero(~set_ok)
        gone[rejected] = alive[rejected] & (_pairs(values[rejected], tolerances)
                                            == _pairs(known_values[rejected], tolerances) - 1)
        known_values = values
        keep = np.where(gone, np.argmax(np.abs(roots[:, k - 1].imag), axis=-1), keep)
        dead = ~alive | gone
        if dead.any():
            previous_gap = np.where(alive, np.min(np.stack([pair.outside[rows, keep], pair.apart]), axis=0),
                                    survivor_gap)
            root, survivor_gap[dead], single_ok = _single(values[dead], prediction[dead, keep[dead]],
                                                          previous_gap[dead])
            ok[dead] &= single_ok
            roots[dead, k, keep[dead]] = root
            bound[dead, k] = _closest_to(values[dead], root, tolerances)
        ok &= set_ok | dead
        alive &= ~gone
        roots[alive, k], outside[alive, k] = matched.roots[alive], matched.outside[alive]
        pair = matched
    return roots, outside, bound, ok


def _pairs(values, tolerances: Tolerances):
    """The number of oscillatory pairs (upper roots above ``real_root``) of each row of ``values`` (K, n)."""
    return np.sum(values.imag > tolerances.real_root * eigenvalue_scale(values), axis=-1)


def _exact_outside(system, u, roots):
    """The whole spectrum (K, n) of A(u) at speeds u (K,) [m/s] and the distance (K, 2) [1/s] of the roots of
    each row nearest ``roots`` (K, 2) to every other root outside that pair (``eigvals``)."""
    values = _eigenvalues(*system[:3], u[:, None])[:, 0]
    j = np.argmin(np.abs(values[:, None, :] - roots[:, :, None]), axis=-1)
    return values, _pair_of(values, j).outside


def _step(system, u, prediction, previous: _Pair, start_u, start_values, alive, tolerances: Tolerances):
    """The structural pair at speeds u (K,) [m/s] matched to its ``prediction`` (K, 2), whether the set is
    accepted, and the whole spectrum (K, n) where it was needed (NaN rows elsewhere): module docstring, step 3.
    ``start_u`` (K,) [m/s] and ``start_values`` (K, n) are the step's start and its spectrum where known (NaN
    rows elsewhere, filled in here where needed).

    Where both modes are ``alive``, the pair from Newton's method and the lower bounds of its gaps
    (:func:`_pair_near`) decide a step when each root misses its prediction by less than ACCEPT times its
    bounded distance to every root outside the pair, at both ends of the step, and to the other root of
    the pair: then each prediction's nearest root is its own, by more than three times its miss, so that
    the matching on the whole spectrum (:func:`_matched`) picks the same two and, its gaps being at least
    the bounds, accepts them. Every other step is matched on the whole spectrum (``eigvals``) with the
    exact gaps at its start (``previous.exact``: found again where they were bounds), and so is every
    step without the ``fast`` extra, where that is the cheaper of the two; :func:`_pair_near`'s numpy
    form is then the reference the compiled kernel is tested against.
    """
    count, n = u.size, system[0].shape[-1]
    roots = np.full((count, 2), np.nan + 0j)
    outside = np.full((count, 2), np.nan)
    clear = np.zeros(count, dtype=bool)
    exact = np.zeros(count, dtype=bool)
    # Without the compiled kernels (no fast extra, or a call too small to pay for loading them) the numpy
    # form of the pair and its bounds costs more than eigvals of the whole spectrum (Jones: 8 against 6 us
    # per design and speed), which decides every step identically.
    near = np.flatnonzero(alive & np.all(np.isfinite(prediction), axis=-1)) if fused.worth(count) else np.empty(0, int)
    if near.size:
        got, gap, found = _pair_near(system, u[near], prediction[near], tolerances, rows=near)
        with np.errstate(invalid="ignore"):
            miss = np.abs(got - prediction[near])
            apart = np.abs(got[:, 0] - got[:, 1])[:, None]
            clear[near] = found & np.all(miss < ACCEPT * np.minimum(np.minimum(gap, previous.outside[near]), apart),
                                         axis=-1)
        roots[near], outside[near] = got, gap
    rest = np.flatnonzero(~clear)
    if rest.size == count and np.all(previous.exact):
        # Every step on the whole spectrum with the exact gaps at its start (no copies of the rows).
        values = _eigenvalues(*system[:3], u[:, None])[:, 0]
        matched, matched_ok = _matched(values, np.where(alive[:, None], prediction, 0.0), previous)
        return _Pair(matched.roots, matched.outside, matched.apart, np.ones(count, dtype=bool)), matched_ok, values
    values = np.full((count, n), np.nan + 0j)
    if rest.size:
        values[rest] = _eigenvalues(*(x[rest] for x in system[:3]), u[rest, None])[:, 0]
        start_gap = previous.outside[rest].copy()
        again = np.flatnonzero(~previous.exact[rest] & alive[rest])
        if again.size:
            redo = rest[again]
            start_values[redo], start_gap[again] = _exact_outside(_subset(system, redo), start_u[redo],
                                                                  previous.roots[redo])
        sub = _Pair(None, start_gap, previous.apart[rest])
        matched, matched_ok = _matched(values[rest], np.where(alive[rest, None], prediction[rest], 0.0), sub)
        roots[rest], outside[rest] = matched.roots, matched.outside
        exact[rest] = True
        clear[rest] = matched_ok
    return _Pair(roots, outside, np.abs(roots[:, 0] - roots[:, 1]), exact), clear, values


def _single(values, prediction, previous_gap):
    """The root of ``values`` (K, n) nearest each prediction (K,), its distance to every other root, and
    whether the miss is below ACCEPT times that distance and ``previous_gap`` (K,)."""
    rows = np.arange(values.shape[0])
    distance = np.abs(values - prediction[:, None])
    j = np.argmin(distance, axis=-1)
    others = np.abs(values - values[rows, j][:, None])
    others[rows, j] = np.inf
    gap = np.min(others, axis=-1)
    return values[rows, j], gap, distance[rows, j] < ACCEPT * np.minimum(gap, previous_gap)


def _closest_to(values, root, tolerances: Tolerances):
    """The smallest relative separation [-] (K,) of the frequency of ``root`` (K,) from that of any other
    oscillatory root of ``values`` (K, n) (inf: none)."""
    upper = values.imag > tolerances.real_root * eigenvalue_scale(values)
    other = upper & (np.abs(values - root[:, None]) > 0.0)
    w, w0 = values.imag, np.abs(root.imag)[:, None]
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = np.abs(w - w0) / (0.5 * (w + w0))
    return np.min(np.where(other & (w0 > 0.0), rel, np.inf), axis=-1, initial=np.inf)


def _separation(roots, floor_frequency):
    """s = |omega_1 - omega_2| / mean (...) of two roots (..., 2), inf where either does not oscillate
    (above ``floor_frequency``) or is not known."""
    w = np.abs(roots.imag)
    both = np.all(w > floor_frequency[..., None], axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.abs(w[..., 0] - w[..., 1]) / (0.5 * (w[..., 0] + w[..., 1]))
    return np.where(both & np.isfinite(s), s, np.inf)


def _minimum(system, grid, roots, outside, floor: float):
    """(min of s on the grid's range, its speed, whether the refinement's matching was accepted) per design
    from the tracked roots (module docstring, step 4)."""
    count, points = grid.shape
    rows = np.arange(count)
    floor_frequency = floor * np.max(np.abs(roots.imag), axis=(1, 2))
    s = _separation(roots, floor_frequency[:, None])
    k = np.argmin(s, axis=1)
    value = s[rows, k]
    speed = np.where(np.isfinite(value), grid[rows, k], np.nan)
    # The speeds before a structural mode goes real (all of them where none does).
    live = np.sum(np.all(np.isfinite(roots), axis=-1), axis=1)
    search = np.isfinite(value) & (live >= 3)
    # The two lowest local minima of the grid: the deeper dip may lie about the second.
    padded = np.pad(s, ((0, 0), (1, 1)), constant_values=np.inf)
    local = (s <= padded[:, :-2]) & (s <= padded[:, 2:]) & np.isfinite(s)
    local[rows, k] = False
    second = np.argmin(np.where(local, s, np.inf), axis=1)
    has_second = local[rows, second]
    # Both minima of every design refined in one pass (entries: the first minima, then the second).
    found, found_speed, found_ok = _refined_at(system, grid, roots, outside, np.concatenate([rows, rows]),
                                               np.concatenate([k, second]),
                                               np.concatenate([search, search & has_second]), live, floor_frequency)
    # The grid's minimum unless a refined one is lower (the first of equal ones).
    values = np.stack([value, found[:count], found[count:]])
    best = np.argmin(values, axis=0)
    speed = np.stack([speed, found_speed[:count], found_speed[count:]])[best, rows]
    return values[best, rows], speed, found_ok[:count] & found_ok[count:]


def _refined_at(system, grid, roots, outside, of, k, where, live, floor_frequency):
    """The minimum of s (E,), its speed and whether the matching was accepted, refined about grid speed k
    (E,) of the designs ``of`` (E,) for the entries ``where`` (inf elsewhere), in one bracket halving."""
    count, points = k.size, grid.shape[1]
    value, speed, ok = np.full(count, np.inf), np.full(count, np.nan), np.ones(count, dtype=bool)
    interior = np.flatnonzero(where & (k > 0) & (k < live[of] - 1))
    # A minimum at an end of the grid may still lie inside the end step: its midpoint makes the bracket.
    # (Not towards a mode going real: s rises to 2 there as that mode's frequency falls to zero.)
    ends = np.flatnonzero(where & ((k == 0) | (k == points - 1)) & (live[of] == points))
    if not interior.size + ends.size:
        return value, speed, ok
    pick = (of[interior, None], k[interior, None] + np.arange(-1, 2))
    u, r, o = grid[pick], roots[pick], outside[pick]
    matched = np.ones(interior.size + ends.size, dtype=bool)
    if ends.size:
        last = k[ends] == points - 1
        # The end step (from the end inwards) and the three end speeds of the quadratic prediction.
        pair = np.where(last[:, None], [points - 1, points - 2], [0, 1])
        known = np.where(last[:, None], [points - 3, points - 2, points - 1], [0, 1, 2])
        design = of[ends, None]
        bracket, bracket_roots, bracket_outside, matched[interior.size:] = _with_midpoint(
            _subset(system, of[ends]), grid[design, pair], roots[design, pair], outside[design, pair],
            grid[design, known], roots[design, known])
        u, r, o = (np.concatenate(x) for x in ((u, bracket), (r, bracket_roots), (o, bracket_outside)))
    entries = np.concatenate([interior, ends])
    value[entries], speed[entries], ok[entries] = _halved(_subset(system, of[entries]), u, r, o,
                                                          floor_frequency[of[entries]])
    ok[entries] &= matched
    return value, speed, ok


def _with_midpoint(system, u, roots, outside, known_u, known_roots):
    """The bracket (K, 3) of the two speeds u (K, 2) and their midpoint, its roots and distances, and whether
    the midpoint's pair is accepted (predicted by the quadratic through ``known_u`` (K, 3))."""
    mid = 0.5 * (u[:, 0] + u[:, 1])
    bracket = _Pair(None, np.min(outside, axis=1), np.min(np.abs(roots[..., 0] - roots[..., 1]), axis=1))
    pair, set_ok = _pair_at(system, mid, _quadratic(known_u, known_roots, mid), bracket)
    return (np.stack([u[:, 0], mid, u[:, 1]], axis=1), np.stack([roots[:, 0], pair.roots, roots[:, 1]], axis=1),
            np.stack([outside[:, 0], pair.outside, outside[:, 1]], axis=1), set_ok)


def _halved(system, u, roots, outside, floor_frequency):
    """Minimum of s, its speed and whether every match was accepted, in the brackets u (K, 3) of an interior
    grid minimum, the roots (K, 3, 2) and their distances to the other roots known at them: HALVINGS
    halvings, then the parabola (module docstring, step 4)."""
    count = u.shape[0]
    rows = np.arange(count)
    ok = np.ones(count, dtype=bool)
    # The two midpoints of each bracket are solved in one call: the designs twice over.
    twice = _subset(system, np.concatenate([rows, rows]))
    for _ in range(HALVINGS):
        mid = 0.5 * (u[:, :-1] + u[:, 1:])
        at = np.concatenate([mid[:, 0], mid[:, 1]])
        apart = np.min(np.abs(roots[..., 0] - roots[..., 1]), axis=1)
        bracket = _Pair(None, np.tile(np.min(outside, axis=1), (2, 1)), np.tile(apart, 2))
        pair, set_ok = _pair_at(twice, at, _quadratic(np.tile(u, (2, 1)), np.tile(roots, (2, 1, 1)), at), bracket)
        ok &= set_ok[:count] & set_ok[count:]
        u5 = np.stack([u[:, 0], mid[:, 0], u[:, 1], mid[:, 1], u[:, 2]], axis=1)
        r5 = np.stack([roots[:, 0], pair.roots[:count], roots[:, 1], pair.roots[count:], roots[:, 2]], axis=1)
        o5 = np.stack([outside[:, 0], pair.outside[:count], outside[:, 1], pair.outside[count:], outside[:, 2]], axis=1)
        s = _separation(r5, floor_frequency[:, None])
        j = np.clip(np.argmin(s, axis=1), 1, 3)
        pick = (rows[:, None], j[:, None] + np.arange(-1, 2))
        u, roots, outside = u5[pick], r5[pick], o5[pick]
    # The parabola through s^2, which is smooth both at a frequency crossing (a(U - U0))^2 and at a
    # veering (a(U - U0))^2 + c^2, where s itself has a corner or a sharp bottom.
    y0, y1, y2 = (_separation(roots, floor_frequency[:, None]) ** 2).T
    with np.errstate(invalid="ignore", divide="ignore"):
        curvature = y0 - 2.0 * y1 + y2
        shift = np.where(curvature > 0.0, 0.5 * (y0 - y2) / curvature, 0.0)
        vertex = y1 - 0.125 * (y2 - y0) ** 2 / curvature
    # The vertex only inside the bracket (|shift| <= 1 step) and at s^2 >= 0; a negative vertex means
    # that s^2 is no parabola there (the square-root branch point of two roots about to coalesce, where
    # s^2 falls linearly): then, as elsewhere, the smallest of the three values.
    use = (curvature > 0.0) & np.isfinite(vertex) & (np.abs(shift) <= 1.0) & (vertex >= 0.0)
    h = u[:, 1] - u[:, 0]
    candidates = np.stack([y0, y1, y2, np.where(use, vertex, np.inf)], axis=1)
    at = np.stack([u[:, 0], u[:, 1], u[:, 2], u[:, 1] + np.where(use, shift, 0.0) * h], axis=1)
    best = np.argmin(candidates, axis=1)
    value, at = np.sqrt(candidates[rows, best]), at[rows, best]
    return value, at, ok


def _subset(system, idx):
    """The system (A0, A1, A2 and the lag decomposition of :func:`_lag_form`) of the designs ``idx``."""
    return tuple(None if x is None else x[idx] for x in system)


def _lag_form(a0, a1, a2):
    """(Lambda (D, N), V (D, N, N), V^-1) of the lag block A_zz(U) = U E, E = V Lambda V^-1, of D systems whose
    state is x = [q, qdot, z] with two coordinates q (:func:`_newton_roots`); (None, None, None) for another layout."""
    n = a0.shape[-1]
    z = slice(4, n)
    if n <= 4 or np.any(a0[:, z, z]) or np.any(a2[:, z, z]):
        return None, None, None
    lam, vec = np.linalg.eig(a1[:, z, z])
    return lam, vec, np.linalg.inv(vec)


def _pair_at(system, u, prediction, bracket: _Pair):
    """The structural pair at speeds u (K,) [m/s] matched to the predictions (K, 2), and whether it is accepted.

    Newton's method on the structural determinant (:func:`_newton_roots`) from each prediction; a
    converged pair is accepted where each root misses its prediction by less than ACCEPT times the
    bracket's distance to every root outside the pair (the gaps at the bracket's speeds, where the
    whole spectrum is known) and the two are distinct roots. The designs where it is not are
    matched on the whole spectrum (``eigvals``), by :func:`_matched`, as before any Newton step.
    """
    roots, converged = _newton_roots(system, u, prediction)
    miss = np.abs(roots - prediction)
    with np.errstate(invalid="ignore"):
        distinct = np.abs(roots[:, 0] - roots[:, 1]) > DOUBLE_ROOT * np.max(np.abs(roots), axis=1)
        ok = (np.all(converged, axis=-1) & distinct & np.all(roots.imag > 0.0, axis=-1)
              & np.all(miss < ACCEPT * bracket.outside, axis=-1))
    pair = _Pair(roots, bracket.outside.copy(), np.abs(roots[:, 0] - roots[:, 1]))
    rest = np.flatnonzero(~ok)
    if rest.size:
        values = _eigenvalues(*(x[rest] for x in system[:3]), u[rest, None])[:, 0]
        sub = _Pair(None, bracket.outside[rest], bracket.apart[rest])
        matched, matched_ok = _matched(values, prediction[rest], sub)
        pair.roots[rest], pair.outside[rest], pair.apart[rest] = matched.roots, matched.outside, matched.apart
        ok[rest] = matched_ok
    return pair, ok


def _newton_roots(system, u, guess, compiled: bool = True):
    r"""Roots (K, 2) of the structural determinant of A(u) near ``guess`` (K, 2) [1/s] and whether they converged.

    With the state x = [q, qdot, z] (two coordinates q, lag states z) and a lag block
    :math:`A_{zz}(U) = U E` (the layout of the Jones and Peters sections), the eigenvalues of A(U)
    outside the lag poles are the roots of :math:`\det D(s) = 0`,

    .. math::

        D(s) = s^2 I - s A_{dd} - A_{dq} - A_{dz} (sI - UE)^{-1} (A_{zq} + s A_{zd}),

    the 2 x 2 frequency-domain determinant of the section with the lags eliminated (d the qdot
    rows and columns); with :math:`E = V \Lambda V^{-1}` the lag term is the rational function
    :math:`\sum_i g_i (h_i + s j_i)^T / (s - U\Lambda_i)`, its derivative in closed form (E is
    decomposed once per design, :func:`_lag_form`). A layout without that lag block (``system``
    without its decomposition), a root that does not converge within :data:`NEWTON_STEPS` steps to
    ``NEWTON_TOLERANCE`` relative, or a non-finite iterate, is not converged. With the ``fast`` extra
    (and ``compiled``) the same iteration runs compiled
    (:func:`wingflutter.numerics.state_mechanism_fused.newton_roots`).
    """
    count = system[0].shape[0]
    if system[3] is None:
        return np.full((count, 2), np.nan + 0j), np.zeros((count, 2), dtype=bool)
    if compiled and fused.worth(count):
        return fused.newton_roots(*system, u, guess, steps=NEWTON_STEPS, tolerance=NEWTON_TOLERANCE)
    return _iterated(_lag_terms(system, u), guess)


def _determinant(s, terms):
    """D(s) (K, 2, 4) of :func:`_newton_roots` flattened row-major, at the roots s (K, 2), and 1 / (s - p) (K, 2, N)."""
    _, poles, gh, gj, _, base, rate, _, _ = terms
    r = 1.0 / (s[..., None] - poles)
    xx = s[..., None]
    return xx * xx * _EYE - xx * rate - base - (r @ gh + xx * (r @ gj)), r


_EYE = np.array([1.0, 0.0, 0.0, 1.0])


def _iterated(terms, guess):
    """Newton's method of :func:`_newton_roots` on the determinant's ``terms`` (:func:`_lag_terms`) from ``guess``."""
    _, poles, gh, gj, gd, base, rate, _, _ = terms
    count = guess.shape[0]
    eye = _EYE
    s = guess.astype(complex)
    converged = np.zeros(s.shape, dtype=bool)
    # The rows still iterated and their data; rows whose two roots have converged leave once they are
    # at least half of them (the copy then pays), keeping the iterate of their converged step.
    rows = np.arange(count)
    part = (s, poles, gh, gj, gd, base, rate)
    with np.errstate(all="ignore"):
        for _ in range(NEWTON_STEPS):
            x, p, a, b, c, q, v = part
            r = 1.0 / (x[..., None] - p)                                      # (K, 2, N)
            xx = x[..., None]
            dm = xx * xx * eye - xx * v - q - (r @ a + xx * (r @ b))
            dd = 2.0 * xx * eye - v + (r * r) @ c
            f = dm[..., 0] * dm[..., 3] - dm[..., 1] * dm[..., 2]
            df = dd[..., 0] * dm[..., 3] + dm[..., 0] * dd[..., 3] - dd[..., 1] * dm[..., 2] - dm[..., 1] * dd[..., 2]
            step = f / df
            x = x - step
            done = np.abs(step) <= NEWTON_TOLERANCE * np.abs(x)
            s[rows], converged[rows] = x, done
            open_ = ~np.all(done, axis=-1)
            if not open_.any():
                break
            if 2 * np.count_nonzero(open_) <= rows.size:
                rows = rows[open_]
                part = (x[open_],) + tuple(y[open_] for y in part[1:])
            else:
                part = (x,) + part[1:]
    return s, converged & np.isfinite(s)


def _pair_near(system, u, guess, tolerances: Tolerances, compiled: bool = True, rows=None):
    r"""The structural pair (K, 2) of A(u) at speeds u (K,) [m/s] near ``guess`` (K, 2) [1/s], a lower bound of
    each root's distance to every root of A(u) outside the pair (K, 2) [1/s], and where they were found (K,)
    (module docstring, step 2), for the systems ``rows`` (K,) of the stack (all of them by default).

    The pair is found by Newton's method on the structural determinant (:func:`_iterated`). Its eigenvectors
    follow in closed form, :math:`x = [q, sq, (sI - UE)^{-1}(A_{zq} + sA_{zd})q]` with q the null vector of
    the 2 x 2 D(s), and span with their conjugates a real invariant subspace W = [W_1; W_2] (4 + N rows):
    the similarity :math:`T = [[W_1, 0], [W_2, I]]` makes :math:`T^{-1}A T` block upper triangular, its
    lower block :math:`A_{zz} - W_2 W_1^{-1} A_{xz}` (N x N) holding the other N roots (the lag roots).
    In the eigenvector basis V of E that block is :math:`U\Lambda - P G`, the lag poles and a rank-two
    coupling (:math:`G = A_{dz} V`, :math:`P = V^{-1} (W_2 W_1^{-1})_{:,d}`), so Gershgorin's discs of its
    rows, and those of its columns, each hold every lag root: the distance to the nearer of the two unions'
    farthest-reaching discs, less the round-off eps kappa(T) |A|_1 of the deflation, bounds the distance to
    the lag roots from below; the conjugates of the pair are known exactly. Not found where Newton's method
    does not converge, a root is not oscillatory (``real_root`` of the larger, since a real root is its own
    conjugate), the two are one (``DOUBLE_ROOT``), or the similarity's condition number exceeds
    :data:`DEFLATION_CONDITION`. With the ``fast`` extra (and ``compiled``) the same steps run compiled,
    :func:`wingflutter.numerics.state_mechanism_fused.pair_near`.
    """
    rows = np.arange(system[0].shape[0]) if rows is None else rows
    count = rows.size
    outside = np.full((count, 2), np.nan)
    found = np.zeros(count, dtype=bool)
    if system[3] is None:
        return np.full((count, 2), np.nan + 0j), outside, found
    if compiled and fused.worth(count):
        return fused.pair_near(*system, rows, u, guess, steps=NEWTON_STEPS, tolerance=NEWTON_TOLERANCE,
                               real_root=tolerances.real_root, double_root=DOUBLE_ROOT, condition=DEFLATION_CONDITION,
                               eps=EPS)
    system = _subset(system, rows)
    terms = _lag_terms(system, u)
    roots, converged = _iterated(terms, guess)
    at, h, j, vec, inv = terms[0], terms[7], terms[8], system[4], system[5]
    n = at.shape[-1]
    with np.errstate(all="ignore"):
        dm, r = _determinant(roots, terms)
        # The null vector of each 2 x 2 D(s) from its larger row: (D01, -D00) or (D11, -D10).
        first = (np.abs(dm[..., 0]) ** 2 + np.abs(dm[..., 1]) ** 2 >= np.abs(dm[..., 2]) ** 2 + np.abs(dm[..., 3]) ** 2)
        q = np.where(first[..., None], np.stack([dm[..., 1], -dm[..., 0]], axis=-1),
                     np.stack([dm[..., 3], -dm[..., 2]], axis=-1))                       # (K, 2, 2)
        lag = r * (np.einsum("knc,kmc->kmn", h, q) + roots[..., None] * np.einsum("knc,kmc->kmn", j, q))
        x = np.concatenate([q, roots[..., None] * q, np.einsum("kab,kmb->kma", vec, lag)], axis=-1)
        w = np.stack([x[:, 0].real, x[:, 0].imag, x[:, 1].real, x[:, 1].imag], axis=-1)  # (K, n, 4)
        w = w / np.linalg.norm(w, axis=-2, keepdims=True)
        w1 = np.where(np.isfinite(w[:, :4]), w[:, :4], 0.0)
        w1_inv = regular_solve(w1, np.broadcast_to(np.eye(4), (count, 4, 4)))
        k = w[:, 4:] @ w1_inv
        # kappa_1(T) = |T|_1 |T^-1|_1, T^-1 = [[W_1^-1, 0], [-K, I]].
        kappa = (np.maximum(np.max(np.sum(np.abs(w), axis=-2), axis=-1), 1.0)
                 * np.maximum(np.max(np.sum(np.abs(w1_inv), axis=-2) + np.sum(np.abs(k), axis=-2), axis=-1), 1.0))
        # The lag block in V's basis, U Lambda - P G; its resolvent at each root (Woodbury: the 2 x 2 S).
        p, g = inv @ k[:, :, 2:4], at[:, 2:4, 4:] @ vec                                   # (K, N, 2), (K, 2, N)
        d = -r                                                                            # 1/(U Lambda - s) (K, 2, N)
        x_, y_ = d[..., :, None] * p[:, None], g[:, None] * d[..., None, :]             # (K, 2, N, 2), (K, 2, 2, N)
        s_ = np.eye(2) - y_ @ p[:, None]                                                  # (K, 2, 2, 2)
        det = s_[..., 0, 0] * s_[..., 1, 1] - s_[..., 0, 1] * s_[..., 1, 0]
        s_inv = np.stack([np.stack([s_[..., 1, 1], -s_[..., 0, 1]], -1),
                          np.stack([-s_[..., 1, 0], s_[..., 0, 0]], -1)], -2) / det[..., None, None]
        resolvent = x_ @ s_inv @ y_
        diagonal = np.einsum("...ii->...i", resolvent)
        diagonal += d
        # Two lower bounds of the distance to the lag roots: 1 / |resolvent|_F <= sigma_min, and Gershgorin's
        # discs of the rows, and of the columns, of the block (each union holds every lag root).
        smallest = 1.0 / np.sqrt(np.sum(np.abs(resolvent) ** 2, axis=(-2, -1)))
        coupling = p @ g
        centres = terms[1][:, 0, :] - np.diagonal(coupling, axis1=-2, axis2=-1)           # (K, N)
        size = np.abs(coupling)
        own = np.diagonal(size, axis1=-2, axis2=-1)
        radii = np.stack([np.sum(size, axis=-1) - own, np.sum(size, axis=-2) - own])     # (2, K, N)
        reach = np.abs(roots[None, :, :, None] - centres[None, :, None, :]) - radii[:, :, None, :]
        round_off = EPS * kappa * np.max(np.sum(np.abs(at), axis=-2), axis=-1)
        lag_gap = np.maximum(np.maximum(smallest, np.max(np.min(reach, axis=-1), axis=0)) - round_off[:, None], 0.0)
        mirror = np.abs(roots[:, :, None] - np.conj(roots)[:, None, :])                 # (K, 2, 2)
        outside = np.minimum(lag_gap, np.min(mirror, axis=-1))
        scale = np.max(np.abs(roots), axis=-1)
        found = (np.all(converged, axis=-1) & np.all(roots.imag > tolerances.real_root * scale[:, None], axis=-1)
                 & (np.abs(roots[:, 0] - roots[:, 1]) > DOUBLE_ROOT * scale) & (kappa <= DEFLATION_CONDITION)
                 & np.all(np.isfinite(outside), axis=-1))
    return roots, outside, found


def _lag_terms(system, u):
    """The terms of :func:`_newton_roots`'s determinant at speeds u (K,) [m/s]: A(u) (K, n, n), the lag poles
    u Lambda (K, 1, N), the residues g h^T, g j^T, g (h + p j)^T (K, N, 4), A_dq and A_dd (K, 1, 4), and
    h = V^-1 A_zq, j = V^-1 A_zd (K, N, 2)."""
    a0, a1, a2, lam, vec, inv = system
    count, n = a0.shape[0], a0.shape[-1]
    z = slice(4, n)
    w = u[:, None, None]
    at = a0 + w * a1 + (w * w) * a2
    d, q = slice(2, 4), slice(0, 2)
    g = at[:, d, z] @ vec                                                     # (K, 2, N)
    h, j = inv @ at[:, z, q], inv @ at[:, z, d]                               # (K, N, 2)
    poles = (u[:, None] * lam)[:, None, :]                                    # (K, 1, N)
    # The residues g_i h_i^T, g_i j_i^T and g_i (h_i + p_i j_i)^T, flattened (K, N, 4).
    gh = (g.transpose(0, 2, 1)[..., :, None] * h[..., None, :]).reshape(count, -1, 4)
    gj = (g.transpose(0, 2, 1)[..., :, None] * j[..., None, :]).reshape(count, -1, 4)
    gd = gh + poles[:, 0, :, None] * gj
    base = at[:, d, q].reshape(count, 1, 4)                                   # A_dq
    rate = at[:, d, d].reshape(count, 1, 4)                                   # A_dd
    return at, poles, gh, gj, gd, base, rate, h, j


def _quadratic(u, roots, at):
    """Lagrange interpolation (K, 2) at ``at`` (K,) of roots (K, 3, 2) known at speeds u (K, 3)."""
    x0, x1, x2 = u[:, 0], u[:, 1], u[:, 2]
    with np.errstate(invalid="ignore", divide="ignore"):
        l0 = (at - x1) * (at - x2) / ((x0 - x1) * (x0 - x2))
        l1 = (at - x0) * (at - x2) / ((x1 - x0) * (x1 - x2))
        l2 = (at - x0) * (at - x1) / ((x2 - x0) * (x2 - x1))
    return l0[:, None] * roots[:, 0] + l1[:, None] * roots[:, 1] + l2[:, None] * roots[:, 2]


# Grid steps of [lo, hi] of the continued fallback (:func:`continued_separation`): those of the finest
# grid of the fast tracking, so that the fallback samples s as finely as the tracking it replaces.
CONTINUED_STEPS = COARSE_STEPS * 2**MAX_DOUBLINGS


def continued_separation(a0, a1, a2, rest_values, rest_slopes, lo, hi, *, floor: float,
                         tolerances: Tolerances = DEFAULT_TOLERANCES) -> StructuralSeparation:
    """The closest approach of the structural frequencies on [lo, hi] of D systems by the per-design rule.

    The designs :func:`structural_separation` leaves open (a step it cannot match safely, or a
    mode gone real whose bound leaves the label open) are decided here as the per-design sweep
    decides them: every root is continued by :func:`wingflutter.numerics.continuation.decide` (the
    per-design predictor, assignment and acceptance, with the exact slopes), a rejected step is
    halved while halving converges (``CONVERGENCE``) and longer than ``ROUND_OFF_STEP``, and
    where halving stops the optimal assignment stands; vectorised over designs x steps. A mode is
    its two branches from rest (the upper root and its conjugate), its frequency that of
    :meth:`wingflutter.core.sweep.Sweep.mode_eigenvalues`: the larger imaginary part of the two,
    or the mirror image of a lower member whose upper member no branch of the other mode holds
    (a pair formed with a lag root). s is sampled on :data:`CONTINUED_STEPS` steps of [lo, hi]
    (:data:`REST_STEPS` of [0, lo] before them), its grid minimum refined by the parabola through
    s^2 (step 4 of the module docstring, without the halvings): within a few 1e-3 of the
    continuous minimum at the sharp minima of coalescing designs (on random Jones and Peters
    sections, 99 % of them within 4e-3 of :func:`structural_separation`'s), far below the default
    tolerance. Every design with two oscillatory roots at rest is decided: ``ambiguous`` is true
    only without them, and ``bound`` is infinite. Its cost, about 130 ``eig`` of A(U) per design,
    is that of a few designs: the fast tracking leaves none to two per 10,000 random sections.

    Parameters and returns as :func:`structural_separation`.
    """
    count = a0.shape[0]
    start, _slope, no_pair = _structural_at_rest(rest_values, rest_slopes, tolerances)
    rest_steps = np.where(lo > 0.0, REST_STEPS, 0)
    separation, at_speed = np.full(count, np.inf), np.full(count, np.nan)
    for rest in np.unique(rest_steps):
        idx = np.flatnonzero((rest_steps == rest) & ~no_pair)
        if not idx.size:
            continue
        grid = _grid(lo[idx], hi[idx], int(rest), CONTINUED_STEPS if np.any(hi[idx] > lo[idx]) else 0)
        sys = (a0[idx], a1[idx], a2[idx])
        values = _continued(*sys, rest_values[idx], rest_slopes[idx], grid)
        own = np.argmin(np.abs(rest_values[idx][:, None, :] - start[idx][:, :, None]), axis=-1)
        mirror = np.argmin(np.abs(rest_values[idx][:, None, :] - np.conj(start[idx])[:, :, None]), axis=-1)
        branches = np.concatenate([own, mirror], axis=1)
        roots = np.take_along_axis(values, np.broadcast_to(branches[:, None, :], values.shape[:2] + (4,)), axis=-1)
        w = _mode_frequencies(roots)[:, int(rest):]
        u = grid[:, int(rest):]
        floor_frequency = floor * np.max(np.abs(w), axis=(1, 2))
        s = _separation(1j * w, floor_frequency[:, None])
        value, speed = _grid_minimum(u, s)
        separation[idx], at_speed[idx] = value, speed
    separation[no_pair] = np.nan
    return StructuralSeparation(separation=separation, at_speed=at_speed, bound=np.full(count, np.inf),
                                ambiguous=no_pair)


def _continued(a0, a1, a2, rest_values, rest_slopes, grid):
    """Every root (D, N, n) of A(U) on ``grid`` (D, N), reordered into continuous branches by the per-design rule."""
    count, points = grid.shape
    n = rest_values.shape[-1]
    values = np.empty((count, points, n), dtype=complex)
    slopes = np.empty_like(values)
    values[:, 0], slopes[:, 0] = rest_values, rest_slopes
    if points > 1:
        values[:, 1:], slopes[:, 1:] = _spectrum(a0[:, None], a1[:, None], a2[:, None], grid[:, 1:])
    gaps = root_gaps(values)
    design = np.repeat(np.arange(count), points - 1)
    ends = [(grid[:, sl].ravel(), values[:, sl].reshape(-1, n), slopes[:, sl].reshape(-1, n),
             gaps[:, sl].reshape(-1, n)) for sl in (slice(0, -1), slice(1, None))]
    shortest = ROUND_OFF_STEP * np.max(np.abs(grid), axis=1)[design]
    perm = _halved_steps(*ends, (a0, a1, a2), design, shortest).reshape(count, points - 1, n)
    order = np.empty((count, points, n), dtype=np.intp)
    order[:, 0] = np.arange(n)
    for k in range(points - 1):
        order[:, k + 1] = np.take_along_axis(perm[:, k], order[:, k], axis=1)
    return np.take_along_axis(values, order, axis=-1)


def _spectrum(a0, a1, a2, u):
    """Eigenvalues and their derivatives d lambda / dU (..., n) at speeds u (...) [m/s]."""
    w = u[..., None, None]
    values, right = np.linalg.eig(a0 + w * a1 + (w * w) * a2)
    return values, eigenvalue_slopes(right.reshape((-1,) + right.shape[-2:]),
                                     np.broadcast_to(a1 + 2.0 * w * a2, right.shape).reshape((-1,) + right.shape[-2:])
                                     ).reshape(values.shape)


def _halved_steps(start, end, sys, design, shortest, parent=None):
    """Permutations (K, n) of K steps of the designs ``design`` (K,): the rule of
    :func:`wingflutter.numerics.continuation.continue_branches`, halving a rejected step while it converges."""
    perm, accepted, worst = decide(start, end)
    converging = np.ones(perm.shape[0], dtype=bool) if parent is None else worst < CONVERGENCE * parent
    split = np.flatnonzero(~accepted & converging & (np.abs(end[0] - start[0]) > 2.0 * shortest))
    if split.size:
        at = 0.5 * (start[0][split] + end[0][split])
        of = design[split]
        lam, rate = _spectrum(sys[0][of], sys[1][of], sys[2][of], at)
        middle = (at, lam, rate, root_gaps(lam))
        starts = tuple(np.concatenate([x[split], m]) for x, m in zip(start, middle))
        ends = tuple(np.concatenate([m, x[split]]) for m, x in zip(middle, end))
        halves = _halved_steps(starts, ends, sys, np.tile(of, 2), np.tile(shortest[split], 2), np.tile(worst[split], 2))
        perm[split] = np.take_along_axis(halves[split.size:], halves[:split.size], axis=1)
    return perm


def _mode_frequencies(roots):
    """Frequencies (D, N, 2) [rad/s] of the two modes from their branches (D, N, 4): own 0, 1, mirrors 2, 3
    (:func:`continued_separation`), each the root its mode shows (:func:`wingflutter.core.sweep.shown_pair`)."""
    return np.stack([shown_pair(roots[..., m], roots[..., m + 2], roots[..., [1 - m, 3 - m]])[0].imag
                     for m in range(2)], axis=-1)


def _grid_minimum(u, s):
    """min of s (D,) over the grid (D, N) refined by the parabola through s^2 about an interior minimum, its speed."""
    count, points = u.shape
    rows = np.arange(count)
    k = np.argmin(s, axis=1)
    value, speed = s[rows, k], u[rows, k]
    inner = np.flatnonzero(np.isfinite(value) & (k > 0) & (k < points - 1))
    if inner.size:
        pick = (inner[:, None], k[inner, None] + np.arange(-1, 2))
        y0, y1, y2 = (s[pick] ** 2).T
        with np.errstate(invalid="ignore", divide="ignore"):
            curvature = y0 - 2.0 * y1 + y2
            shift = 0.5 * (y0 - y2) / curvature
            vertex = y1 - 0.125 * (y2 - y0) ** 2 / curvature
        use = (curvature > 0.0) & np.isfinite(vertex) & (np.abs(shift) <= 1.0) & (vertex >= 0.0) & (vertex < y1)
        h = u[inner, k[inner]] - u[inner, k[inner] - 1]
        value[inner] = np.where(use, np.sqrt(np.where(use, vertex, 0.0)), value[inner])
        speed[inner] = np.where(use, speed[inner] + np.where(use, shift, 0.0) * h, speed[inner])
    return value, np.where(np.isfinite(value), speed, np.nan)


__all__ = ["COARSE_STEPS", "CONTINUED_STEPS", "HALVINGS", "MAX_DOUBLINGS", "REST_STEPS", "StructuralSeparation",
           "continued_separation", "structural_separation"]
