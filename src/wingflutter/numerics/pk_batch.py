"""The p-k roots of both branches of many Theodorsen sections on a few speeds each, batched.

The hard / soft rule (:mod:`wingflutter.flutter.classify`) needs the frequencies of the p-k roots
of the two structural modes up to the flutter speed. Each design's roots are continued along its
own increasing speeds (a row of an (N, S) array; every design has S speeds) as the p-k method
continues them (:mod:`wingflutter.numerics.pk_continuation`): from the roots at rest
(:func:`~wingflutter.numerics.harmonic_batch.rest_roots`, the still-air modes with their tangents),
each root is predicted by the cubic through the last two roots and their tangents dp/dU
and corrected by Newton in the two real unknowns (sigma, omega) on det F of the p-k matrix
(:func:`~wingflutter.numerics.harmonic_batch.pk_determinant`, Theodorsen's C(k) and dC/dk at the
root's own k, the package's assembly of the aerodynamic terms). All designs, branches and Newton
iterations run as array operations; the only loop is over the steps. The same algorithm compiled
into one loop over designs (numba, the ``fast`` extra) is
:func:`wingflutter.campaign.theodorsen_fused.track_roots`, which the Theodorsen batch runs on large
batches; a change here must be made there too (``tests/campaign/test_theodorsen_fused.py``).

A step **fails** where a correction does not converge within :data:`NEWTON_LIMIT` iterations,
stops contracting, leaves omega > 0, or lands farther from its prediction than
:data:`~wingflutter.numerics.pk_continuation.CAPTURE` times the distance to the other branch's
prediction (the p-k continuation's capture test: the two branches may have been swapped), or
where the two corrected roots coincide. A failed step is halved, as the p-k continuation does,
and doubles again after each success up to the grid's step, but never beyond the nearest speed
where a step failed before that speed is reached (the p-k continuation's bisection). Where the
step falls below the p-k continuation's smallest step
(:data:`~wingflutter.numerics.pk_continuation.STEP_FLOOR` of the envelope), the p-k continuation's
own rule applies: the branch that failed has met another fixed point of k and vanished (a fold),
or its frequency has reached zero. Its root curve is followed through the fold
(:func:`~wingflutter.numerics.pk_fold.past_fold` on det F); where it comes back past that speed, on
the upper branch of an S of fixed points, the branch continues there (:attr:`Tracked.folds` marks
the step, over which its frequency is not continuous). Otherwise the design is **lost** there: the
branch has no oscillatory root beyond, and the p-k method continues it as an aperiodic root.
:func:`closest_separation` therefore takes the separation over the speeds where both branches
were found, as the hard / soft rule (:mod:`wingflutter.flutter.classify`) takes it over the speeds
where both oscillate.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wingflutter.numerics.harmonic_batch import SectionArrays, pk_determinant
from wingflutter.numerics.pk_continuation import CAPTURE, CONTRACTION, STEP_FLOOR
from wingflutter.numerics.pk_fold import past_fold

# Newton iterations per speed; from the tangent prediction of a step of an eighth of the range
# the correction converges quadratically in 3 to 5, so reaching this limit means no convergence.
NEWTON_LIMIT = 12
# A correction stops when its step is below STOP |p|: Newton converges quadratically, so the error
# after that step is of order its square, 2^-20 (1e-6) relative. The frequencies feed only the
# separation (the flutter point is harmonic_batch's), compared with a tolerance of order 0.1 and
# a per-design grid whose resolution in it is ~1e-3, a thousand times coarser; a tighter stop
# would only add an iteration to a quarter of the corrections.
STOP = 2.0**-10
# Two corrected roots this close (relative to |p|) are one root: the p-k continuation's
# coincidence test (numerics.pk_continuation._coincident).
COINCIDENT = 1e-6
# Samples per grid step of the Hermite interpolants of the frequencies (hermite_minimum): they
# place the closest approach within 1/16 of a step, where the separation, evaluated there on exact
# roots, lies above its minimum by the square of that offset times its curvature.
HERMITE_SAMPLES = 8


@dataclass(frozen=True)
class Tracked:
    """The roots of :func:`track_roots` (N designs, S speeds).

    Attributes
    ----------
    roots, slopes : ndarray (N, S, 2) complex
        The roots [1/s] and their tangents dp/dU [1/m] at the speeds; NaN from where a design is lost.
    lost : ndarray (N, 2) of bool
        Which branch's correction failed where the design was lost (module docstring); both
        False where it was tracked to its last speed.
    last_speed : ndarray (N,)
        The last speed [m/s] where both roots were found: the last grid speed, or, for a design
        lost, the nearest to its loss that its halved steps reached (within ``floor``).
    last_roots : ndarray (N, 2) complex
        The roots [1/s] there.
    folds : ndarray (N, S) of bool
        Where a branch was continued past a fold (:mod:`wingflutter.numerics.pk_fold`) in the step
        up to that speed: the branch is another there, and its frequency is not continuous over it.
    """

    roots: np.ndarray
    slopes: np.ndarray
    lost: np.ndarray
    last_speed: np.ndarray
    last_roots: np.ndarray
    folds: np.ndarray


def track_roots(sections: SectionArrays, start, slopes, speeds, floor) -> Tracked:
    """The p-k roots of both branches at every design's speeds (module docstring).

    Parameters
    ----------
    sections : SectionArrays
        N designs.
    start : ndarray (N, 2) complex
        The roots [1/s] at ``speeds[:, 0]`` (lowest frequency first), e.g. the roots at rest.
    slopes : ndarray (N, 2) complex
        Their tangents dp/dU [1/m] there.
    speeds : ndarray (N, S)
        Increasing speeds U [m/s] per design.
    floor : ndarray (N,)
        The smallest step [m/s]: a design whose halved step falls below it is lost, the p-k
        continuation's :data:`~wingflutter.numerics.pk_continuation.STEP_FLOOR` times its span
        (:func:`step_floor`).

    Returns
    -------
    Tracked
    """
    tracked, failed_at, kept = _follow(sections, start, slopes, speeds, floor)
    rows = np.flatnonzero(tracked.lost.any(axis=1))
    # Branches that failed at the smallest step have located a fold of their fixed point: they
    # continue past it on the upper branch of an S where there is one (numerics.pk_fold), as the p-k
    # continuation's do, and are lost only where there is none. All designs' folds are searched in one
    # call, and the designs found tracked on from there in one call, until none is found.
    while rows.size:
        new, new_slopes, found = _past_fold(sections, rows, tracked.last_speed[rows], tracked.last_roots[rows],
                                            failed_at[rows], kept[rows], ~tracked.lost[rows])
        rows, new, new_slopes = rows[found], new[found], new_slopes[found]
        if rows.size == 0:
            break
        rows = _resume(sections, tracked, failed_at, kept, speeds, floor, rows, new, new_slopes)
    return tracked


def _resume(sections, tracked: Tracked, failed_at, kept, speeds, floor, rows, start, slopes):
    """Continue the designs ``rows`` from their roots ``start`` (R, 2) and tangents past a fold at
    ``failed_at`` over the rest of their speeds, written into ``tracked`` (in place); returns the
    designs lost again. Designs with the same grid columns left are continued in one call, from
    the speed past the fold to those columns (as the compiled tracking continues each design)."""
    count = speeds.shape[1]
    # The first grid column at or past the fold.
    column = np.count_nonzero(speeds[rows] < failed_at[rows, None], axis=1)
    again = []
    for first in np.unique(column):
        at = np.flatnonzero(column == first)
        r = rows[at]
        if first < count:
            tracked.folds[r, first] = True
        grid = np.hstack([failed_at[r, None], speeds[r, first:]])
        part, part_failed, part_kept = _follow(sections.take(r), start[at], slopes[at], grid, floor[r])
        tracked.roots[r, first:] = part.roots[:, 1:]
        tracked.slopes[r, first:] = part.slopes[:, 1:]
        tracked.lost[r] = part.lost
        tracked.last_speed[r] = part.last_speed
        tracked.last_roots[r] = part.last_roots
        failed_at[r] = part_failed
        kept[r] = part_kept
        again.append(r[part.lost.any(axis=1)])
    return np.concatenate(again)


def _follow(sections: SectionArrays, start, slopes, speeds, floor):
    """:func:`track_roots` without the continuation past folds: the :class:`Tracked` result, and, for the
    designs lost, the speed [m/s] where their step failed at the smallest step and the roots (N, 2) there
    of the branches that did not fail (NaN elsewhere)."""
    n, count = speeds.shape
    roots = np.full((n, count, 2), complex(np.nan, np.nan))
    roots[:, 0] = start
    tangents = roots.copy()
    tangents[:, 0] = slopes
    lost = np.zeros((n, 2), bool)
    folds = np.zeros((n, count), bool)
    failed_at = np.full(n, np.nan)
    good_roots = np.full((n, 2), complex(np.nan, np.nan))
    p, dp = np.asarray(start, complex).copy(), np.asarray(slopes, complex).copy()
    curvature = np.zeros_like(p)
    cubic = np.zeros_like(p)
    u = speeds[:, 0].copy()
    column = np.ones(n, np.int64)
    floor = np.asarray(floor, float)
    step = speeds[:, min(1, count - 1)] - speeds[:, 0]
    # The nearest speed where a step failed: no step goes beyond it before it is reached, as in the p-k
    # continuation, so that a root that ceases to exist (a fold) is located by bisection, and a longer
    # step cannot jump over the fold to another root.
    bad = np.full(n, np.inf)
    active = np.full(n, count > 1)
    while active.any():
        rows = np.flatnonzero(active)
        target = speeds[rows, column[rows]]
        u1 = np.minimum(np.minimum(u[rows] + step[rows], target), bad[rows])
        h = (u1 - u[rows])[:, None]
        pred = p[rows] + h * (dp[rows] + h * (curvature[rows] + h * cubic[rows]))
        q, dq, ok = _correct(sections, rows, u1, pred)
        # The tests on distances compare their squares (no hypot: a fifth of the compiled tracking's time).
        gap = CAPTURE * CAPTURE * _square(pred[:, 0] - pred[:, 1])[:, None]
        ok &= _square(q - pred) <= gap
        ok &= (_square(q[:, 0] - q[:, 1]) > COINCIDENT * COINCIDENT * np.max(_square(q), axis=1))[:, None]
        good = ok.all(axis=1)
        g, hg = rows[good], h[good]
        with np.errstate(divide="ignore", invalid="ignore"):
            # The cubic through the last two roots and their tangents (p(u + t) = p + dp t +
            # curvature t^2 + cubic t^3 from the new root): the next prediction's error is of fourth
            # order in the step, which saves a Newton iteration on a fifth of the corrections.
            a_ = (p[g] - q[good] + hg * dq[good]) / hg**2
            b_ = (dp[g] - dq[good]) / hg
            curvature[g] = np.where(hg > 0.0, 3.0 * a_ + b_, 0.0)
            cubic[g] = np.where(hg > 0.0, (2.0 * a_ + b_) / hg, 0.0)
        p[g], dp[g], u[g] = q[good], dq[good], u1[good]
        bad[g[u1[good] >= bad[g]]] = np.inf
        reached = g[u1[good] >= target[good]]
        roots[reached, column[reached]] = p[reached]
        tangents[reached, column[reached]] = dp[reached]
        column[reached] += 1
        active[reached[column[reached] >= count]] = False
        # After a success the step doubles again, up to the grid's own step (to which a step of zero
        # length, between two equal grid speeds, also returns).
        g = g[active[g]]
        grid_step = speeds[g, column[g]] - speeds[g, column[g] - 1]
        step[g] = np.minimum(np.where(step[g] > 0.0, 2.0 * step[g], np.inf), grid_step)
        # A failed step is halved down to the p-k continuation's smallest step, as that continuation does.
        f = rows[~good]
        bad[f] = np.minimum(bad[f], u1[~good])
        step[f] = 0.5 * h[~good, 0]
        gone = step[f] < floor[f]
        lost[f[gone]] = ~ok[~good][gone]
        failed_at[f[gone]] = u1[~good][gone]
        good_roots[f[gone]] = q[~good][gone]
        active[f[gone]] = False
    return Tracked(roots=roots, slopes=tangents, lost=lost, last_speed=u, last_roots=p, folds=folds), failed_at, good_roots


def _past_fold(sections: SectionArrays, rows, speed, p, target, q, ok):
    """The designs ``rows``' roots at ``target`` (R,) [m/s] where a branch failed (``ok`` (R, 2)
    False) at the smallest step from ``p`` (R, 2) [1/s] at ``speed`` (R,) [m/s]: the failed branches
    continued past their folds (:func:`~wingflutter.numerics.pk_fold.past_fold` on det F), the others
    kept (``q``). Returns the roots and tangents at ``target``, each (R, 2), and which designs have
    both (R,) (found, converged, not coincident)."""
    design, branch = np.nonzero(~ok)

    def evaluate(points, u, root):
        return pk_determinant(sections.take(rows[design[points]]), root, u)

    guess, found = past_fold(evaluate, speed[design], p[design, branch], target[design], STOP, NEWTON_LIMIT)
    start = q.copy()
    start[design, branch] = guess
    both = np.ones(rows.size, bool)
    both[design[~found]] = False
    new = np.full((rows.size, 2), complex(np.nan, np.nan))
    slopes = new.copy()
    f = np.flatnonzero(both)
    new[f], slopes[f], converged = _correct(sections, rows[f], target[f], start[f])
    both[f] = converged.all(axis=1) & (
        _square(new[f, 0] - new[f, 1]) > COINCIDENT * COINCIDENT * np.max(_square(new[f]), axis=1))
    return new, slopes, both


def step_floor(speed_max):
    """The p-k continuation's smallest step [m/s] on envelopes up to ``speed_max`` [m/s] (array):
    :data:`~wingflutter.numerics.pk_continuation.STEP_FLOOR` times the span that continuation
    covers, from its first speed (U -> 0+) to the top speed (:func:`~wingflutter.numerics.pk_continuation.continue_pk`)."""
    return STEP_FLOOR * np.maximum(np.abs(np.asarray(speed_max, float)), np.finfo(float).tiny)


def _correct(sections: SectionArrays, rows, speed, pred):
    """Newton on det F at ``speed`` (R,) from ``pred`` (R, 2): roots, tangents dp/dU and convergence, each (R, 2)."""
    r_count = rows.size
    design = np.repeat(rows, 2)
    u = np.repeat(speed, 2)
    p = pred.reshape(-1).copy()
    dp = np.zeros_like(p)
    converged = np.zeros(p.size, bool)
    failed = np.zeros(p.size, bool)
    previous = np.full(p.size, np.inf)
    for _ in range(NEWTON_LIMIT):
        a = np.flatnonzero(~(converged | failed))
        if a.size == 0:
            break
        r, r_s, r_w, r_u = pk_determinant(sections.take(design[a]), p[a], u[a])
        re_s, re_w, im_s, im_w = r_s.real, r_w.real, r_s.imag, r_w.imag
        with np.errstate(divide="ignore", invalid="ignore"):
            det = re_s * im_w - re_w * im_s
            ds = -(im_w * r.real - re_w * r.imag) / det
            dw = -(-im_s * r.real + re_s * r.imag) / det
            dp[a] = (-(im_w * r_u.real - re_w * r_u.imag) + 1j * (im_s * r_u.real - re_s * r_u.imag)) / det
        new = p[a] + ds + 1j * dw
        p[a] = new
        # The step's length and the roots' moduli squared, as in track_roots.
        length = ds * ds + dw * dw
        finite = np.isfinite(new) & (new.imag > 0.0)
        converged[a] = finite & (length <= STOP * STOP * _square(new))
        # Newton must contract (the p-k continuation's rule): a step longer than CONTRACTION times
        # the previous one is outside the root's basin, and the step is halved instead.
        failed[a] = ~finite | (~converged[a] & (length > CONTRACTION * CONTRACTION * previous[a]))
        previous[a] = length
    ok = (converged & ~failed).reshape(r_count, 2)
    return p.reshape(r_count, 2), dp.reshape(r_count, 2), ok


def _square(z):
    """|z|^2 of a complex array."""
    return z.real * z.real + z.imag * z.imag


def hermite_minimum(speeds, tracked: Tracked, rows, column, first: int):
    """Where the cubic Hermite interpolants of the two branch frequencies come closest about a grid column.

    For the designs ``rows`` (R,) and their grid columns ``column`` (R,) (of :func:`track_roots`'s
    ``speeds`` and result ``tracked``), each frequency is interpolated on the grid steps either side
    of the column, from column ``first`` on, by the cubic through its values and exact tangents
    d omega/dU (the imaginary parts of the tracked slopes) at the step's ends, and the relative
    separation of the two interpolants is sampled :data:`HERMITE_SAMPLES` times a step. Returns
    ``(speed (R,) [m/s], start (R,) int)``: the speed of the smallest sampled separation and the grid
    column at the lower end of its step, from which to continue the roots to that speed.
    """
    last = speeds.shape[1] - 1
    lower = np.stack([np.maximum(column - 1, first), column], axis=1)
    upper = np.stack([column, np.minimum(column + 1, last)], axis=1)
    r = rows[:, None]
    u0, u1 = speeds[r, lower], speeds[r, upper]
    h = (u1 - u0)[..., None]
    # The frequencies and the step times their tangents at both ends (R, 2 steps, 2 branches), times the
    # cubic Hermite basis on [0, 1] at the samples: (R, 2, 2, samples), summed in the compiled search's
    # order (campaign.theodorsen_fused).
    ends = (tracked.roots[r, lower].imag, h * tracked.slopes[r, lower].imag,
            tracked.roots[r, upper].imag, h * tracked.slopes[r, upper].imag)
    omega = (ends[0][..., None] * _HERMITE_BASIS[0] + ends[1][..., None] * _HERMITE_BASIS[1]
             + ends[2][..., None] * _HERMITE_BASIS[2] + ends[3][..., None] * _HERMITE_BASIS[3])
    with np.errstate(invalid="ignore"):
        ratio = ((omega[:, :, 0] - omega[:, :, 1]) / (omega[:, :, 0] + omega[:, :, 1])) ** 2
    # A step of zero length (at the grid's ends, or between equal speeds) is the column alone, sampled as the
    # other step's end: its samples, equal to that one up to the round-off of the basis, are left out, so
    # that round-off does not pick the column to continue from.
    ratio = np.where(np.isfinite(ratio) & (h > 0.0), ratio, np.inf).reshape(rows.size, 2 * (HERMITE_SAMPLES + 1))
    best = np.argmin(ratio, axis=1)
    side, sample = np.divmod(best, HERMITE_SAMPLES + 1)
    i = np.arange(rows.size)
    speed = u0[i, side] + (u1[i, side] - u0[i, side]) * _HERMITE_T[sample]
    return speed, lower[i, side]


_HERMITE_T = np.linspace(0.0, 1.0, HERMITE_SAMPLES + 1)
_HERMITE_BASIS = np.stack([2 * _HERMITE_T**3 - 3 * _HERMITE_T**2 + 1, _HERMITE_T**3 - 2 * _HERMITE_T**2 + _HERMITE_T,
                           -2 * _HERMITE_T**3 + 3 * _HERMITE_T**2, _HERMITE_T**3 - _HERMITE_T**2])


def closest_separation(speeds, tracked: Tracked, first: int):
    """The closest relative separation of the two branch frequencies from column ``first`` of the
    speeds on, and the column of the grid minimum: ``(separation (N,) [-], column (N,) int)``.

    ``speeds`` are :func:`track_roots`'s, ``tracked`` its result. The separation is
    :math:`2\\sqrt{g}` at the grid minimum of :math:`g = ((\\omega_1 - \\omega_2)/(\\omega_1 + \\omega_2))^2`
    (the relative separation of :mod:`wingflutter.flutter.classify`, smooth through a crossing),
    not refined by a parabola: where a heavily damped root veers past the other, g has a corner
    that a parabola would overshoot (below zero); where
    :math:`\\omega_1 - \\omega_2` changes sign between two tracked speeds the frequencies cross and
    the separation is 0.

    The minimum is over the speeds where both roots were found, as the hard / soft rule takes it
    over the speeds where both branches oscillate: a design lost (module docstring) has a branch
    that the p-k method continues as an aperiodic root from there on, so its minimum is over the
    grid speeds tracked and the last speed reached, where that is a searched speed. The separation
    is NaN where no searched speed has both roots (the rule's ``soft``).
    """
    rows = np.arange(speeds.shape[0])
    omega = tracked.roots[:, first:].imag
    finite = np.isfinite(omega).all(axis=2)
    difference = np.where(finite, omega[..., 0] - omega[..., 1], np.nan)
    with np.errstate(invalid="ignore"):
        ratio = np.where(finite, (difference / (omega[..., 0] + omega[..., 1])) ** 2, np.inf)
        # A sign change over a step past a fold is no crossing: the branch there is another.
        crossing = np.any((difference[:, 1:] * difference[:, :-1] <= 0.0) & ~tracked.folds[:, first + 1:], axis=1)
    # The last speed reached counts where the design was lost inside the searched speeds.
    ends = tracked.lost.any(axis=1) & (tracked.last_speed >= speeds[:, first])
    last = np.where(finite.any(axis=1), finite.shape[1] - 1 - np.argmax(finite[:, ::-1], axis=1), 0)
    end = tracked.last_roots.imag
    with np.errstate(invalid="ignore"):
        end_difference = end[:, 0] - end[:, 1]
        end_ratio = np.where(ends, (end_difference / (end[:, 0] + end[:, 1])) ** 2, np.inf)
        after = tracked.folds[rows, np.minimum(first + last + 1, tracked.folds.shape[1] - 1)]
        crossing |= ends & ~after & (difference[rows, last] * end_difference <= 0.0)
    best = np.fmin(np.min(ratio, axis=1), np.where(np.isfinite(end_ratio), end_ratio, np.inf))
    separation = np.where(crossing, 0.0, np.where(np.isfinite(best), 2.0 * np.sqrt(best), np.nan))
    return separation, first + np.argmin(ratio, axis=1)


__all__ = ["closest_separation", "hermite_minimum", "step_floor", "track_roots"]
