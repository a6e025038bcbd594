"""The ``[envelope]`` table of a case file: the flight envelope of ``wingflutter envelope``.

Keys (:data:`ENVELOPE_KEYS`): ``altitudes`` [m] (a list, or ``{start, stop, num}``) or
``altitudes_ft`` [ft]; ``dive_speed_eas`` [m/s] and / or ``dive_mach``, or ``dive_speed_table =
{altitudes = [...], speeds = [...]}`` (with ``dive_mach`` optional); ``margin`` (``"cs25"``,
``"far23"`` or a factor); ``required_damping`` (g_req, default 0). Every value is validated by
:class:`~wingflutter.atmosphere.envelope.FlightEnvelope`; errors name the key.
"""

from __future__ import annotations

import numpy as np

from wingflutter.atmosphere import FOOT
from wingflutter.atmosphere.envelope import MARGIN_RULES, DiveSpeedTable, FlightEnvelope
from wingflutter.core.messages import shown
from wingflutter.core.validate import InputError
from wingflutter.io.case import check_keys, number

WHERE = "envelope"
ENVELOPE_KEYS = {
    "altitudes": "H [m]: a list, or {start, stop, num} (num evenly spaced altitudes, ends included)",
    "altitudes_ft": "H [ft], instead of altitudes",
    "dive_speed_eas": "V_D, design dive speed [m/s EAS]",
    "dive_mach": "M_D, design dive Mach number [-], 0 < M_D < 1",
    "dive_speed_table": "{altitudes = [m], speeds = [m/s EAS]}: V_D against altitude, instead of dive_speed_eas",
    "margin": f"{' | '.join(repr(k) for k in MARGIN_RULES)} (factors {', '.join(f'{v:g}' for v in MARGIN_RULES.values())} "
              "on V_D, EAS) or a factor from 1 to 3 (default \"cs25\")",
    "required_damping": "g_req [-]: a mode whose damping g rises above it fails as flutter does (default 0, e.g. -0.03)",
}
RANGE_KEYS = ("start", "stop", "num")
TABLE_KEYS = ("altitudes", "speeds")
MAX_ALTITUDES = 1000
"""Most altitudes of one envelope: each is a matched-point flutter solution (a second or more for a wing)."""


def envelope_from_table(table: dict) -> FlightEnvelope:
    """Validate an ``[envelope]`` table and build its :class:`FlightEnvelope`."""
    check_keys(table, ENVELOPE_KEYS, WHERE)
    present = [k for k in ("altitudes", "altitudes_ft") if k in table]
    if len(present) != 1:
        raise InputError("give one of envelope.altitudes [m] or envelope.altitudes_ft [ft]"
                         + ("" if not present else f", got both"))
    key = present[0]
    heights = _altitudes(table[key], f"{WHERE}.{key}") * (FOOT if key == "altitudes_ft" else 1.0)
    options = {name: number(table, name, WHERE) for name in ("dive_speed_eas", "dive_mach", "required_damping")
               if name in table}
    if "dive_speed_table" in table:
        options["dive_speed_table"] = _dive_table(table["dive_speed_table"])
    if "margin" in table:
        margin = table["margin"]
        options["margin"] = margin if isinstance(margin, str) else number(table, "margin", WHERE)
    try:
        return FlightEnvelope(altitudes=tuple(float(h) for h in heights), **options)
    except InputError as exc:
        raise InputError(_keyed(str(exc), key)) from None


def _keyed(message: str, altitude_key: str) -> str:
    """The envelope's message with its key as a case-file key (``envelope.dive_mach ...``), or under ``[envelope]``."""
    if message.startswith("altitudes "):
        message = altitude_key + message[len("altitudes"):]
    first = message.split(" ", 1)[0].split(".", 1)[0]
    return f"{WHERE}.{message}" if first in ENVELOPE_KEYS else f"[{WHERE}] {message}"


def _altitudes(value, where: str) -> np.ndarray:
    if isinstance(value, dict):
        check_keys(value, RANGE_KEYS, where)
        missing = [k for k in RANGE_KEYS if k not in value]
        if missing:
            raise InputError(f"{where} needs start, stop and num; missing {', '.join(missing)}")
        count = value["num"]
        if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= MAX_ALTITUDES:
            raise InputError(f"{where}.num must be a whole number from 1 to {MAX_ALTITUDES}, got {shown(count)}")
        start, stop = number(value, "start", where), number(value, "stop", where)
        return np.linspace(start, stop, count)
    values = _numbers(value, where)
    if not 1 <= len(values) <= MAX_ALTITUDES:
        raise InputError(f"{where} must hold 1 to {MAX_ALTITUDES} altitudes, got {len(values)}")
    return np.asarray(values, dtype=float)


def _numbers(value, where: str) -> list[float]:
    if not isinstance(value, list):
        raise InputError(f"{where} must be a list of numbers, got {shown(value)}")
    # number() names its value f"{table}.{key}": here the table is the list and the key its index.
    return [number({f"{i}": item}, f"{i}", where) for i, item in enumerate(value)]


def _dive_table(value) -> DiveSpeedTable:
    where = f"{WHERE}.dive_speed_table"
    if not isinstance(value, dict):
        raise InputError(f"{where} must be a table {{altitudes = [...], speeds = [...]}}, got {shown(value)}")
    check_keys(value, TABLE_KEYS, where)
    missing = [k for k in TABLE_KEYS if k not in value]
    if missing:
        raise InputError(f"{where} needs altitudes and speeds; missing {', '.join(missing)}")
    return DiveSpeedTable(altitudes=tuple(_numbers(value["altitudes"], f"{where}.altitudes")),
                          speeds=tuple(_numbers(value["speeds"], f"{where}.speeds")))


__all__ = ["ENVELOPE_KEYS", "MAX_ALTITUDES", "envelope_from_table"]
