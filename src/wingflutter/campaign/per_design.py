"""Designs analysed one by one: each design's case as ``wingflutter solve`` (and ``envelope``) would analyse it.

Every design of a sweep without the vectorised boundary (:attr:`~wingflutter.campaign.sweep_def.SweepDefinition.vectorised`)
is built by :func:`~wingflutter.io.case.case_from_dict` from its tables and analysed by
``case.method.analyze``, the path of ``wingflutter solve``. Its row holds the
:data:`~wingflutter.campaign.runner.RESULT_COLUMNS`, then

* ``required_damping_speed`` [m/s TAS] when the base case sets ``aero.required_damping``: the first
  speed at which a mode's damping g rises above g_req (NaN: none in the sweep's speeds);
* when the base case has an ``[envelope]``, the clearance of the design over it
  (:func:`~wingflutter.flutter.envelope.clear_envelope`, the path of ``wingflutter envelope``):
  ``clearance_margin`` [%], the smallest margin 100 (V_crit,EAS / V_D,EAS(H) - 1) over the
  envelope's altitudes (``margin_percent`` of ``envelope.csv``; a lower bound where
  ``clearance_critical`` is ``none``), ``clearance_altitude`` [m] where it occurs,
  ``clearance_critical`` (``flutter``, ``damping``, ``divergence``, or ``none`` when nothing is
  critical in the analysed range; empty for invalid designs) and ``cleared`` (every altitude passes;
  false for invalid designs);
* ``notes``: the notes of the result, then those of the clearance, joined by ``"; "``.

A refused design (or one the analysis cannot handle numerically, or whose clearance is refused,
e.g. a flutter Mach number reaching 1) gets the status ``invalid input: <message>`` and empty
results: one bad design never stops a sweep.
"""

from __future__ import annotations

import math

import numpy as np

from wingflutter.campaign import status as statuses
from wingflutter.core.validate import InputError
from wingflutter.flutter.envelope import clear_envelope
from wingflutter.io.case import case_from_dict

RESULT_COLUMNS = ("flutter_speed", "flutter_frequency_hz", "mechanism", "divergence_speed", "status")
REQUIRED_DAMPING_SPEED = "required_damping_speed"
CLEARANCE_COLUMNS = ("clearance_margin", "clearance_altitude", "clearance_critical", "cleared")
NOTES = "notes"
FLOAT_COLUMNS = ("flutter_speed", "flutter_frequency_hz", "divergence_speed", REQUIRED_DAMPING_SPEED, "clearance_margin",
                 "clearance_altitude")
TEXT_COLUMNS = ("mechanism", "status", "clearance_critical", NOTES)
BOOL_COLUMNS = ("cleared",)
NO_CRITICAL = "none"
"""``clearance_critical`` where no critical speed lies in the analysed range (the margin is then a lower bound)."""


def result_columns(*, required_damping: bool = False, clearance: bool = False) -> tuple[str, ...]:
    """The result columns of a per-design table, in order (module docstring)."""
    return (RESULT_COLUMNS + ((REQUIRED_DAMPING_SPEED,) if required_damping else ())
            + (CLEARANCE_COLUMNS if clearance else ()) + (NOTES,))


def design_status(result, speed_max: float) -> str:
    """Status of one analysed design (:func:`wingflutter.campaign.status.status_codes`): the
    :class:`~wingflutter.flutter.result.FlutterResult` ``result`` in an envelope up to ``speed_max`` [m/s]."""
    code = statuses.status_codes(_nan(result.flutter_speed), _nan(result.divergence_speed), speed_max,
                                 result.unstable_from_zero, result.model.get("converged") is not False)
    return str(statuses.status_names(code))


def _nan(value) -> float:
    return math.nan if value is None else float(value)


def _invalid(names, message: str) -> dict:
    row = {name: math.nan for name in names if name in FLOAT_COLUMNS}
    row.update({name: "" for name in names if name in TEXT_COLUMNS})
    row.update({name: False for name in names if name in BOOL_COLUMNS})
    row["status"] = f"{statuses.INVALID}: {message}"
    return row


def analyse_one(tables: dict, *, required_damping: bool = False, clearance: bool = False) -> dict:
    """The row of one design (module docstring): a dict keyed by :func:`result_columns`.

    Parameters
    ----------
    tables : dict
        The design's case tables.
    required_damping : bool
        Add ``required_damping_speed`` (the base case sets ``aero.required_damping``).
    clearance : bool
        Clear the design over its ``[envelope]`` and add the clearance columns.
    """
    names = result_columns(required_damping=required_damping, clearance=clearance)
    try:
        case = case_from_dict(tables)
        result = case.method.analyze(case.structure, case.aero, case.flow, case.classifier)
        cleared = None if not clearance else clear_envelope(case.structure, aero=case.aero, method=case.method,
                                                            flow=case.flow, envelope=case.envelope,
                                                            classifier=case.classifier)
    except InputError as exc:
        return _invalid(names, " ".join(str(exc).split()))
    except (ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
        message = " ".join(str(exc).split())
        return _invalid(names, f"the analysis failed ({type(exc).__name__}: {message})")
    row = {"flutter_speed": _nan(result.flutter_speed), "flutter_frequency_hz": _nan(result.flutter_frequency_hz),
           "mechanism": str(result.mechanism), "divergence_speed": _nan(result.divergence_speed),
           "status": design_status(result, case.flow.grid.speed_max)}
    notes = list(result.notes)
    if required_damping:
        row[REQUIRED_DAMPING_SPEED] = _nan(result.required_damping_speed)
    if cleared is not None:
        row.update(clearance_cells(cleared))
        notes.extend(cleared.notes)
    row[NOTES] = "; ".join(notes)
    return row


def clearance_cells(clearance) -> dict:
    """The clearance columns of a :class:`~wingflutter.flutter.envelope.Clearance`."""
    smallest = clearance.smallest
    return {"clearance_margin": 100.0 * smallest.margin, "clearance_altitude": float(smallest.altitude),
            "clearance_critical": smallest.critical or NO_CRITICAL, "cleared": bool(clearance.cleared)}


def analyse_designs(definition, start: int, stop: int) -> dict:
    """Result columns of designs ``start <= i < stop`` of ``definition`` analysed one by one: the
    :func:`result_columns` of the sweep, one array each."""
    options = dict(required_damping=definition.required_damping, clearance=definition.clearance)
    rows = [analyse_one(definition.design_table(i), **options) for i in range(start, stop)]
    columns = {}
    for name in result_columns(**options):
        values = [row[name] for row in rows]
        kind = float if name in FLOAT_COLUMNS else bool if name in BOOL_COLUMNS else object
        columns[name] = np.asarray(values, dtype=kind)
    return columns


__all__ = ["BOOL_COLUMNS", "CLEARANCE_COLUMNS", "FLOAT_COLUMNS", "NOTES", "REQUIRED_DAMPING_SPEED", "RESULT_COLUMNS",
           "TEXT_COLUMNS", "analyse_designs", "analyse_one", "clearance_cells", "design_status", "result_columns"]
