"""Exact stability boundaries: the reduced-time bialternate pencil against the quadratic route.

Both routes are exact, so their flutter speeds must agree to the round-off of the eigenvalue
solvers: 1e-8 relative, or the first-order uncertainty of the crossing from the condition
number of its eigenvalue where that is larger (an ill-conditioned lag-state matrix); the reduced-time
matrices must reproduce the eigenvalues of A(U)/U to round-off.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg
import scipy.optimize

from hp_case import HP
from spectra import crossing_round_off, spectrum_distance
from wingflutter import QuasiSteady, TypicalSection
from wingflutter.aero.finite_state import Jones, Peters
from wingflutter.aero.strip import StripJones, StripQuasiSteady
from wingflutter.core.tolerances import Tolerances
from wingflutter.numerics.boundary import bialternate_sum, kronecker_flutter_speeds, reduced_time_form
from wingflutter.geometry import RectangularPlanform, TrapezoidalPlanform
from wingflutter.structure.wing_model import Wing


def section(**changes):
    return TypicalSection.from_nondimensional(**{**HP, **changes}, semichord=1.0, pitch_frequency=50.0, density=1.225)


def goland(planform=None, modes=2):
    planform = planform or RectangularPlanform(semi_span=6.096, chord=1.8288)
    return Wing(planform=planform, elastic_axis=-0.34, cg_offset=0.2, mass_per_span=35.71, pitch_inertia=8.64,
                bending_stiffness=9.77e6, torsional_stiffness=0.987e6, bending_modes=modes, torsion_modes=modes)


SYSTEMS = {
    "jones section": lambda: Jones().system(section(), 1.225),
    "peters 6 section": lambda: Peters(states=6).system(section(), 1.225),
    "peters 10 section": lambda: Peters(states=10).system(section(), 1.225),
    "quasi-steady section": lambda: QuasiSteady(apparent_mass=True).system(section(), 1.225),
    "quasi-steady strip": lambda: StripQuasiSteady(apparent_mass=True).system(goland(modes=3), 1.225),
    "jones strip": lambda: StripJones().system(goland(), 1.225),
    "jones tapered strip": lambda: StripJones(semichord_groups=2).system(
        goland(TrapezoidalPlanform(semi_span=6.096, root_chord=2.4, tip_chord=1.2), modes=1), 1.225),
}


def test_bialternate_sum_eigenvalues_are_the_pairwise_sums():
    rng = np.random.default_rng(7)
    a = rng.normal(size=(6, 6))
    lam = np.linalg.eigvals(a)
    i, j = np.tril_indices(6, -1)
    assert spectrum_distance(np.linalg.eigvals(bialternate_sum(a)), lam[i] + lam[j]) <= 1e-10


@pytest.mark.parametrize("name", sorted(SYSTEMS))
def test_reduced_time_form_has_the_eigenvalues_of_a_over_u(name):
    system = SYSTEMS[name]()
    b0, b2 = reduced_time_form(system)
    for u in (3.0, 80.0, 400.0):
        lam = np.linalg.eigvals(system.matrix(u)) / u
        p = np.linalg.eigvals(b0 + b2 / u**2)
        assert spectrum_distance(p, lam) <= 1e-9 * np.max(np.abs(lam))


@pytest.mark.parametrize("name", sorted(SYSTEMS))
def test_reduced_pencil_and_companion_route_give_the_same_flutter_points(name):
    system = SYSTEMS[name]()
    reduced = kronecker_flutter_speeds(system)
    companion = kronecker_flutter_speeds(system, reduced=False)
    # Points beyond 1e4 m/s are round-off roots of the near-singular pencils, not boundaries.
    reduced = [p for p in reduced if p[0] < 1e4]
    companion = [p for p in companion if p[0] < 1e4]
    assert reduced and len(reduced) == len(companion)
    for (u1, w1), (u2, w2) in zip(reduced, companion):
        rel = max(1e-8, crossing_round_off(system, u1, w1))
        assert u1 == pytest.approx(u2, rel=rel) and w1 == pytest.approx(w2, rel=rel)
        lam = np.linalg.eigvals(system.matrix(u1))
        assert np.min(np.abs(lam - 1j * w1)) <= 1e-7 * np.max(np.abs(lam))


def test_system_without_reduced_form_uses_the_companion_route():
    """Damping proportional to U^0 (structural damping) breaks the reduced form; the answer stays exact."""
    system = Jones().system(section(), 1.225)
    damped = type(system)(a0=system.a0.copy(), a1=system.a1, a2=system.a2, dof_names=system.dof_names)
    damped.a0[2:4, 2:4] -= 0.5 * np.eye(2)
    assert reduced_time_form(damped) is None
    (u, w), = [p for p in kronecker_flutter_speeds(damped) if p[0] < 1e4][:1]
    lam = np.linalg.eigvals(damped.matrix(u))
    assert np.min(np.abs(lam - 1j * w)) <= 1e-7 * np.max(np.abs(lam)) and math.isfinite(u)


def test_numerically_singular_pencil_falls_back_or_refuses(monkeypatch):
    """Below Tolerances.singular small systems take the quadratic route; large ones refuse rather than guess."""
    from wingflutter.numerics import boundary

    system = SYSTEMS["jones section"]()
    expected = kronecker_flutter_speeds(system)
    everything_singular = Tolerances(singular=1.0)
    assert np.ravel(kronecker_flutter_speeds(system, tolerances=everything_singular)) == pytest.approx(np.ravel(expected), rel=1e-10)
    monkeypatch.setattr(boundary, "MAX_COMPANION_STATES", 4)
    with pytest.raises(ValueError, match="numerically singular"):
        kronecker_flutter_speeds(system, tolerances=everything_singular)


# A Peters section with 10 inflow states (design 69 of random_sections(100, seed=7) in
# tests/numerics/test_state_batch.py) whose first Hopf point, 6.6 m/s, lies at 1e-5 of its
# balance speed in theta = 1/U^2: the pencil without its known kernel projected out left the
# candidate 3e-3 off, outside the window in which it is polished, and the per-design route lost it.
LOW_HOPF = TypicalSection(semichord=0.2722156192672923, mass_per_span=2.284898304440836,
                          pitch_inertia=0.02861727920730571, elastic_axis=-0.4610228699893826,
                          cg_offset=0.11333256214330084, plunge_stiffness=9692.378429357674,
                          pitch_stiffness=57.71953386994783)
LOW_HOPF_DENSITY = 0.5485430554394806


def test_per_design_and_batch_find_a_hopf_point_among_the_kernel_round_off():
    """The exact boundary's first flutter point of LOW_HOPF, per design and in the batch (one
    pencil), against an independent root finder: Brent's method on Re lambda(U) of the branch,
    whose sign changes between 6.5 and 6.7 m/s. The crossing is defined only to the round-off of
    sigma (about 1e-9 1/s against a slope of 5e-3 1/m: 3e-8 relative); measured 4e-8 per design."""
    from wingflutter.campaign.batch_state import solve_state_batch
    from wingflutter.numerics.boundary import _hopf_candidates, exact_boundary

    system = Peters(states=10).system(LOW_HOPF, LOW_HOPF_DENSITY)

    def sigma(u):
        lam = np.linalg.eigvals(system.matrix(u))
        return lam[np.argmin(np.abs(lam - 68.854j))].real

    assert sigma(6.5) < 0.0 < sigma(6.7)
    reference = scipy.optimize.brentq(sigma, 6.5, 6.7, xtol=1e-15, rtol=1e-15)
    # The per-design pencil (the batch's) has a candidate within hopf_window, 1e-3 (measured
    # 3e-4 off); without the projection the nearest was 7.29 m/s, 10 % off, reached only by the
    # wide window of an ill-conditioned pencil.
    candidates, _ = _hopf_candidates(system)
    assert np.min(np.abs(candidates - reference)) <= Tolerances().hopf_window * reference
    flutter = [p for p in exact_boundary(system) if p.kind == "flutter"]
    assert flutter[0].direction == 1
    assert flutter[0].speed == pytest.approx(reference, rel=1e-7)
    fields = ("semichord", "mass_per_span", "pitch_inertia", "elastic_axis", "cg_offset", "plunge_stiffness",
              "pitch_stiffness")
    batch = solve_state_batch(Peters(states=10), **{f: np.array([getattr(LOW_HOPF, f)]) for f in fields},
                              density=np.array([LOW_HOPF_DENSITY]), speed_min=0.0, speed_max=250.0)
    # The batch's Newton iteration stops once sigma is within round_off_margin (16) times its
    # round-off bound (numerics/state_batch.py), earlier than the per-design polish: measured 1.3e-7.
    assert batch.flutter_speed[0] == pytest.approx(reference, rel=1e-6)


def random_peters_10(count):
    """Peters-10 systems of the first ``count`` sections of random_sections(100, seed=7) in
    tests/numerics/test_state_batch.py, with the sections and densities."""
    from test_state_batch import random_sections

    sections, densities = random_sections(count, seed=7)
    return [Peters(states=10).system(s, rho) for s, rho in zip(sections, densities)], sections, densities


def test_per_design_and_batch_find_a_hopf_point_far_from_the_balance_shift():
    """Design 20 of the Peters-10 sections crosses at 13.66 m/s, where its ill-conditioned pencil
    (rcond 1e-12) put its candidate at 16.07 m/s, 18 % off and outside the wide window: both
    routes missed it. Re-shifted on the candidate the pencil finds it; the first flutter point per
    design and in the batch against Brent's method on Re lambda(U) of the branch (its sign changes
    between 13.6 and 13.7 m/s), to the crossing's first-order round-off (its eigenvalue's condition
    number is large: 4e-4 relative; measured 7e-7 per design)."""
    from wingflutter.campaign.batch_state import solve_state_batch
    from wingflutter.numerics.boundary import exact_boundary

    systems, sections, densities = random_peters_10(21)
    system = systems[20]

    def sigma(u):
        lam = np.linalg.eigvals(system.matrix(u))
        return lam[np.argmin(np.abs(lam - 124.5287j))].real

    assert sigma(13.6) < 0.0 < sigma(13.7)
    reference = scipy.optimize.brentq(sigma, 13.6, 13.7, xtol=1e-15, rtol=1e-15)
    allowed = crossing_round_off(system, reference, 124.5287)
    flutter = [p for p in exact_boundary(system) if p.kind == "flutter"]
    assert flutter[0].direction == 1
    assert flutter[0].speed == pytest.approx(reference, rel=allowed)
    fields = ("semichord", "mass_per_span", "pitch_inertia", "elastic_axis", "cg_offset", "plunge_stiffness",
              "pitch_stiffness")
    batch = solve_state_batch(Peters(states=10), **{f: np.array([getattr(sections[20], f)]) for f in fields},
                              density=densities[20:21], speed_min=0.0, speed_max=250.0)
    assert batch.flutter_speed[0] == pytest.approx(reference, rel=allowed)


def test_no_duplicate_flutter_points_on_random_peters_10_sections():
    """The per-design flutter points up to 1,000 m/s of 60 Peters-10 sections, each checked by the
    eigenvalues of A(U) at U (1 -+ 1e-5): the branch nearest i omega changes the sign of its
    growth there, in the point's direction, and no two points lie within that distance of each
    other. Candidates re-shifted onto one crossing gave it twice, 5e-9 to 2e-8 apart (designs 6
    and 24, at 433 and 456 m/s). Points beyond 1,000 m/s (up to 8e6 m/s) are neutral to the
    round-off of growths there, 1e-9 of |lambda|, and are not checked."""
    from wingflutter.numerics.boundary import exact_boundary

    delta = 1e-5
    systems, _, _ = random_peters_10(60)
    checked = 0
    for system in systems:
        points = [p for p in exact_boundary(system) if p.kind == "flutter" and p.speed <= 1000.0]
        speeds = np.array([p.speed for p in points])
        assert np.all(np.diff(speeds) > 2.0 * delta * speeds[1:])
        for p in points:
            below, above = (_branch_growth(system, p.speed * (1.0 + side * delta), p.frequency) for side in (-1.0, 1.0))
            assert np.sign(above) - np.sign(below) == 2 * p.direction
            checked += 1
    assert checked >= 40


def _branch_growth(system, u, frequency):
    """Re lambda [1/s] of the eigenvalue of A(u) nearest i ``frequency``."""
    lam = np.linalg.eigvals(system.matrix(u))
    return lam[np.argmin(np.abs(lam - 1j * frequency))].real


# Design 415 of the benchmark's random sections (benchmarks/bench_state_batch.py, seed 3): a Peters-10
# section whose ill-conditioned pencil left its first candidate far enough off that the batch's Newton
# iteration stopped 9e-4 from the crossing (at 8.6794 m/s, sigma = +3.6e-7 1/s).
FAR_CANDIDATE = TypicalSection(semichord=1.0, mass_per_span=42.93573832601781, pitch_inertia=16.083520463272716,
                               elastic_axis=-0.33197193728667923, cg_offset=0.22699688535966042,
                               plunge_stiffness=166461.9682139976, pitch_stiffness=40208.80115818179)


def test_a_reshifted_candidate_is_polished_to_its_crossing_in_the_batch():
    """The root nearest an ill-conditioned pencil's candidate, re-solved alone (inverse and Rayleigh-quotient
    iteration), lets the batch's Newton iteration reach the crossing: the growth of the branch (eigvals, an
    independent method) changes sign within 3e-5 of the batch's U_F (measured 5.7e-6 from Brent's root of
    it, where sigma is smooth to 1e-12 of its 4.5e-8 change over 1e-4)."""
    from wingflutter.campaign.batch_state import solve_state_batch

    system = Peters(states=10).system(FAR_CANDIDATE, 1.225)

    def sigma(u):
        lam = np.linalg.eigvals(system.matrix(u))
        return lam[np.argmin(np.abs(lam - 70.7337j))].real

    fields = ("semichord", "mass_per_span", "pitch_inertia", "elastic_axis", "cg_offset", "plunge_stiffness",
              "pitch_stiffness")
    batch = solve_state_batch(Peters(states=10), **{f: np.array([getattr(FAR_CANDIDATE, f)]) for f in fields},
                              density=np.array([1.225]), speed_min=0.0, speed_max=250.0)
    speed = batch.flutter_speed[0]
    assert sigma(speed * (1.0 - 3e-5)) < 0.0 < sigma(speed * (1.0 + 3e-5))


def test_no_neutral_point_at_the_round_off_of_infinite_speed():
    """Designs 51 and 83 of random_peters_10 have a branch whose growth tends to zero like 1/U without
    changing sign (eigvals of A(U): of one sign within 10 % about 3.4e6 and 7.5e6 m/s, at 3e-11 and 5e-13
    of |lambda|): their pencils' double root at theta = 0 split by round-off gave flutter points there.
    None is found above 1e5 m/s now, while design 67 keeps its genuine crossing at 2.92e4 m/s (the
    growth changes sign within 1 % of it, at 2e-10 of |lambda| either side)."""
    from wingflutter.numerics.boundary import exact_boundary

    systems, _, _ = random_peters_10(84)
    for i in (51, 83):
        assert not [p for p in exact_boundary(systems[i]) if p.kind == "flutter" and p.speed > 1e5]
    high = [p for p in exact_boundary(systems[67]) if p.kind == "flutter" and p.speed > 1e4]
    assert len(high) == 1 and high[0].speed == pytest.approx(2.92e4, rel=1e-3)
    for factor, sign in ((0.99, 1.0), (1.01, -1.0)):
        lam = np.linalg.eigvals(systems[67].matrix(high[0].speed * factor))
        assert sign * lam[np.argmin(np.abs(lam - 1j * high[0].frequency))].real > 0.0
