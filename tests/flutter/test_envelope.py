"""Flutter clearance of a flight envelope (issue 15, item 7) against closed forms.

The steady section's aerodynamic loads depend on the dynamic pressure alone, so its flutter
and divergence speeds are the same in EAS at every altitude (q = rho_0 V_EAS^2 / 2): the
clearance margin at an altitude is then V_F,EAS(0) / V_D,EAS(H) - 1, with V_D,EAS(H) from the
ICAO table's speed of sound and density (read here from ``ambiance`` directly, not through the
envelope). Its torsional divergence has the closed form q_D = k_alpha / (4 pi b^2 (a + 1/2)).
"""

from __future__ import annotations

import math

import pytest
from ambiance import Atmosphere

from wingflutter import PK, PMethod, SpeedGrid, Steady, TypicalSection
from wingflutter.aero.theodorsen import Theodorsen
from wingflutter.atmosphere.envelope import DiveSpeedTable, FlightEnvelope, MARGIN_RULES
from wingflutter.atmosphere.flow import Flow
from wingflutter.core.validate import InputError
from wingflutter.flutter.analysis import analyze
from wingflutter.flutter.envelope import clear_envelope
from validation_registry import validation

RHO0 = 1.225
MASS = 20.0 * math.pi * RHO0
ALTITUDES = (0.0, 4000.0, 8000.0, 11000.0)


def _section(**changes) -> TypicalSection:
    values = dict(semichord=1.0, mass_per_span=MASS, elastic_axis=-0.2, cg_offset=0.1, plunge_frequency=40.0,
                  pitch_frequency=100.0, radius_of_gyration_squared=0.24)
    return TypicalSection.from_frequencies(**{**values, **changes})


def _flow(speed_max: float = 400.0) -> Flow:
    return Flow.at(altitude=0.0, speeds=SpeedGrid(speed_min=0.0, speed_max=speed_max, speed_step=1.0))


def _mach_line_eas(mach: float, altitude: float) -> float:
    """M a sqrt(rho / rho_0) [m/s] at the geopotential ``altitude`` [m] (ambiance takes geometric heights)."""
    air = Atmosphere(float(Atmosphere.geop2geom_height(altitude).ravel()[0]))
    return mach * float(air.speed_of_sound[0]) * math.sqrt(float(air.density[0]) / RHO0)


SECTION = _section()
SEA_LEVEL = analyze(SECTION, aero=Steady(), method=PMethod(), flow=_flow())


@validation(kind="validation", source="closed form: steady loads are q times the motion, so V_F,EAS is the same at every altitude; V_D,EAS = min(V_D, M_D a sqrt(rho / rho_0)) with a and rho of the ICAO table (references.md sec. 4, 6)",
            tolerance="1e-9 relative on the margin (refined flutter speed); 1e-6 on V_D,EAS (ambiance against itself through geometric heights)")
def test_steady_section_margins_follow_the_closed_form():
    flutter = SEA_LEVEL.flutter_speed_eas
    envelope = FlightEnvelope(altitudes=list(ALTITUDES), dive_speed_eas=0.8 * flutter, dive_mach=0.45)
    clearance = clear_envelope(SECTION, aero=Steady(), method=PMethod(), flow=_flow(), envelope=envelope)
    assert [p.altitude for p in clearance.points] == list(ALTITUDES)
    for point in clearance.points:
        dive = min(0.8 * flutter, _mach_line_eas(0.45, point.altitude))
        assert point.dive_speed_eas == pytest.approx(dive, rel=1e-6)
        assert point.dive_limit == ("V_D" if 0.8 * flutter < _mach_line_eas(0.45, point.altitude) else "M_D")
        assert point.critical == "flutter"
        assert point.critical_speed_eas == pytest.approx(flutter, rel=1e-9)
        assert point.margin == pytest.approx(flutter / point.dive_speed_eas - 1.0, rel=1e-9)
        assert point.passed == (point.margin >= 0.15)
        assert point.matched.iterations == 1
    # V_D governs low, M_D high: the margin is +25 % below the crossover and grows above it.
    assert clearance.points[0].margin == pytest.approx(0.25, rel=1e-9)
    assert clearance.points[-1].dive_limit == "M_D" and clearance.points[-1].margin > 0.25
    assert clearance.cleared and clearance.smallest.altitude == 0.0
    assert clearance.verdict().startswith("CLEARED: ")


@pytest.mark.parametrize("factor, cleared", [(1.15 * (1.0 + 1e-4), True), (1.15 * (1.0 - 1e-4), False)])
@validation(kind="property", source="CS 25.629(b) / 14 CFR 25.629(b) (references.md sec. 6): free from flutter to 1.15 V_D in EAS",
            tolerance="the verdict turns between 0.9999 and 1.0001 of the required margin")
def test_verdict_turns_at_the_cs25_margin(factor, cleared):
    dive = SEA_LEVEL.flutter_speed_eas / factor
    envelope = FlightEnvelope(altitudes=[0.0, 6000.0], dive_speed_eas=dive, margin="cs25")
    clearance = clear_envelope(SECTION, aero=Steady(), method=PMethod(), flow=_flow(), envelope=envelope)
    assert clearance.cleared is cleared
    assert all(p.passed is cleared for p in clearance.points)
    assert clearance.verdict().startswith("CLEARED: " if cleared else "NOT CLEARED: 2 of 2 altitudes fail")
    assert f"{100.0 * (factor - 1.0):+.1f} %" in clearance.verdict()


def test_far23_margin_is_twenty_percent():
    envelope = FlightEnvelope(altitudes=[0.0], dive_speed_eas=SEA_LEVEL.flutter_speed_eas / 1.18, margin="far23")
    clearance = clear_envelope(SECTION, aero=Steady(), method=PMethod(), flow=_flow(), envelope=envelope)
    assert MARGIN_RULES == {"cs25": 1.15, "far23": 1.2}
    assert envelope.margin == 1.2 and not clearance.cleared
    assert clearance.points[0].margin == pytest.approx(0.18, rel=1e-9)
    assert "14 CFR 23.629" in clearance.verdict()


@validation(kind="validation", source="closed form: torsional divergence q_D = k_alpha / (4 pi b^2 (a + 1/2)) of the steady section (references.md sec. 4)",
            tolerance="1e-9 relative (closed form against the exact divergence root)")
def test_divergence_sets_the_critical_speed_by_its_closed_form():
    # Elastic axis aft (a = 0.2) and the mass centre on it: no flutter, torsional divergence at
    # q_D = k_alpha / (4 pi b^2 (a + 1/2)), k_alpha = m r^2 b^2 omega_alpha^2.
    section = _section(elastic_axis=0.2, cg_offset=0.0)
    q_divergence = MASS * 0.24 * 100.0 ** 2 / (4.0 * math.pi * 0.7)
    divergence_eas = math.sqrt(2.0 * q_divergence / RHO0)
    envelope = FlightEnvelope(altitudes=[0.0, 10000.0], dive_speed_eas=150.0)
    clearance = clear_envelope(section, aero=Steady(), method=PMethod(), flow=_flow(), envelope=envelope)
    for point in clearance.points:
        assert point.result.flutter_speed is None
        assert point.critical == "divergence"
        assert point.critical_speed_eas == pytest.approx(divergence_eas, rel=1e-9)
        assert point.margin == pytest.approx(divergence_eas / 150.0 - 1.0, rel=1e-9)
    assert "diverges" in clearance.verdict()


@pytest.mark.parametrize("top, cleared", [(1.16 * 100.0, True), (1.14 * 100.0, False)])
def test_no_flutter_in_the_range_is_a_lower_bound(top, cleared):
    # The steady section flutters near 184 m/s: a range ending below that finds nothing, and the
    # clearance can claim only the range's top.
    envelope = FlightEnvelope(altitudes=[0.0, 5000.0], dive_speed_eas=100.0)
    flow = _flow(top)
    top_eas = top * math.sqrt(flow.density / RHO0)
    clearance = clear_envelope(SECTION, aero=Steady(), method=PMethod(), flow=flow, envelope=envelope)
    for point in clearance.points:
        assert point.critical is None and point.margin_is_lower_bound
        assert point.searched_to_eas == pytest.approx(top_eas, rel=1e-12)
        assert point.margin == pytest.approx(top_eas / 100.0 - 1.0, rel=1e-12)
    assert clearance.cleared is cleared
    assert "at least" in clearance.verdict()
    assert ("extend flow.speed_max" in clearance.verdict()) is not cleared


def test_required_damping_crossing_sets_the_margin_below_flutter():
    section = _section(structural_damping=0.05)
    envelope = FlightEnvelope(altitudes=[0.0, 3000.0], dive_speed_eas=150.0, required_damping=-0.03)
    clearance = clear_envelope(section, aero=Theodorsen(), method=PK(), flow=_flow(), envelope=envelope)
    for point in clearance.points:
        result = point.result
        assert point.critical == "damping"
        assert result.required_damping == -0.03
        assert result.required_damping_speed < result.flutter_speed
        assert point.critical_speed_eas == pytest.approx(result.required_damping_speed * math.sqrt(result.density / RHO0),
                                                         rel=1e-12)
    assert "reaches g = -0.03" in clearance.verdict()


def test_zero_required_damping_is_the_flutter_criterion():
    envelope = FlightEnvelope(altitudes=[0.0], dive_speed_eas=100.0)
    clearance = clear_envelope(SECTION, aero=Theodorsen(), method=PK(), flow=_flow(), envelope=envelope)
    assert clearance.points[0].critical == "flutter"
    assert clearance.points[0].result.required_damping is None


def test_dive_speed_table_interpolates_linearly():
    table = DiveSpeedTable(altitudes=(0.0, 10000.0), speeds=(120.0, 100.0))
    envelope = FlightEnvelope(altitudes=[0.0, 2500.0, 10000.0], dive_speed_table=table, dive_mach=0.55)
    assert envelope.dive_speed(2500.0) == (pytest.approx(115.0, rel=1e-15), "V_D")
    high = envelope.dive_speed(10000.0)
    assert high[1] == "M_D" and high[0] == pytest.approx(_mach_line_eas(0.55, 10000.0), rel=1e-6)
    assert envelope.required_speed(2500.0) == pytest.approx(1.15 * 115.0, rel=1e-15)


@pytest.mark.parametrize("fields, needle", [
    (dict(dive_speed_eas=0.0), "dive_speed_eas"),
    (dict(dive_speed_eas=-5.0), "dive_speed_eas"),
    (dict(dive_mach=1.0), "dive_mach"),
    (dict(dive_speed_eas=100.0, margin="cs23"), "margin must be 'cs25' or 'far23'"),
    (dict(dive_speed_eas=100.0, margin=0.9), "margin must lie in [1.0, 3.0]"),
    (dict(dive_speed_eas=100.0, margin=15.0), "margin must lie in [1.0, 3.0]"),
    (dict(), "needs a dive speed"),
    (dict(dive_speed_eas=100.0, dive_speed_table=DiveSpeedTable(altitudes=(0.0, 1.0), speeds=(1.0, 1.0))),
     "both given"),
    (dict(dive_speed_table=DiveSpeedTable(altitudes=(0.0, 5000.0), speeds=(100.0, 90.0))),
     "outside dive_speed_table.altitudes"),
])
def test_bad_envelopes_are_refused_naming_the_field(fields, needle):
    with pytest.raises(InputError, match=None) as info:
        FlightEnvelope(altitudes=[0.0, 8000.0], **fields)
    assert needle in str(info.value)


def test_altitude_beyond_the_table_is_refused():
    with pytest.raises(InputError, match="outside the standard atmosphere"):
        FlightEnvelope(altitudes=[-6000.0], dive_speed_eas=100.0)
