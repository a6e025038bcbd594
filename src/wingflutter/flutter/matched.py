"""Matched-point flutter: the flutter point at which Mach number, speed and density agree.

At an altitude H the air fixes the density and the speed of sound a; a compressible aerodynamic
model (Prandtl-Glauert, :mod:`wingflutter.aero.compressibility`) is evaluated at one reference
Mach number M. The flutter point found, U_F(M), is consistent only if its own Mach number
U_F(M) / a equals M: the matched point is the fixed point

.. math::

    r(M) = \\frac{U_F(M)}{a(H)} - M = 0, \\qquad M_0 = 0,

solved until :math:`|r(M_n)| \\le` :data:`MACH_TOLERANCE` (MSC Nastran's PKNL with matched
Mach, velocity and density lists; Rodden & Johnson 1994, ch. 3). The first step is the
fixed-point step :math:`M_1 = M_0 + r(M_0)`, the next ones secant steps through the last two
points (superlinear; the fixed-point map alone contracts only by :math:`|dM_F/dM|`, 0.3 to 0.6
for a wing at altitude, and took up to 28 solutions on the Goland wing at 12 km where the secant
takes 7). Aerodynamics that do not depend on M (``aero.mach_dependent`` false: no compressibility
law) make r(M) + M constant, so their first solution is the matched point; its flutter Mach
number may then exceed 1, which the result's transonic note flags. Every step is one
:func:`~wingflutter.flutter.analysis.flutter_at`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wingflutter.core.validate import InputError, finite
from wingflutter.flutter.analysis import flutter_at
from wingflutter.flutter.result import FlutterResult

# A refined flutter speed is exact to about 1e-10 relative; 1e-8 in Mach is far below any
# aerodynamic effect and far above that round-off, so the iteration always ends where it can.
MACH_TOLERANCE = 1e-8
# The secant steps converge superlinearly (a handful of solutions); 50 leaves room for a flutter
# Mach number near 1, where r(M) steepens, and an unconverged point is then reported as such.
MAX_ITERATIONS = 50


@dataclass(frozen=True)
class MatchedPoint:
    """The flutter point of one altitude at which the aerodynamics' Mach number is the flutter Mach number.

    Attributes
    ----------
    altitude : float
        H [m] (geopotential, standard atmosphere).
    mach : float or None
        The matched Mach number [-]; None where there is no flutter point in the envelope.
    iterations : int
        Flutter solutions made (1 for aerodynamics that do not depend on the Mach number).
    converged : bool
        True if the last two Mach numbers agree to :data:`MACH_TOLERANCE` (or there is no flutter).
    result : FlutterResult
        The flutter result at the matched Mach number: its speeds as TAS, EAS, Mach and q, its
        frequency, mechanism and divergence speed.
    """

    altitude: float
    mach: float | None
    iterations: int
    converged: bool
    result: FlutterResult


def matched_point(structure, *, aero, method, flow, altitude: float, classifier=None) -> MatchedPoint:
    """The matched-point flutter solution at ``altitude`` [m] (module docstring).

    Parameters
    ----------
    structure, aero, method, flow, classifier
        As for :func:`~wingflutter.flutter.analysis.flutter_at`.
    altitude : float
        H [m].

    Returns
    -------
    MatchedPoint
    """
    altitude = finite("altitude", altitude)

    def solve(mach: float):
        result = flutter_at(structure, aero=aero, method=method, flow=flow, classifier=classifier, altitude=altitude,
                            mach=mach)
        found = result.flutter_mach
        if aero.mach_dependent and result.flutter_speed is not None and found is not None and not found < 1.0:
            raise InputError(f"at altitude {altitude:g} m the flutter Mach number reaches {found:.4g}: the "
                             "subsonic compressibility law does not apply")
        return result, found

    previous = None
    mach = 0.0
    for iteration in range(1, MAX_ITERATIONS + 1):
        result, found = solve(mach)
        if result.flutter_speed is None or found is None:
            return MatchedPoint(altitude=altitude, mach=None, iterations=iteration, converged=True, result=result)
        if not aero.mach_dependent or abs(found - mach) <= MACH_TOLERANCE:
            return MatchedPoint(altitude=altitude, mach=found, iterations=iteration, converged=True, result=result)
        previous, mach = (mach, found - mach), _next_mach(mach, found - mach, previous)
    return MatchedPoint(altitude=altitude, mach=mach, iterations=MAX_ITERATIONS, converged=False, result=result)


def _next_mach(mach: float, residual: float, previous: tuple[float, float] | None) -> float:
    """The next Mach number of the iteration on r(M) = M_F(M) - M: the secant step through the last
    two points, or the fixed-point step M + r (the first step, and wherever the secant leaves [0, 1))."""
    step = mach + residual
    if previous is None or previous[1] == residual:
        return step
    secant = mach - residual * (mach - previous[0]) / (residual - previous[1])
    return secant if 0.0 <= secant < 1.0 else step


def flutter_boundary(structure, *, aero, method, flow, altitudes, classifier=None) -> tuple[MatchedPoint, ...]:
    """:func:`matched_point` at every altitude [m] of ``altitudes``: the flutter boundary against altitude."""
    heights = np.atleast_1d(np.asarray(altitudes, dtype=float))
    if heights.ndim != 1 or heights.size == 0:
        raise InputError(f"altitudes must be a non-empty list of numbers, got {altitudes!r}")
    return tuple(matched_point(structure, aero=aero, method=method, flow=flow, altitude=float(h), classifier=classifier)
                 for h in heights)


__all__ = ["MACH_TOLERANCE", "MAX_ITERATIONS", "MatchedPoint", "flutter_boundary", "matched_point"]
