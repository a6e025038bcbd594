"""Mode tracking across airspeeds by eigenvector correlation.

Eigen solvers return eigenvalues in no particular order, and sorting them by frequency swaps
branches wherever two frequencies cross or coalesce (the mode-switching bugs SHARPy and pyNastran
users keep filing). wingflutter instead pairs the eigenvectors of consecutive speeds by their
correlation, the modal assurance criterion

.. math::

    \\mathrm{MAC}_{ij} = \\frac{|y_i^H y_j|^2}{(y_i^H y_i)(y_j^H y_j)},

computed on the structural part of the state eigenvector with its velocity block divided by
:math:`|\\lambda|`, :math:`y = [\\phi, (\\lambda/|\\lambda|)\\phi]`. That scaling makes the two
members of a lightly damped conjugate pair nearly orthogonal (for :math:`\\lambda = i\\omega`,
:math:`y^H \\bar y = (1 + e^{-i\\pi})\\phi^H\\bar\\phi = 0`), so conjugates are never confused.
A small penalty on the eigenvalue distance breaks ties where eigenvectors become parallel
(exactly at a coalescence point).

The pairing of every consecutive pair of speeds is computed at once; where the row-wise best
matches already form a permutation (almost every step) that permutation is the optimal
assignment, otherwise :func:`scipy.optimize.linear_sum_assignment` decides. The per-step
permutations are then composed with a parallel prefix scan, so no Python loop runs per speed.

Where the MAC cannot decide (*ambiguous* steps: eigenvectors turning parallel at a crossing of a
one-way coupled pair, at a coalescence, or two real roots of one mode), and where it is not
trusted even after sub-stepping (*uncertain* steps at the deepest level, where one mode shape
swings through the other's), the branches are paired by their tangents. With the eigenvalue
derivatives :math:`\\lambda' = d\\lambda/dU` at both ends of the step :math:`h = U_{k+1} - U_k`,
pairing root i at :math:`U_k` with root j at :math:`U_{k+1}` costs

.. math::

    c_{ij} = |\\lambda_j - \\lambda_i - h\\lambda'_i| + |\\lambda_j - \\lambda_i - h\\lambda'_j|,

the misses of the forward and the backward first-order predictions, and the assignment minimises
the total. For the right pairing both misses are :math:`O(h^2\\lambda'')`; for a swap across a
crossing at fraction :math:`\\theta` of the step they add up to about
:math:`|\\lambda'_1 - \\lambda'_2| h` whatever :math:`\\theta`, so a genuine crossing is kept even
when it lies at the very start of a step (or of a sub-step chain), where a prediction from the
previous speed has no history to use: that was how a one-way coupled crossing swapped branches.
The rule needs no previous speed, so every step is decided on its own, in one batch. Roots in
opposite half-planes are never paired this way (a conjugate is not a continuation).

The tangents decide a step only where each root's miss is well below its next best, and a run of
consecutive doubtful steps only if they decide all of it. Near an exceptional point (a
coalescence, where :math:`\\lambda'` is unbounded) or across an unresolved veering they do not,
and the whole run keeps the rules used without derivatives: the MAC pairing, and for ambiguous
steps the linear prediction :math:`2\\lambda_k - \\lambda_{k-1}` from the previous speed, whose
pairings of consecutive steps hang together. Where a crossing falls exactly on a speed the matrix
is defective there; the derivative callback then gives the two branches' one-sided slopes (see
:mod:`wingflutter.numerics.eigen_sweep`).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linear_sum_assignment

EIGENVALUE_WEIGHT = 0.5
# Two candidates whose MAC differs by less than this are told apart by eigenvalue continuity.
AMBIGUITY = 0.2
CONTINUITY_MAC_WEIGHT = 1e-6
# Cost, in units of the largest |lambda|, of continuing a branch by a root in the other half-plane.
OPPOSITE_SIDE_COST = 10.0
# A tangent pairing decides a step only where each root's miss is below this share of its next best.
DECISIVE_TANGENT = 0.25
# Finite stand-in for the cost of a pairing whose prediction overflowed.
UNREACHABLE = 1e300
# Sub-stepping of uncertain steps: MAC below which a pairing is not trusted, intermediate speeds
# per step, recursion depth, and a cap on refined steps per sweep.
UNCERTAIN_MAC = 0.9
# Branches whose eigenvector lies less than this in the structural states (aerodynamic lag
# states) never trigger sub-stepping.
STRUCTURAL_SHARE = 0.3
SUBSTEPS = 8
MAX_DEPTH = 2
MAX_REFINED_STEPS = 500


def correlation_vectors(eigenvalues: np.ndarray, eigenvectors: np.ndarray, n_dof: int, dof_scale=None) -> np.ndarray:
    """Vectors y = [phi, (lambda/|lambda|) phi] used for correlation, of length the structural share.

    Parameters
    ----------
    eigenvalues : ndarray (..., n)
    eigenvectors : ndarray (..., n_states, n), columns are eigenvectors.
    n_dof : int
        Number of structural coordinates (states ``[q, qdot, lag...]``).
    dof_scale : ndarray (n_dof,), optional
        Factors that make the coordinates commensurate (1/b [1/m] for a plunge h [m]), applied
        to both blocks, so that the correlation does not depend on the unit of length.
    """
    vec = eigenvectors.copy()
    if dof_scale is not None:
        factor = np.asarray(dof_scale, dtype=float)[:, None]
        vec[..., :n_dof, :] *= factor
        if vec.shape[-2] >= 2 * n_dof:
            vec[..., n_dof : 2 * n_dof, :] *= factor
    mag = np.abs(eigenvalues)
    scale = np.where(mag > 0.0, mag, 1.0)[..., None, :]
    vec[..., n_dof : 2 * n_dof, :] /= scale
    norm = np.linalg.norm(vec, axis=-2, keepdims=True)
    # Normalised by the whole state, so a branch's length is its structural share (1 without lag
    # states): aerodynamic lag branches are short and never drive the sub-stepping.
    return vec[..., : 2 * n_dof, :] / np.where(norm > 0.0, norm, 1.0)


def _scores(mac: np.ndarray, lam_from: np.ndarray, lam_to: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """Pairing score: MAC minus the weighted relative eigenvalue distance."""
    return mac - EIGENVALUE_WEIGHT * np.abs(lam_from[..., :, None] - lam_to[..., None, :]) / scale[..., None, None]


def _assign(score: np.ndarray) -> np.ndarray:
    """Optimal permutation per step: the row-wise best where it is one, else an assignment."""
    perm = np.argmax(score, axis=-1)
    n = score.shape[-1]
    if n < 63:
        # n distinct targets set all n bits: a permutation check without sorting
        valid = np.bitwise_or.reduce(np.left_shift(1, perm), axis=-1) == (1 << n) - 1
    else:
        valid = np.all(np.sort(perm, axis=-1) == np.arange(n), axis=-1)
    for k in np.flatnonzero(~valid):
        rows, cols = linear_sum_assignment(score[k], maximize=True)
        perm[k, rows] = cols
    return perm


def step_permutations(eigenvalues: np.ndarray, vectors: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Best pairing of each speed's eigenvalues with the previous speed's.

    ``eigenvalues`` (..., N, n) and correlation ``vectors`` (..., N, m, n) may have leading axes
    (independent chains of N speeds). Returns

    * ``perm`` (..., N - 1, n): eigenvalue ``i`` at speed k maps to ``perm[k - 1, i]`` at speed k + 1;
    * ``mac`` (..., N - 1, n, n): the MAC matrices of every step;
    * ``ambiguous`` (..., N - 1): steps where some eigenvector correlates about equally well with two
      rival candidates (eigenvectors turning parallel at a crossing of a one-way coupled pair, at
      coalescence, or for two real roots of one mode);
    * ``uncertain`` (..., N - 1): steps where an oscillatory branch's chosen MAC is low or barely
      beats a rival: the mode shapes changed too much within the step.

    A candidate in the opposite half-plane (the conjugate of an oscillatory branch) is never a
    rival: the sign of the frequency tells them apart, however alike a heavily damped pair's
    correlation vectors are.
    """
    return _pairing(eigenvalues, vectors)[:4]


def _pairing(eigenvalues: np.ndarray, vectors: np.ndarray):
    """:func:`step_permutations` plus the ambiguous steps where a structural branch is ambiguous.

    Only those are worth the derivatives of :func:`tangent_permutations`: an aerodynamic lag root
    is ambiguous at nearly every step (its own continuation is no rival, being mostly lag
    states), and linear extrapolation has always settled those. Everything that belongs to one
    speed (norms, scale, half-plane) is computed once per speed, not once per step end.
    """
    share = np.sum(vectors.real**2 + vectors.imag**2, axis=-2)
    overlap = np.matmul(np.swapaxes(vectors[..., :-1, :, :], -1, -2).conj(), vectors[..., 1:, :, :])
    norms = share[..., :-1, :, None] * share[..., 1:, None, :]
    mac = (overlap.real**2 + overlap.imag**2) / np.where(norms > 0.0, norms, 1.0)
    scale = _row_max(np.abs(eigenvalues))
    scale = np.where(scale > 0.0, scale, 1.0)
    lam_from, lam_to = eigenvalues[..., :-1, :], eigenvalues[..., 1:, :]
    lead = mac.shape[:-2]
    n = eigenvalues.shape[-1]
    score = _scores(mac, lam_from, lam_to, np.maximum(scale[..., :-1], scale[..., 1:]))
    perm = _assign(score.reshape(-1, n, n)).reshape(lead + (n,))
    if n < 2:
        none = np.zeros(lead, dtype=bool)
        return perm, mac, none, none, none
    side = _sides(eigenvalues, scale)
    side_from, side_to = side[..., :-1, :], side[..., 1:, :]
    substantial = share > STRUCTURAL_SHARE**2
    rivals = (side_from[..., :, None] * side_to[..., None, :] >= 0.0) & substantial[..., 1:, None, :]
    second, first = _top_two(np.where(rivals, mac, 0.0))
    tied = first - second < AMBIGUITY
    ambiguous = np.any(tied, axis=-1)
    chosen = np.take_along_axis(mac, perm[..., None], axis=-1)[..., 0]
    runner_up = np.where(first > chosen, first, second)
    oscillatory = (side_from != 0.0) & np.take_along_axis(side_to != 0.0, perm, axis=-1) & substantial[..., :-1, :]
    weak = (chosen < UNCERTAIN_MAC) | (chosen - runner_up < AMBIGUITY)
    uncertain = np.any(weak & oscillatory, axis=-1)
    return perm, mac, ambiguous, uncertain, np.any(tied & substantial[..., :-1, :], axis=-1)


def _row_max(x: np.ndarray) -> np.ndarray:
    """Maximum over the last (short) axis, one elementwise pass per column.

    numpy's own reduction pays a fixed cost per row, which dominates for the few eigenvalues of
    a row and the thousands of rows of a sweep.
    """
    out = x[..., 0].copy()
    for j in range(1, x.shape[-1]):
        np.maximum(out, x[..., j], out=out)
    return out


def _top_two(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Second largest and largest entry over the last (short) axis, as :func:`_row_max` does it."""
    first = x[..., 0].copy()
    second = np.full_like(first, -np.inf)
    for j in range(1, x.shape[-1]):
        column = x[..., j]
        np.maximum(second, np.minimum(first, column), out=second)
        np.maximum(first, column, out=first)
    return second, first


def tangent_permutations(lam_from, lam_to, slope_from, slope_to, step, mac) -> tuple[np.ndarray, np.ndarray]:
    r"""Pairing of K steps by agreement with each root's tangent at both ends.

    Parameters
    ----------
    lam_from, lam_to : ndarray (K, n)
        Eigenvalues at the start and the end of each step [1/s].
    slope_from, slope_to : ndarray (K, n)
        Their derivatives :math:`d\lambda/dU` [1/m]; non-finite values (a defective matrix) count
        as zero, i.e. the nearest root.
    step : ndarray (K,)
        Speed steps h [m/s].
    mac : ndarray (K, n, n)
        MAC matrices of the steps, only a tie-breaker.

    Returns
    -------
    perm : ndarray (K, n) of int
        Minimises :math:`\sum_i |\lambda_j - \lambda_i - h\lambda'_i| + |\lambda_j - \lambda_i - h\lambda'_j|`
        over assignments i -> j (module docstring); a root never continues into the opposite
        half-plane.
    decisive : ndarray (K,) of bool
        Steps where every root's chosen cost is below ``DECISIVE_TANGENT`` times its best
        alternative. Near an exceptional point (a coalescence, where :math:`\lambda'` grows without
        bound) the first-order predictions overshoot for every candidate alike and the step is
        left undecided.
    """
    scale = np.maximum(np.max(np.abs(lam_from), axis=-1), np.max(np.abs(lam_to), axis=-1))
    scale = np.where(scale > 0.0, scale, 1.0)
    with np.errstate(all="ignore"):
        ahead = np.where(np.isfinite(slope_from), slope_from, 0.0) * step[:, None]
        behind = np.where(np.isfinite(slope_to), slope_to, 0.0) * step[:, None]
        change = lam_to[:, None, :] - lam_from[:, :, None]
        miss = np.abs(change - ahead[:, :, None]) + np.abs(change - behind[:, None, :])
        opposite = _sides(lam_from, scale)[:, :, None] * _sides(lam_to, scale)[:, None, :] < 0.0
        cost = miss / scale[:, None, None] + OPPOSITE_SIDE_COST * opposite
    # An overflowing prediction is merely a bad one; the assignment needs finite costs.
    cost = np.nan_to_num(cost, nan=UNREACHABLE, posinf=UNREACHABLE)
    perm = _assign(CONTINUITY_MAC_WEIGHT * mac - cost)
    chosen = np.take_along_axis(cost, perm[..., None], axis=-1)[..., 0]
    np.put_along_axis(cost, perm[..., None], np.inf, axis=-1)
    runner_up = np.min(cost, axis=-1)
    decisive = np.all(chosen <= DECISIVE_TANGENT * runner_up, axis=-1) & np.all(runner_up > 0.0, axis=-1)
    return perm, decisive


def _sides(lam: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """Sign of the frequency, 0 for roots on the real axis (to 1e-6 of ``scale``)."""
    return np.sign(np.where(np.abs(lam.imag) > 1e-6 * scale[..., None], lam.imag, 0.0))


def _resolve_ambiguous(eigenvalues, perm, mac, ambiguous) -> np.ndarray:
    r"""Re-pair the ambiguous steps against each branch's linearly extrapolated eigenvalue.

    Where the eigenvectors cannot tell two branches apart, continuity of the eigenvalue decides:
    the distance term compares the next eigenvalues with the prediction
    :math:`2\lambda_k - \lambda_{k-1}` of each tracked branch instead of :math:`\lambda_k`.
    All ambiguous steps are screened at once; only those whose pairing changes are then revisited
    in increasing speed, each change relabelling the branches of all later speeds.
    """
    n = eigenvalues.shape[1]
    scale = _row_max(np.abs(eigenvalues))
    scale = np.where(scale > 0.0, scale, 1.0)
    order = compose_permutations(perm)
    steps = np.flatnonzero(ambiguous)
    steps = steps[steps > 0]

    def repaired(ks):
        now = np.take_along_axis(eigenvalues[ks], order[ks], axis=1)
        before = np.take_along_axis(eigenvalues[ks - 1], order[ks - 1], axis=1)
        predicted = np.empty((ks.size, n), dtype=complex)
        np.put_along_axis(predicted, order[ks], 2.0 * now - before, axis=1)
        step_scale = np.maximum(scale[ks], scale[ks + 1])
        distance = np.abs(predicted[:, :, None] - eigenvalues[ks + 1][:, None, :]) / step_scale[:, None, None]
        # The MAC only breaks ties here: it is what could not decide.
        return _assign(CONTINUITY_MAC_WEIGHT * mac[ks] - distance)

    changed = steps[np.any(repaired(steps) != perm[steps], axis=1)]
    for k in changed:
        new = repaired(np.array([k]))[0]
        if np.array_equal(new, perm[k]):
            continue
        old_next, new_next = perm[k][order[k]], new[order[k]]
        label = np.empty(n, dtype=np.intp)
        label[old_next] = np.arange(n)
        order[k + 1 :] = order[k + 1 :][:, label[new_next]]
        perm[k] = new
    return order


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


def track(eigenvalues: np.ndarray, eigenvectors: np.ndarray, n_dof: int, *, speeds=None, solve=None, slope=None,
          dof_scale=None) -> np.ndarray:
    """Order of the eigenvalues at every speed that keeps each branch continuous.

    Parameters
    ----------
    eigenvalues : ndarray (N, n)
        Eigenvalues at N speeds, in solver order [1/s].
    eigenvectors : ndarray (N, n_states, n)
        Matching eigenvectors (columns).
    n_dof : int
        Number of structural coordinates.
    speeds : ndarray (N,), optional
        The speeds [m/s]; with ``solve``, uncertain steps are sub-stepped (see :func:`track_vectors`).
    solve : callable, optional
        ``solve(speeds) -> (eigenvalues, correlation vectors)`` at other speeds.
    slope : callable, optional
        ``slope(speeds, eigenvalues) -> d lambda / dU`` [1/m], elementwise for eigenvalues (K, n)
        at speeds (K,), the two branches' slopes at a double root; with ``speeds``, ambiguous
        steps are paired by tangents.
    dof_scale : ndarray (n_dof,), optional
        Commensurate coordinates for the correlation (see :func:`correlation_vectors`).

    Returns
    -------
    order : ndarray (N, n) of int
        ``np.take_along_axis(eigenvalues, order, axis=1)[:, j]`` is branch j across speeds.
    """
    if eigenvalues.shape[0] == 1:
        return np.arange(eigenvalues.shape[1])[None, :]
    vectors = correlation_vectors(eigenvalues, eigenvectors, n_dof, dof_scale)
    return track_vectors(eigenvalues, vectors, speeds=speeds, solve=solve, slope=slope)


def shape_vectors(eigenvalues: np.ndarray, shapes: np.ndarray) -> np.ndarray:
    r"""Correlation vectors of unit mode shapes phi (..., n_dof, n) of a second-order system.

    The vector is :math:`[\phi, (\lambda/|\lambda|)\phi]/\sqrt2`, the same as
    :func:`correlation_vectors` builds from a state eigenvector :math:`[\phi, \lambda\phi]`.
    """
    mag = np.abs(eigenvalues)
    phase = np.where(mag > 0.0, eigenvalues / np.where(mag > 0.0, mag, 1.0), 1.0)
    return np.concatenate([shapes, shapes * phase[..., None, :]], axis=-2) * np.sqrt(0.5)


def track_shapes(eigenvalues: np.ndarray, shapes: np.ndarray, *, speeds=None, solve=None, slope=None) -> np.ndarray:
    """:func:`track` for unit mode shapes phi (N, n_dof, n) of a second-order system."""
    if eigenvalues.shape[0] == 1:
        return np.arange(eigenvalues.shape[1])[None, :]
    return track_vectors(eigenvalues, shape_vectors(eigenvalues, shapes), speeds=speeds, solve=solve, slope=slope)


def track_vectors(eigenvalues: np.ndarray, vectors: np.ndarray, *, speeds=None, solve=None, slope=None) -> np.ndarray:
    """Branch order from correlation vectors, sub-stepping the steps the correlation cannot trust.

    A step is *uncertain* where an oscillatory branch's chosen MAC falls below
    ``UNCERTAIN_MAC`` or barely beats a rival: the eigenvectors changed too much within the step
    (a crossing of a one-way coupled pair, where one mode shape swings through the other's).
    With ``solve``, every uncertain step is re-tracked through ``SUBSTEPS`` intermediate speeds
    (all of them in one batched call per level, to ``MAX_DEPTH`` levels) and the composed
    permutation replaces it. With ``slope``, the steps that stay doubtful at any level (ambiguous
    for a structural branch, or uncertain and not sub-stepped further) are paired by tangents
    (:func:`tangent_permutations`) where these decide; the ambiguous steps left over are paired by
    linear extrapolation, the uncertain ones keep the MAC pairing.
    """
    perm, mac, ambiguous, uncertain, structural = _pairing(eigenvalues, vectors)
    steps = np.flatnonzero(uncertain)[:MAX_REFINED_STEPS]
    if solve is not None and speeds is not None and steps.size:
        perm[steps] = _refined(eigenvalues[steps], eigenvalues[steps + 1], vectors[steps], vectors[steps + 1],
                               speeds[steps], speeds[steps + 1], solve, slope, 1)
        ambiguous[steps] = False
        uncertain[steps] = False
    doubtful = (ambiguous & structural) | uncertain
    if slope is not None and speeds is not None and doubtful.any():
        k = np.flatnonzero(doubtful)
        _tangent_steps(perm, ambiguous, (k,), eigenvalues[k], eigenvalues[k + 1], speeds[k], speeds[k + 1], mac[k], slope)
    if np.any(ambiguous[1:]):
        return _resolve_ambiguous(eigenvalues, perm, mac, ambiguous)
    return compose_permutations(perm)


def _tangent_steps(perm, ambiguous, where, lam_from, lam_to, speed_from, speed_to, mac, slope) -> None:
    """Settle, in place, the doubtful steps ``perm[where]`` that tangents decide.

    ``where`` is a tuple of index arrays in increasing order, its last one the step along a chain.
    Consecutive steps form a run; a run is settled only if the tangents decide all of its steps.
    Otherwise the whole run is left to linear extrapolation, whose pairings of consecutive steps
    hang together (each extrapolates along the previous one), so that a guess at one step is
    still consistent with, or undone at, the next; a tangent-settled neighbour would freeze it.
    """
    k = lam_from.shape[0]
    at, lam = np.concatenate([speed_from, speed_to]), np.concatenate([lam_from, lam_to])
    # Consecutive ambiguous steps share their speeds: each distinct speed is differentiated once.
    speed, first, back = np.unique(at, return_index=True, return_inverse=True)
    shared = np.array_equal(lam[first][back], lam)
    both = slope(speed, lam[first])[back] if shared else slope(at, lam)
    new, decisive = tangent_permutations(lam_from, lam_to, both[:k], both[k:], speed_to - speed_from, mac)
    step = where[-1]
    start = np.ones(k, dtype=bool)
    start[1:] = step[1:] != step[:-1] + 1
    for index in where[:-1]:
        start[1:] |= index[1:] != index[:-1]
    run = np.cumsum(start) - 1
    undecided = np.bincount(run, weights=~decisive)
    settle = undecided[run] == 0.0
    settled = tuple(index[settle] for index in where)
    perm[settled] = new[settle]
    ambiguous[settled] = False


def _refined(lam_from, lam_to, vec_from, vec_to, speed_from, speed_to, solve, slope, depth: int) -> np.ndarray:
    """Permutations (K, n) of K steps, each tracked through SUBSTEPS intermediate speeds."""
    k, n = lam_from.shape
    frac = np.linspace(0.0, 1.0, SUBSTEPS + 1)[1:-1]
    inner = speed_from[:, None] + (speed_to - speed_from)[:, None] * frac
    inner_lam, inner_vec = solve(inner.ravel())
    lam = np.concatenate([lam_from[:, None], inner_lam.reshape(k, -1, n), lam_to[:, None]], axis=1)
    vec = np.concatenate([vec_from[:, None], inner_vec.reshape((k, -1) + vec_from.shape[1:]), vec_to[:, None]], axis=1)
    at = np.concatenate([speed_from[:, None], inner, speed_to[:, None]], axis=1)
    perm, mac, ambiguous, uncertain, structural = _pairing(lam, vec)
    if depth < MAX_DEPTH and uncertain.any():
        c, j = np.nonzero(uncertain)
        perm[c, j] = _refined(lam[c, j], lam[c, j + 1], vec[c, j], vec[c, j + 1], at[c, j], at[c, j + 1], solve, slope, depth + 1)
        ambiguous[c, j] = False
        uncertain[c, j] = False
    doubtful = (ambiguous & structural) | uncertain
    if slope is not None and doubtful.any():
        c, j = np.nonzero(doubtful)
        _tangent_steps(perm, ambiguous, (c, j), lam[c, j], lam[c, j + 1], at[c, j], at[c, j + 1], mac[c, j], slope)
    out = np.broadcast_to(np.arange(n), (k, n)).copy()
    for step in range(perm.shape[1]):
        out = np.take_along_axis(perm[:, step], out, axis=-1)
    # Inside a chain too, eigenvalue continuity settles what the eigenvectors cannot.
    for chain in np.flatnonzero(np.any(ambiguous[:, 1:], axis=1)):
        out[chain] = _resolve_ambiguous(lam[chain], perm[chain], mac[chain], ambiguous[chain])[-1]
    return out
