r"""Branches of eigenvalues across a parameter by predictor-corrector continuation.

Eigen solvers return the eigenvalues of each matrix in no particular order; a *branch* is the
continuous path of one eigenvalue as the parameter p (the airspeed U [m/s], or the reduced
frequency k of the k method) moves. One rule decides every step :math:`p_k \to p_{k+1}`,
:math:`h = p_{k+1} - p_k`:

1. **Predict.** Each eigenvalue is carried across the step by its own derivative, forward from
   the start, :math:`\hat\lambda_i = \lambda_i + h\lambda'_i`, and backward from the end,
   :math:`\check\mu_j = \mu_j - h\mu'_j` (:math:`\mu` the eigenvalues at :math:`p_{k+1}`). Pairing
   root i with root j costs the two misses,

   .. math::

       c_{ij} = |\mu_j - \hat\lambda_i| + |\lambda_i - \check\mu_j|,

   both :math:`O(h^2\lambda'')` for the true continuation. The derivative
   :math:`\lambda' = w A' v / (w v)` (left and right eigenvectors, :func:`eigenvalue_slopes`) is
   that of the root itself, so a crossing of two branches anywhere in the step, even at its very
   start, is kept: the swapped pairing misses by about :math:`|\lambda'_1 - \lambda'_2| h`. The
   backward half labels a root that sits exactly on a crossing: there the two roots are equal,
   only their derivatives tell which arrives along which.
2. **Match.** The pairing is the optimal assignment of :math:`c_{ij}`.
3. **Accept** the step only if every chosen cost is below ``ACCEPT`` = 1/4 of the *gap* of both
   its ends: the distance from the root to the nearest other root at that speed. Then each
   prediction lies within a quarter gap of its match and at least three quarters of a gap from
   every other root, so no other pairing is close; for a wrong pairing to pass, the true
   prediction error would have to exceed the accepted one threefold. Roots closer than
   ``DOUBLE_ROOT`` = :math:`10^{-6}` times the largest :math:`|\lambda|` are one double root to
   round-off (a defective pair is split by about :math:`\sqrt\epsilon \approx 1.5\cdot10^{-8}`
   relative, times the conditioning of the matrix, hence the margin); their gap is measured to
   the nearest root outside the pair, and which of the two equal values continues which branch
   is decided by the derivatives alone.
4. **Otherwise halve** the step: the eigenvalues and derivatives at the midpoints of every
   rejected step come from one batched call, both halves are decided by the same rule, and the
   halving recurses while it converges. A first-order prediction misses by :math:`O(h^2)`, so
   each halving cuts a step's worst cost fourfold; a half whose worst cost is not below
   ``CONVERGENCE`` = 1/2 of its parent step's is not helped by halving: its misses are round-off
   (roots split by it, e.g. a multiple root of several identical lag states) or the square-root
   branch point of an exceptional point (a complex pair meeting the real axis, where the miss
   falls only like :math:`\sqrt h`). Halving stops, too, at steps shorter than
   ``ROUND_OFF_STEP`` = :math:`\sqrt\epsilon` times the largest :math:`|p|`: such a step moves a
   simple eigenvalue by about :math:`\sqrt\epsilon|\lambda|`, the round-off of a nearly
   defective pair, so a shorter step cannot tell more. Where halving stops, the optimal
   assignment stands; at an exceptional point which real root continues which member of the
   pair is decided by round-off.

Every step of the grid is decided at once, vectorised over steps; the per-step permutations are
composed by a parallel prefix scan (:func:`compose_permutations`), so no Python loop runs per
parameter value.
"""

from __future__ import annotations

import numpy as np
import scipy

ACCEPT = 0.25
CONVERGENCE = 0.5
DOUBLE_ROOT = 1e-6
ROUND_OFF_STEP = float(np.sqrt(np.finfo(float).eps))
# Finite stand-in for the cost of a pairing whose prediction overflowed (an infinite derivative at
# an exceptional point): merely a bad pairing, which the assignment needs as a finite number.
UNREACHABLE = 1e300


def continue_branches(params: np.ndarray, values: np.ndarray, slopes: np.ndarray, solve) -> np.ndarray:
    """Order of the eigenvalues at every parameter value that keeps each branch continuous.

    Parameters
    ----------
    params : ndarray (N,)
        Strictly monotonic parameter values (airspeeds [m/s], or reduced frequencies [-]).
    values : ndarray (N, n)
        Eigenvalues at each parameter value, in solver order.
    slopes : ndarray (N, n)
        Their derivatives with respect to the parameter; a double root's two values carry the
        slopes of its two branches (:func:`wingflutter.numerics.eigen_sweep` gives them).
    solve : callable
        ``solve(at) -> (values, slopes)`` for parameter values ``at`` (K,), shapes (K, n), used at
        the midpoints of rejected steps.

    Returns
    -------
    order : ndarray (N, n) of int
        ``np.take_along_axis(values, order, axis=1)[:, j]`` is branch j.
    """
    params = np.asarray(params, dtype=float)
    n = values.shape[1]
    if params.size < 2 or n < 2:
        return np.broadcast_to(np.arange(n), values.shape).copy()
    shortest = ROUND_OFF_STEP * float(np.max(np.abs(params)))
    gaps = root_gaps(values)
    ends = (params[:-1], values[:-1], slopes[:-1], gaps[:-1]), (params[1:], values[1:], slopes[1:], gaps[1:])
    return compose_permutations(_steps(*ends, solve, shortest))


def _steps(start, end, solve, shortest: float, parent=None) -> np.ndarray:
    """Permutations (K, n) of K steps, each end a tuple (p (K,), values, slopes, gaps (K, n)).

    A rejected step is split at its midpoint if it is longer than twice ``shortest`` and its
    worst cost is below ``CONVERGENCE`` times that of the step it is a half of (``parent``, (K,));
    both halves of all of them are decided together, recursively, and composed.
    """
    perm, accepted, worst = decide(start, end)
    converging = np.ones(perm.shape[0], dtype=bool) if parent is None else worst < CONVERGENCE * parent
    split = np.flatnonzero(~accepted & converging & (np.abs(end[0] - start[0]) > 2.0 * shortest))
    if split.size:
        at = 0.5 * (start[0][split] + end[0][split])
        lam, rate = solve(at)
        middle = (at, lam, rate, root_gaps(lam))
        # sub-steps 0..K-1 run from the starts to the midpoints, K..2K-1 on to the ends
        starts = tuple(np.concatenate([x[split], m]) for x, m in zip(start, middle))
        ends = tuple(np.concatenate([m, x[split]]) for m, x in zip(middle, end))
        halves = _steps(starts, ends, solve, shortest, np.tile(worst[split], 2))
        perm[split] = np.take_along_axis(halves[split.size :], halves[: split.size], axis=1)
    return perm


def decide(start, end) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Pairing of K steps by their predictions and whether it is unambiguous (module docstring).

    Parameters
    ----------
    start, end : tuple
        ``(p (K,), values (K, n), slopes (K, n), gaps (K, n))`` at the two ends of each step.

    Returns
    -------
    perm : ndarray (K, n) of int
        Root i at the start continues as root ``perm[k, i]`` at the end: the optimal assignment.
    accepted : ndarray (K,) of bool
        Every chosen cost is below ``ACCEPT`` times the gap of its root at both ends.
    worst : ndarray (K,)
        The largest chosen cost of each step.
    """
    p0, lam0, rate0, gap0 = start
    p1, lam1, rate1, gap1 = end
    h = (p1 - p0)[:, None]
    with np.errstate(all="ignore"):
        ahead = lam0 + h * rate0
        behind = lam1 - h * rate1
        cost = np.abs(lam1[:, None, :] - ahead[:, :, None]) + np.abs(lam0[:, :, None] - behind[:, None, :])
    if not (np.isfinite(ahead).all() and np.isfinite(behind).all()):
        np.nan_to_num(cost, copy=False, nan=UNREACHABLE, posinf=UNREACHABLE)
    perm = _assign(cost)
    chosen = np.take_along_axis(cost, perm[..., None], axis=-1)[..., 0]
    gap = np.minimum(gap0, np.take_along_axis(gap1, perm, axis=-1))
    return perm, np.all(chosen < ACCEPT * gap, axis=-1), np.max(chosen, axis=-1)


def root_gaps(values: np.ndarray) -> np.ndarray:
    """Distance (..., n) from each root to the nearest root that is not the same root to round-off.

    Roots closer than ``DOUBLE_ROOT`` times the largest :math:`|\\lambda|` of their row are one
    (double) root; the distance to the nearest root outside that cluster counts, infinite if
    there is none.
    """
    n = values.shape[-1]
    tie = DOUBLE_ROOT * np.max(np.abs(values), axis=-1)
    gap = np.full(values.shape, np.inf)
    # one pass per pair of columns: far cheaper than an (..., n, n) array for a few roots
    for i in range(n):
        for j in range(i + 1, n):
            d = np.abs(values[..., i] - values[..., j])
            d[d <= tie] = np.inf
            np.minimum(gap[..., i], d, out=gap[..., i])
            np.minimum(gap[..., j], d, out=gap[..., j])
    return gap


def _assign(cost: np.ndarray) -> np.ndarray:
    """Optimal permutation per step: the row-wise cheapest where it is one, else an assignment."""
    perm = np.argmin(cost, axis=-1)
    n = cost.shape[-1]
    if n < 63:
        # n distinct targets set all n bits: a permutation check without sorting
        valid = np.bitwise_or.reduce(np.left_shift(1, perm), axis=-1) == (1 << n) - 1
    else:
        valid = np.all(np.sort(perm, axis=-1) == np.arange(n), axis=-1)
    for k in np.flatnonzero(~valid):
        rows, cols = scipy.optimize.linear_sum_assignment(cost[k])
        perm[k, rows] = cols
    return perm


def compose_permutations(perm: np.ndarray) -> np.ndarray:
    """Cumulative index of every branch at every speed from the step permutations.

    Returns ``order`` of shape (N, n) with ``order[0] = arange(n)`` and
    ``order[k + 1] = perm[k][order[k]]``, computed by a Hillis-Steele prefix scan on flat indices.
    """
    n_steps, n = perm.shape
    out = np.empty((n_steps + 1, n), dtype=np.intp)
    out[0] = np.arange(n)
    out[1:] = perm
    row_start = n * np.arange(n_steps + 1, dtype=np.intp)[:, None]
    shift = 1
    while shift <= n_steps:
        out[shift:] = out[shift:].ravel()[out[:-shift] + row_start[: n_steps + 1 - shift]]
        shift *= 2
    return out


def eigenvalue_slopes(right: np.ndarray, rate: np.ndarray) -> np.ndarray:
    r"""First-order perturbation :math:`d\lambda_i = w_i A' v_i / (w_i v_i)` of every eigenvalue.

    Parameters
    ----------
    right : ndarray (K, n, n)
        Right eigenvectors (columns) of the matrices.
    rate : ndarray (K, n, n)
        Derivative :math:`A'` of the matrices with respect to the parameter.

    Returns
    -------
    ndarray (K, n)
        The derivatives; the left eigenvectors are the rows of :math:`V^{-1}` (so that
        :math:`w_i v_i = 1`; the pseudo-inverse if V is exactly singular). Huge or not finite at
        a defective eigenvalue, where V is singular.
    """
    try:
        left = np.linalg.inv(right)
    except np.linalg.LinAlgError:
        left = np.linalg.pinv(right)
    with np.errstate(all="ignore"):
        return np.einsum("kij,kjl,kli->ki", left, rate, right)
