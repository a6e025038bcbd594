"""Flutter clearance of a flight envelope: the matched-point boundary against the enlarged V_D / M_D envelope.

At every altitude H of a :class:`~wingflutter.atmosphere.envelope.FlightEnvelope` the matched
flutter point (:func:`~wingflutter.flutter.matched.matched_point`) gives the flutter speed, the
divergence speed and, with a required damping g_req, the first speed where a mode's damping g
rises above g_req. The lowest of the three, in EAS, is the **critical speed** V_crit(H); its margin

.. math::

    m(H) = \\frac{V_{crit,EAS}(H)}{V_{D,EAS}(H)} - 1

passes where it is at least ``margin - 1`` (+15 % for CS 25.629). The envelope is **cleared**
when every altitude passes.

Every altitude is analysed over the case's sweep **in equivalent airspeed** (the case's true
airspeeds given as EAS in its own air, :meth:`~wingflutter.atmosphere.flow.Flow.with_speed_kind`),
so the same range of dynamic pressure is searched at every altitude. Where no flutter lies inside
that range, the margin is only known to be at least that of the range's top speed: a lower
bound, reported as such, which passes only if that top reaches the required speed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from wingflutter.atmosphere.envelope import FlightEnvelope
from wingflutter.flutter.classify import Classifier
from wingflutter.flutter.envelope_table import clearance_csv, clearance_dict, clearance_rows, verdict
from wingflutter.flutter.matched import MatchedPoint, matched_point

DIVE_LINE_POINTS = 241
"""Altitudes of the drawn V_D / M_D line: 50 m apart over 12 km, finer than a line width shows."""
CRITICAL_KINDS = ("flutter", "damping", "divergence")
"""What may set the critical speed, in the order that decides a tie (a damping crossing at g_req =
0 is the flutter crossing itself)."""


@dataclass(frozen=True, kw_only=True)
class ClearancePoint:
    """The clearance of one altitude.

    Attributes
    ----------
    altitude : float
        H [m].
    dive_speed_eas : float
        V_D,EAS(H) [m/s].
    dive_limit : str
        ``"V_D"`` or ``"M_D"``: which of the two sets V_D,EAS here.
    required_speed_eas : float
        margin x V_D,EAS(H) [m/s].
    searched_to_eas : float
        The top of the analysed speed range [m/s EAS].
    critical : str or None
        ``"flutter"``, ``"damping"`` (g rises above g_req) or ``"divergence"``: what sets the
        critical speed; None if none of them lies in the analysed range.
    critical_speed_eas : float or None
        V_crit,EAS [m/s].
    margin : float
        m(H) = V_crit,EAS / V_D,EAS - 1 [-]; with ``critical`` None, the lower bound
        searched_to_eas / V_D,EAS - 1.
    passed : bool
        m(H) >= margin factor - 1.
    matched : MatchedPoint
        The matched-point flutter solution (its ``result`` holds every speed as TAS, EAS, Mach
        and q, the frequency, mechanism and notes).
    """

    altitude: float
    dive_speed_eas: float
    dive_limit: str
    required_speed_eas: float
    searched_to_eas: float
    critical: str | None
    critical_speed_eas: float | None
    margin: float
    passed: bool
    matched: MatchedPoint

    @property
    def margin_is_lower_bound(self) -> bool:
        """True where no critical speed lies in the analysed range (:attr:`margin` is then a bound)."""
        return self.critical is None

    @property
    def result(self):
        """The :class:`~wingflutter.flutter.result.FlutterResult` at the matched point."""
        return self.matched.result


@dataclass(frozen=True, kw_only=True)
class Clearance:
    """The flutter clearance of a flight envelope: one :class:`ClearancePoint` per altitude.

    Attributes
    ----------
    envelope : FlightEnvelope
    points : tuple of ClearancePoint
        In increasing altitude.
    """

    envelope: FlightEnvelope
    points: tuple[ClearancePoint, ...]

    @property
    def cleared(self) -> bool:
        """True if every altitude passes."""
        return all(p.passed for p in self.points)

    @property
    def smallest(self) -> ClearancePoint:
        """The altitude of the smallest margin (the lowest of them on a tie)."""
        return min(self.points, key=lambda p: p.margin)

    @property
    def required_margin(self) -> float:
        """margin factor - 1 [-]."""
        return self.envelope.margin - 1.0

    @property
    def smallest_margin(self) -> float:
        """The smallest m(H) [-] over the altitudes (a lower bound where :attr:`smallest` has no critical speed)."""
        return self.smallest.margin

    @property
    def notes(self) -> tuple[str, ...]:
        """The notes of the result at the altitude of the smallest margin (each altitude's are in :meth:`to_dict`)."""
        point = self.smallest
        return tuple(f"at {point.altitude:,.0f} m: {note}" for note in point.result.notes)

    def dive_line(self, points: int = DIVE_LINE_POINTS) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The V_D / M_D line and the margin line on ``points`` altitudes over the envelope's range:
        altitudes [m], V_D,EAS(H) [m/s] and margin x V_D,EAS(H) [m/s]."""
        heights = np.linspace(self.envelope.altitudes[0], self.envelope.altitudes[-1], points)
        dive = np.array([self.envelope.dive_speed(float(h))[0] for h in heights])
        return heights, dive, self.envelope.margin * dive

    def rows(self) -> list[dict]:
        """One dict per altitude, the columns of :meth:`to_csv` (SI units, frequencies in Hz)."""
        return clearance_rows(self)

    def to_csv(self) -> str:
        """``envelope.csv``: :meth:`rows` as CSV text (columns in :data:`~wingflutter.flutter.envelope_table.COLUMNS`)."""
        return clearance_csv(self)

    def verdict(self) -> str:
        """One paragraph starting with ``CLEARED`` or ``NOT CLEARED``, then the smallest margin and where."""
        return verdict(self)

    def to_dict(self) -> dict:
        """JSON-ready summary: the envelope, the verdict and the rows."""
        return clearance_dict(self)

    def plot(self, **kwargs):
        """The V-h figure; see :func:`wingflutter.plotting.envelope.plot_envelope`."""
        from wingflutter.plotting.envelope import plot_envelope

        return plot_envelope(self, **kwargs)


def clear_envelope(structure, *, aero, method, flow, envelope: FlightEnvelope, classifier=None, progress=None) -> Clearance:
    """The flutter clearance of ``structure`` over ``envelope`` (module docstring).

    Parameters
    ----------
    structure, aero, method, classifier
        As for :func:`~wingflutter.flutter.analysis.flutter_at`; the classifier's required
        damping is replaced by the envelope's g_req (none for g_req = 0, the flutter criterion).
    flow : Flow
        The sweep: its true airspeeds in its own air give the EAS range analysed at every altitude.
    envelope : FlightEnvelope
    progress : callable, optional
        ``progress(done, total, item)`` after each altitude (``item`` names the next one).

    Returns
    -------
    Clearance
    """
    if not isinstance(envelope, FlightEnvelope):
        raise TypeError(f"envelope must be a FlightEnvelope, got {type(envelope).__name__} {envelope!r:.80}")
    # g_req = 0 is the flutter criterion itself: no second crossing is asked for then.
    level = None if envelope.required_damping == 0.0 else envelope.required_damping
    classifier = replace(Classifier() if classifier is None else classifier, required_damping=level)
    sweep = flow.with_speed_kind("eas")
    top = float(sweep.given_speeds().speed_max)
    points = []
    total = len(envelope.altitudes)
    for done, altitude in enumerate(envelope.altitudes):
        if progress is not None:
            progress(done, total, f"H = {altitude:,.0f} m")
        matched = matched_point(structure, aero=aero, method=method, flow=sweep, altitude=altitude, classifier=classifier)
        points.append(_point(envelope, altitude, top, matched))
    if progress is not None:
        progress(total, total)
    return Clearance(envelope=envelope, points=tuple(points))


def critical_speed(result) -> tuple[str | None, float | None]:
    """What sets the lowest of the flutter, required-damping and divergence speeds [m/s EAS] of ``result``."""
    speeds = {"flutter": result.flutter_speed, "damping": result.required_damping_speed,
              "divergence": result.divergence_speed}
    found = [(result.airspeed(speeds[kind], "eas"), kind) for kind in CRITICAL_KINDS
             if speeds[kind] is not None and math.isfinite(speeds[kind])]
    if not found:
        return None, None
    speed, kind = min(found, key=lambda item: (item[0], CRITICAL_KINDS.index(item[1])))
    return kind, float(speed)


def _point(envelope: FlightEnvelope, altitude: float, top: float, matched: MatchedPoint) -> ClearancePoint:
    dive, limit = envelope.dive_speed(altitude)
    required = envelope.margin * dive
    kind, speed = critical_speed(matched.result)
    # A divergence speed is exact at any speed, a flutter speed only inside the range; above the
    # range's top a flutter speed may lie below the divergence speed unseen.
    if speed is None or speed > top:
        kind, speed = None, None
    reached = top if speed is None else speed
    margin = reached / dive - 1.0
    return ClearancePoint(altitude=altitude, dive_speed_eas=dive, dive_limit=limit, required_speed_eas=required,
                          searched_to_eas=top, critical=kind, critical_speed_eas=speed, margin=margin,
                          passed=margin >= envelope.margin - 1.0, matched=matched)


__all__ = ["CRITICAL_KINDS", "Clearance", "ClearancePoint", "clear_envelope", "critical_speed"]
