"""What the automatic map of a sweep shows: its two keys, their labels, units and scales, and its title.

A sweep whose base case has an ``[envelope]`` has a second map, of the smallest clearance margin
(:func:`clearance_spec`). The maps are drawn over the first two numeric swept keys that take at least two distinct values;
any further swept key is held at its middle value (:func:`wingflutter.plotting.maps.middle_values`,
named in the map's title). Labels and units come from the case-key tables
(:mod:`wingflutter.io.key_labels`); a key swept as a ``scale = "log"`` range or sample set is drawn
on a log axis. The title names the model and the parameters the sweep keeps fixed.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from wingflutter.campaign.flight_keys import ENVELOPE_PLACEHOLDERS
from wingflutter.campaign.sweep_def import SweepDefinition, _flatten
from wingflutter.io.envelope_case import envelope_from_table
from wingflutter.io.key_labels import KEY_TABLES, key_label


@dataclass(frozen=True)
class MapSpec:
    """Inputs of :func:`wingflutter.plotting.maps.plot_flutter_map` for a sweep.

    Attributes
    ----------
    x, y : str
        The mapped keys.
    labels : dict
        Axis label (name, symbol, unit) of every swept key.
    scales : dict
        ``"log"`` or ``"linear"`` per swept numeric key.
    title : str
        Model and fixed parameters.
    quantity : str
        The coloured column: ``"flutter_speed"`` or ``"clearance_margin"``.
    threshold : float or None
        The required clearance margin [%] (``clearance_margin`` maps whose ``envelope.margin`` is not swept).
    """

    x: str
    y: str
    labels: dict
    scales: dict
    title: str
    quantity: str = "flutter_speed"
    threshold: float | None = None


def map_columns(definition: SweepDefinition, spec: MapSpec) -> list[str]:
    """The columns of the results table a map of ``spec`` reads: the swept keys (the axes, panels and the keys held
    at their middle value), the status and the quantity (with the clearance marks' columns)."""
    quantity = ["flutter_speed", "status"]
    if spec.quantity == "clearance_margin":
        quantity += ["clearance_margin", "clearance_critical", "cleared"]
    return [*definition.keys, *quantity]


def held_values(definition: SweepDefinition, spec: MapSpec) -> dict:
    """The value each further numeric swept key is held at on the map: the middle of its distinct values (the
    lower of two middles), as :func:`wingflutter.plotting.maps.middle_values` finds it in the whole table; only
    the designs that hold these values are read for the map."""
    held = {}
    for key in definition.numeric_keys:
        if key in (spec.x, spec.y):
            continue
        for axis in definition.axes:
            if key in axis.keys:
                values = np.unique(axis.values[:, axis.keys.index(key)].astype(float))
                if values.size > 1:
                    held[key] = float(values[(values.size - 1) // 2])
    return held


def distinct_values(definition: SweepDefinition, key: str) -> int:
    """Number of distinct values of swept ``key`` (a list such as [0.5, 0.5] spans no map axis)."""
    for axis in definition.axes:
        if key in axis.keys:
            return int(np.unique(axis.values[:, axis.keys.index(key)].astype(float)).size)
    return 0


def map_keys(definition: SweepDefinition) -> tuple[str, str] | None:
    """(x, y): the first two numeric swept keys with at least two distinct values, else None."""
    keys = [k for k in definition.numeric_keys if distinct_values(definition, k) >= 2]
    return (keys[0], keys[1]) if len(keys) >= 2 else None


def key_scale(definition: SweepDefinition, key: str) -> str:
    """``"log"`` for a key swept with ``scale = "log"``, else ``"linear"``."""
    spec = _flatten(definition.raw.get("sweep", {})).get(key)
    return "log" if isinstance(spec, dict) and spec.get("scale") == "log" else "linear"


def map_spec(definition: SweepDefinition) -> MapSpec | None:
    """The :class:`MapSpec` of a sweep, or None when fewer than two keys span an axis."""
    keys = map_keys(definition)
    if keys is None:
        return None
    return MapSpec(
        x=keys[0], y=keys[1],
        labels={k: key_label(k).axis_label for k in definition.keys},
        scales={k: key_scale(definition, k) for k in definition.numeric_keys},
        title=f"{model_text(definition)}; fixed: {fixed_text(definition)}",
    )


def clearance_spec(definition: SweepDefinition) -> MapSpec | None:
    """The :class:`MapSpec` of the clearance-margin map of a sweep with an ``[envelope]``, or None
    (no envelope, or fewer than two keys span an axis). The required margin is the threshold of
    the colours unless ``envelope.margin`` is swept (then it differs between designs)."""
    spec = map_spec(definition)
    if spec is None or not definition.clearance:
        return None
    table = dict(definition.base["envelope"])
    table.update({key.split(".", 1)[1]: ENVELOPE_PLACEHOLDERS[key.split(".", 1)[1]] for key in definition.keys
                  if key.startswith("envelope.")})
    envelope = envelope_from_table(table)
    swept = "envelope.margin" in definition.keys
    heights = envelope.altitudes
    span = f"H = {heights[0]:,.0f} m" if len(heights) == 1 else \
        f"H = {heights[0]:,.0f} to {heights[-1]:,.0f} m ({len(heights)} altitudes)"
    rule = "margin swept" if swept else f"required {envelope.margin_label}"
    title = f"smallest clearance margin over {span}, {rule}; {aero_text(definition)}; fixed: {fixed_text(definition, envelope=True)}"
    return replace(spec, title=title, quantity="clearance_margin",
                   threshold=None if swept else 100.0 * (envelope.margin - 1.0))


def model_text(definition: SweepDefinition) -> str:
    """The mapped quantity and the aerodynamic model (and method) of the sweep's base case."""
    return f"flutter speed, {aero_text(definition)}"


def aero_text(definition: SweepDefinition) -> str:
    """The aerodynamic model (and method) of the sweep's base case."""
    method = definition.base.get("aero", {}).get("method")
    return (f"{definition.model} aerodynamics{' with apparent mass' if definition.apparent_mass else ''}"
            f"{f' (method {method})' if method else ''}")


def fixed_text(definition: SweepDefinition, envelope: bool = False) -> str:
    """``symbol = value unit`` of every documented scalar key of the base case that is not swept
    (with ``envelope``, those of ``[envelope]`` too, but its margin, which the clearance title names)."""
    parts = []
    for table, content in definition.base.items():
        if table == "aero" or not isinstance(content, dict) or (table == "envelope" and not envelope):
            continue
        for name, value in content.items():
            key = f"{table}.{name}"
            if (name not in KEY_TABLES.get(table, {}) or key in definition.keys or isinstance(value, (dict, list, bool))
                    or key.startswith("flow.speed_") or key == "envelope.margin"):
                continue
            label = key_label(key)
            unit = "" if label.unit in ("", "-") else f" {label.unit}"
            shown = f"{value:.4g}" if isinstance(value, (int, float)) else str(value)
            parts.append(f"{label.symbol or label.name} = {shown}{unit}")
    flow = definition.base.get("flow", {})
    if "speed_max" in flow:
        parts.append(f"U up to {flow['speed_max']:g} m/s")
    return ", ".join(parts)


__all__ = ["MapSpec", "clearance_spec", "distinct_values", "held_values", "key_scale", "map_columns", "map_keys", "map_spec"]
