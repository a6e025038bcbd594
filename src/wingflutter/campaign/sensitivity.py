"""Sensitivities of the exact flutter and divergence speeds to any case key, at one design.

The flutter speed is a root :math:`W_F = U_F^2` of the boundary quadratic :math:`Q(W; p)` of
:mod:`wingflutter.numerics.hurwitz` (the Hurwitz determinant over :math:`U^2`, or the discriminant
for the steady model). Implicit differentiation of :math:`Q(W_F(p); p) = 0` gives

.. math::

    \\frac{dU_F}{dp} = -\\frac{1}{2 U_F}\\,\\frac{\\partial Q/\\partial p}{\\partial Q/\\partial W},
    \\qquad \\frac{\\partial Q}{\\partial W} = 2 q_2 W_F + q_1,

and likewise for divergence with :math:`a_0(W) = d_0 + d_2 W + d_4 W^2`. The partial derivative
:math:`\\partial Q/\\partial p` is taken by complex step, :math:`\\mathrm{Im}\\,Q(W_F; p + ih)/h`
with :math:`h = 10^{-30} |p|` (Squire & Trapp, SIAM Rev. 40, 1998): exact to round-off, with no
subtractive cancellation. Units: [m/s] per unit of the key (``section.mass_ratio`` [-],
``section.semichord`` [m], ...).
"""

from __future__ import annotations

import math

import numpy as np

from wingflutter.core.validate import InputError
from wingflutter.campaign.batch import section_matrices, solve_batch
from wingflutter.campaign.sweep_def import SWEEPABLE, design_tables
from wingflutter.io.case import case_from_dict, uses_flight_conditions
from wingflutter.numerics.hurwitz import boundary_quadratic, quartic

STEP = 1e-30
# The exact boundary is the closed form of a 2-DOF section: the keys of a [section] case.
SENSITIVITY_KEYS = tuple(k for k in SWEEPABLE if k.split(".", 1)[0] in ("section", "flow", "aero"))


def _value(tables: dict, table: str, name: str, default=None):
    return tables.get(table, {}).get(name, default)


def dimensional_inputs(tables: dict) -> dict:
    """Keyword inputs of :func:`solve_batch` from case tables, complex values allowed.

    The conversions of :func:`wingflutter.io.case.section_from_table`: ``m = mu pi rho b^2``,
    ``I_alpha = r^2 m b^2``, ``k_h = m omega_h^2``, ``k_alpha = I_alpha omega_alpha^2``.
    """
    rho = _value(tables, "flow", "density", 1.225)
    b = _value(tables, "section", "semichord")
    mu = _value(tables, "section", "mass_ratio")
    m = mu * math.pi * rho * b**2 if mu is not None else _value(tables, "section", "mass_per_span")
    r2 = _value(tables, "section", "radius_of_gyration_squared")
    inertia = r2 * m * b**2 if r2 is not None else _value(tables, "section", "pitch_inertia")
    kh, ka = _value(tables, "section", "plunge_stiffness"), _value(tables, "section", "pitch_stiffness")
    if kh is None:
        w_a = _value(tables, "section", "pitch_frequency")
        w_h = _value(tables, "section", "plunge_frequency")
        if w_h is None:
            w_h = _value(tables, "section", "frequency_ratio") * w_a
        kh, ka = m * w_h**2, inertia * w_a**2
    return dict(semichord=b, mass_per_span=m, pitch_inertia=inertia, elastic_axis=_value(tables, "section", "elastic_axis"),
                cg_offset=_value(tables, "section", "cg_offset"), plunge_stiffness=kh, pitch_stiffness=ka, density=rho,
                lift_slope=_value(tables, "aero", "lift_slope", 2.0 * math.pi))


def _model(case) -> tuple[str, bool]:
    """The model name and apparent-mass flag of a case, its [aero] defaults applied (io.case)."""
    return case.aero.name, bool(getattr(case.aero, "apparent_mass", False))


def _perturbed(tables: dict, key: str):
    table, name = key.split(".", 1)
    value = tables.get(table, {}).get(name)
    if value is None:
        raise InputError(f"sensitivity to '{key}': the case does not set {key}")
    h = STEP * max(abs(float(value)), 1.0)
    return design_tables(tables, {key: complex(value, h)}), h


def _derivative(tables: dict, key: str, which: str) -> float:
    if key not in SENSITIVITY_KEYS:
        raise InputError(f"unknown key '{key}' for a sensitivity (the keys of a [section] case); valid keys: "
                         f"{', '.join(SENSITIVITY_KEYS)}")
    case = case_from_dict(tables)
    conditions = uses_flight_conditions(tables, (key,))
    if conditions:
        raise InputError(f"sensitivities use the density and lift slope of the tables; {', '.join(conditions)} "
                         "is not supported here: give flow.density, incompressible")
    if case.structure.structural_damping:
        raise InputError("sensitivities use the exact boundary of an undamped section (real springs); "
                         "structure.damping is not supported here: give 0 or leave it out")
    model, apparent_mass = _model(case)
    if model not in ("steady", "quasi-steady"):
        raise InputError(f"sensitivities need the exact boundary: aero.model must be steady or quasi-steady, got {model!r}")
    grid = case.flow.grid
    res = solve_batch(**dimensional_inputs(tables), speed_min=grid.speed_min, speed_max=grid.speed_max, model=model,
                      apparent_mass=apparent_mass, mechanism=False)
    speed = float(res.flutter_speed[0] if which == "flutter" else res.divergence_speed[0])
    if not math.isfinite(speed) or speed <= 0.0:
        raise InputError(f"d({which} speed)/d({key}): the design has no {which} speed at which to differentiate"
                         + (" (unstable from U -> 0+)" if speed == 0.0 else ""))
    w = speed * speed
    nominal = quartic(*section_matrices(**dimensional_inputs(tables), model=model, apparent_mass=apparent_mass))
    complex_tables, h = _perturbed(tables, key)
    shifted = quartic(*section_matrices(**dimensional_inputs(complex_tables), model=model, apparent_mass=apparent_mass))
    if which == "flutter":
        _, q1, q2 = boundary_quadratic(nominal)
        s0, s1, s2 = boundary_quadratic(shifted)
        d_param = (s0 + w * (s1 + w * s2)).imag / h
        d_w = 2.0 * q2 * w + q1
    else:
        d_param = (shifted.d0 + w * (shifted.d2 + w * shifted.d4)).imag / h
        d_w = nominal.d2 + 2.0 * w * nominal.d4
    return float(np.real(-d_param / d_w / (2.0 * speed))[0])


def flutter_speed_sensitivity(tables: dict, key: str) -> float:
    """d(U_F)/d(key) [m/s per unit of the key] at the design described by case ``tables``.

    Parameters
    ----------
    tables : dict
        Case tables (``[section]``, ``[flow]``, ``[aero]``) as parsed from TOML.
    key : str
        Dotted case key, e.g. ``"section.mass_ratio"``; it must be set in ``tables``.
    """
    return _derivative(tables, key, "flutter")


def divergence_speed_sensitivity(tables: dict, key: str) -> float:
    """d(U_D)/d(key) [m/s per unit of the key]; see :func:`flutter_speed_sensitivity`."""
    return _derivative(tables, key, "divergence")
