"""Tests of wingflutter.geometry.planform.

Hand values come from the seed paper's Table 3 (rectangle c = 1.6 m, b = 4.57 m; trapezoid
Cr = 2.833 m, Ct = 0.895 m, b = 7.95 m; ellipse b = 5.165 m, c0 = 1.55 m). Closed forms are
checked against adaptive quadrature to 1e-10 relative: QUADPACK reaches ~1e-15 on these smooth
or piecewise-linear integrands, so 1e-10 only leaves room for round-off.
"""

import dataclasses
import math

import numpy as np
import pytest

from wingflutter.core.validate import InputError
from wingflutter.geometry import (
    PLANFORM_KINDS,
    EllipticalPlanform,
    Inconsistency,
    Planform,
    RectangularPlanform,
    TabulatedPlanform,
    TrapezoidalPlanform,
    check_consistency,
    integrate_planform,
    planform_from_dict,
)

QUAD_RTOL = 1e-10

RECT = RectangularPlanform(semi_span=4.57, chord=1.6)
TRAP = TrapezoidalPlanform(semi_span=7.95, root_chord=2.833, tip_chord=0.895)
ELL = EllipticalPlanform(semi_span=5.165, root_chord=1.55)
TAB = TabulatedPlanform(stations=[0.0, 1.2, 3.0, 6.5], chords=[2.4, 2.4, 1.7, 0.0])

PLANFORMS = {
    "rectangle": RECT,
    "trapezoid": TRAP,
    "untapered trapezoid": TrapezoidalPlanform(semi_span=3.0, root_chord=1.0, tip_chord=1.0),
    "ellipse": ELL,
    "tabulated": TAB,
    "tabulated with cranked tip": TabulatedPlanform(
        stations=[0.0, 0.5, 2.0, 2.1], chords=[1.0, 1.3, 0.4, 0.35]
    ),
}


def _closed_forms(planform):
    return {
        "area": planform.area,
        "aspect_ratio": planform.aspect_ratio,
        "mean_aerodynamic_chord": planform.mean_aerodynamic_chord,
        "spanwise_mac_position": planform.spanwise_mac_position(),
    }


@pytest.mark.parametrize("planform", PLANFORMS.values(), ids=PLANFORMS.keys())
def test_closed_forms_match_quadrature(planform):
    numeric = integrate_planform(planform)
    for name, value in _closed_forms(planform).items():
        assert value == pytest.approx(getattr(numeric, name), rel=QUAD_RTOL), name


@pytest.mark.parametrize("planform", PLANFORMS.values(), ids=PLANFORMS.keys())
def test_general_definitions_hold(planform):
    # AR = (2b)^2 / S and taper = tip / root for every family, whatever its closed forms.
    assert planform.aspect_ratio == pytest.approx(4 * planform.semi_span**2 / planform.area)
    assert planform.taper_ratio == pytest.approx(planform.tip_chord / planform.root_chord)
    assert planform.chord(0.0) == pytest.approx(planform.root_chord, rel=1e-15)
    assert planform.chord(planform.semi_span) == pytest.approx(planform.tip_chord, abs=1e-15)
    assert isinstance(planform, Planform)


def test_chord_laws_against_explicit_formulas():
    y = np.linspace(0.0, RECT.semi_span, 7)
    np.testing.assert_array_equal(RECT.chord(y), np.full(7, 1.6))

    y = np.linspace(0.0, 7.95, 11)
    np.testing.assert_allclose(TRAP.chord(y), 2.833 - (2.833 - 0.895) * y / 7.95, rtol=1e-15)

    y = np.linspace(0.0, 5.165, 11)
    np.testing.assert_allclose(ELL.chord(y), 1.55 * np.sqrt(1 - (y / 5.165) ** 2), rtol=1e-14)

    np.testing.assert_array_equal(TAB.chord(np.array(TAB.stations)), TAB.chords)
    assert TAB.chord(2.1) == pytest.approx(0.5 * (2.4 + 1.7), rel=1e-15)


def test_chord_is_vectorised_and_scalar_in_scalar_out():
    y = np.linspace(0.0, TRAP.semi_span, 12).reshape(3, 4)
    out = TRAP.chord(y)
    assert out.shape == (3, 4)
    assert isinstance(TRAP.chord(1.0), float)
    assert isinstance(ELL.chord(np.float64(1.0)), float)


def test_trapezoid_mac_sits_at_its_spanwise_station():
    assert TRAP.chord(TRAP.spanwise_mac_position()) == pytest.approx(
        TRAP.mean_aerodynamic_chord, rel=1e-14
    )


def test_rectangle_hand_values():
    assert RECT.area == pytest.approx(14.624, rel=1e-14)
    assert RECT.aspect_ratio == pytest.approx(5.7125, rel=1e-14)
    assert RECT.mean_aerodynamic_chord == 1.6
    assert RECT.taper_ratio == 1.0
    assert RECT.spanwise_mac_position() == pytest.approx(4.57 / 2)


def test_trapezoid_hand_values():
    lam = 0.895 / 2.833
    assert TRAP.area == pytest.approx(29.6376, rel=1e-14)
    assert TRAP.aspect_ratio == pytest.approx(4 * 7.95 / 3.728, rel=1e-14)
    assert TRAP.taper_ratio == pytest.approx(lam, rel=1e-15)
    assert TRAP.mean_aerodynamic_chord == pytest.approx(
        2 / 3 * 2.833 * (1 + lam + lam**2) / (1 + lam), rel=1e-14
    )


def test_ellipse_closed_forms_and_corrected_mac():
    c0, b = 1.55, 5.165
    assert ELL.area == pytest.approx(math.pi / 2 * b * c0, rel=1e-15)
    assert ELL.aspect_ratio == pytest.approx(8 * b / (math.pi * c0), rel=1e-15)
    assert ELL.tip_chord == 0.0
    assert ELL.taper_ratio == 0.0
    numeric = integrate_planform(ELL)
    assert numeric.mean_aerodynamic_chord == pytest.approx(8 * c0 / (3 * math.pi), rel=QUAD_RTOL)
    # The seed paper's eq. 19 (4 c0 / (3 pi)) is off by a factor of two.
    assert numeric.mean_aerodynamic_chord == pytest.approx(2 * 4 * c0 / (3 * math.pi))


def test_tabulated_with_two_stations_equals_trapezoid():
    tab = TabulatedPlanform(stations=[0.0, 7.95], chords=[2.833, 0.895])
    for name, value in _closed_forms(TRAP).items():
        assert _closed_forms(tab)[name] == pytest.approx(value, rel=1e-14), name
    y = np.linspace(0.0, 7.95, 23)
    np.testing.assert_allclose(tab.chord(y), TRAP.chord(y), rtol=1e-14)
    assert tab.root_chord == TRAP.root_chord
    assert tab.tip_chord == TRAP.tip_chord
    assert tab.semi_span == TRAP.semi_span


def test_tabulated_accepts_arrays_and_stores_tuples():
    tab = TabulatedPlanform(stations=np.array([0.0, 1.0]), chords=np.array([2.0, 1.0]))
    assert tab.stations == (0.0, 1.0)
    assert tab.chords == (2.0, 1.0)
    assert tab == TabulatedPlanform(stations=[0, 1], chords=[2, 1])
    assert tab.breakpoints() == ()
    assert TAB.breakpoints() == (1.2, 3.0)


# ---------------------------------------------------------------- refusal of bad inputs


@pytest.mark.parametrize(
    ("build", "name"),
    [
        (lambda: RectangularPlanform(semi_span=4.0, chord=0.0), "chord"),
        (lambda: RectangularPlanform(semi_span=4.0, chord=-1.6), "chord"),
        (lambda: RectangularPlanform(semi_span=0.0, chord=1.6), "semi_span"),
        (lambda: RectangularPlanform(semi_span=4.0, chord=math.nan), "chord"),
        (lambda: TrapezoidalPlanform(semi_span=7.95, root_chord=0.0, tip_chord=0.9), "root_chord"),
        (lambda: TrapezoidalPlanform(semi_span=7.95, root_chord=2.8, tip_chord=0.0), "tip_chord"),
        (lambda: TrapezoidalPlanform(semi_span=7.95, root_chord=2.8, tip_chord=-0.1), "tip_chord"),
        (lambda: TrapezoidalPlanform(semi_span=7.95, root_chord=2.8, tip_chord=3.0), "tip_chord"),
        (lambda: TrapezoidalPlanform(semi_span=-1.0, root_chord=2.8, tip_chord=1.0), "semi_span"),
        (lambda: EllipticalPlanform(semi_span=5.0, root_chord=0.0), "root_chord"),
        (lambda: EllipticalPlanform(semi_span=math.inf, root_chord=1.0), "semi_span"),
        (lambda: TabulatedPlanform(stations=[], chords=[]), "stations"),
        (lambda: TabulatedPlanform(stations=[0.0], chords=[1.0]), "stations"),
        (lambda: TabulatedPlanform(stations=[0.0, 2.0, 1.0], chords=[1, 1, 1]), "stations[2]"),
        (lambda: TabulatedPlanform(stations=[0.0, 1.0, 1.0], chords=[1, 1, 1]), "stations[2]"),
        (lambda: TabulatedPlanform(stations=[0.5, 1.0], chords=[1, 1]), "stations[0]"),
        (lambda: TabulatedPlanform(stations=[[0.0, 1.0]], chords=[1, 1]), "stations"),
        (lambda: TabulatedPlanform(stations=[0.0, 1.0], chords=[1, 1, 1]), "chords"),
        (lambda: TabulatedPlanform(stations=[0.0, 1.0], chords=[1.0, -0.1]), "chords[1]"),
        (lambda: TabulatedPlanform(stations=[0.0, 1.0], chords=[0.0, 1.0]), "chords[0]"),
        (lambda: TabulatedPlanform(stations=[0.0, math.nan], chords=[1, 1]), "stations"),
    ],
)
def test_bad_inputs_are_refused_naming_the_parameter(build, name):
    with pytest.raises(InputError, match=name.replace("[", r"\[").replace("]", r"\]")):
        build()


def test_tabulated_zero_chord_away_from_root_is_allowed():
    assert TabulatedPlanform(stations=[0.0, 1.0], chords=[1.0, 0.0]).tip_chord == 0.0


@pytest.mark.parametrize("planform", PLANFORMS.values(), ids=PLANFORMS.keys())
@pytest.mark.parametrize("y", [-0.01, 1.001, [0.0, 1.5], np.nan])
def test_chord_refuses_stations_off_the_span(planform, y):
    y = np.asarray(y, dtype=float) * planform.semi_span
    with pytest.raises(InputError, match="^y "):
        planform.chord(y)


def test_chord_tolerates_round_off_at_the_tip():
    y = np.linspace(0.0, 1.0, 11) * ELL.semi_span * (1 + 1e-15)
    assert ELL.chord(y)[-1] == 0.0


def test_rectangle_chord_given_once():
    assert RectangularPlanform(semi_span=1.0, root_chord=0.5) == RectangularPlanform(
        semi_span=1.0, chord=0.5
    )
    with pytest.raises(InputError, match="chord"):
        RectangularPlanform(semi_span=1.0)
    with pytest.raises(InputError, match="chord"):
        RectangularPlanform(semi_span=1.0, chord=0.5, root_chord=0.5)


def test_planforms_are_frozen_hashable_and_replaceable():
    with pytest.raises(dataclasses.FrozenInstanceError):
        TRAP.root_chord = 3.0
    assert len({RECT, TRAP, ELL, TAB, RectangularPlanform(semi_span=4.57, chord=1.6)}) == 4
    longer = dataclasses.replace(RECT, semi_span=7.0)
    assert longer.aspect_ratio == pytest.approx(2 * 7.0 / 1.6)


# ---------------------------------------------------------------- redundant inputs


def test_trapezoid_from_inputs_refuses_the_papers_area_with_both_values():
    with pytest.raises(InputError) as err:
        TrapezoidalPlanform.from_inputs(
            semi_span=7.95, root_chord=2.833, tip_chord=0.895, area=25.0
        )
    message = str(err.value)
    assert message.startswith("area: given 25 m^2")
    assert "semi_span=7.95 m, root_chord=2.833 m, tip_chord=0.895 m give 29.64 m^2" in message
    assert "18.6 % > 0.5 %" in message


def test_from_inputs_accepts_agreement_within_half_a_percent():
    ok = TrapezoidalPlanform.from_inputs(
        semi_span=7.95, root_chord=2.833, tip_chord=0.895, area=29.6376 * 1.004
    )
    assert ok == TRAP
    with pytest.raises(InputError, match="aspect_ratio"):
        TrapezoidalPlanform.from_inputs(
            semi_span=7.95,
            root_chord=2.833,
            tip_chord=0.895,
            aspect_ratio=TRAP.aspect_ratio * 1.006,
        )
    assert TrapezoidalPlanform.from_inputs(
        semi_span=7.95, root_chord=2.833, tip_chord=0.895, area=25.0, rtol=0.2
    ) == TRAP


@pytest.mark.parametrize(
    "names",
    [
        ("semi_span", "chord"),
        ("semi_span", "area"),
        ("semi_span", "aspect_ratio"),
        ("chord", "area"),
        ("chord", "aspect_ratio"),
        ("area", "aspect_ratio"),
        ("semi_span", "mean_aerodynamic_chord"),
        ("semi_span", "chord", "area", "aspect_ratio"),
    ],
)
def test_rectangle_from_any_sufficient_pair(names):
    values = {
        "semi_span": 4.57,
        "chord": 1.6,
        "area": RECT.area,
        "aspect_ratio": RECT.aspect_ratio,
        "mean_aerodynamic_chord": 1.6,
    }
    built = RectangularPlanform.from_inputs(**{n: values[n] for n in names})
    assert built.semi_span == pytest.approx(4.57, rel=1e-14)
    assert built.root_chord == pytest.approx(1.6, rel=1e-14)


@pytest.mark.parametrize(
    "names",
    [
        ("semi_span", "root_chord", "tip_chord"),
        ("semi_span", "root_chord", "area"),
        ("semi_span", "tip_chord", "aspect_ratio"),
        ("root_chord", "tip_chord", "area"),
        ("root_chord", "tip_chord", "aspect_ratio"),
        ("area", "aspect_ratio", "taper_ratio"),
        ("area", "aspect_ratio", "root_chord"),
        ("semi_span", "root_chord", "taper_ratio"),
        ("semi_span", "root_chord", "mean_aerodynamic_chord"),
        ("semi_span", "tip_chord", "mean_aerodynamic_chord"),
        ("semi_span", "taper_ratio", "mean_aerodynamic_chord"),
        ("area", "aspect_ratio", "mean_aerodynamic_chord"),
    ],
)
def test_trapezoid_from_any_sufficient_triple(names):
    values = {
        "semi_span": 7.95,
        "root_chord": 2.833,
        "tip_chord": 0.895,
        "area": TRAP.area,
        "aspect_ratio": TRAP.aspect_ratio,
        "taper_ratio": TRAP.taper_ratio,
        "mean_aerodynamic_chord": TRAP.mean_aerodynamic_chord,
    }
    built = TrapezoidalPlanform.from_inputs(**{n: values[n] for n in names})
    for field in ("semi_span", "root_chord", "tip_chord"):
        assert getattr(built, field) == pytest.approx(getattr(TRAP, field), rel=1e-12), field


@pytest.mark.parametrize(
    "names",
    [
        ("semi_span", "root_chord"),
        ("semi_span", "area"),
        ("semi_span", "aspect_ratio"),
        ("root_chord", "area"),
        ("root_chord", "aspect_ratio"),
        ("area", "aspect_ratio"),
        ("mean_aerodynamic_chord", "semi_span"),
        ("mean_aerodynamic_chord", "area"),
    ],
)
def test_ellipse_from_any_sufficient_pair(names):
    values = {
        "semi_span": 5.165,
        "root_chord": 1.55,
        "area": ELL.area,
        "aspect_ratio": ELL.aspect_ratio,
        "mean_aerodynamic_chord": ELL.mean_aerodynamic_chord,
    }
    built = EllipticalPlanform.from_inputs(**{n: values[n] for n in names})
    assert built.semi_span == pytest.approx(5.165, rel=1e-12)
    assert built.root_chord == pytest.approx(1.55, rel=1e-12)


def test_papers_ellipse_span_and_area_fix_a_larger_root_chord():
    # Table 3: b = 5.165 m, S = 22.5 m^2, AR 4.75 agree with each other, not with c0 = 1.55 m.
    ell = EllipticalPlanform.from_inputs(semi_span=5.165, area=22.5, aspect_ratio=4.75)
    assert ell.root_chord == pytest.approx(2 * 22.5 / (math.pi * 5.165), rel=1e-14)
    with pytest.raises(InputError, match=r"area: given 22.5 m\^2 but .* give 12.58 m\^2"):
        EllipticalPlanform.from_inputs(semi_span=5.165, area=22.5, root_chord=1.55)


@pytest.mark.parametrize(
    ("cls", "given", "missing", "suggested"),
    [
        (RectangularPlanform, {"semi_span": 4.0}, "chord", "area"),
        (
            TrapezoidalPlanform,
            {"semi_span": 7.95, "area": 25.0},
            "root_chord, tip_chord",
            "taper_ratio",
        ),
        (TrapezoidalPlanform, {"root_chord": 2.0, "tip_chord": 1.0}, "semi_span", "aspect_ratio"),
        (EllipticalPlanform, {"area": 22.5}, "semi_span, root_chord", "aspect_ratio"),
    ],
)
def test_insufficient_inputs_name_what_is_missing(cls, given, missing, suggested):
    with pytest.raises(InputError, match="insufficient") as err:
        cls.from_inputs(**given)
    assert f"do not determine {missing}" in str(err.value)
    assert suggested in str(err.value).split("also give one of:")[1]


def test_redundant_but_insufficient_trapezoid_inputs():
    # b, S and AR are linked by AR = 4 b^2 / S, so they fix no chord.
    with pytest.raises(InputError, match="do not determine root_chord, tip_chord"):
        TrapezoidalPlanform.from_inputs(semi_span=7.95, area=25.0, aspect_ratio=10.0)


def test_from_inputs_validates_each_value_by_name():
    with pytest.raises(InputError, match="area must be positive"):
        RectangularPlanform.from_inputs(semi_span=4.0, area=-1.0)
    with pytest.raises(InputError, match="taper_ratio"):
        TrapezoidalPlanform.from_inputs(semi_span=4.0, root_chord=2.0, taper_ratio=1.2)
    with pytest.raises(InputError, match="tip_chord must not exceed root_chord"):
        TrapezoidalPlanform.from_inputs(semi_span=4.0, root_chord=2.0, tip_chord=2.5)


def test_derived_invalid_value_says_where_it_came_from():
    with pytest.raises(InputError, match=r"tip_chord must be positive.*derived from the given"):
        TrapezoidalPlanform.from_inputs(semi_span=7.95, root_chord=2.833, area=10.0)
    with pytest.raises(InputError, match="mean_aerodynamic_chord"):
        TrapezoidalPlanform.from_inputs(
            semi_span=7.95, root_chord=2.833, mean_aerodynamic_chord=1.0
        )


def test_tabulated_from_inputs_checks_stated_values():
    assert TabulatedPlanform.from_inputs(
        stations=[0.0, 7.95], chords=[2.833, 0.895], area=29.6376
    ) == TabulatedPlanform(stations=[0.0, 7.95], chords=[2.833, 0.895])
    with pytest.raises(InputError, match=r"given 25 m\^2 but the chord table .* gives 29.64 m\^2"):
        TabulatedPlanform.from_inputs(stations=[0.0, 7.95], chords=[2.833, 0.895], area=25.0)


# ---------------------------------------------------------------- consistency report


def test_check_consistency_reports_the_papers_trapezoid():
    found = check_consistency(
        TRAP, area=25.0, aspect_ratio=7.1, mean_aerodynamic_chord=1.86, root_chord=2.833
    )
    assert [item.quantity for item in found] == ["area", "aspect_ratio", "mean_aerodynamic_chord"]
    area = found[0]
    assert isinstance(area, Inconsistency)
    assert area.stated == 25.0
    assert area.computed == pytest.approx(29.6376, rel=1e-14)
    assert area.relative_difference == pytest.approx((29.6376 - 25.0) / 25.0, rel=1e-12)
    assert area.unit == "m^2"
    assert "25 m^2" in area.explanation and "29.64 m^2" in area.explanation
    assert "S = b (Cr + Ct)" in area.explanation
    assert found[1].computed == pytest.approx(8.530042918, rel=1e-9)


def test_check_consistency_is_quiet_on_agreement_and_skips_unstated():
    assert check_consistency(RECT, area=14.624, aspect_ratio=5.7, chord=1.6, root_chord=None) == []
    assert check_consistency(ELL) == []


def test_check_consistency_never_raises_on_disagreement():
    found = check_consistency(ELL, area=1e-9, aspect_ratio=1e9, tip_chord=0.0, taper_ratio=0.5)
    assert [item.quantity for item in found] == ["area", "aspect_ratio", "taper_ratio"]


def test_check_consistency_rejects_unknown_quantity_with_suggestion():
    with pytest.raises(InputError, match="did you mean 'aspect_ratio'"):
        check_consistency(TRAP, aspect_ration=7.1)


# ---------------------------------------------------------------- kinds


@pytest.mark.parametrize("planform", PLANFORMS.values(), ids=PLANFORMS.keys())
def test_to_dict_round_trips_through_planform_from_dict(planform):
    assert planform_from_dict(**planform.to_dict()) == planform


def test_planform_from_dict_kinds():
    assert set(PLANFORM_KINDS) == {"rectangular", "trapezoidal", "elliptical", "tabulated"}
    assert planform_from_dict(" Rectangular ", semi_span=4.57, chord=1.6) == RECT
    ell = planform_from_dict("elliptical", semi_span=5.165, area=ELL.area)
    assert ell.root_chord == pytest.approx(1.55, rel=1e-14)
    with pytest.raises(InputError, match=r"area: given 25 m\^2"):
        planform_from_dict(
            "trapezoidal", semi_span=7.95, root_chord=2.833, tip_chord=0.895, area=25
        )


def test_planform_from_dict_suggests_the_nearest_kind_and_input():
    with pytest.raises(InputError, match="did you mean 'elliptical'"):
        planform_from_dict("eliptical", semi_span=1.0, root_chord=1.0)
    with pytest.raises(InputError, match="did you mean 'trapezoidal'"):
        planform_from_dict("trapezoid", semi_span=1.0, root_chord=1.0, tip_chord=0.5)
    with pytest.raises(InputError, match="did you mean 'chord'"):
        planform_from_dict("rectangular", semi_span=1.0, chrod=1.0)
    with pytest.raises(InputError, match="kind"):
        planform_from_dict(3, semi_span=1.0)
