"""The Wing input (issue 5): spanwise laws, the WingStructure it builds, and bad input."""

import math

import numpy as np
import pytest

from tests.validation_registry import validation
from wingflutter.core.validate import InputError
from wingflutter.geometry import EllipticalPlanform, RectangularPlanform, TabulatedPlanform, TrapezoidalPlanform
from wingflutter.structure.wing import SpanwiseTable
from wingflutter.structure.wing_model import ChordLaw, Wing

GOLAND = dict(elastic_axis=-0.34, cg_offset=0.2, mass_per_span=35.71, pitch_inertia=8.64,
              bending_stiffness=9.77e6, torsional_stiffness=0.987e6)


def _wing(planform=None, **kw):
    args = {**GOLAND, **kw}
    return Wing(planform=planform or RectangularPlanform(semi_span=6.096, chord=1.8288), **args)


@validation(kind="property", source="closed form: uniform clamped-free beam and shaft, omega = lambda^2 sqrt(EI/(m L^4)), (pi/2L) sqrt(GJ/I)",
            tolerance="1e-10 relative (Gauss quadrature of the exact modes)")
def test_uniform_uncoupled_frequencies_closed_form():
    """Without CG offset, one bending and one torsion mode give the exact uncoupled frequencies."""
    wing = _wing(cg_offset=0.0, bending_modes=1, torsion_modes=1)
    lam = 1.8751040687119611
    omega_h = lam**2 * math.sqrt(9.77e6 / (35.71 * 6.096**4))
    omega_a = math.pi / (2 * 6.096) * math.sqrt(0.987e6 / 8.64)
    assert np.sort(wing.in_vacuo_modes().omega) == pytest.approx(sorted([omega_h, omega_a]), rel=1e-10)
    assert wing.uncoupled_torsion_frequency() == pytest.approx(omega_a, rel=1e-10)
    assert wing.reference_frequency() == pytest.approx(omega_a, rel=1e-10)


def test_cg_offset_distance_is_x_alpha_times_local_semichord():
    trap = TrapezoidalPlanform(semi_span=5.0, root_chord=2.0, tip_chord=1.0)
    wing = _wing(trap)
    y = np.linspace(0.0, 5.0, 11)
    x = wing.structure().properties(y).cg_offset_distance
    assert x == pytest.approx(0.2 * 0.5 * trap.chord(y), rel=1e-14)
    rect = _wing()
    assert rect.structure().cg_offset_distance == pytest.approx(0.2 * 0.9144)


def test_chord_law_on_tapered_wing_is_tabulated_accurately():
    """GJ ~ c^4 on a 2:1 taper: the tabulation (41 tip-clustered stations) is within 1e-3."""
    trap = TrapezoidalPlanform(semi_span=5.0, root_chord=2.0, tip_chord=1.0)
    wing = _wing(trap, torsional_stiffness=ChordLaw(root_value=1e6, exponent=4))
    y = np.linspace(0.0, 5.0, 57)
    exact = 1e6 * (trap.chord(y) / 2.0) ** 4
    tab = wing.structure().properties(y).torsional_stiffness
    assert tab == pytest.approx(exact, rel=1e-3)
    assert wing.property_at("torsional_stiffness", y) == pytest.approx(exact, rel=1e-14)
    assert wing.structure().properties(np.array([5.0])).torsional_stiffness[0] == pytest.approx(1e6 / 16)


def test_reference_values_are_mac_based():
    trap = TrapezoidalPlanform(semi_span=5.0, root_chord=2.0, tip_chord=1.0)
    wing = _wing(trap)
    assert wing.reference_chord() == pytest.approx(trap.mean_aerodynamic_chord)
    assert wing.reference_semichord() == pytest.approx(0.5 * trap.mean_aerodynamic_chord)


def test_elliptical_wing_builds_with_zero_tip_chord():
    wing = _wing(EllipticalPlanform(semi_span=5.0, root_chord=2.0))
    assert wing.local_semichord(5.0) == 0.0
    assert np.all(np.isfinite(wing.in_vacuo_modes().omega))


def test_spanwise_tables_are_accepted():
    table = SpanwiseTable(stations=(0.0, 3.0, 6.096), values=(40.0, 35.0, 30.0))
    wing = _wing(mass_per_span=table)
    assert wing.structure().properties(np.array([3.0])).mass_per_span[0] == pytest.approx(35.0)


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: _wing(TabulatedPlanform(stations=(0.0, 2.0, 4.0), chords=(1.0, 0.0, 0.5))), "chord must be positive"),
        (lambda: _wing(TrapezoidalPlanform(semi_span=4.0, root_chord=1.0, tip_chord=1.5)), "tip_chord must not exceed"),
        (lambda: _wing(mass_per_span=SpanwiseTable(stations=(), values=())), "stations"),
        (lambda: _wing(mass_per_span=SpanwiseTable(stations=(0.0, 4.0, 3.0), values=(1.0, 2.0, 3.0))), "strictly increasing"),
        (lambda: _wing(mass_per_span=SpanwiseTable(stations=(0.0, 3.0), values=(1.0, 2.0))), "cover"),
        (lambda: _wing(mass_per_span=-1.0), "mass_per_span"),
        (lambda: _wing(elastic_axis=1.2), "elastic_axis"),
        (lambda: _wing(pitch_inertia=0.5), "pitch_inertia"),
        (lambda: _wing(bending_modes=0), "bending_modes"),
        (lambda: _wing(torsion_modes=10**6), "at most 50"),
        (lambda: _wing(EllipticalPlanform(semi_span=5.0, root_chord=2.0), torsional_stiffness=ChordLaw(root_value=1e6, exponent=4)), "vanishes"),
        (lambda: ChordLaw(root_value=1.0, exponent=-1.0), "exponent"),
    ],
)
def test_bad_wing_input_names_the_parameter(make, match):
    with pytest.raises(InputError, match=match):
        make()
