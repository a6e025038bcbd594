"""Every mode's p-k root over airspeed: continuation in U, then one batched correction on the grid.

1. **Continuation in U.** All oscillatory modes advance together by a step h [m/s]: each root is
   predicted along its tangent dp/dU (:meth:`~wingflutter.numerics.pk_equation.Evaluation.tangent`)
   and corrected by Newton on the p-k equation (:mod:`wingflutter.numerics.pk_equation`). A step
   is accepted when every correction converges within ``max_iterations``, stays nearer its
   prediction than half the distance to any other mode's (so no mode is captured by another's
   root) and keeps omega > 0; otherwise h is halved. h grows by half after easy steps.
2. **Folds and aperiodic roots.** When a mode's correction still fails at the step floor, its
   oscillatory root no longer continues in U: the fixed point k = omega b / U has met another
   fixed point and vanished (a fold), or reached k = 0. The root curve is then followed by
   pseudo-arclength continuation through the fold (:mod:`wingflutter.numerics.pk_fold`); where it
   comes back past that speed, on the upper branch of an S of fixed points, the mode continues
   there. Where it does not (it runs to omega = 0), the mode's oscillatory root no longer exists
   and, as in NASTRAN's PK method, the mode continues as the real roots of the p-k equation at
   k -> 0+ (:meth:`~wingflutter.numerics.pk_equation.PKEquation.quasi_static_roots`), the two
   nearest its last root; at a static divergence one of them crosses zero. A mode is unconverged
   only where it has neither an oscillatory root nor a real one.
3. **Dense output.** Every speed of the user's grid is then predicted by cubic Hermite
   interpolation of the accepted steps and corrected by Newton, all speeds and modes in one batch.

The results therefore do not depend on the grid: the grid only says where they are reported.
"""

from __future__ import annotations

from dataclasses import dataclass

import math

import numpy as np

from wingflutter.numerics.pk_equation import PKEquation
from wingflutter.numerics.pk_fold import past_fold

OSCILLATORY, APERIODIC, LOST = 0, 1, 2
# A corrected root must stay within this fraction of the distance from its prediction to the
# nearest other predicted root (or its own mirror image): beyond it, Newton may have been
# captured by a neighbour's basin, so the step is refused and halved.
CAPTURE = 0.5
# Smallest continuation step, relative to the speed span: 2^-20 (about 1e-6), far below any grid
# step a case may give (a grid holds at most 2e6 speeds), so a mode's oscillatory root is declared
# lost only where it has really ceased to exist, located to this resolution.
STEP_FLOOR = 2.0**-20
# Largest step, relative to the span: the Hermite prediction of the dense output between steps
# must lie well inside Newton's basin; 1/16 of the span keeps its error ~ (1/16)^4 of the roots'
# variation, and the continuation itself halves the step wherever the roots turn faster.
STEP_CEILING = 1.0 / 16.0
# Step control: the next step is scaled so that the predictor's error, relative to the distance
# to the nearest other root, would be this target (an eighth of the refusal threshold CAPTURE);
# the tangent predictor's error grows as h^2, so the scale is sqrt(TARGET / ratio), kept within
# [1/2, 2] per step.
TARGET = CAPTURE / 8.0
# The continuation's own corrections only anchor the predictions of the grid correction, which
# solves to the user's tolerance; 2^-20 (about 1e-6) relative is far below the Hermite error.
ANCHOR_TOLERANCE = 2.0**-20
# Newton must contract: a step longer than this fraction of the previous one means the iterate
# is not in the root's basin of quadratic convergence (a fold ahead, or a neighbour's root), so
# the correction stops at once and the continuation step is halved, instead of iterating on.
CONTRACTION = 0.5
# The largest useful iteration limit: every accepted Newton step is at most CONTRACTION times
# the previous one, so from a first step as large as the root itself the correction reaches
# round-off (machine epsilon) within log(eps) / log(CONTRACTION) = 52 steps; a higher limit could
# only make a failing correction slower, never let one converge.
MAX_ITERATIONS = int(math.ceil(math.log(np.finfo(float).eps) / math.log(CONTRACTION)))


@dataclass(frozen=True)
class PKRoots:
    """p-k roots of every mode on a speed grid.

    Attributes
    ----------
    speeds : ndarray (N,)
        U [m/s].
    roots : ndarray (N, m) complex
        Each mode's root [1/s]: oscillatory (omega > 0), or the upper of its real roots where it is
        aperiodic; NaN where unconverged.
    partners : ndarray (N, m) complex
        The mirror root conj(p) where oscillatory, the lower real root where aperiodic (NaN if the
        k -> 0 equation has only one for it).
    shapes, partner_shapes : ndarray (N, n, m) complex
        Unit right null vectors (displacements) of the roots and partners.
    aperiodic, converged : ndarray (N, m) of bool
    iterations : ndarray (N, m) of int
        Newton iterations of the grid correction (0 where aperiodic).
    failures : tuple of str
        Per mode, why and from where it is unconverged ("" if never).
    rest, rest_slopes : ndarray (m,) complex
        The roots [1/s] and their tangents dp/dU [1/m] at the start of the continuation, U -> 0+
        (NaN where no root converged there).
    """

    speeds: np.ndarray
    roots: np.ndarray
    partners: np.ndarray
    shapes: np.ndarray
    partner_shapes: np.ndarray
    aperiodic: np.ndarray
    converged: np.ndarray
    iterations: np.ndarray
    failures: tuple
    rest: np.ndarray
    rest_slopes: np.ndarray


@dataclass
class _Step:
    """One accepted continuation step."""

    speed: float
    p: np.ndarray
    dp: np.ndarray
    left: np.ndarray
    right: np.ndarray
    state: np.ndarray
    slots: np.ndarray


def newton(eq: PKEquation, speed, p, left, right, tolerance: float, max_iterations: int, chord: bool = False):
    """Newton on the p-k equation at every point; ``(p, left, right, dp/dU, converged, iterations)``.

    A point converges when both components of its step are below ``tolerance * |p|``; one whose
    iterate leaves omega > 0, becomes non-finite or stops contracting stops, unconverged. With
    ``chord`` the Jacobian of the first iteration is kept (the simplified Newton method), so each
    later iteration costs one Q(k) and one bordered solve: for a start already close to the root,
    as in the grid correction, it converges about as fast at a third of the cost.
    """
    p, left, right = p.astype(complex), left.astype(complex), right.astype(complex)
    speed = np.broadcast_to(np.asarray(speed, float), p.shape).copy()
    dp = np.zeros_like(p)
    conv = np.zeros(p.size, bool)
    its = np.zeros(p.size, int)
    active = np.flatnonzero(p.imag > 0.0)
    previous = np.full(p.size, np.inf)
    border_left, border_right = left.copy(), right.copy()
    jacobian = None
    for it in range(1, max_iterations + 1):
        if active.size == 0:
            break
        if jacobian is None:
            ev = eq.evaluate(speed[active], p[active], border_left[active], border_right[active])
            ds, dw = ev.newton_step()
            dp[active] = ev.tangent()
            left[active], right[active] = ev.left, ev.right
            if chord:
                jacobian = np.zeros((4, p.size))
                jacobian[:, active] = [ev.r_sigma.real, ev.r_omega.real, ev.r_sigma.imag, ev.r_omega.imag]
            else:
                border_left[active], border_right[active] = ev.left, ev.right
        else:
            r, right[active] = eq.residual(speed[active], p[active], border_left[active], border_right[active])
            a, b, c, d = jacobian[:, active]
            det = a * d - b * c
            with np.errstate(divide="ignore", invalid="ignore"):
                ds, dw = -(d * r.real - b * r.imag) / det, -(-c * r.real + a * r.imag) / det
        p[active] = p[active] + ds + 1j * dw
        its[active] = it
        scale = np.abs(p[active])
        length = np.hypot(ds, dw)
        finite = np.isfinite(length) & (p[active].imag > 0.0)
        small = finite & (np.abs(ds) <= tolerance * scale) & (np.abs(dw) <= tolerance * scale)
        contracting = length <= CONTRACTION * previous[active]
        conv[active[small]] = True
        previous[active] = length
        active = active[finite & ~small & contracting]
    return p, left, right, dp, conv, its


def continue_pk(eq: PKEquation, speeds: np.ndarray, start: np.ndarray, vectors: np.ndarray,
                first_speed: float, tolerance: float, max_iterations: int) -> PKRoots:
    """p-k roots of every mode at ``speeds`` [m/s] (increasing; ``first_speed`` replaces U = 0).

    ``start`` (m,) are the in-vacuo roots [1/s] and ``vectors`` (m, n) their mode shapes.
    """
    steps, failures = _continuation(eq, speeds, start, vectors, first_speed, tolerance, max_iterations)
    return _dense(eq, speeds, first_speed, steps, failures, tolerance, max_iterations)


def start_roots(eq: PKEquation, first_speed: float, start: np.ndarray, vectors: np.ndarray, tolerance: float,
                max_iterations: int):
    """The roots p [1/s] at ``first_speed`` (U -> 0+) from the in-vacuo roots ``start`` (m,) and
    shapes ``vectors`` (m, n), with their null vectors, slopes dp/dU [1/m] and convergence flags:
    where every continuation starts, and what decides the growth at rest."""
    p, left, right, dp, conv, _ = newton(eq, first_speed, start.copy(), vectors.copy(), vectors.copy(), tolerance,
                                         4 * max_iterations)
    return p, left, right, dp, conv


def _continuation(eq, speeds, start, vectors, first_speed, tolerance, max_iterations):
    m = start.size
    end = float(speeds[-1])
    span = max(end - first_speed, abs(end), np.finfo(float).tiny)
    h_min, h_max = STEP_FLOOR * span, STEP_CEILING * span
    p, left, right, dp, conv = start_roots(eq, first_speed, start, vectors, tolerance, max_iterations)
    state = np.where(conv, OSCILLATORY, LOST)
    failures = ["" if c else f"no p-k root near the in-vacuo root at U = {first_speed:.6g} m/s" for c in conv]
    steps = [_Step(first_speed, p, dp, left, right, state, np.full((m, 2), np.nan))]
    u, h = first_speed, h_max / 4.0
    nominal, bad = h, np.inf
    anchor = max(tolerance, ANCHOR_TOLERANCE)
    while u < end:
        # Never beyond the nearest speed where a step failed: from each accepted point the failed
        # speed is tried again, then the half step, so a vanishing root is bracketed by bisection.
        h = min(h, end - u, bad - u)
        last = steps[-1]
        u1 = u + h if end - (u + h) > h_min else end
        failed, ratio, new = _trial(eq, u1, last, anchor, max_iterations)
        if failed.any() and 0.5 * (u1 - u) >= h_min:
            bad = min(bad, u1)
            h = 0.5 * (u1 - u)
            continue
        p1, left1, right1, dp1 = new
        if failed.any():
            _past_fold(eq, u1, last, (p1, left1, right1, dp1), failed, anchor, max_iterations)
        state1 = last.state.copy()
        state1[failed] = APERIODIC
        step = _Step(u1, p1, dp1, left1, right1, state1, last.slots.copy())
        _aperiodic_roots(eq, step, last, failures)
        steps.append(step)
        u = u1
        if failed.any():
            # The modes left are as smooth as before the bisection that located the transition.
            h, bad = nominal, np.inf
            continue
        if u1 >= bad:
            bad = np.inf
        scale = np.sqrt(TARGET / ratio) if ratio > 0.0 else 2.0
        h = min((u1 - last.speed) * float(np.clip(scale, 0.5, 2.0)), h_max)
        if bad == np.inf:
            nominal = h
    return steps, failures


def _past_fold(eq, u1, last: _Step, new, failed, tolerance, max_iterations) -> None:
    """The failed modes' roots at ``u1`` past a fold of their fixed points
    (:func:`~wingflutter.numerics.pk_fold.past_fold`), written into ``new`` (roots, null vectors,
    tangents) where found, converged and not the root at ``u1`` of another mode; those modes are
    cleared from ``failed`` (in place). The others stay failed (aperiodic or lost)."""
    modes = np.flatnonzero(failed)
    left, right = last.left[modes].copy(), last.right[modes].copy()

    def evaluate(points, speed, p):
        ev = eq.evaluate(speed, p, left[points], right[points])
        left[points], right[points] = ev.left, ev.right
        return ev.r, ev.r_sigma, ev.r_omega, ev.r_speed

    guess, found = past_fold(evaluate, np.full(modes.size, last.speed), last.p[modes], np.full(modes.size, u1),
                             tolerance, max_iterations)
    for i in np.flatnonzero(found):
        j = modes[i]
        q, lq, rq, dq, conv, _ = newton(eq, u1, guess[i:i + 1], left[i:i + 1], right[i:i + 1], tolerance,
                                        max_iterations)
        others = np.flatnonzero((last.state == OSCILLATORY) & ~failed & (np.arange(last.p.size) != j))
        if conv[0] and not _coincident(np.concatenate([q, new[0][others]]))[0]:
            for array, value in zip(new, (q[0], lq[0], rq[0], dq[0])):
                array[j] = value
            failed[j] = False


def _trial(eq, u1, last: _Step, tolerance, max_iterations):
    """Correct every oscillatory mode at ``u1``.

    Returns which modes failed, the largest predictor error relative to its root's gap among
    those that did not, and the new roots, null vectors and tangents.
    """
    osc = np.flatnonzero(last.state == OSCILLATORY)
    p1, left1, right1, dp1 = last.p.copy(), last.left.copy(), last.right.copy(), last.dp.copy()
    failed = np.zeros(last.p.size, bool)
    if osc.size == 0:
        return failed, 0.0, (p1, left1, right1, dp1)
    pred = last.p[osc] + (u1 - last.speed) * last.dp[osc]
    q, lq, rq, dq, conv, _ = newton(eq, u1, pred, last.left[osc], last.right[osc], tolerance, max_iterations)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.abs(q - pred) / _gaps(pred)
    ok = conv & (ratio <= CAPTURE) & ~_coincident(q)
    failed[osc] = ~ok
    p1[osc], left1[osc], right1[osc], dp1[osc] = q, lq, rq, dq
    return failed, float(np.max(ratio[ok])) if ok.any() else 0.0, (p1, left1, right1, dp1)


def _gaps(pred: np.ndarray) -> np.ndarray:
    """Distance from each predicted root to the nearest other mode's (infinite for a single mode).

    A root's own mirror image is not a neighbour: Newton is kept at omega > 0, so a root whose
    frequency falls towards zero is stopped there (and continues as aperiodic), never captured.
    """
    if pred.size < 2:
        return np.full(pred.shape, np.inf)
    d = np.abs(pred[:, None] - pred[None, :])
    np.fill_diagonal(d, np.inf)
    return d.min(axis=1)


def _coincident(q: np.ndarray) -> np.ndarray:
    """Roots that landed on another mode's root (to round-off of the Newton tolerance's order)."""
    d = np.abs(q[:, None] - q[None, :])
    np.fill_diagonal(d, np.inf)
    return np.any(d <= 1e-6 * np.abs(q)[:, None], axis=1)


def _aperiodic_roots(eq: PKEquation, step: _Step, last: _Step, failures: list) -> None:
    """Assign the real k -> 0+ roots at ``step.speed`` to the aperiodic modes (in place)."""
    aper = np.flatnonzero(step.state == APERIODIC)
    if aper.size == 0:
        return
    lam = eq.quasi_static_roots([step.speed])[0]
    real = np.sort(lam.real[lam.imag == 0.0])[::-1]
    newly = aper[last.state[aper] == OSCILLATORY]
    old = aper[last.state[aper] == APERIODIC]
    taken = np.zeros(real.size, bool)
    for j in old:
        for slot in range(2):
            ref = last.slots[j, slot]
            step.slots[j, slot] = _nearest(real, taken, ref)
    for j in newly:
        for slot in range(2):
            step.slots[j, slot] = _nearest(real, taken, last.p[j])
    for j in aper:
        s = step.slots[j]
        if np.isnan(s[0]) and np.isnan(s[1]):
            step.state[j] = LOST
            failures[j] = failures[j] or (
                f"from U = {step.speed:.6g} m/s it has neither an oscillatory p-k root nor a real root at k -> 0")
        elif np.isnan(s[0]) or (s[1] > s[0]):
            step.slots[j] = s[::-1]
        step.p[j] = step.slots[j, 0]


def _nearest(real: np.ndarray, taken: np.ndarray, ref) -> float:
    """The free real root nearest ``ref`` (marked taken), or NaN."""
    if not np.isfinite(ref):
        return np.nan
    free = np.flatnonzero(~taken)
    if free.size == 0:
        return np.nan
    i = free[np.argmin(np.abs(real[free] - ref))]
    taken[i] = True
    return float(real[i])


def _dense(eq, speeds, first_speed, steps, failures, tolerance, max_iterations) -> PKRoots:
    """The roots at every grid speed from the accepted steps (see the module docstring)."""
    n_speed, m, n = speeds.size, steps[0].p.size, steps[0].right.shape[1]
    at = np.array([s.speed for s in steps])
    u = np.maximum(speeds, first_speed)
    hi = np.clip(np.searchsorted(at, u, side="left"), 1, at.size - 1) if at.size > 1 else np.zeros(n_speed, int)
    lo = np.maximum(hi - 1, 0)
    state_at = np.array([s.state for s in steps])
    p_at = np.array([s.p for s in steps])
    dp_at = np.array([s.dp for s in steps])
    left_at = np.array([s.left for s in steps])
    right_at = np.array([s.right for s in steps])
    slots_at = np.array([s.slots for s in steps])
    state = np.where((state_at[lo] == OSCILLATORY) & (state_at[hi] == OSCILLATORY), OSCILLATORY,
                     np.where(state_at[hi] == LOST, LOST, np.where(u[:, None] <= at[lo][:, None], state_at[lo], state_at[hi])))
    roots = np.full((n_speed, m), complex(np.nan, np.nan))
    partners = roots.copy()
    shapes = np.zeros((n_speed, n, m), complex)
    partner_shapes = shapes.copy()
    iterations = np.zeros((n_speed, m), int)
    converged = np.zeros((n_speed, m), bool)
    rows, cols = np.nonzero(state == OSCILLATORY)
    if rows.size:
        pred = _hermite(u[rows], at[lo[rows]], at[hi[rows]], p_at[lo[rows], cols], p_at[hi[rows], cols],
                        dp_at[lo[rows], cols], dp_at[hi[rows], cols])
        q, _, right, _, conv, its = newton(eq, u[rows], pred, left_at[lo[rows], cols], right_at[lo[rows], cols],
                                           tolerance, max_iterations, chord=True)
        for i in np.flatnonzero(~conv):
            # Rare: the Hermite prediction fell outside Newton's basin; continue from the step below.
            step = steps[lo[rows[i]]]
            q[i], right[i], conv[i] = _local(eq, u[rows[i]], step, cols[i], tolerance, max_iterations)
        roots[rows, cols] = np.where(conv, q, complex(np.nan, np.nan))
        partners[rows, cols] = np.conj(roots[rows, cols])
        shapes[rows, :, cols] = right
        partner_shapes[rows, :, cols] = np.conj(right)
        iterations[rows, cols] = its
        converged[rows, cols] = conv
        for j in np.unique(cols[~conv]):
            bad = u[rows[(cols == j) & ~conv]]
            failures[j] = failures[j] or f"the grid correction did not converge at {bad.size} speeds in U = {bad.min():.6g}-{bad.max():.6g} m/s"
    aper_rows = np.flatnonzero(np.any(state == APERIODIC, axis=1))
    if aper_rows.size:
        _dense_aperiodic(eq, u, aper_rows, state, lo, hi, at, slots_at, roots, partners, shapes, partner_shapes, converged)
    return PKRoots(speeds=speeds, roots=roots, partners=partners, shapes=shapes, partner_shapes=partner_shapes,
                   aperiodic=state == APERIODIC, converged=converged, iterations=iterations, failures=tuple(failures),
                   rest=np.where(steps[0].state == OSCILLATORY, steps[0].p, np.nan),
                   rest_slopes=np.where(steps[0].state == OSCILLATORY, steps[0].dp, np.nan))


def _local(eq, target: float, step: _Step, j: int, tolerance, max_iterations):
    """Mode j's root at ``target`` [m/s] by continuation from ``step`` alone: ``(p, right, converged)``."""
    u, p, dp, left, right = step.speed, step.p[j:j + 1], step.dp[j:j + 1], step.left[j:j + 1], step.right[j:j + 1]
    h = target - u
    h_min = STEP_FLOOR * max(abs(target), np.finfo(float).tiny)
    while u < target:
        u1 = min(u + h, target)
        pred = p + (u1 - u) * dp
        q, lq, rq, dq, conv, _ = newton(eq, u1, pred, left, right, tolerance, max_iterations)
        if not conv[0]:
            if h <= h_min:
                return complex(np.nan, np.nan), right[0], False
            h *= 0.5
            continue
        u, p, dp, left, right = u1, q, dq, lq, rq
    return p[0], right[0], True


def _hermite(u, u0, u1, p0, p1, d0, d1):
    """Cubic Hermite interpolation of p(U) from values and slopes at u0 and u1."""
    h = u1 - u0
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(h > 0.0, (u - u0) / h, 0.0)
    t2, t3 = t * t, t * t * t
    return ((2 * t3 - 3 * t2 + 1) * p0 + (t3 - 2 * t2 + t) * h * d0
            + (-2 * t3 + 3 * t2) * p1 + (t3 - t2) * h * d1)


def _dense_aperiodic(eq, u, rows, state, lo, hi, at, slots_at, roots, partners, shapes, partner_shapes, converged):
    """Real k -> 0+ roots of the aperiodic modes at the grid speeds ``rows`` (in place)."""
    speeds = u[rows]
    values, vectors = _quasi_static_spectrum(eq, speeds)
    real = values.imag == 0.0
    taken = ~real
    n = shapes.shape[1]
    for j in range(state.shape[1]):
        sel = state[rows, j] == APERIODIC
        if not sel.any():
            continue
        r = np.flatnonzero(sel)
        g = rows[r]
        for slot, target, target_shapes in ((0, roots, shapes), (1, partners, partner_shapes)):
            a, b = slots_at[lo[g], j, slot], slots_at[hi[g], j, slot]
            with np.errstate(divide="ignore", invalid="ignore"):
                t = np.clip(np.where(at[hi[g]] > at[lo[g]], (u[g] - at[lo[g]]) / (at[hi[g]] - at[lo[g]]), 1.0), 0.0, 1.0)
            ref = np.where(np.isfinite(a), a + t * (b - a), b)
            dist = np.where(taken[r], np.inf, np.abs(values[r].real - ref[:, None]))
            pick = np.argmin(dist, axis=1)
            found = np.isfinite(dist[np.arange(r.size), pick])
            taken[r[found], pick[found]] = True
            value = np.where(found, values[r, pick].real + 0j, complex(np.nan, np.nan))
            target[g, j] = value
            target_shapes[g, :, j] = _unit(vectors[r, :n, pick])
            if slot == 0:
                converged[g, j] = found


def _quasi_static_spectrum(eq: PKEquation, speeds):
    """Roots [1/s] and state eigenvectors of the k -> 0+ p-k matrix at ``speeds``."""
    return np.linalg.eig(eq.quasi_static_matrix(speeds))


def _unit(v: np.ndarray) -> np.ndarray:
    norm = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(norm > 0.0, norm, 1.0)


__all__ = ["APERIODIC", "LOST", "OSCILLATORY", "PKRoots", "continue_pk", "newton"]
