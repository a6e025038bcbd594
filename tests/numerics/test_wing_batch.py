"""Wings in batches (issue 16, item 2): stacked assembly and batched exact flutter of strip wings.

The stacked Rayleigh-Ritz and state matrices of a :class:`~wingflutter.structure.wing_stack.WingStack`
are compared with each wing's own reduction (:meth:`Wing.modal`, ``system``), and the batch's
flutter and divergence speeds and statuses (:func:`wingflutter.campaign.wing_batch.solve_wing_batch`)
with the per-design p-method (``analyze_wing(..., method=PMethod())``), design by design, on
random Goland-like wings (EI, GJ, mass, inertia, CG and elastic-axis offsets varied by +-30 %).
The per-design p-method is independent of the batch: it sweeps and tracks the state-space roots
in U and finds its exact boundary as the real roots of the bialternate pencil of A(U), polished
on the branch's growth; the batch scans the harmonic problem [A(u) - Z K] q = 0 in u = U / omega.
"""

import math

import numpy as np
import pytest

from wingflutter.aero.strip import StripJones, StripPeters, StripQuasiSteady, StripSteady, StripTheodorsen
from wingflutter.campaign import status
from wingflutter.campaign.per_design import design_status
from wingflutter.campaign.wing_batch import solve_wing_batch
from wingflutter.core.sweep import SpeedGrid
from wingflutter.core.validate import InputError
from wingflutter.flutter.analysis import Flow
from wingflutter.flutter.p_method import PMethod
from wingflutter.flutter.wing_analysis import analyze_wing
from wingflutter.geometry import RectangularPlanform, TrapezoidalPlanform
from wingflutter.numerics import wing_batch
from wingflutter.numerics.continuation import eigenvalue_slopes
from wingflutter.structure.wing import SpanwiseTable
from wingflutter.structure.wing_model import ChordLaw, Wing
from wingflutter.structure.wing_stack import WingStack

RHO, SPEED_MAX = 1.225, 250.0
GOLAND = dict(semi_span=6.096, chord=1.8288, elastic_axis=-0.34, cg_offset=0.2, mass_per_span=35.71, pitch_inertia=8.64,
              bending_stiffness=9.77e6, torsional_stiffness=0.987e6)
VARIED = ("elastic_axis", "cg_offset", "mass_per_span", "pitch_inertia", "bending_stiffness", "torsional_stiffness")
# The stacked matrices are each wing's own up to the round-off of eta = y / L (1e-15 measured).
ASSEMBLY = 1e-13
# The bar for state-space models; both routes converge to round-off (2e-12 measured).
REL = 1e-9
# The per-design speed grid: the exact points do not depend on it, and a coarse grid keeps the
# per-design p-method cheap (50 ms a quasi-steady design, 0.4 s a Jones one).
STEP = 10.0


def goland_factors(n: int, seed: int) -> np.ndarray:
    """Factors in [0.7, 1.3] on the varied Goland properties, one row per design."""
    return np.random.default_rng(seed).uniform(0.7, 1.3, (n, len(VARIED)))


def goland_wing(factors) -> Wing:
    props = {name: GOLAND[name] * f for name, f in zip(VARIED, factors)}
    return Wing(planform=RectangularPlanform(semi_span=GOLAND["semi_span"], chord=GOLAND["chord"]), **props)


def goland_arrays(factors: np.ndarray) -> dict:
    return dict(semi_span=np.full(factors.shape[0], GOLAND["semi_span"]), root_chord=GOLAND["chord"],
                **{name: GOLAND[name] * factors[:, i] for i, name in enumerate(VARIED)})


def relative_error(a, b) -> float:
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def test_stacked_rayleigh_ritz_and_state_matrices_equal_each_wing():
    factors = goland_factors(4, seed=1)
    wings = [goland_wing(f) for f in factors]
    tapered = [Wing(planform=TrapezoidalPlanform(semi_span=7.0 * f[0], root_chord=2.2, tip_chord=1.1 * f[1]),
                    elastic_axis=SpanwiseTable(stations=(0.0, 2.0 * f[0], 7.0 * f[0]), values=(-0.3, -0.2, -0.25)),
                    cg_offset=0.15 * f[2], mass_per_span=ChordLaw(root_value=40.0 * f[3], exponent=2.0),
                    pitch_inertia=ChordLaw(root_value=10.0, exponent=3.0),
                    bending_stiffness=SpanwiseTable(stations=(0.0, 3.0 * f[0], 7.0 * f[0]), values=(1e7 * f[4], 8e6, 3e6)),
                    torsional_stiffness=ChordLaw(root_value=1.2e6 * f[5], exponent=4.0), bending_modes=4, torsion_modes=2)
               for f in factors[:3]]
    stacks = [(WingStack.from_wings(wings), wings), (WingStack.from_arrays(**goland_arrays(factors)), wings),
              (WingStack.from_wings(tapered), tapered)]
    for stack, group in stacks:
        modal = stack.modal()
        for d, wing in enumerate(group):
            assert relative_error(modal.mass[d], wing.modal().mass) < ASSEMBLY
            assert relative_error(modal.stiffness[d], wing.modal().stiffness) < ASSEMBLY
        for aero in (StripQuasiSteady(apparent_mass=True, finite_span=True, tip_loss="elliptic"), StripJones(),
                     StripPeters(states=4)):
            stacked = aero.state_matrices(stack, RHO)
            for d, wing in enumerate(group):
                system = aero.system(wing, RHO)
                for a, b in zip(stacked, (system.a0, system.a1, system.a2)):
                    assert relative_error(a[d], b) < ASSEMBLY


def test_from_arrays_tables_split_panels_as_a_wing_does():
    stations = (0.0, 0.4, 1.0)
    gj = np.array([[1.1e6, 0.9e6, 0.5e6], [0.9e6, 0.8e6, 0.6e6]])
    stack = WingStack.from_arrays(semi_span=[6.0, 7.5], root_chord=[1.8, 2.0], tip_chord=[0.9, 1.2], elastic_axis=-0.3,
                                  cg_offset=[0.2, 0.1], mass_per_span=[30.0, 35.0], pitch_inertia=[8.0, 9.0],
                                  bending_stiffness=[9e6, 1e7], torsional_stiffness=gj, stations=stations)
    for d in range(2):
        length = stack.semi_span[d]
        wing = Wing(planform=TrapezoidalPlanform(semi_span=length, root_chord=[1.8, 2.0][d], tip_chord=[0.9, 1.2][d]),
                    elastic_axis=-0.3, cg_offset=[0.2, 0.1][d], mass_per_span=[30.0, 35.0][d], pitch_inertia=[8.0, 9.0][d],
                    bending_stiffness=[9e6, 1e7][d],
                    torsional_stiffness=SpanwiseTable(stations=tuple(length * np.array(stations)), values=tuple(gj[d])))
        assert stack.eta.size == wing.modal().quadrature_y.size
        assert relative_error(stack.modal().stiffness[d], wing.modal().stiffness) < ASSEMBLY
        assert stack.reference_semichord[d] == pytest.approx(wing.reference_semichord(), rel=1e-15)
        assert stack.aspect_ratio[d] == pytest.approx(wing.aspect_ratio, rel=1e-15)


def _uncertainty(aero, wing, speed: float) -> float:
    """|sigma| / |d sigma / dU| [m/s] of the per-design flutter point: how far it can be from its own root."""
    system = aero.system(wing, RHO)
    values, right = np.linalg.eig(system.matrix(np.array([speed])))
    j = int(np.argmin(np.abs(values[0].real)))
    slope = eigenvalue_slopes(right, (system.a1 + 2.0 * speed * system.a2)[None])[0, j]
    return abs(values[0, j].real / slope.real)


def _nan(x) -> float:
    return math.nan if x is None else float(x)


def _agree(batch: float, reference: float, slack: float = 0.0) -> bool:
    if math.isnan(reference) or math.isnan(batch):
        return math.isnan(reference) and math.isnan(batch)
    return abs(batch - reference) <= REL * abs(reference) + slack


def _compare(aero, factors, *, speed_min=0.0):
    """Every design's batch result against its per-design p-method analysis."""
    wings = [goland_wing(f) for f in factors]
    got = solve_wing_batch(WingStack.from_arrays(**goland_arrays(factors)), aero, density=RHO, speed_min=speed_min,
                           speed_max=SPEED_MAX)
    flow = Flow(density=RHO, grid=SpeedGrid(speed_min=speed_min, speed_max=SPEED_MAX, speed_step=STEP))
    names = status.status_names(got.status)
    seen = set()
    for d, wing in enumerate(wings):
        ref = analyze_wing(wing, aero=aero, method=PMethod(), flow=flow).result
        seen.add(design_status(ref, SPEED_MAX))
        exact = _nan(ref.exact_flutter_speed)
        # A slow crossing (a hump rising through zero at a few m/s) leaves the per-design polish
        # off its root by about one Newton step |sigma| / |d sigma / dU| (4e-5 relative measured
        # at U = 0.69 m/s), beyond the round-off the batch's root reaches: the comparison allows
        # twice that step (its linear estimate, with room for the curvature).
        slack = 0.0 if math.isnan(exact) else 2.0 * _uncertainty(aero, wing, exact)
        assert _agree(got.exact_flutter_speed[d], exact, slack), (d, got.exact_flutter_speed[d], exact)
        assert _agree(got.flutter_speed[d], _nan(ref.flutter_speed), slack), (d, got.flutter_speed[d], ref.flutter_speed)
        assert _agree(got.divergence_speed[d], _nan(ref.divergence_speed)), (d, got.divergence_speed[d], ref.divergence_speed)
        assert bool(got.unstable_from_zero[d]) == ref.unstable_from_zero
        assert names[d] == design_status(ref, SPEED_MAX), (d, names[d], design_status(ref, SPEED_MAX))
    return seen


@pytest.mark.parametrize("apparent_mass", [True, False])
def test_quasi_steady_wings_equal_the_per_design_p_method(apparent_mass):
    seen = _compare(StripQuasiSteady(apparent_mass=apparent_mass), goland_factors(24, seed=7))
    # The designs cover flutter and instability from rest (without apparent mass every one is).
    assert status.UNSTABLE_FROM_ZERO in seen and (status.FLUTTER in seen or not apparent_mass)


def test_jones_wings_equal_the_per_design_p_method():
    assert status.FLUTTER in _compare(StripJones(), goland_factors(6, seed=8))


def test_envelope_from_above_zero_follows_the_p_method():
    # From 30 m/s some designs start unstable (the p-method reports speed_min) or flutter above it.
    seen = _compare(StripQuasiSteady(apparent_mass=True), goland_factors(12, seed=9), speed_min=30.0)
    assert status.FLUTTER in seen


def test_a_count_that_disagrees_leaves_the_design_undecided(monkeypatch):
    # A scan that misses every crossing (its finder replaced by one that finds none) leaves the
    # unstable roots at speed_max unaccounted for: no flutter speed is given, even after the
    # widened lattices, and the status says the batch could not decide.
    factors = goland_factors(3, seed=8)
    stack = WingStack.from_arrays(**goland_arrays(factors))
    decided = solve_wing_batch(stack, StripJones(), density=RHO, speed_min=0.0, speed_max=SPEED_MAX)
    assert np.all(decided.undecided == wing_batch.DECIDED) and np.all(np.isfinite(decided.flutter_speed))
    passes = []

    def blind(whitened, designs, lo, hi, widen):
        passes.append(widen)
        empty = np.zeros(0)
        return empty.astype(int), empty, empty, empty.astype(np.int8)

    monkeypatch.setattr(wing_batch, "_crossings", blind)
    missed = solve_wing_batch(stack, StripJones(), density=RHO, speed_min=0.0, speed_max=SPEED_MAX)
    assert passes == [wing_batch.EXTENSION**i for i in range(wing_batch.EXTENSIONS + 1)]
    assert np.all(missed.undecided == wing_batch.NOT_COUNTED)
    assert np.all(np.isnan(missed.flutter_speed)) and np.all(np.isnan(missed.exact_flutter_speed))
    np.testing.assert_array_equal(missed.divergence_speed, decided.divergence_speed)
    assert set(status.status_names(missed.status)) == {status.NOT_CONVERGED}
    assert missed.reason(0).startswith("the crossings found do not account")


def test_the_batch_refuses_what_it_does_not_solve():
    stack = WingStack.from_arrays(**goland_arrays(goland_factors(2, seed=1)))
    for aero in (StripSteady(), StripTheodorsen()):
        with pytest.raises(InputError, match="quasi-steady, Jones or Peters"):
            solve_wing_batch(stack, aero, density=RHO, speed_min=0.0, speed_max=SPEED_MAX)
    with pytest.raises(InputError, match="speed_min < speed_max"):
        solve_wing_batch(stack, StripJones(), density=RHO, speed_min=100.0, speed_max=50.0)
    one = goland_wing(np.ones(len(VARIED)))
    other = Wing(planform=RectangularPlanform(semi_span=6.0, chord=1.8), elastic_axis=-0.3, cg_offset=0.2,
                 mass_per_span=35.0, pitch_inertia=8.6, bending_stiffness=9.8e6,
                 torsional_stiffness=SpanwiseTable(stations=(0.0, 3.0, 6.0), values=(1e6, 9e5, 8e5)))
    with pytest.raises(InputError, match="one layout"):
        WingStack.from_wings([one, other])
    with pytest.raises(InputError, match="mode counts"):
        WingStack.from_wings([one, Wing(planform=one.planform, elastic_axis=-0.34, cg_offset=0.2, mass_per_span=35.71,
                                        pitch_inertia=8.64, bending_stiffness=9.77e6, torsional_stiffness=0.987e6,
                                        bending_modes=4)])
    with pytest.raises(InputError, match="pitch_inertia"):
        WingStack.from_arrays(**{**goland_arrays(goland_factors(2, seed=1)), "pitch_inertia": [8.64, 0.1]})
