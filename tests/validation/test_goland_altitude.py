"""The Goland wing's flutter boundary from sea level to 12,000 m (matched points, issue 15).

Sources: Goland, J. Appl. Mech. 12 (1945) and Goland & Luke (1948), U_F = 137.2 m/s at sea level
(docs/references.md, section 2); the ICAO Standard Atmosphere, Doc 7488/3 (1993), for the air at
each altitude (references.md, section 4); and closed forms of the model (docs/theory.md, "Flutter
boundary against altitude"). The wing is examples/goland.toml (3 + 3 modes, Theodorsen strip
theory by p-k). Its sweep is given in equivalent airspeed, 5 to 250 m/s EAS, so that it covers
the same dynamic pressures at every altitude: the flutter TAS grows to 241 m/s at 12 km and would
leave a 0-250 m/s TAS grid. Every flutter and divergence point is refined by root finding, so it
does not depend on the grid (docs/theory.md, "Airspeeds").

Measured (incompressible): 136.95, 132.19, 128.35, 125.01 and 121.58 m/s EAS at 0, 3, 6, 9 and
12 km, 11.2 % less over 12 km while the TAS rises 76 %; divergence 252.28 m/s EAS everywhere.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from scipy.linalg import eig
from scipy.optimize import brentq

from tests.validation_registry import validation
from wingflutter.aero.strip import StripQuasiSteady, StripSteady
from wingflutter.atmosphere.flow import Flow
from wingflutter.atmosphere.standard import SEA_LEVEL_DENSITY, standard_atmosphere
from wingflutter.core.sweep import SpeedGrid
from wingflutter.flutter.matched import MACH_TOLERANCE, flutter_boundary
from wingflutter.flutter.p_method import PMethod
from wingflutter.flutter.wing_analysis import WingMethod, analyze_wing
from wingflutter.io.case import load_case

CASE = load_case(Path(__file__).resolve().parents[2] / "examples" / "goland.toml")
ALTITUDES = (0.0, 3000.0, 6000.0, 9000.0, 12000.0)
"""H [m]: sea level to 12 km, across the tropopause at 11 km."""
EAS_SWEEP = Flow.at(altitude=0.0, speeds=SpeedGrid(speed_min=5.0, speed_max=250.0, speed_step=5.0), speed_kind="eas")
"""The boundary's sweep [m/s EAS]: the same dynamic pressures at every altitude."""
TAS_SWEEP = SpeedGrid(speed_min=4.0, speed_max=400.0, speed_step=4.0)
"""An independent TAS grid [m/s] for the density cases, reaching above the 241 m/s of 12 km."""

GOLAND_SPEED, GOLAND_BAND = 137.2, 0.005
"""Goland's U_F [m/s] and the band of tests/validation/test_goland_strip_theory.py (S value to 4
digits, GJ copies spread 0.15 % in U_F)."""
SAME_POINT = 1e-9
"""Relative agreement of two solutions of the same flutter equations by different routes: each
flutter or divergence point is refined to about 1e-10 (measured: agreement to 1e-14)."""
CONSTANT_Q = 1e-8
"""Relative spread allowed in an equivalent airspeed that the closed form makes altitude
independent (measured: 1e-14)."""
COALESCENCE_FREQUENCY = 1e-5
"""Relative spread of the flutter frequency of the steady model: it flutters by a coalescence,
where the frequency varies as the square root of the distance to the flutter speed, so a
round-off of 1e-14 in the speed is one of about 1e-7 in the frequency (measured 7e-7)."""
PINNED = 1e-6
"""Relative tolerance of the regression numbers: far above the 1e-14 machine-to-machine round-off
of the refined points, far below any modelling change."""
THIN_AIR = 1.225e-8
"""rho [kg/m^3] of the vanishing-damping limit, rho_0 / 1e8 (mass ratio 1.1e9): the first omitted
term of the perturbation series is O(rho / rho_0) = 1e-8 (measured 1.2e-9 relative)."""


PRANDTL_GLAUERT = replace(CASE.aero, compressibility="prandtl-glauert")
"""The case's Theodorsen strip model with the Prandtl-Glauert lift slope (reference Mach 0 until matched)."""


def _steady_wing_method():
    return WingMethod(method=PMethod())


def _boundary(aero, method=None):
    return flutter_boundary(CASE.structure, aero=aero, method=CASE.method if method is None else method,
                            flow=EAS_SWEEP, altitudes=ALTITUDES, classifier=CASE.classifier)


@pytest.fixture(scope="module")
def theodorsen():
    """The incompressible Theodorsen boundary (the case's model)."""
    return _boundary(CASE.aero)


@pytest.fixture(scope="module")
def steady():
    """The steady strip model's boundary: loads q C_La alpha, no aerodynamic mass or damping."""
    return _boundary(StripSteady(), _steady_wing_method())


@pytest.fixture(scope="module")
def prandtl_glauert():
    """The Theodorsen boundary with Prandtl-Glauert, matched in Mach number at every altitude."""
    return _boundary(PRANDTL_GLAUERT)


def _density_case(structure, density, aero=None):
    """A plain wing analysis in air of ``density`` [kg/m^3] over :data:`TAS_SWEEP`."""
    flow = Flow(density=density, grid=TAS_SWEEP)
    return analyze_wing(structure, aero=CASE.aero if aero is None else aero, method=CASE.method.method, flow=flow,
                        classifier=CASE.classifier).result


def _torsional_divergence_eas():
    """V_D [m/s EAS] of a uniform straight cantilever: q_D = (pi / 2L)^2 GJ / (C_La c e), e = b (1/2 + a).

    Bending does not change the incidence of an unswept wing, so divergence is torsion alone, and
    sin(pi y / 2L), the first assumed torsion mode, is its exact shape.
    """
    wing = CASE.structure
    chord = wing.planform.root_chord
    lever = chord / 2.0 * (0.5 + wing.elastic_axis)
    q_d = (math.pi / (2.0 * wing.planform.semi_span)) ** 2 * wing.torsional_stiffness / (
        CASE.aero.lift_slope * chord * lever)
    return math.sqrt(2.0 * q_d / SEA_LEVEL_DENSITY)


@validation(kind="validation", source="Goland 1945; Goland & Luke 1948 (references.md sec. 2): U_F = 137.2 m/s at sea level",
            tolerance="0.5 % (as test_goland_strip_theory: S value to 4 digits, GJ copies spread 0.15 % in U_F)")
def test_sea_level_point_is_goland(theodorsen):
    """The boundary's sea-level point flutters at Goland's 137.2 m/s, in TAS and in EAS."""
    sea_level = theodorsen[0]
    assert sea_level.altitude == 0.0
    assert sea_level.result.flutter_speed == pytest.approx(GOLAND_SPEED, rel=GOLAND_BAND)
    assert sea_level.result.flutter_speed_eas == pytest.approx(GOLAND_SPEED, rel=GOLAND_BAND)


@validation(kind="property", source="ICAO Doc 7488/3 density at each altitude; the same equations solved as a density case on another (TAS) grid",
            tolerance="1e-9 relative (points refined to 1e-10; measured 1e-14)")
@pytest.mark.parametrize("index", [0, 1, 2, 3, 4])
def test_boundary_point_equals_the_density_case(theodorsen, index):
    """Each boundary point equals a plain analysis at that altitude's standard density: TAS, EAS, Mach, frequency, divergence."""
    point = theodorsen[index]
    density = standard_atmosphere(point.altitude).density
    direct = _density_case(CASE.structure, density)
    got = point.result
    assert got.flow.density == pytest.approx(density, rel=1e-15)
    for name in ("flutter_speed", "flutter_speed_eas", "flutter_mach", "flutter_frequency", "divergence_speed",
                 "divergence_speed_eas"):
        assert getattr(got, name) == pytest.approx(getattr(direct, name), rel=SAME_POINT), name


@validation(kind="validation", source="closed form: steady loads are q times a fixed matrix, q = rho_0 V_EAS^2 / 2, so flutter and divergence are fixed dynamic pressures",
            tolerance="1e-8 relative in EAS (measured 1e-14); frequency 1e-5 (a coalescence: sqrt sensitivity to round-off)")
def test_steady_flutter_eas_is_independent_of_altitude(steady):
    """Steady strip theory: the flutter and divergence EAS (102.06 and 252.28 m/s) and the flutter frequency are the same at every altitude."""
    sea_level = steady[0].result
    assert sea_level.flutter_speed is not None and sea_level.flutter_speed < sea_level.divergence_speed
    for point in steady[1:]:
        got = point.result
        assert got.flutter_speed_eas == pytest.approx(sea_level.flutter_speed_eas, rel=CONSTANT_Q)
        assert got.divergence_speed_eas == pytest.approx(sea_level.divergence_speed_eas, rel=CONSTANT_Q)
        assert got.flutter_frequency == pytest.approx(sea_level.flutter_frequency, rel=COALESCENCE_FREQUENCY)
        # The same q in thinner air is a higher true airspeed.
        assert got.flutter_speed > sea_level.flutter_speed


@validation(kind="validation", source="closed form: torsional divergence of a uniform straight cantilever, q_D = (pi/2L)^2 GJ / (C_La c b (1/2 + a)), a static instability",
            tolerance="1e-9 relative (the assumed torsion mode sin(pi y/2L) is the exact divergence shape)")
def test_theodorsen_divergence_eas_is_the_closed_form_at_every_altitude(theodorsen):
    """The Theodorsen boundary diverges at the closed-form 252.28 m/s EAS at every altitude: divergence has no k."""
    expected = _torsional_divergence_eas()
    for point in theodorsen:
        assert point.result.divergence_speed_eas == pytest.approx(expected, rel=SAME_POINT)


@validation(kind="property", source="the flutter equation divided by rho: altitude enters only through the mass ratio mu = m / (pi rho b^2)",
            tolerance="1e-9 relative (two solutions of the same equations; measured 1e-14)")
@pytest.mark.parametrize("index", [2, 4])
def test_altitude_acts_through_the_mass_ratio(theodorsen, index):
    """A wing s = rho_0/rho times heavier and stiffer (same frequencies, mu times s) at sea level flutters at the altitude point's TAS and frequency."""
    point = theodorsen[index]
    scale = SEA_LEVEL_DENSITY / point.result.flow.density
    wing = CASE.structure
    heavy = replace(wing, mass_per_span=scale * wing.mass_per_span, pitch_inertia=scale * wing.pitch_inertia,
                    bending_stiffness=scale * wing.bending_stiffness,
                    torsional_stiffness=scale * wing.torsional_stiffness)
    sea_level = _density_case(heavy, SEA_LEVEL_DENSITY)
    assert sea_level.flutter_speed == pytest.approx(point.result.flutter_speed, rel=SAME_POINT)
    assert sea_level.flutter_frequency == pytest.approx(point.result.flutter_frequency, rel=SAME_POINT)
    assert sea_level.divergence_speed == pytest.approx(point.result.divergence_speed, rel=SAME_POINT)


GOLAND_BOUNDARY_EAS = (136.950262742, 132.194296565, 128.346570733, 125.006272215, 121.581581723)
"""wingflutter's Goland flutter EAS [m/s] at :data:`ALTITUDES` (Theodorsen strip p-k, incompressible)."""


@validation(kind="regression", source="wingflutter's own Goland boundary (docs/theory.md table); no published altitude boundary",
            tolerance="1e-6 relative; monotone: EAS falls and TAS rises at every step (0 < -dlnV_EAS/dln rho < 1/2; measured 0.07-0.12)")
def test_theodorsen_flutter_eas_falls_monotonically(theodorsen):
    """The Theodorsen flutter EAS falls at every altitude step, by 11.2 % over 12 km, while the TAS rises: nearly constant q, far from constant TAS."""
    eas = np.array([p.result.flutter_speed_eas for p in theodorsen])
    tas = np.array([p.result.flutter_speed for p in theodorsen])
    density = np.array([p.result.flow.density for p in theodorsen])
    np.testing.assert_allclose(eas, GOLAND_BOUNDARY_EAS, rtol=PINNED)
    # The exponent n of V_EAS ~ rho^n between neighbours: 0 is a fixed dynamic pressure, 1/2 a fixed TAS.
    exponent = np.diff(np.log(eas)) / np.diff(np.log(density))
    assert np.all(exponent > 0.0) and np.all(exponent < 0.5)
    assert np.all(np.diff(tas) > 0.0)
    assert 1.0 - eas[-1] / eas[0] == pytest.approx(0.112, abs=0.001)


def _first_order_limit_eas(wing) -> float:
    """V_EAS [m/s] where quasi-steady strip theory with apparent mass flutters as rho -> 0 at fixed q.

    At fixed q = rho_0 V^2 / 2 the stiffness 2 q K_a1 stays while the damping U C = V sqrt(rho_0 rho)
    C_1 and the apparent mass (proportional to rho) vanish (K_a1, C_1 at unit density). The modes of
    M qdd + (K + 2 q K_a1) q = 0 are neutral below their coalescence (K_a1 is not symmetric), and a
    vanishing damping eps C_1 moves each root by -eps psi^T C_1 phi / (2 psi^T M phi), psi the left
    and phi the right eigenvector: the limit boundary is the first q where that changes sign.
    """
    still = StripSteady().system(wing, 1.0).second_order
    damping = StripQuasiSteady(apparent_mass=True).system(wing, 1.0).second_order.damping

    def first_order_damping(eas):
        q = 0.5 * SEA_LEVEL_DENSITY * eas * eas
        values, left, right = eig(still.stiffness + 2.0 * q * still.aero_stiffness, still.mass, left=True, right=True)
        assert np.all(np.abs(values.imag) < 1e-9 * np.abs(values)), "past the coalescence"
        psi, phi = left.conj(), right
        return min((psi[:, r] @ damping @ phi[:, r] / (psi[:, r] @ still.mass @ phi[:, r])).real
                   for r in range(values.size))

    speeds = np.arange(1.0, 101.0)
    signs = np.array([first_order_damping(v) for v in speeds]) > 0.0
    step = int(np.flatnonzero(signs[:-1] & ~signs[1:])[0])
    return brentq(first_order_damping, speeds[step], speeds[step + 1], xtol=1e-12)


@validation(kind="validation", source="closed form: first-order perturbation of the neutral modes of the undamped circulatory system (Ziegler's destabilization paradox; Kirillov & Verhulst 2010)",
            tolerance="1e-8 relative at rho = rho_0 / 1e8 (the omitted terms are O(rho / rho_0); measured 1.2e-9)")
def test_vanishing_aerodynamic_damping_does_not_restore_the_quasi_static_boundary(steady):
    """As rho -> 0 at fixed q the aerodynamic damping vanishes, yet quasi-steady flutter tends to 57.10 m/s EAS, not the steady 102.06."""
    wing = CASE.structure
    limit = _first_order_limit_eas(wing)
    flow = Flow.at(density=THIN_AIR, speeds=SpeedGrid(speed_min=1.0, speed_max=150.0, speed_step=1.0), speed_kind="eas")
    thin = _steady_wing_method().analyze(wing, StripQuasiSteady(apparent_mass=True), flow, CASE.classifier)
    assert thin.flutter_speed_eas == pytest.approx(limit, rel=1e-8)
    assert limit < steady[0].result.flutter_speed_eas


@validation(kind="regression", source="wingflutter's own Goland solution at mu = 1110 (docs/theory.md thin-air table)",
            tolerance="1e-6 relative; below the steady model's 102.06 m/s EAS")
def test_theodorsen_flutter_eas_falls_below_the_quasi_static_value_in_thin_air(steady):
    """At rho = rho_0 / 100 (mu = 1110, k_F = 0.054) Theodorsen strip theory flutters at 92.38 m/s EAS, below the steady model's 102.06."""
    flow = Flow.at(density=SEA_LEVEL_DENSITY / 100.0, speeds=EAS_SWEEP.given_speeds(), speed_kind="eas")
    thin = CASE.method.analyze(CASE.structure, CASE.aero, flow, CASE.classifier)
    assert thin.flutter_speed_eas == pytest.approx(92.3833770775, rel=PINNED)
    assert thin.flutter_speed_eas < steady[0].result.flutter_speed_eas


@validation(kind="property", source="flutter.matched: aerodynamics that do not depend on M make r(M) + M constant, so the first solution is the matched point",
            tolerance="exactly 1 solution; the matched Mach is the result's flutter Mach")
def test_incompressible_points_match_at_the_first_solution(theodorsen, steady):
    """With compressibility off every matched point is its first flutter solution, and converged."""
    for point in theodorsen + steady:
        assert point.iterations == 1 and point.converged
        assert point.mach == point.result.flutter_mach


@validation(kind="property", source="matched point M_F = V_F,TAS / a(H), a from ICAO Doc 7488/3; closed form U_D(M) = U_D(0) (1 - M^2)^(1/4) (references.md sec. 4)",
            tolerance="1e-8 in Mach (MACH_TOLERANCE); divergence 1e-8 relative (its reference Mach is the last iterate, within 1e-8 of M_F); EAS strictly below incompressible")
@pytest.mark.parametrize("index", [0, 1, 2, 3, 4])
def test_prandtl_glauert_boundary_is_matched(theodorsen, prandtl_glauert, index):
    """With Prandtl-Glauert the matched Mach number is V_F,TAS / a(H), a fresh solution at it confirms it, and the EAS lies below the incompressible one."""
    point, incompressible = prandtl_glauert[index], theodorsen[index].result
    air = standard_atmosphere(point.altitude)
    got = point.result
    assert point.converged and point.iterations > 2
    assert abs(got.flutter_speed / air.speed_of_sound - point.mach) <= MACH_TOLERANCE
    again = _density_case(CASE.structure, air.density, aero=replace(PRANDTL_GLAUERT, mach=point.mach))
    assert abs(again.flutter_speed / air.speed_of_sound - point.mach) <= MACH_TOLERANCE
    assert got.flutter_speed_eas < incompressible.flutter_speed_eas
    # The result's aerodynamics are those of the last iterate, within MACH_TOLERANCE of M_F; dlnU_D/dM
    # = -M / (2 (1 - M^2)) is below 1 in magnitude under M = 0.7, so U_D is within that relatively.
    expected_divergence = incompressible.divergence_speed_eas * (1.0 - point.mach ** 2) ** 0.25
    assert got.divergence_speed_eas == pytest.approx(expected_divergence, rel=MACH_TOLERANCE)
