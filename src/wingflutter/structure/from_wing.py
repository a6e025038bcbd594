r"""Typical-section properties of a wing from its loading and planform (seed paper Section 3.3, Table 3).

The seed paper turns a wing into one representative section per unit span:

.. math::

    m = \frac{(W/S)\, S}{2 b}, \qquad
    I_\alpha = m\, r^2 \left(\frac{\bar c}{2}\right)^2, \qquad
    b_s = \frac{\bar c}{2},

with the wing loading ``W/S`` [kg/m^2] (a mass per area, as the paper states it), the whole-wing
area ``S`` [m^2], the semi-span ``b`` [m], the mean aerodynamic chord ``c_bar`` [m], the squared
radius of gyration about the elastic axis in semichords ``r^2`` [-] and the section's semichord
``b_s`` [m]. ``m`` [kg/m] is the wing's mass spread uniformly over its span ``2 b``. Table 3 uses
``r^2 = 0.25``: ``I_alpha = m (c_bar / 2)^2 * 0.25`` gives 19.0, 76.4 and 39.9 kg m^2/m from its
stated masses and chords. The elastic axis ``a`` and static unbalance ``x_alpha`` [semichords]
are given; the springs come from a stiffness strategy of :mod:`wingflutter.structure.stiffness`,
with the semi-span as the cantilever length.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from wingflutter.core.validate import InputError, finite_array, positive
from wingflutter.geometry import Planform, planform_from_dict
from wingflutter.structure.section import TypicalSection
from wingflutter.structure.stiffness import Flexible, Rigid

__all__ = [
    "PAPER_RADIUS_OF_GYRATION_SQUARED",
    "mass_per_span_from_loading",
    "pitch_inertia_from_chord",
    "section_from_planform",
    "section_from_wing",
]

#: r^2 about the elastic axis in semichords implied by the seed paper's Table 3 [-].
PAPER_RADIUS_OF_GYRATION_SQUARED = 0.25


def _positive_array(name: str, value) -> np.ndarray:
    arr = finite_array(name, value)
    if np.any(arr <= 0.0):
        raise InputError(f"{name} must be positive, got {value!r}")
    return arr


def mass_per_span_from_loading(wing_loading, area, semi_span):
    """Mass per unit span ``m = (W/S) S / (2 b)`` [kg/m].

    Parameters
    ----------
    wing_loading : array_like
        W/S [kg/m^2], wing mass per planform area.
    area : array_like
        S [m^2], whole-wing area.
    semi_span : array_like
        b [m], root-to-tip length.

    Returns
    -------
    ndarray or float
        m [kg/m], broadcast over the inputs (a float for scalar inputs).
    """
    out = _positive_array("wing_loading", wing_loading) * _positive_array("area", area) / (2.0 * _positive_array("semi_span", semi_span))
    return float(out) if out.ndim == 0 else out


def pitch_inertia_from_chord(mass_per_span, mean_aerodynamic_chord, radius_of_gyration_squared=PAPER_RADIUS_OF_GYRATION_SQUARED):
    """Pitch inertia about the elastic axis ``I_alpha = m r^2 (c_bar / 2)^2`` [kg m^2/m].

    Parameters
    ----------
    mass_per_span : array_like
        m [kg/m].
    mean_aerodynamic_chord : array_like
        c_bar [m]; its half is the section's semichord.
    radius_of_gyration_squared : array_like
        r^2 [-] about the elastic axis in semichords, default 0.25 (the seed paper's Table 3).

    Returns
    -------
    ndarray or float
        I_alpha [kg m^2/m], broadcast over the inputs.
    """
    m = _positive_array("mass_per_span", mass_per_span)
    semichord = 0.5 * _positive_array("mean_aerodynamic_chord", mean_aerodynamic_chord)
    out = m * _positive_array("radius_of_gyration_squared", radius_of_gyration_squared) * semichord**2
    return float(out) if out.ndim == 0 else out


def section_from_wing(
    *,
    wing_loading: float,
    area: float,
    semi_span: float,
    mean_aerodynamic_chord: float,
    elastic_axis: float,
    cg_offset: float,
    stiffness: Rigid | Flexible,
    radius_of_gyration_squared: float = PAPER_RADIUS_OF_GYRATION_SQUARED,
) -> TypicalSection:
    """Typical section of a wing from its loading, area, semi-span and MAC.

    Parameters
    ----------
    wing_loading : float
        W/S [kg/m^2].
    area : float
        S [m^2], whole wing.
    semi_span : float
        b [m]; also the cantilever length of a :class:`~wingflutter.structure.stiffness.Flexible`
        stiffness that has no length of its own.
    mean_aerodynamic_chord : float
        c_bar [m]; the section's semichord is ``c_bar / 2``.
    elastic_axis : float
        a [-], semichords aft of mid-chord.
    cg_offset : float
        x_alpha [-], semichords aft of the elastic axis.
    stiffness : Rigid or Flexible
        Spring strategy.
    radius_of_gyration_squared : float
        r^2 [-] about the elastic axis, default 0.25 (Table 3).

    Returns
    -------
    TypicalSection
    """
    if not isinstance(stiffness, (Rigid, Flexible)):
        raise InputError(f"stiffness must be Rigid(...) or Flexible(...), got {stiffness!r}")
    b = positive("semi_span", semi_span)
    m = mass_per_span_from_loading(wing_loading, area, b)
    i_alpha = pitch_inertia_from_chord(m, mean_aerodynamic_chord, radius_of_gyration_squared)
    length = None if getattr(stiffness, "length", None) is not None else b
    k_h, k_alpha = stiffness.stiffnesses(mass_per_span=m, pitch_inertia=i_alpha, length=length)
    return TypicalSection(
        semichord=0.5 * positive("mean_aerodynamic_chord", mean_aerodynamic_chord),
        mass_per_span=m,
        pitch_inertia=i_alpha,
        elastic_axis=elastic_axis,
        cg_offset=cg_offset,
        plunge_stiffness=k_h,
        pitch_stiffness=k_alpha,
    )


def section_from_planform(
    planform: Planform | Mapping,
    *,
    wing_loading: float,
    elastic_axis: float,
    cg_offset: float,
    stiffness: Rigid | Flexible,
    radius_of_gyration_squared: float = PAPER_RADIUS_OF_GYRATION_SQUARED,
) -> TypicalSection:
    """Typical section of a wing whose area, semi-span and MAC come from its planform.

    Parameters
    ----------
    planform : Planform or mapping
        A planform of :mod:`wingflutter.geometry`, or its inputs as a mapping with a ``"kind"``
        key (e.g. ``{"kind": "trapezoidal", "semi_span": 7.95, "root_chord": 2.833,
        "tip_chord": 0.895}``), built by :func:`~wingflutter.geometry.planform_from_dict`, which
        cross-checks redundant inputs (area, aspect ratio, MAC) within 0.5 %.
    wing_loading, elastic_axis, cg_offset, stiffness, radius_of_gyration_squared
        As in :func:`section_from_wing`.

    Returns
    -------
    TypicalSection

    Raises
    ------
    InputError
        If redundant planform inputs disagree (the message shows the given and the computed
        value), or any input is invalid.
    """
    if isinstance(planform, Mapping):
        inputs = dict(planform)
        if "kind" not in inputs:
            raise InputError(f"planform inputs need a 'kind' key, got keys {sorted(inputs)!r}")
        planform = planform_from_dict(inputs.pop("kind"), **inputs)
    if not isinstance(planform, Planform):
        raise InputError(f"planform must be a Planform or a mapping of its inputs, got {planform!r}")
    return section_from_wing(
        wing_loading=wing_loading,
        area=planform.area,
        semi_span=planform.semi_span,
        mean_aerodynamic_chord=planform.mean_aerodynamic_chord,
        elastic_axis=elastic_axis,
        cg_offset=cg_offset,
        stiffness=stiffness,
        radius_of_gyration_squared=radius_of_gyration_squared,
    )
