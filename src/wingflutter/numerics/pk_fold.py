"""p-k roots past a fold of their fixed point, by pseudo-arclength continuation of the root curves.

The p-k roots of one mode are the zeros of a residual r(sigma, omega, U) of the p-k equation (the
bordered residual of :mod:`wingflutter.numerics.pk_equation` per design, det F of
:func:`~wingflutter.numerics.harmonic_batch.pk_determinant` in the Theodorsen batch): two real
equations in three real unknowns, a curve in (sigma, omega, U). Where the fixed point
k = omega b / U meets another and the two vanish, the curve turns back in U (a fold,
:math:`\\partial r / \\partial(\\sigma, \\omega)` singular), and a continuation in U
(:mod:`wingflutter.numerics.pk_continuation`, :mod:`wingflutter.numerics.pk_batch`) cannot pass.
When the frequency there is not zero, the curve may turn forward again at a second fold: the
fixed points form an S over U, and past the speed where the lower branch ends the mode's root is
the one on the upper branch. This is the root the p-k method's own iteration, restarted at that
speed from the mode's last root, settles on; without it a mode would be declared lost where its
root exists, and a flutter crossing on the upper branch (a coalescence whose frequencies meet in
such a fold) would not be seen.

The curves are followed by Keller's pseudo-arclength method (Keller, "Numerical solution of
bifurcation and nonlinear eigenvalue problems", in *Applications of Bifurcation Theory*, Academic
Press 1977; Allgower & Georg, *Introduction to Numerical Continuation Methods*, SIAM 2003,
ch. 2): the tangent is the null vector of the 2 x 3 real Jacobian, the predictor a step along it,
the corrector Newton on the residual and the plane normal to the tangent. Coordinates are scaled
by each root's own modulus and speed, so the arclength is dimensionless; Newton's steps do not
depend on the residual's scale, so both residuals give the same curve and the same points. All
points (modes or designs) advance together as array operations.
"""

from __future__ import annotations

import numpy as np

# The length of curve searched past one fold (dimensionless, in units of the root's modulus and
# of the speed): the branches of an S are fixed points of one mode at one speed, within its root's
# own size of each other, so the curve between them is of that length. A curve not back past the
# target speed by then has no upper branch there (it runs back in U towards k -> 0, as a mode
# that turns aperiodic does), and the mode continues as before (aperiodic or lost).
ARC_LENGTH = 1.0
# Largest arclength step, and the most corrector attempts (accepted or halved) of one search:
# ARC_LENGTH / MAX_STEP accepted steps at the largest, and as many halvings again.
MAX_STEP = 1.0 / 16.0
MAX_STEPS = 2 * int(ARC_LENGTH / MAX_STEP)
# First arclength step, relative to MAX_STEP: 2^-10 of the root's size (and of the speed), below
# the width of the S the search is for, and doubled after each step the corrector takes.
FIRST_STEP = 2.0**-10
# Smallest arclength step, relative to MAX_STEP: the step is halved after a corrector fails, and
# below this the curve is not followable (a branch point of the curve itself).
STEP_FLOOR = 2.0**-20
# Newton's corrector must contract by this factor per iteration, as the continuation's does.
CONTRACTION = 0.5


def past_fold(evaluate, speed, p, target, tolerance: float, max_iterations: int):
    """Where the root curves through ``p`` [1/s] at ``speed`` [m/s] pass ``target`` [m/s] again, forward.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(points, u, p) -> (r, r_sigma, r_omega, r_speed)``: the residual and its
        derivatives [s, s, s/m] (complex arrays) for the points ``points`` (indices into the
        arrays below) at speeds ``u`` [m/s] and roots ``p`` [1/s].
    speed, p, target : ndarray (P,)
        Each point's last speed [m/s] and root [1/s] before the fold, and the speed past it [m/s].
    tolerance : float
        Newton's stop, relative, in the scaled coordinates.
    max_iterations : int
        Newton iterations per corrector.

    Returns
    -------
    guess : ndarray (P,) complex
        The root [1/s] at ``target`` interpolated on the curve's last step (the start for Newton's
        method at that speed); NaN where not found.
    found : ndarray (P,) bool
        False where the curve reaches omega <= 0 (the root goes to k -> 0), does not come back past
        ``target`` within :data:`ARC_LENGTH`, or cannot be followed.
    """
    speed, target = np.asarray(speed, float), np.asarray(target, float)
    p = np.asarray(p, complex)
    count = p.size
    unit = np.stack([np.abs(p), np.abs(p), np.maximum(np.abs(speed), np.abs(target))], axis=1)
    x = np.stack([p.real, p.imag, speed], axis=1) / unit
    everyone = np.arange(count)
    tangent = _tangent(_jacobian(evaluate(everyone, speed, p), unit))
    tangent *= np.where(tangent[:, 2] < 0.0, -1.0, 1.0)[:, None]
    step = np.full(count, MAX_STEP * FIRST_STEP)
    travelled = np.zeros(count)
    guess = np.full(count, complex(np.nan, np.nan))
    found = np.zeros(count, bool)
    active = np.isfinite(tangent).all(axis=1)
    for _ in range(MAX_STEPS):
        rows = np.flatnonzero(active)
        if rows.size == 0:
            break
        predicted = x[rows] + step[rows, None] * tangent[rows]
        new, jacobian, ok = _correct(evaluate, rows, predicted, tangent[rows], unit[rows], tolerance, max_iterations)
        failed = rows[~ok]
        step[failed] *= 0.5
        active[failed[step[failed] < MAX_STEP * STEP_FLOOR]] = False
        rows, new, jacobian = rows[ok], new[ok], jacobian[ok]
        oscillatory = (new[:, 1] > 0.0) & (new[:, 2] > 0.0)
        active[rows[~oscillatory]] = False
        rows, new, jacobian = rows[oscillatory], new[oscillatory], jacobian[oscillatory]
        turned = _tangent(jacobian)
        turned *= np.where(np.einsum("ij,ij->i", turned, tangent[rows]) < 0.0, -1.0, 1.0)[:, None]
        back = new[:, 2] * unit[rows, 2] >= target[rows]
        b = rows[back]
        t = (target[b] / unit[b, 2] - x[b, 2]) / (new[back, 2] - x[b, 2])
        at = (x[b] + t[:, None] * (new[back] - x[b])) * unit[b]
        guess[b] = at[:, 0] + 1j * at[:, 1]
        found[b] = True
        active[b] = False
        travelled[rows] += np.linalg.norm(new - x[rows], axis=1)
        x[rows], tangent[rows] = new, turned
        step[rows] = np.minimum(2.0 * step[rows], MAX_STEP)
        active[rows[travelled[rows] >= ARC_LENGTH]] = False
    return guess, found


def _jacobian(derivatives, unit) -> np.ndarray:
    """The (P, 2, 3) real Jacobians of (Re r, Im r) in the scaled coordinates."""
    _, r_sigma, r_omega, r_speed = derivatives
    row = np.stack([r_sigma * unit[:, 0], r_omega * unit[:, 1], r_speed * unit[:, 2]], axis=1)
    return np.stack([row.real, row.imag], axis=1)


def _tangent(jacobian) -> np.ndarray:
    """Unit null vectors (P, 3) of the Jacobians: the curves' directions."""
    t = np.cross(jacobian[:, 0], jacobian[:, 1])
    with np.errstate(divide="ignore", invalid="ignore"):
        return t / np.linalg.norm(t, axis=1, keepdims=True)


def _correct(evaluate, rows, predicted, tangent, unit, tolerance, max_iterations):
    """Newton on r = 0 and tangent . (x - predicted) = 0 from ``predicted`` (R, 3).

    Returns the corrected points (R, 3), the Jacobians of their last evaluation (R, 2, 3), a step
    below the tolerance from them (they only orient the next predictor), and which converged.
    """
    x = predicted.copy()
    jacobian = np.full((rows.size, 2, 3), np.nan)
    previous = np.full(rows.size, np.inf)
    done = np.zeros(rows.size, bool)
    alive = np.ones(rows.size, bool)
    for _ in range(max_iterations):
        a = np.flatnonzero(alive & ~done)
        if a.size == 0:
            break
        p = x[a, 0] * unit[a, 0] + 1j * x[a, 1] * unit[a, 1]
        u = x[a, 2] * unit[a, 2]
        inside = (p.imag > 0.0) & (u > 0.0)
        alive[a[~inside]] = False
        a, p, u = a[inside], p[inside], u[inside]
        derivatives = evaluate(rows[a], u, p)
        jacobian[a] = _jacobian(derivatives, unit[a])
        system = np.concatenate([jacobian[a], tangent[a, None, :]], axis=1)
        residual = np.stack([derivatives[0].real, derivatives[0].imag,
                             np.einsum("ij,ij->i", tangent[a], x[a] - predicted[a])], axis=1)
        dx = _solve3(system, -residual)
        length = np.linalg.norm(dx, axis=1)
        contracting = np.isfinite(length) & (length <= CONTRACTION * previous[a])
        alive[a[~contracting]] = False
        a, dx, length = a[contracting], dx[contracting], length[contracting]
        x[a] += dx
        previous[a] = length
        done[a[length <= tolerance]] = True
    return x, jacobian, done & alive


def _solve3(a, b):
    """Solutions of the 3 x 3 systems a x = b, (R, 3, 3) and (R, 3), by Cramer's rule: a singular
    system gives non-finite x (refused by the caller) instead of stopping the whole stack."""
    det = np.linalg.det(a)
    out = np.empty_like(b)
    with np.errstate(divide="ignore", invalid="ignore"):
        for i in range(3):
            ai = a.copy()
            ai[:, :, i] = b
            out[:, i] = np.linalg.det(ai) / det
    return out


__all__ = ["past_fold"]
