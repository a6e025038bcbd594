"""The p-method's decisions: one refinement, one test of instability, the exact boundary first.

Every check compares against a closed form (the Routh-Hurwitz quadratic, U_D = sqrt(8) b omega_alpha
of the Hodges & Pierce section, an eigenvalue solve of A(U) at one speed) or against the same
analysis with other tolerances; none compares a result with the function that produced it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hp_case import HP
from wingflutter import Flow, QuasiSteady, SpeedGrid, Steady, TypicalSection, analyze
from wingflutter.core.tolerances import Tolerances, is_unstable
from wingflutter.flutter.p_method import PMethod
from wingflutter.numerics.boundary import first_flutter_speed_2dof, refine_crossing

MODELS = {"steady": Steady(), "quasi-steady+apparent-mass": QuasiSteady(apparent_mass=True)}


def unit_section(**changes) -> TypicalSection:
    """Hodges & Pierce with b = omega_alpha = rho = 1, so that speeds are U / (b omega_alpha)."""
    return TypicalSection.from_nondimensional(**{**HP, **changes}, semichord=1.0, pitch_frequency=1.0, density=1.0)


def flow(lo=0.0, hi=4.0, step=0.01) -> Flow:
    return Flow(density=1.0, grid=SpeedGrid(speed_min=lo, speed_max=hi, speed_step=step))


def nearest_root(system, u, value):
    lam = np.linalg.eigvals(system.matrix(u))
    return lam[np.argmin(np.abs(lam - value))]


@pytest.mark.parametrize("model", sorted(MODELS))
@pytest.mark.parametrize("offset", [0.0, 0.3])
def test_refine_crossing_lands_on_the_closed_form_flutter_speed(model, offset):
    """A step [u0, u0 + 0.05] around the closed-form U_F (or starting exactly on it) refines to it.

    Quasi-steady: a simple crossing, to 1e-12. Steady: a defective one (sigma ~ sqrt(U - U_F)),
    located only to the zone below U_F where the round-off of the nearly defective pair,
    eps |lambda| / (c sqrt(U_F - U)), exceeds the refinement level probe_growth |lambda|: 1e-9.
    """
    system = MODELS[model].system(unit_section(), 1.0)
    u_f, omega = first_flutter_speed_2dof(system.second_order)
    u0 = u_f - offset * 0.05
    u1 = u0 + 0.05
    l0 = nearest_root(system, u0, 1j * omega)
    # Past an undamped coalescence the pair +-sigma + i omega is equidistant from i omega: the
    # growing member is chosen by its sign, not by whichever the solver lists first.
    upper = [x for x in np.linalg.eigvals(system.matrix(u1)) if x.imag > 0.0]
    l1 = max(upper, key=lambda x: x.real)
    guess = lambda u: l0 + (u - u0) / (u1 - u0) * (l1 - l0)  # noqa: E731 - the branch across the step
    speed, value = refine_crossing(system, u0, u1, guess)
    assert speed == pytest.approx(u_f, rel=1e-9 if system.undamped else 1e-12)
    # Below an undamped coalescence the two frequencies split like sqrt(U_F - U): 1e-9 in U is 3e-5 in omega.
    assert abs(value.imag) == pytest.approx(omega, rel=1e-4 if system.undamped else 1e-9)


def test_refine_crossing_of_a_real_root_through_zero():
    """Quasi-steady: the aperiodic root crosses zero at U_D = sqrt(8) b omega_alpha (det K(U) = 0) to 1e-12."""
    system = MODELS["quasi-steady+apparent-mass"].system(unit_section(), 1.0)
    u0, u1 = 2.8, 2.9
    l0, l1 = (nearest_root(system, u, 0.0) for u in (u0, u1))
    assert is_unstable(np.linalg.eigvals(system.matrix(u1))).any()
    speed, value = refine_crossing(system, u0, u1, lambda u: l0 + (u - u0) / (u1 - u0) * (l1 - l0))
    assert speed == pytest.approx(math.sqrt(8.0), rel=1e-12) and abs(value) <= 1e-9


@pytest.mark.parametrize("model", sorted(MODELS))
def test_speeds_do_not_depend_on_the_instability_threshold(model):
    """The flutter speed (exact) and the sweep's own crossing (refined to sigma = 0) are the same for
    thresholds 2^-16 and 2^-24: the threshold only brackets the crossing, it does not place it."""
    results = [analyze(unit_section(), aero=MODELS[model], method=PMethod(tolerances=Tolerances(unstable=t)), flow=flow())
               for t in (2.0**-16, 2.0**-24)]
    assert results[0].flutter_speed == pytest.approx(results[1].flutter_speed, rel=1e-12)
    assert results[0].sweep_flutter_speed == pytest.approx(results[1].sweep_flutter_speed, rel=1e-10)
    assert results[0].sweep_flutter_speed == pytest.approx(results[0].exact_flutter_speed, rel=1e-10)


def test_every_disagreement_beyond_the_cross_check_is_a_note():
    """With cross_check = 0 a note appears exactly when a crossing's sweep speed differs from its exact speed."""
    result = analyze(unit_section(), aero=MODELS["quasi-steady+apparent-mass"],
                     method=PMethod(tolerances=Tolerances(cross_check=0.0)), flow=flow())
    differ = [c for c in result.crossings if c.sweep_speed is not None and c.sweep_speed != c.speed]
    notes = [n for n in result.notes if "differs from the exact boundary point" in n]
    assert len(notes) == len(differ)
    default = analyze(unit_section(), aero=MODELS["quasi-steady+apparent-mass"], flow=flow())
    assert default.notes == ()


@pytest.mark.parametrize("model", sorted(MODELS))
def test_envelope_start_reports_the_unstable_branch_frequency(model):
    """speed_min = 1.1 U_F: the flutter frequency is |omega| of the fastest-growing root of A(speed_min) itself."""
    section, aero = unit_section(), MODELS[model]
    system = aero.system(section, 1.0)
    u_min = 1.1 * first_flutter_speed_2dof(system.second_order)[0]
    result = analyze(section, aero=aero, flow=flow(lo=u_min, hi=2.5))
    lam = np.linalg.eigvals(system.matrix(u_min))
    growing = lam[np.argmax(lam.real)]
    assert result.flutter_speed == u_min
    assert result.flutter_frequency == pytest.approx(abs(growing.imag), rel=1e-12)


@pytest.mark.parametrize("scale", [1e-6, 1.0, 1e6])
def test_is_unstable_is_scale_free(scale):
    """Scaling every root by c > 0 (a change of time unit) changes no decision; sigma = 0 is stable."""
    lam = np.array([1e-7 + 1j, -1e-3 + 2j, 2e-6 + 0.5j, 0.0, -1.0])
    assert list(is_unstable(scale * lam)) == [False, False, True, False, False]


def test_tolerances_keep_their_documented_relations():
    """speed = unstable^2 and probe_growth = eps / probe, as docs/theory.md states."""
    t = Tolerances()
    assert t.speed == t.unstable**2
    assert t.probe_growth == np.finfo(float).eps / t.probe
    with pytest.raises(TypeError):
        Tolerances(2.0**-20)  # keyword-only
