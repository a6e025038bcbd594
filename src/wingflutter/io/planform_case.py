r"""The ``[planform_section]`` table of a case file: a typical section derived from a wing.

Instead of giving the section directly (``[section]``), a case may describe the wing it stands
for, as the seed paper does (Section 3.3, Table 3); the section follows from
:func:`wingflutter.structure.from_wing.section_from_planform`:

.. math::

    m = \frac{(W/S)\, S}{2 b}, \qquad I_\alpha = m\, r^2 \left(\frac{\bar c}{2}\right)^2, \qquad
    b_s = \frac{\bar c}{2},

with the springs from EI and GJ over the semi-span ``b`` through a stiffness mapping of
:mod:`wingflutter.structure.stiffness` (``cantilever``: :math:`k_h = m\,\omega_h^2`,
:math:`k_\alpha = I_\alpha \omega_\alpha^2` of the first clamped-free modes; ``paper``:
:math:`k_h = 3 EI / b^3`, :math:`k_\alpha = GJ / b`).

Keys of ``[planform_section]`` (:data:`PLANFORM_SECTION_KEYS`):

* ``planform`` = ``"rectangular"`` | ``"trapezoidal"`` | ``"elliptical"``;
* any sufficient subset of the planform inputs ``semi_span`` [m], ``chord`` [m] (rectangular),
  ``root_chord`` [m], ``tip_chord`` [m] (trapezoidal), ``area`` [m^2], ``aspect_ratio`` [-],
  ``taper_ratio`` [-] (trapezoidal), ``mean_aerodynamic_chord`` [m]; redundant inputs are
  cross-checked within 0.5 % (:func:`wingflutter.geometry.planform_from_dict`);
* ``wing_loading`` W/S [kg/m^2], ``elastic_axis`` a and ``cg_offset`` x_alpha [semichords of
  the MAC], ``bending_stiffness`` EI [N m^2], ``torsional_stiffness`` GJ [N m^2/rad];
* ``mapping`` = ``"cantilever"`` (default) | ``"paper"``;
* ``radius_of_gyration_squared`` r^2 [-] about the elastic axis (default 0.25, Table 3).

Inputs that only one kind of planform uses may be put in a sub-table named after it, e.g.
``[planform_section.trapezoidal]`` with ``taper_ratio = 0.316``: it applies when
``planform = "trapezoidal"`` and is ignored otherwise, so one base case serves every planform of
a sweep over ``planform_section.planform``. A key may not be given both in ``[planform_section]``
and in a sub-table.
"""

from __future__ import annotations

import math

from wingflutter.core.validate import InputError, numerical_range
from wingflutter.io.case import (envelope_of, Case, aero_from_table, check_keys, check_tables, flow_from_table, number, suggest,
                                 with_structure_table)
from wingflutter.structure.from_wing import PAPER_RADIUS_OF_GYRATION_SQUARED, section_from_planform
from wingflutter.structure.stiffness import MAPPINGS, Flexible

PLANFORM_KINDS = ("rectangular", "trapezoidal", "elliptical")
GEOMETRY_KEYS = {
    "semi_span": "b, root to tip [m]",
    "chord": "constant chord of a rectangular wing [m]",
    "root_chord": "[m] (trapezoidal, elliptical)",
    "tip_chord": "[m] (trapezoidal)",
    "area": "whole-wing area S [m^2]",
    "aspect_ratio": "(2b)^2 / S [-]",
    "taper_ratio": "tip / root chord [-] (trapezoidal)",
    "mean_aerodynamic_chord": "[m]",
}
PROPERTY_KEYS = {
    "wing_loading": "W/S, wing mass per planform area [kg/m^2]",
    "elastic_axis": "a, elastic axis aft of mid-chord [semichords]",
    "cg_offset": "x_alpha, CG aft of the elastic axis [semichords]",
    "bending_stiffness": "EI [N m^2]",
    "torsional_stiffness": "GJ [N m^2/rad]",
    "radius_of_gyration_squared": "r^2 about the elastic axis [-] (default 0.25)",
}
PLANFORM_SECTION_KEYS = {
    "planform": '"rectangular" | "trapezoidal" | "elliptical"',
    **GEOMETRY_KEYS,
    **PROPERTY_KEYS,
    "mapping": '"cantilever" (default) | "paper"',
    **{kind: f"sub-table of inputs used only when planform = {kind!r}" for kind in PLANFORM_KINDS},
}
REQUIRED = ("planform", "wing_loading", "elastic_axis", "cg_offset", "bending_stiffness", "torsional_stiffness")
WHERE = "planform_section"


def planform_kind(table: dict) -> str:
    """The validated ``planform`` value of a ``[planform_section]`` table."""
    kind = table.get("planform")
    if not isinstance(kind, str) or kind not in PLANFORM_KINDS:
        raise InputError(f"{WHERE}.planform must be one of {', '.join(PLANFORM_KINDS)}, got {kind!r}"
                         f"{suggest(str(kind), PLANFORM_KINDS)}")
    return kind


def mapping_name(table: dict) -> str:
    """The validated ``mapping`` value (default ``"cantilever"``)."""
    mapping = table.get("mapping", "cantilever")
    if not isinstance(mapping, str) or mapping not in MAPPINGS:
        raise InputError(f"{WHERE}.mapping must be one of {', '.join(MAPPINGS)}, got {mapping!r}"
                         f"{suggest(str(mapping), MAPPINGS)}")
    return mapping


def check_table(table) -> None:
    """Key-set checks of a ``[planform_section]`` table (unknown, missing and duplicated keys)."""
    if not isinstance(table, dict):
        raise InputError(f"[{WHERE}] must be a table, got {table!r}")
    check_keys(table, PLANFORM_SECTION_KEYS, WHERE)
    for key in REQUIRED:
        if key not in table:
            raise InputError(f"missing key {WHERE}.{key} ({PLANFORM_SECTION_KEYS[key]})")
    for kind in PLANFORM_KINDS:
        if kind not in table:
            continue
        sub = table[kind]
        if not isinstance(sub, dict):
            raise InputError(f"{WHERE}.{kind} must be a table of {kind} planform inputs, got {sub!r}")
        check_keys(sub, GEOMETRY_KEYS, f"{WHERE}.{kind}")
        for key in sub:
            if key in table:
                raise InputError(f"{WHERE}.{key} is given twice, in [{WHERE}] and in [{WHERE}.{kind}]; keep one")


def geometry_inputs(table: dict, kind: str) -> dict:
    """Planform inputs of ``kind``: the geometric keys of the table plus its ``kind`` sub-table."""
    sub = table.get(kind, {})
    merged = {**{k: v for k, v in table.items() if k in GEOMETRY_KEYS}, **sub}
    return {k: number(merged, k, f"{WHERE}.{kind}" if k in sub else WHERE) for k in merged}


def section_from_planform_table(table: dict):
    """Build a :class:`~wingflutter.structure.section.TypicalSection` from a ``[planform_section]`` table."""
    check_table(table)
    kind = planform_kind(table)
    mapping = mapping_name(table)
    geometry = geometry_inputs(table, kind)
    props = {k: number(table, k, WHERE) for k in PROPERTY_KEYS if k in table}
    try:
        stiffness = Flexible(bending_stiffness=props["bending_stiffness"],
                             torsional_stiffness=props["torsional_stiffness"], mapping=mapping)
        section = section_from_planform(
            {"kind": kind, **geometry}, wing_loading=props["wing_loading"], elastic_axis=props["elastic_axis"],
            cg_offset=props["cg_offset"], stiffness=stiffness,
            radius_of_gyration_squared=props.get("radius_of_gyration_squared", PAPER_RADIUS_OF_GYRATION_SQUARED))
    except InputError as exc:
        raise InputError(f"{WHERE} ({kind}): {exc}") from None
    _check_frequencies(section, props, kind)
    return section


def _check_frequencies(section, props: dict, kind: str) -> None:
    """Refuse a derived section whose frequencies left the floating-point range.

    With EI, GJ > 0 both springs are positive, so :math:`\\omega_h = \\sqrt{k_h/m}` and
    :math:`\\omega_\\alpha = \\sqrt{k_\\alpha/I_\\alpha}` [rad/s] must be finite and positive;
    plain float arithmetic turns a subnormal mass (W/S = 1e-320 kg/m^2) into an infinite
    frequency, or a subnormal spring into a zero one, without any floating-point exception.
    """
    omega_h, omega_a = section.plunge_frequency, section.pitch_frequency
    if all(math.isfinite(w) and w > 0.0 for w in (omega_h, omega_a)):
        return
    given = ", ".join(f"{k} = {props[k]!r}" for k in ("wing_loading", "bending_stiffness", "torsional_stiffness"))
    raise InputError(f"{WHERE} ({kind}): {given} give mass_per_span = {section.mass_per_span:.4g} kg/m, "
                     f"pitch_inertia = {section.pitch_inertia:.4g} kg m^2/m and frequencies omega_h = {omega_h:.4g}, "
                     f"omega_alpha = {omega_a:.4g} rad/s: outside the floating-point range of the analysis")


def planform_case_from_dict(data: dict) -> Case:
    """Validate a case with a ``[planform_section]`` table (instead of ``[section]``) and build it."""
    if "section" in data:
        raise InputError(f"give [section] or [{WHERE}], not both")
    check_tables(data, (WHERE, "flow", "aero", "structure", "envelope"))
    flow = flow_from_table(data.get("flow", {}))
    table = data[WHERE]
    given = ", ".join(f"{k} = {v!r}" for k, v in table.items() if not isinstance(v, (dict, list)))
    with numerical_range(f"[{WHERE}] ({given})"):
        structure = section_from_planform_table(table)
    structure = with_structure_table(structure, data.get("structure", {}))
    aero, method, classifier = aero_from_table(data.get("aero", {}))
    return Case(structure=structure, flow=flow, aero=aero, method=method, classifier=classifier,
                envelope=envelope_of(data), raw=data)
