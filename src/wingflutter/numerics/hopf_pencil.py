r"""The Hopf points of a stack of reduced-time pencils: every candidate flutter speed, no speed grid.

One code for one system (:func:`wingflutter.numerics.boundary.exact_boundary`, a stack of one)
and for many (:mod:`wingflutter.numerics.state_batch`). In reduced time
(:func:`~wingflutter.numerics.bialternate.reduced_time_form`) :math:`B(\theta) = B_0 + \theta B_2`,
:math:`\theta = 1/U^2`, has a pair summing to zero exactly at the real roots of
:math:`\det(C_0 + \theta C_2) = 0`, :math:`C_k = 2B_k \odot I` (bialternate sums).
:math:`B_2` (the structural stiffness) has nonzero columns only in the set Q of the n_dof
coordinates, so :math:`C_2` has nonzero columns only in the set S of index pairs touching Q.
With a shift :math:`\theta_s` and :math:`C_s = C_0 + \theta_s C_2`, the roots are
:math:`\theta = \theta_s - 1/\mu` for the nonzero eigenvalues :math:`\mu` of
:math:`Y = (C_s^{-1})_{S,:} (C_2)_{:,S}`. :math:`C_2` restricted to S has a kernel known in
closed form (:func:`_known_kernel`, Cartan's lemma), whose exact zeros :math:`\mu` come out
of an eigenvalue solver as round-off that passes for Hopf points at low speed, and whose
round-off pollutes the genuine low-speed roots: without the projection a Peters section with 10
inflow states has its Hopf point at 6.6 m/s (1e-5 of its balance speed in theta) 3e-3 off, outside
the window in which it is polished. The kernel is projected out (:func:`_deflated`) in the
coordinates that balance Y, where the projection does not depend on the units of the states: a
flap of 3000 rad/s on a section of 1 rad/s, whose stiffness columns are nine million apart, keeps
its candidates to 3e-8, in any units of the flap angle.

The pencils are balanced first (:func:`balanced_form`, LAPACK's xGEBAL by powers of two, a
similarity that keeps every pair sum) and shifted to :math:`\theta_s = 1/U_b^2` at the balance
speed :math:`U_b = \sqrt{\|A_0\|/\|A_2\|}`, with the second shift :math:`-\theta_s/2` where the
first is singular to working precision. Far from that shift an ill-conditioned pencil's roots
are inaccurate (18 % for a Peters section with 10 inflow states); the root nearest each of its
candidates is re-solved alone, by inverse and Rayleigh-quotient iteration (:func:`_reshifted`).
"""

from __future__ import annotations

import numpy as np

from wingflutter.core.tolerances import Tolerances
from wingflutter.numerics.bialternate import TINY, bialternate_sum

# Diagonal balancing by powers of two (LAPACK's xGEBAL without permutations): three sweeps reach
# the scaling of ten on random Jones and Peters sections with b, omega_alpha and rho varied over
# a decade or more (the same condition numbers of the shifted bialternate matrix to the first
# percentile); a sweep that changes nothing ends it earlier. A cap, not a tolerance: the scaling
# only conditions the pencils.
BALANCE_SWEEPS = 3
# xGEBAL accepts a new scaling of a row and column when it reduces their norms' sum below this
# fraction of its old value (LAPACK's FACTOR).
BALANCE_GAIN = 0.95
# Sweeps of the same rule on the matrix Y whose known kernel is projected out (:func:`_deflated`):
# one brings the kernel's round-off in the soft coordinates of a stiff flap to that of a balanced
# matrix (its Hopf candidates 3e-8 off, 3e-7 after three; the Peters-10 LOW_HOPF section of
# tests/numerics/test_boundary.py 3e-4; both inside their windows), at a third of the cost.
DEFLATION_BALANCE_SWEEPS = 1
# The re-solution of an ill-conditioned pencil's candidate (:func:`_reshifted`): steps of inverse iteration
# with the shift on the candidate, which turn the iterate towards the root nearest it (two steps from a
# uniform start multiply that root's share by the square of its distance ratio to the next root), then
# Rayleigh-quotient steps, a cap: they converge quadratically, in two to three steps to root_speed.
INVERSE_STEPS = 2
RAYLEIGH_STEPS = 6
# A Rayleigh-quotient step that moves the estimate by at least this fraction of the step before has reached
# the round-off of an ill-conditioned root (1e-8 relative on Peters-10 sections), where no step improves it.
STAGNATION = 0.5


def balanced_form(b0, b2, a0, a2):
    """The reduced-time stack (B0, B2) (D, n, n) balanced, its shift theta_s (D,) [s^2/m^2] and the balance speed (D,) [m/s].

    The balance speed :math:`U_b = \\sqrt{\\|A_0\\|/\\|A_2\\|}` of each system (Frobenius norms of
    its coefficient matrices ``a0``, ``a2``) is the speed at which the terms balance, the scale
    against which round-off zeros of U are judged; the shift is :math:`1/U_b^2`.
    """
    balance = np.sqrt(np.linalg.norm(a0, axis=(-2, -1)) / np.maximum(np.linalg.norm(a2, axis=(-2, -1)), TINY))
    shift = balance**-2
    b0, b2 = _balanced(b0, b2, shift)
    return b0, b2, shift, balance


def _balanced(b0, b2, shift):
    """(B0, B2) under the diagonal similarity that balances B0 + shift B2 (per design).

    A similarity keeps every eigenvalue and pair sum; it conditions the pencils (1e9 -> 3e2 for
    a Jones strip wing). ``scipy.linalg.matrix_balance`` balances one matrix at a time; this is
    its xGEBAL rule on the stack.
    """
    d = _balancing(b0 + shift[:, None, None] * b2)
    similarity = d[:, None, :] / d[:, :, None]
    return b0 * similarity, b2 * similarity


def _balancing(matrix, sweeps: int = BALANCE_SWEEPS):
    """Powers of two d (D, n) such that D^-1 A D (D = diag d) has rows and columns of balanced norms.

    LAPACK's xGEBAL without permutations, vectorised over the designs: index by index, the
    power of two f closest to sqrt(r / c) (c, r the column and row norms) scales column i by f
    and row i by 1/f when that lowers c + r below ``BALANCE_GAIN`` of its value; at most
    ``sweeps`` sweeps. The squared magnitudes are kept and scaled by f^2, exactly (f is a power
    of two). A zero or NaN norm gives a NaN or infinite f, whose comparison fails: no scaling.
    """
    work = np.square(np.abs(matrix))
    n = work.shape[-1]
    d = np.ones(work.shape[:-1])
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for _ in range(sweeps):
            changed = False
            for i in range(n):
                c, r = np.sqrt(work[:, :, i].sum(axis=-1)), np.sqrt(work[:, i, :].sum(axis=-1))
                f = np.exp2(np.round(0.5 * np.log2(r / c)))
                accept = c * f + r / f < BALANCE_GAIN * (c + r)
                if not accept.any():
                    continue
                changed = True
                f = np.where(accept, f, 1.0)
                d[:, i] *= f
                f *= f
                work[:, :, i] *= f[:, None]
                work[:, i, :] /= f[:, None]
            if not changed:
                break
    return d


def solved(matrix, rhs):
    """X = matrix^-1 rhs (D, m, k) and the reciprocal condition number of the matrix in the 1-norm (D,), estimated.

    :math:`1/(\\|A\\|_1 \\|A^{-1}\\|_1)` with :math:`\\|A^{-1}\\|_1` from the first step and a half of
    Hager's estimator (Higham's LAPACK xLACN2, used by xGECON, which numpy has no batched form
    of): :math:`x = A^{-1}e/m` is solved with the right-hand sides (one factorisation), and
    :math:`\\|A^{-T}\\mathrm{sign}(x)\\|_\\infty` is a second lower bound, one more solve of one column.
    Both are lower bounds of :math:`\\|A^{-1}\\|_1`, so the estimate is never below the exact
    reciprocal condition number, and on random Jones, Peters-6 and Peters-10 sections it is at most
    6 times above it (median 1.0): far inside the 500 times between ``ill_conditioned`` and
    ``hopf_window`` (eps / rcond against the window). The bound :math:`\\|B\\| / (\\|A\\| \\|X\\|)` of the right-hand sides
    alone overestimates it by up to 11,000 times for Peters sections with 10 inflow states (7e-13
    taken for 8e-9), which then pass for well conditioned. A matrix singular to the last bit gets
    NaN and 0 (:func:`regular_solve`).
    """
    count, m = matrix.shape[0], matrix.shape[-1]
    start = np.broadcast_to(np.full((m, 1), 1.0 / m), (count, m, 1))
    both = np.concatenate([rhs, start], axis=-1)
    x = regular_solve(matrix, both)
    z = regular_solve(np.swapaxes(matrix, -1, -2), _signs(x[:, :, -1:]))
    inverse_norm = np.maximum(np.sum(np.abs(x[:, :, -1]), axis=-1), np.max(np.abs(z[:, :, 0]), axis=-1))
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        rcond = 1.0 / (_one_norm(matrix) * inverse_norm)
    return x[:, :, :-1], np.where(np.isfinite(rcond), rcond, 0.0)


def regular_solve(matrix, rhs):
    """matrix^-1 rhs (D, m, k), NaN for the matrices singular to the last bit (a zero pivot, which
    makes numpy refuse the whole stack; found by the sign of the determinant, from the same LU)."""
    try:
        return np.linalg.solve(matrix, rhs)
    except np.linalg.LinAlgError:
        sign, _ = np.linalg.slogdet(matrix)
        regular = sign != 0.0
        x = np.full(rhs.shape, np.nan)
        if regular.any():
            x[regular] = np.linalg.solve(matrix[regular], rhs[regular])
        return x


def _signs(x):
    """+1 or -1 by the sign of each entry, +1 at zero (Hager's vector of signs)."""
    return np.where(x >= 0.0, 1.0, -1.0)


def _one_norm(a):
    """The 1-norm (largest column sum of magnitudes) of each matrix of a stack (D,)."""
    return np.max(np.sum(np.abs(a), axis=-2), axis=-1)


def shift_solved(matrix, other, rhs, shift, tolerances: Tolerances):
    """matrix^-1 rhs (D, m, k) for the shifted matrices ``matrix`` (D, m, m) at ``shift``, its reciprocal
    condition estimate (:func:`solved`) and the shift used.

    The per-design route's two shifts, ``shift`` and ``-shift / 2`` (a root on one makes its
    matrix singular): where the first is singular to working precision (``tolerances.singular``)
    ``other(rows, theta)`` gives the matrices of those rows at the second, and the better of the
    two is kept.
    """
    x, rcond = solved(matrix, rhs)
    used = shift.copy()
    retry = np.flatnonzero(rcond < tolerances.singular)
    if retry.size:
        second = -0.5 * shift[retry]
        x2, rcond2 = solved(other(retry, second), rhs[retry])
        better = rcond2 > rcond[retry]
        pick = retry[better]
        x[pick], rcond[pick], used[pick] = x2[better], rcond2[better], second[better]
    return x, rcond, used


def hopf_candidates(b0, b2, shift, balance, tolerances: Tolerances):
    """Real positive speeds U [m/s] at which two eigenvalues sum to zero, ascending per design (D, r), NaN-padded.

    The candidates of a pencil whose reciprocal condition number is below ``ill_conditioned`` are
    re-solved each at its own shift (:func:`_reshifted`). Also the relative half-width of the
    window about each design's candidates in which their crossings are looked for
    (``hopf_window``, or ``hopf_window_wide`` for such a pencil), and whether the pencil is regular
    (D,): False where it is singular to working precision at both shifts or the stiffness columns
    are dependent (a free plunge), whose candidates are then not all found.
    """
    speeds, rcond, regular, _ = _pencil_speeds(b0, b2, shift, balance, tolerances)
    speeds = _reshifted(b0, b2, balance, speeds, regular & (rcond < tolerances.ill_conditioned), tolerances)
    window = np.where(rcond >= tolerances.ill_conditioned, tolerances.hopf_window, tolerances.hopf_window_wide)
    return speeds, window, regular


def _reshifted(b0, b2, balance, speeds, refine, tolerances: Tolerances):
    r"""The candidates ``speeds`` (D, r) [m/s] of the designs ``refine`` (D,) re-solved at each candidate.

    A root theta of the pencil comes out of the eigenvalues mu with an error of about
    eps / rcond relative to its distance from the shift; far from the balance speed an
    ill-conditioned pencil leaves it off by up to 18 % (a Peters-10 section crossing at 13.66 m/s
    with its candidate at 16.07 m/s). Only the root nearest the candidate is wanted there, and it
    alone is re-solved: :data:`INVERSE_STEPS` steps of inverse iteration with the shift on the
    candidate, :math:`v \leftarrow (C_0 + \theta_s C_2)^{-1} C_2 v` (the iterate turns towards the
    eigenvector of the largest mu, the root nearest the shift), then Rayleigh-quotient steps with
    the shift on the estimate :math:`\theta = \theta_s - 1/\mu`, :math:`\mu = v^T(C_0 + \theta_s
    C_2)^{-1}C_2 v` (unit v), which converge quadratically, until the estimate moves by less than
    ``root_speed`` (relative), by no less than :data:`STAGNATION` times its last move (the root's
    round-off), or after :data:`RAYLEIGH_STEPS`. A shift singular to the last bit is
    the root to working precision: the estimate stays. An estimate that is not a positive theta
    keeps the candidate; one that converges to the root at U = infinity (:func:`_at_infinity`) is no
    candidate. Two candidates may converge on one crossing; their polished points are
    merged by the caller.
    """
    rows, ranks = np.nonzero(refine[:, None] & np.isfinite(speeds))
    if not rows.size:
        return speeds
    # The bialternate sums once per design, however many of its candidates are re-solved.
    designs, of = np.unique(rows, return_inverse=True)
    c0, c2 = bialternate_sum(b0[designs]), bialternate_sum(b2[designs])
    theta = speeds[rows, ranks] ** -2
    shift = theta.copy()
    vector = np.full((rows.size, c0.shape[-1]), c0.shape[-1] ** -0.5)
    active = np.arange(rows.size)
    last_move = np.full(rows.size, np.inf)
    for step in range(INVERSE_STEPS + RAYLEIGH_STEPS):
        stiffness = c2[of[active]]
        x = regular_solve(c0[of[active]] + shift[active, None, None] * stiffness,
                          stiffness @ vector[active, :, None])[..., 0]
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            mu = np.einsum("ki,ki->k", vector[active], x)
            estimate = shift[active] - 1.0 / mu
            size = np.linalg.norm(x, axis=-1)
            usable = np.isfinite(estimate) & (estimate > 0.0) & (size > 0.0)
            move = np.abs(estimate - theta[active])
            # Still converging: a move above root_speed that is below half the last (quadratic convergence
            # ends at the round-off of the root, where the moves stop shrinking).
            moved = (move > tolerances.root_speed * np.abs(estimate)) & (move < STAGNATION * last_move[active])
        last_move[active] = move
        theta[active[usable]] = estimate[usable]
        vector[active[usable]] = x[usable] / size[usable, None]
        if step + 1 < INVERSE_STEPS:
            active = active[usable]
            continue
        shift[active[usable]] = estimate[usable]
        active = active[usable & moved]
        if not active.size:
            break
    speeds = speeds.copy()
    speeds[rows, ranks] = np.where(_at_infinity(theta, balance[rows], tolerances), np.nan, theta ** -0.5)
    speeds = np.sort(speeds, axis=-1)
    return _distinct(speeds, tolerances)


def _pencil_speeds(b0, b2, shift, balance, tolerances: Tolerances):
    """The real positive roots U [m/s] of the pencils shifted to ``shift`` (D,), ascending, NaN-padded (D, r), without
    duplicates; the reciprocal condition number of the shifted matrix used, whether the pencil is regular, and the
    shift used (D,) [s^2/m^2]."""
    n = b0.shape[-1]
    p, q = np.tril_indices(n, -1)
    stiff = np.flatnonzero(np.any(b2 != 0.0, axis=(0, 1)))
    columns = np.flatnonzero(np.isin(p, stiff) | np.isin(q, stiff))
    count = b0.shape[0]
    if columns.size == 0:
        # No stiffness: B(theta) does not depend on theta, and no speed is a root.
        return np.empty((count, 0)), np.ones(count), np.ones(count, dtype=bool), shift
    c2 = bialternate_sum(b2)[:, :, columns]

    def shifted(rows, theta):
        return bialternate_sum(b0[rows] + theta[:, None, None] * b2[rows])

    y, rcond, used = shift_solved(shifted(slice(None), shift), shifted, c2, shift, tolerances)
    small, independent = _deflated(y[:, columns, :], b2, stiff, p[columns], q[columns], tolerances)
    regular = (rcond >= tolerances.singular) & independent
    small[~regular] = 0.0
    mu = np.linalg.eigvals(small)
    size = np.abs(mu)
    # U scales like sqrt(mu), so the round-off zeros of U (root_speed) are those of mu squared.
    nonzero = size > tolerances.root_speed**2 * np.maximum(np.max(size, axis=-1, keepdims=True), TINY)
    with np.errstate(divide="ignore", invalid="ignore"):
        theta = used[:, None] - 1.0 / np.where(nonzero, mu, 1.0)
        real = (nonzero & (np.abs(theta.imag) <= tolerances.real_speed * np.abs(theta))
                & ~_at_infinity(theta.real, balance[:, None], tolerances))
        speeds = np.where(real, 1.0 / np.sqrt(np.where(real, theta.real, 1.0)), np.nan)
    # The round-off of roots at U = 0, against the balance speed, and duplicates.
    speeds = np.where(speeds > tolerances.root_speed * balance[:, None], speeds, np.nan)
    speeds = np.sort(speeds, axis=-1)
    return _distinct(speeds, tolerances), rcond, regular, used


def _at_infinity(theta, balance, tolerances: Tolerances):
    """Whether each root theta [s^2/m^2] is that of U = infinity: not positive, or within ``real_speed`` of zero
    relative to the balance shift 1 / balance^2 (``balance`` [m/s], broadcast).

    A pencil whose branch tends to neutral as U grows without bound (a pair of B0 summing to zero:
    its growth falls like 1/U and never changes sign) has a double root at theta = 0, which round-off
    splits by about sqrt(eps) of the shift: candidates at thousands of times the balance speed (two of
    100 random Peters-10 sections, at 3.4e6 and 7.5e6 m/s, 7,200 and 12,500 times theirs, theta 1.9e-8
    and 6.4e-9 of the shift, the growth of the branch 3e-11 and 5e-13 of |lambda| and of one sign
    within 10 % about them). ``real_speed``, 8 sqrt(eps), is the tolerance above that split; a genuine
    crossing is then beyond 2,900 times the balance speed.
    """
    return ~(theta > tolerances.real_speed * balance ** -2.0)


def _distinct(speeds, tolerances: Tolerances):
    """Ascending speeds (D, r) [m/s] with those within ``root_speed`` relative of the one below dropped, NaN last."""
    speeds = speeds.copy()
    repeated = np.diff(speeds, axis=-1) <= tolerances.root_speed * np.maximum(speeds[:, 1:], TINY)
    speeds[:, 1:][repeated] = np.nan
    return np.sort(speeds, axis=-1)


def _deflated(y, b2, stiff, p, q, tolerances: Tolerances):
    r"""Y (D, r, r) with its known kernel projected out (D, r - k, r - k), in the coordinates that balance Y,
    and whether the k kernel vectors are independent (D,).

    The kernel N (:func:`_known_kernel`) is exact, but an orthonormal complement of it is not
    invariant under a scaling of the states: where the stiffness columns of B_2 are decades apart
    (a flap of 3000 rad/s on a section of 1 rad/s) the complement taken in the pencil's own
    coordinates mixes the kernel's round-off, :math:`\epsilon\|Y\|`, into the small eigenvalues of
    the soft coordinates (a candidate 0.2 off for a Peters section with that flap). Taken after the
    diagonal similarity :math:`\Lambda` (powers of two, :func:`_balancing`) that balances Y,
    :math:`\Lambda^{-1} Y \Lambda` with kernel :math:`\Lambda^{-1} N`, the round-off is that of
    a balanced matrix, as the eigenvalue solver's own, and the same candidate is 3e-8 off. The
    rank decision is scale-invariant too: each kernel vector is normalised, so a diagonal of the
    QR factor below ``tolerances.singular`` of the largest is a vector within working precision
    of the span of the others (dependent stiffness columns, as for a free plunge), which leaves
    a kernel this projection does not describe.
    """
    count = y.shape[0]
    kernel = _known_kernel(b2, stiff, p, q)
    if kernel is None:
        return y.copy(), np.ones(count, dtype=bool)
    d = _balancing(y, DEFLATION_BALANCE_SWEEPS)
    y = y * (d[:, None, :] / d[:, :, None])
    kernel = kernel / d[:, :, None]
    norms = np.linalg.norm(kernel, axis=-2)
    full, factor = np.linalg.qr(kernel / np.where(norms > 0.0, norms, 1.0)[:, None, :], mode="complete")
    diagonal = np.abs(np.diagonal(factor, axis1=-2, axis2=-1))
    independent = np.all(norms > 0.0, axis=-1) & (np.min(diagonal, axis=-1) > tolerances.singular * np.max(diagonal, axis=-1))
    complement = full[:, :, kernel.shape[-1]:]
    return np.swapaxes(complement, -1, -2) @ y @ complement, independent


def _known_kernel(b2, stiff, p, q):
    r"""The known kernel (D, r, k) of C_2 on the pairs (p, q), or None where it is not known.

    B_2 = P E_Q^T has nonzero columns only in Q (the coordinates, whose rows of B_2 are zero:
    kinematic rows), so the bialternate sum, :math:`x\wedge y \mapsto B_2x\wedge y + x\wedge B_2y`,
    maps every :math:`\omega_{ab} = P_a\wedge e_b + P_b\wedge e_a`, a <= b in Q, to
    :math:`P_a\wedge P_b + P_b\wedge P_a = 0` (Cartan's lemma: these k = |Q|(|Q| + 1)/2 are the
    whole kernel for independent columns P_a). Those exact zero eigenvalues mu = 0 are the roots
    of the pencil at theta = infinity; computed, they are round-off of size up to 1e-10 that
    would pass for Hopf points at U ~ 1e-5 of the balance speed. Projecting them out
    (:math:`T = [N, N_\perp]` orthogonal makes :math:`T^T Y T` block triangular, since
    :math:`Y N = 0`) leaves the other eigenvalues exactly as they are. Where the rows of Q in
    B_2 are not zero the identity does not hold: None.
    """
    if np.any(b2[:, stiff][:, :, stiff]):
        return None
    columns = b2[:, :, stiff]
    kernel = []
    for i, a in enumerate(stiff):
        for j, b in enumerate(stiff[i:], start=i):
            kernel.append(_wedge_unit(columns[:, :, i], b, p, q) + _wedge_unit(columns[:, :, j], a, p, q))
    return np.stack(kernel, axis=-1)


def _wedge_unit(x, b: int, p, q):
    r"""Coefficients of :math:`x\wedge e_b` (D, r) on the pairs (p, q), p > q: x_p [q = b] - x_q [p = b]."""
    return np.where(q == b, x[:, p], 0.0) - np.where(p == b, x[:, q], 0.0)
