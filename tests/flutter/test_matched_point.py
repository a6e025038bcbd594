"""Matched-point flutter (issue 15, item 4) against the closed form of the steady section.

With steady aerodynamics the aeroelastic stiffness is q C_L_alpha times a fixed matrix, so the
flutter dynamic pressure scales as 1 / C_L_alpha: under Prandtl-Glauert q_F(M) = q_F(0) sqrt(1 - M^2).
The matched point q_F(M) = rho a^2 M^2 / 2 is then, with c = (a / U_F(0))^2,

    c^2 M^4 + M^2 - 1 = 0,   M^2 = (sqrt(1 + 4 c^2) - 1) / (2 c^2).
"""

from __future__ import annotations

import math

import pytest

from wingflutter import PMethod, SpeedGrid, Steady, TypicalSection
from wingflutter.atmosphere.flow import Flow
from wingflutter.flutter.analysis import flutter_at
from wingflutter.flutter.matched import MACH_TOLERANCE, flutter_boundary, matched_point

# Hodges & Pierce's section with omega_alpha = 100 rad/s: steady flutter near M = 0.5.
SECTION = TypicalSection.from_frequencies(semichord=1.0, mass_per_span=20.0 * math.pi * 1.225, elastic_axis=-0.2,
                                          cg_offset=0.1, plunge_frequency=40.0, pitch_frequency=100.0,
                                          radius_of_gyration_squared=0.24)
FLOW = Flow.at(altitude=0.0, speeds=SpeedGrid(speed_min=0.0, speed_max=330.0, speed_step=1.0))


@pytest.mark.parametrize("altitude", [0.0, 3000.0, 6000.0])
def test_steady_section_matches_the_closed_form(altitude):
    compressible = Steady(compressibility="prandtl-glauert", mach=0.0)
    incompressible = flutter_at(SECTION, aero=Steady(), method=PMethod(), flow=FLOW, altitude=altitude)
    point = matched_point(SECTION, aero=compressible, method=PMethod(), flow=FLOW, altitude=altitude)
    a = incompressible.flow.speed_of_sound
    c = (a / incompressible.flutter_speed) ** 2
    expected = math.sqrt((math.sqrt(1.0 + 4.0 * c * c) - 1.0) / (2.0 * c * c))
    assert point.converged and 1 < point.iterations < 30
    assert point.mach == pytest.approx(expected, abs=10 * MACH_TOLERANCE)
    assert point.result.flutter_mach == pytest.approx(point.mach, abs=MACH_TOLERANCE)
    # Compressibility raises the lift slope: the matched flutter speed is below the incompressible one.
    assert point.result.flutter_speed < incompressible.flutter_speed


def test_an_incompressible_model_matches_at_the_second_solution():
    (point,) = flutter_boundary(SECTION, aero=Steady(), method=PMethod(), flow=FLOW, altitudes=[3000.0])
    direct = flutter_at(SECTION, aero=Steady(), method=PMethod(), flow=FLOW, altitude=3000.0)
    # The second solution, at the Mach number of the first, confirms it.
    assert point.iterations == 1 and point.result.flutter_speed == direct.flutter_speed
