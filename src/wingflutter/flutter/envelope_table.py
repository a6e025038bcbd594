"""The tables and the verdict of a flutter clearance (:class:`~wingflutter.flutter.envelope.Clearance`)."""

from __future__ import annotations

import csv
import io
import math

COLUMNS = (
    ("altitude_m", "m", "H, geopotential altitude of the standard atmosphere"),
    ("dive_speed_eas_m_s", "m/s", "V_D,EAS(H) = min(V_D, speed of M_D)"),
    ("dive_limit", "-", "what sets V_D,EAS here: V_D or M_D"),
    ("required_speed_eas_m_s", "m/s", "margin x V_D,EAS: flutter and divergence must lie above it"),
    ("flutter_speed_tas_m_s", "m/s", "matched-point flutter speed, true airspeed (empty: none in the range)"),
    ("flutter_speed_eas_m_s", "m/s", "matched-point flutter speed, equivalent airspeed"),
    ("flutter_mach", "-", "M_F, the matched Mach number"),
    ("flutter_frequency_hz", "Hz", "f_F"),
    ("flutter_mode", "-", "the mode that goes unstable"),
    ("mechanism", "-", "hard (coalescence) or soft flutter"),
    ("divergence_speed_tas_m_s", "m/s", "U_D, true airspeed (empty: none)"),
    ("divergence_speed_eas_m_s", "m/s", "U_D, equivalent airspeed"),
    ("required_damping_speed_eas_m_s", "m/s", "first speed where a mode's g rises above g_req, EAS"),
    ("critical", "-", "what sets the critical speed: flutter, damping or divergence (empty: none in the range)"),
    ("critical_speed_eas_m_s", "m/s", "V_crit,EAS, the lowest of the three speeds"),
    ("searched_to_eas_m_s", "m/s", "top of the analysed speed range, EAS"),
    ("margin_percent", "%", "100 (V_crit,EAS / V_D,EAS - 1); a lower bound where critical is empty"),
    ("margin_is_lower_bound", "-", "true where no critical speed lies in the analysed range"),
    ("required_margin_percent", "%", "100 (margin - 1)"),
    ("result", "-", "pass or fail"),
    ("mach_iterations", "-", "flutter solutions of the matched-point iteration"),
    ("mach_converged", "-", "the matched-point iteration reached its tolerance"),
)
"""Columns of ``envelope.csv``: (name, unit, meaning)."""


def clearance_rows(clearance) -> list[dict]:
    """One dict per altitude with the keys of :data:`COLUMNS`."""
    return [_row(point, clearance.required_margin) for point in clearance.points]


def _row(point, required_margin: float) -> dict:
    result = point.result
    return {
        "altitude_m": point.altitude,
        "dive_speed_eas_m_s": point.dive_speed_eas,
        "dive_limit": point.dive_limit,
        "required_speed_eas_m_s": point.required_speed_eas,
        "flutter_speed_tas_m_s": _number(result.flutter_speed),
        "flutter_speed_eas_m_s": _number(result.flutter_speed_eas),
        "flutter_mach": _number(result.flutter_mach),
        "flutter_frequency_hz": _number(result.flutter_frequency_hz),
        "flutter_mode": result.flutter_mode,
        "mechanism": result.mechanism if result.flutter_speed is not None else None,
        "divergence_speed_tas_m_s": _number(result.divergence_speed),
        "divergence_speed_eas_m_s": _number(result.divergence_speed_eas),
        "required_damping_speed_eas_m_s": _number(None if result.required_damping_speed is None
                                                  else float(result.airspeed(result.required_damping_speed, "eas"))),
        "critical": point.critical,
        "critical_speed_eas_m_s": point.critical_speed_eas,
        "searched_to_eas_m_s": point.searched_to_eas,
        "margin_percent": 100.0 * point.margin,
        "margin_is_lower_bound": point.margin_is_lower_bound,
        "required_margin_percent": 100.0 * required_margin,
        "result": "pass" if point.passed else "fail",
        "mach_iterations": point.matched.iterations,
        "mach_converged": point.matched.converged,
    }


def _number(value):
    return None if value is None or not math.isfinite(value) else float(value)


def _cell(value) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.10g}"
    return str(value)


def clearance_csv(clearance) -> str:
    """CSV text of :func:`clearance_rows`, 10 significant digits, empty cells for no value."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    names = [name for name, _, _ in COLUMNS]
    writer.writerow(names)
    for row in clearance_rows(clearance):
        writer.writerow([_cell(row[name]) for name in names])
    return buf.getvalue()


def clearance_dict(clearance) -> dict:
    """JSON-ready summary: the envelope's inputs, the verdict, the smallest margin and the rows."""
    envelope = clearance.envelope
    table = envelope.dive_speed_table
    smallest = clearance.smallest
    return {
        "cleared": clearance.cleared,
        "verdict": verdict(clearance),
        "smallest_margin_percent": 100.0 * smallest.margin,
        "smallest_margin_altitude_m": smallest.altitude,
        "smallest_margin_is_lower_bound": smallest.margin_is_lower_bound,
        "envelope": {
            "altitudes_m": list(envelope.altitudes),
            "dive_speed_eas_m_s": envelope.dive_speed_eas,
            "dive_mach": envelope.dive_mach,
            "dive_speed_table": None if table is None else {"altitudes_m": list(table.altitudes),
                                                            "speeds_eas_m_s": list(table.speeds)},
            "margin": envelope.margin,
            "rule": envelope.rule,
            "required_damping": envelope.required_damping,
        },
        "notes": list(clearance.notes),
        "columns": {name: {"unit": unit, "meaning": meaning} for name, unit, meaning in COLUMNS},
        "altitudes": [{**row, "notes": list(point.result.notes)}
                      for row, point in zip(clearance_rows(clearance), clearance.points)],
    }


def verdict(clearance) -> str:
    """``CLEARED ...`` or ``NOT CLEARED ...``: the rule, the altitudes, then the smallest margin and where."""
    envelope, points = clearance.envelope, clearance.points
    span = (f"the {len(points)} altitudes from {_height(points[0].altitude)} to {_height(points[-1].altitude)}"
            if len(points) > 1 else f"{_height(points[0].altitude)}")
    damping = "" if envelope.required_damping == 0.0 else f", damping g above {envelope.required_damping:g}"
    failed = [p for p in points if not p.passed]
    if not failed:
        head = f"CLEARED: no flutter{damping} or divergence below {envelope.margin_label} at {span}"
    else:
        where = ", ".join(_height(p.altitude) for p in failed)
        head = (f"NOT CLEARED: {len(failed)} of {len(points)} altitudes fail {envelope.margin_label} "
                f"(flutter{damping} or divergence): {where}")
    return f"{head}; {_smallest(clearance)}."


def _smallest(clearance) -> str:
    point = clearance.smallest
    required = f"required {100.0 * clearance.required_margin:+.1f} %"
    at = f"at {_height(point.altitude)} (V_D {point.dive_speed_eas:.1f} m/s EAS, set by {point.dive_limit})"
    if point.critical is None:
        return (f"the smallest margin is at least {100.0 * point.margin:+.1f} % ({required}) {at}: nothing is "
                f"unstable up to the analysed range's top, {point.searched_to_eas:.1f} m/s EAS"
                + ("" if point.passed else "; extend flow.speed_max to reach the required speed"))
    return (f"the smallest margin is {100.0 * point.margin:+.1f} % ({required}) {at}, where "
            f"{_event(point)} at {point.critical_speed_eas:.1f} m/s EAS")


def _event(point) -> str:
    result = point.result
    if point.critical == "divergence":
        return "the wing diverges"
    mach = "" if result.flutter_mach is None else f", M {result.flutter_mach:.3f}"
    if point.critical == "damping":
        hz = result.required_damping_frequency / (2.0 * math.pi)
        return f"{result.required_damping_mode} ({hz:.3g} Hz) reaches g = {result.required_damping:g}"
    if result.unstable_from_zero:
        return f"{result.flutter_mode} is unstable from U -> 0+"
    return f"{result.mechanism} flutter of {result.flutter_mode} ({result.flutter_frequency_hz:.3g} Hz{mach}) starts"


def _height(altitude: float) -> str:
    return f"{altitude:,.0f} m"


__all__ = ["COLUMNS", "clearance_csv", "clearance_dict", "clearance_rows", "verdict"]
