r"""Planform-parameterised designs: the ``[planform_section]`` base of a sweep as arrays.

The seed paper screens an aspect-ratio / stiffness design space with one typical section per
wing (Section 3.3). Per design, :func:`wingflutter.io.planform_case.section_from_planform_table`
resolves the planform from its inputs and applies

.. math::

    m = \frac{(W/S)\, S}{2 b}, \qquad b_s = \frac{\bar c}{2}, \qquad I_\alpha = m\, r^2 b_s^2,

    \text{cantilever: } k_h = m \left[(\beta_1 L)^2 \sqrt{\tfrac{EI}{m L^4}}\right]^2, \quad
    k_\alpha = I_\alpha \left[\tfrac{\pi}{2} \sqrt{\tfrac{GJ}{I_\alpha L^2}}\right]^2; \qquad
    \text{paper: } k_h = \frac{3 EI}{L^3}, \quad k_\alpha = \frac{GJ}{L},

with ``W/S`` [kg/m^2], ``S`` [m^2], the semi-span ``b = L`` [m], the MAC ``c_bar`` [m], ``r^2`` [-],
``EI`` [N m^2], ``GJ`` [N m^2/rad], ``beta_1 L = 1.8751`` (:mod:`wingflutter.structure.stiffness`).
:func:`sections_from_wing_arrays` is the same conversion on arrays of designs (the same
operations in the same order, so it equals the scalar one to round-off).

The planform itself (area, semi-span and MAC from any sufficient, cross-checked set of inputs)
is resolved by the scalar :func:`wingflutter.geometry.planform_from_dict` once per *distinct*
set of geometric inputs in a chunk (:func:`resolve_geometry`): an aspect-ratio x stiffness
grid has as many distinct planforms as aspect ratios and planform kinds, so this costs nothing
next to the boundary; only random or Latin-hypercube geometric keys make it one call per design.
"""

from __future__ import annotations

import numpy as np

from wingflutter.core.validate import InputError
from wingflutter.geometry import planform_from_dict
from wingflutter.io.planform_case import (GEOMETRY_KEYS, PLANFORM_KINDS, PROPERTY_KEYS, WHERE, check_table,
                                          mapping_name, planform_kind)
from wingflutter.structure.from_wing import PAPER_RADIUS_OF_GYRATION_SQUARED
from wingflutter.structure.stiffness import cantilever_frequencies, paper_springs

PLANFORM_KEY = f"{WHERE}.planform"
SWEEPABLE = (PLANFORM_KEY,) + tuple(f"{WHERE}.{k}" for k in (*GEOMETRY_KEYS, *PROPERTY_KEYS))


def sections_from_wing_arrays(*, wing_loading, area, semi_span, mean_aerodynamic_chord, bending_stiffness,
                              torsional_stiffness, mapping="cantilever",
                              radius_of_gyration_squared=PAPER_RADIUS_OF_GYRATION_SQUARED) -> dict:
    """Typical-section fields of many wings at once (no validation; invalid inputs give NaN).

    Parameters
    ----------
    wing_loading : array_like
        W/S [kg/m^2].
    area : array_like
        S [m^2], whole wing.
    semi_span : array_like
        b [m], also the cantilever length L.
    mean_aerodynamic_chord : array_like
        c_bar [m].
    bending_stiffness, torsional_stiffness : array_like
        EI [N m^2], GJ [N m^2/rad].
    mapping : {"cantilever", "paper"}
    radius_of_gyration_squared : array_like
        r^2 [-] about the elastic axis.

    Returns
    -------
    dict
        ``semichord`` [m], ``mass_per_span`` [kg/m], ``pitch_inertia`` [kg m^2/m],
        ``plunge_stiffness`` [N/m^2], ``pitch_stiffness`` [N m/(rad m)], broadcast arrays.
    """
    wl, s, b, mac, ei, gj, r2 = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (
        wing_loading, area, semi_span, mean_aerodynamic_chord, bending_stiffness, torsional_stiffness,
        radius_of_gyration_squared)))
    with np.errstate(all="ignore"):
        m = wl * s / (2.0 * b)
        semichord = 0.5 * mac
        inertia = m * r2 * semichord**2
        if mapping == "cantilever":
            w_h, w_a = cantilever_frequencies(ei, gj, m, inertia, b)
            k_h, k_a = m * w_h**2, inertia * w_a**2
        elif mapping == "paper":
            k_h, k_a = paper_springs(ei, gj, b)
        else:
            raise ValueError(f"mapping must be 'cantilever' or 'paper', got {mapping!r}")
    return {"semichord": semichord, "mass_per_span": m, "pitch_inertia": inertia, "plunge_stiffness": k_h,
            "pitch_stiffness": k_a}


def _scalar(value):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"not a number: {value!r}")
    return float(value)


def resolve_geometry(kinds: np.ndarray, inputs: dict, table: dict):
    """Area [m^2], semi-span [m] and MAC [m] of each design's planform, NaN where it is refused.

    Parameters
    ----------
    kinds : object ndarray (n,)
        Planform kind per design.
    inputs : dict
        Top-level geometric inputs of ``[planform_section]`` present in the design, one float
        array (n,) per key.
    table : dict
        The base ``[planform_section]`` table (for the per-kind sub-tables).
    """
    n = kinds.shape[0]
    area, span, mac = (np.full(n, np.nan) for _ in range(3))
    names = list(inputs)
    stacked = np.stack([inputs[k] for k in names], axis=1) if names else np.zeros((n, 0))
    for kind in dict.fromkeys(kinds.tolist()):
        rows = np.flatnonzero(kinds == kind)
        if kind not in PLANFORM_KINDS:
            continue
        try:
            sub = {k: _scalar(v) for k, v in table.get(kind, {}).items()}
        except InputError:
            continue
        unique, inverse = np.unique(stacked[rows], axis=0, return_inverse=True)
        values = np.full((unique.shape[0], 3), np.nan)
        for j, row in enumerate(unique):
            try:
                planform = planform_from_dict(kind, **dict(zip(names, row.tolist())), **sub)
            except (InputError, ArithmeticError, ValueError):
                continue
            values[j] = planform.area, planform.semi_span, planform.mean_aerodynamic_chord
        picked = values[inverse.reshape(-1)]
        area[rows], span[rows], mac[rows] = picked[:, 0], picked[:, 1], picked[:, 2]
    return area, span, mac


def planform_section_fields(table: dict, swept: dict, n: int, get) -> tuple[dict, np.ndarray]:
    """Section arrays of the designs of a ``[planform_section]`` sweep, and their invalid mask.

    ``get(table, name, default)`` returns the swept or base value of a key as an array (n,) or
    None (see :func:`wingflutter.campaign.sweep_def.design_arrays`). The mask mirrors the checks
    of the scalar path (planform resolution, :func:`~wingflutter.structure.from_wing.section_from_wing`,
    :class:`~wingflutter.structure.section.TypicalSection`); the messages come from that path.
    """
    kinds = swept.get(PLANFORM_KEY)
    if kinds is None:
        kinds = np.full(n, table.get("planform"), dtype=object)
    geometric = {k: get(WHERE, k) for k in GEOMETRY_KEYS if f"{WHERE}.{k}" in swept or k in table}
    area, span, mac = resolve_geometry(kinds, geometric, table)
    wl, ei, gj = get(WHERE, "wing_loading"), get(WHERE, "bending_stiffness"), get(WHERE, "torsional_stiffness")
    r2 = get(WHERE, "radius_of_gyration_squared", PAPER_RADIUS_OF_GYRATION_SQUARED)
    mapping = table.get("mapping", "cantilever")
    fields = sections_from_wing_arrays(wing_loading=wl, area=area, semi_span=span, mean_aerodynamic_chord=mac,
                                       bending_stiffness=ei, torsional_stiffness=gj, mapping=mapping,
                                       radius_of_gyration_squared=r2)
    a, x_a = get(WHERE, "elastic_axis"), get(WHERE, "cg_offset")
    with np.errstate(all="ignore"):
        bad = ~(wl > 0) | ~(r2 > 0) | ~(ei > 0) | ~(gj > 0) | ~np.isfinite(mac)
        bad |= ~(fields["semichord"] > 0) | ~(fields["mass_per_span"] > 0) | ~(fields["pitch_inertia"] > 0)
        bad |= ~(fields["plunge_stiffness"] >= 0) | ~(fields["pitch_stiffness"] > 0)
        bad |= ~(a > -1) | ~(a < 1) | ~np.isfinite(x_a)
        bad |= ~(fields["pitch_inertia"] / (fields["mass_per_span"] * fields["semichord"] ** 2) > x_a**2)
        for v in (wl, r2, ei, gj, a, x_a, *fields.values()):
            bad |= ~np.isfinite(v)
    return {**fields, "elastic_axis": a, "cg_offset": x_a}, bad


def planform_axis(key: str, values: list) -> np.ndarray:
    """The planform kinds of a string-list axis, as an object array."""
    if key != PLANFORM_KEY:
        raise InputError(f"sweep.{key}: string values are allowed only for {PLANFORM_KEY}; {key} takes numbers, "
                         f"got {values!r}")
    if not values:
        raise InputError(f"sweep.{key} must list at least one planform, got []")
    for v in values:
        if not isinstance(v, str) or v not in PLANFORM_KINDS:
            raise InputError(f"sweep.{key} must list planform names ({', '.join(PLANFORM_KINDS)}), got {v!r}")
    if len(set(values)) != len(values):
        raise InputError(f"sweep.{key} lists a planform twice: {values!r}")
    return np.asarray(values, dtype=object)


def check_planform_template(base: dict, keys) -> None:
    """Key-set checks of a ``[planform_section]`` sweep before any design is computed."""
    table = base.get(WHERE)
    stray = [k for k in keys if k.startswith("section.")]
    if stray:
        raise InputError(f"sweep key {stray[0]!r} applies to a [section] base; this sweep's base case is "
                         f"[{WHERE}]: sweep {WHERE}.* keys instead")
    if "section" in base:
        raise InputError(f"give [section] or [{WHERE}] in the base case, not both")
    if not isinstance(table, dict):
        raise InputError(f"[{WHERE}] must be a table, got {table!r}")
    template = dict(table)
    for key in keys:
        if key.startswith(f"{WHERE}."):
            name = key.split(".", 1)[1]
            template[name] = PLANFORM_KINDS[0] if key == PLANFORM_KEY else 1.0
    try:
        check_table(template)
        planform_kind(template)
        mapping_name(template)
    except InputError as exc:
        raise InputError(f"base case: {exc}") from None
