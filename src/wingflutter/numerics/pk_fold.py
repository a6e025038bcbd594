"""A p-k root past a fold of its fixed point, by pseudo-arclength continuation of the root curve.

The p-k roots of one mode are the zeros of the bordered residual r(sigma, omega, U)
(:mod:`wingflutter.numerics.pk_equation`): two real equations in three real unknowns, a curve in
(sigma, omega, U). Where the fixed point k = omega b / U meets another and the two vanish, the
curve turns back in U (a fold, :math:`\\partial r / \\partial(\\sigma, \\omega)` singular), and the
continuation in U (:mod:`wingflutter.numerics.pk_continuation`) cannot pass. When the frequency
there is not zero, the curve generally turns forward again at a second fold: the fixed points form
an S over U, and past the speed where the lower branch ends the mode's root is the one on the
upper branch. This is the root the p-k method's own iteration, restarted at that speed from the
mode's last root, settles on; without it a mode would be declared lost where its root exists, and
a flutter crossing on the upper branch (a coalescence whose frequencies meet in such a fold) would
not be seen.

The curve is followed by Keller's pseudo-arclength method (Keller, "Numerical solution of
bifurcation and nonlinear eigenvalue problems", in *Applications of Bifurcation Theory*, Academic
Press 1977; Allgower & Georg, *Introduction to Numerical Continuation Methods*, SIAM 2003,
ch. 2): the tangent is the null vector of the 2 x 3 real Jacobian, the predictor a step along it,
the corrector Newton on the residual and the plane normal to the tangent. Coordinates are scaled
by the mode's own root modulus and speed, so the arclength is dimensionless.
"""

from __future__ import annotations

import numpy as np

from wingflutter.numerics.pk_equation import PKEquation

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


def past_fold(eq: PKEquation, speed: float, p: complex, left, right, target: float, tolerance: float,
              max_iterations: int):
    """Where the curve through the mode's root ``p`` [1/s] at ``speed`` [m/s] passes ``target`` [m/s].

    Follows the root curve from (p, speed) forward in U, through any folds, until it passes
    ``target`` going forward. ``left`` and ``right`` (n,) are the root's null-vector estimates.
    Returns ``(p, left, right)`` at ``target``, p interpolated on the curve's last step (the start
    for Newton's method at that speed), or None where the curve reaches omega <= 0 (the root goes
    to k -> 0), does not come back past ``target`` within :data:`ARC_LENGTH`, or cannot be
    followed.
    """
    unit = np.array([abs(p), abs(p), max(abs(speed), abs(target))])
    x = np.array([p.real, p.imag, speed]) / unit
    ev = eq.evaluate(np.array([speed]), np.array([p]), left[None], right[None])
    tangent = _tangent(ev, unit)
    if tangent[2] < 0.0:
        tangent = -tangent
    step = MAX_STEP * FIRST_STEP
    left, right = ev.left[0], ev.right[0]
    travelled = 0.0
    for _ in range(MAX_STEPS):
        if travelled >= ARC_LENGTH:
            break
        corrected = _correct(eq, x + step * tangent, tangent, unit, left, right, tolerance, max_iterations)
        if corrected is None:
            step *= 0.5
            if step < MAX_STEP * STEP_FLOOR:
                break
            continue
        x_new, ev = corrected
        if x_new[1] <= 0.0 or x_new[2] * unit[2] <= 0.0:
            break
        new_tangent = _tangent(ev, unit)
        if new_tangent @ tangent < 0.0:
            new_tangent = -new_tangent
        left, right = ev.left[0], ev.right[0]
        if x_new[2] * unit[2] >= target:
            t = (target / unit[2] - x[2]) / (x_new[2] - x[2])
            guess = (x + t * (x_new - x)) * unit
            return complex(guess[0], guess[1]), left, right
        travelled += float(np.linalg.norm(x_new - x))
        x, tangent = x_new, new_tangent
        step = min(2.0 * step, MAX_STEP)
    return None


def _jacobian(ev, unit) -> np.ndarray:
    """The 2 x 3 real Jacobian of (Re r, Im r) in the scaled coordinates."""
    row = np.array([ev.r_sigma[0] * unit[0], ev.r_omega[0] * unit[1], ev.r_speed[0] * unit[2]])
    return np.vstack([row.real, row.imag])


def _tangent(ev, unit) -> np.ndarray:
    """Unit null vector of the Jacobian: the curve's direction."""
    j = _jacobian(ev, unit)
    t = np.cross(j[0], j[1])
    return t / np.linalg.norm(t)


def _correct(eq, predicted, tangent, unit, left, right, tolerance, max_iterations):
    """Newton on r = 0 and tangent . (x - predicted) = 0 from ``predicted``; ``(x, evaluation)`` or None."""
    x = predicted.copy()
    previous = np.inf
    for _ in range(max_iterations):
        p, u = complex(x[0] * unit[0], x[1] * unit[1]), x[2] * unit[2]
        if not (p.imag > 0.0 and u > 0.0):
            return None
        ev = eq.evaluate(np.array([u]), np.array([p]), left[None], right[None])
        left, right = ev.left[0], ev.right[0]
        system = np.vstack([_jacobian(ev, unit), tangent])
        residual = np.array([ev.r[0].real, ev.r[0].imag, tangent @ (x - predicted)])
        try:
            dx = np.linalg.solve(system, -residual)
        except np.linalg.LinAlgError:
            return None
        length = float(np.linalg.norm(dx))
        if not np.isfinite(length) or length > CONTRACTION * previous:
            return None
        x = x + dx
        if length <= tolerance:
            # The last evaluation, a step below the tolerance away, gives the tangent and null
            # vectors to that accuracy: they only orient the next predictor.
            return (x, ev) if x[1] > 0.0 and x[2] > 0.0 else None
        previous = length
    return None


__all__ = ["past_fold"]
