"""Batched hard / soft classification of Jones and Peters sections against the per-design classifier (issue 16, item 1).

The batch (:func:`wingflutter.campaign.batch_state.solve_state_batch`, kernel
:mod:`wingflutter.numerics.state_mechanism`) continues the two structural roots from rest on a
coarse grid and minimises their relative frequency separation on [speed_min, U_F]; the
reference is ``analyze(section, aero, PMethod())``, whose classifier reads the same rule off the
tracked sweep of its grid (an independent tracker: predictor-corrector continuation of every
root). The two definitions differ by the per-design grid's resolution (``mechanism_band``): the
labels must agree except for designs whose per-design separation lies within one grid step's
variation of the tolerance, and the separations must agree to that variation plus 1e-6 (the
batch's own error: its bracket is narrowed to 1/128 of [speed_min, U_F] and refined by a
parabola). A dense independent sweep that ends exactly at U_F checks the batch's own error.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from mechanism_band import grid_resolution
from test_state_batch import CASES, FIELDS, MODELS, batch, random_sections
from wingflutter.campaign.batch import MECHANISMS
from wingflutter.campaign.batch_state import solve_state_batch
from wingflutter.core.sweep import SpeedGrid
from wingflutter.flutter.analysis import Flow, analyze
from wingflutter.flutter.classify import Classifier, closest_separation
from wingflutter.flutter.p_method import PMethod
from wingflutter.numerics.eigen_sweep import eigen_sweep

# The batch's own error on the separation [-] beside the per-design grid's resolution.
BATCH_ERROR = 1e-6
# Grid steps of the per-design reference: its cost is mostly the exact boundary and the notes, not the grid.
STEPS = 300


def compare(aero, sections, densities, lo, hi, found):
    """(designs whose labels differ outside the band, designs inside the band, designs compared)."""
    wrong, excused, compared = [], [], 0
    for i, section in enumerate(sections):
        grid = SpeedGrid(speed_min=lo[i], speed_max=hi[i], speed_step=(hi[i] - lo[i]) / STEPS)
        result = analyze(section, aero=aero, method=PMethod(), flow=Flow(density=densities[i], grid=grid))
        mine = MECHANISMS[found.mechanism[i]]
        if result.flutter_speed is None:
            assert mine == "none" and np.isnan(found.closest_separation[i])
            continue
        compared += 1
        reference = result.mechanism_inputs.closest_separation
        band = grid_resolution(result)
        assert abs(found.closest_separation[i] - reference) <= band + BATCH_ERROR, (i, found.closest_separation[i],
                                                                                      reference, band)
        if abs(reference - result.mechanism_inputs.tolerance) <= band:
            excused.append(i)
        elif mine != result.mechanism:
            wrong.append(i)
    return wrong, excused, compared


@pytest.mark.parametrize("model", sorted(MODELS))
def test_random_designs_have_the_per_design_mechanism(model):
    """120 random sections: the label of analyze, except within the grid's resolution of the tolerance."""
    aero = MODELS[model]
    sections, densities = random_sections(120, seed=29)
    hi = np.array([5.0 * s.semichord * s.pitch_frequency for s in sections])
    lo = np.zeros(hi.size)
    found = batch(aero, sections, densities, lo, hi)
    assert not found.mechanism_ambiguous.any()
    wrong, excused, compared = compare(aero, sections, densities, lo, hi, found)
    print(model, 'excused', len(excused), 'of', compared)
    assert not wrong
    # Not vacuous: both labels occur, and the band excuses few designs.
    assert {1, 2} <= set(found.mechanism.tolist()) and compared > 80 and len(excused) <= 0.05 * compared


@pytest.mark.parametrize("model", sorted(MODELS))
def test_the_envelope_rules_have_the_per_design_mechanism(model):
    """speed_min > 0 (branches carried from rest), U_F = speed_min and unstable from rest (U_F = 0):
    the separation at speed_min alone or on [speed_min, U_F], as analyze reads it."""
    aero = MODELS[model]
    names = sorted(CASES)
    sections = [CASES[n][0] for n in names]
    lo, hi = (np.array([CASES[n][k] for n in names]) for k in (1, 2))
    found = batch(aero, sections, np.full(len(names), 1.225), lo, hi)
    wrong, _, compared = compare(aero, sections, np.full(len(names), 1.225), lo, hi, found)
    assert not wrong and compared >= 4
    unstable = type(aero)(lift_slope=4.0 * math.pi)
    sections, densities = random_sections(8, seed=3)
    lo, hi = np.zeros(8), np.full(8, 300.0)
    found = batch(unstable, sections, densities, lo, hi)
    assert found.unstable_from_zero.any()
    wrong, _, _ = compare(unstable, sections, densities, lo, hi, found)
    assert not wrong


@pytest.mark.parametrize("model", sorted(MODELS))
def test_the_separation_equals_a_dense_sweep_up_to_the_flutter_speed(model):
    """The batch's separation equals the classifier's on a tracked sweep of 4,001 speeds ending at U_F, to 1e-5."""
    aero = MODELS[model]
    sections, densities = random_sections(6, seed=41)
    found = batch(aero, sections, densities, 0.0, np.array([5.0 * s.semichord * s.pitch_frequency for s in sections]))
    checked = 0
    for i, section in enumerate(sections):
        if np.isnan(found.flutter_speed[i]):
            continue
        sweep = eigen_sweep(aero.system(section, densities[i]), np.linspace(0.0, found.flutter_speed[i], 4001))
        dense = closest_separation(sweep, found.flutter_speed[i], None, 0.1).closest_separation
        assert found.closest_separation[i] == pytest.approx(dense, abs=1e-5)
        checked += 1
    assert checked >= 3


def test_the_coalescence_tolerance_decides_per_design():
    """Each design's own tolerance: the label flips where the tolerance passes its separation."""
    sections, densities = random_sections(20, seed=29)
    arrays = {name: np.array([getattr(s, name) for s in sections]) for name in FIELDS}
    hi = np.array([5.0 * s.semichord * s.pitch_frequency for s in sections])
    loose = solve_state_batch(MODELS["jones"], **arrays, density=densities, speed_max=hi, coalescence_tolerance=0.1)
    flutter = np.flatnonzero((loose.closest_separation > 0.01) & (loose.closest_separation < 0.9))
    tol = np.full(hi.size, 0.1)
    tol[flutter] = loose.closest_separation[flutter] * np.where(np.arange(flutter.size) % 2, 0.99, 1.01)
    found = solve_state_batch(MODELS["jones"], **arrays, density=densities, speed_max=hi, coalescence_tolerance=tol)
    hard = [Classifier(coalescence_tolerance=t).classify(True, s) for t, s in zip(tol[flutter],
                                                                                 loose.closest_separation[flutter])]
    assert [MECHANISMS[m] for m in found.mechanism[flutter]] == hard and {"hard", "soft"} == set(hard)


# Peters designs of examples/planform_sweep.toml whose pitch mode goes real (a static divergence
# below U_F) and whose plunge mode then flutters: in 684, 852 and 1525 a real root of the pitch
# mode later pairs with a lag root into an oscillation that the plunge frequency comes within the
# tolerance of (hard); in 129 it pairs but stays apart (soft); in 903 it stays real up to U_F (soft).
# The batch's fast tracking leaves all of them open (a mode gone real, or the step before its
# exceptional point rejected at every grid).
PLANFORM_DESIGNS = (129, 684, 852, 903, 1525)


def test_a_mode_gone_real_is_decided_as_the_per_design_sweep_decides_it():
    """The planform designs above: decided in the batch, with the label of analyze on the same envelope."""
    import tomllib
    from pathlib import Path

    from wingflutter.campaign.sweep_def import sweep_from_dict
    from wingflutter.io.case import case_from_dict

    data = tomllib.loads((Path(__file__).resolve().parents[2] / "examples" / "planform_sweep.toml").read_text())
    sweep = sweep_from_dict({**data, "aero": {"model": "peters"}})
    cases = [case_from_dict(sweep.design_table(i)) for i in PLANFORM_DESIGNS]
    sections = [case.structure for case in cases]
    densities = np.array([case.flow.density for case in cases])
    lo, hi = np.zeros(len(cases)), np.full(len(cases), 300.0)
    found = batch(MODELS["peters 6"], sections, densities, lo, hi)
    assert not found.mechanism_ambiguous.any()
    wrong, excused, compared = compare(MODELS["peters 6"], sections, densities, lo, hi, found)
    assert not wrong and not excused and compared == len(cases)
    assert [MECHANISMS[m] for m in found.mechanism] == ["soft", "hard", "hard", "soft", "hard"]


# The per-design rule's grid ([lo, U_F] in CONTINUED_STEPS steps, a parabola at its minimum, no halvings)
# leaves it a few 1e-3 from the continuous minimum at the sharp minima of coalescing designs.
CONTINUED_ERROR = 1e-2


@pytest.mark.parametrize("model", sorted(MODELS))
def test_the_per_design_rule_in_the_batch_agrees_with_the_fast_tracking(model):
    """Random sections that the fast tracking decides: continued_separation (every root, the per-design
    acceptance and halving) finds the same separation to CONTINUED_ERROR and the same label outside it."""
    from wingflutter.core.tolerances import DEFAULT_TOLERANCES
    from wingflutter.flutter.classify import OSCILLATORY_FLOOR
    from wingflutter.numerics.state_batch import state_boundaries
    from wingflutter.numerics.state_mechanism import continued_separation, structural_separation

    aero = MODELS[model]
    sections, densities = random_sections(40, seed=7)
    f, (a0, a1, a2) = _state_matrices(aero, sections, densities)
    hi = 5.0 * f["semichord"] * np.array([s.pitch_frequency for s in sections])
    lo = np.zeros(hi.size)
    found = state_boundaries(a0, a1, a2, n_dof=2, speed_min=lo, speed_max=hi, tolerances=DEFAULT_TOLERANCES)
    idx = np.flatnonzero(found.flutter_speed > 0.0)
    args = (a0[idx], a1[idx], a2[idx], found.rest_values[idx], found.rest_slopes[idx], lo[idx], found.flutter_speed[idx])
    fast = structural_separation(*args, floor=OSCILLATORY_FLOOR)
    slow = continued_separation(*args, floor=OSCILLATORY_FLOOR)
    both = ~fast.ambiguous & np.isinf(fast.bound) & np.isfinite(fast.separation)
    assert both.sum() >= 20 and not slow.ambiguous.any()
    assert np.max(np.abs(slow.separation[both] - fast.separation[both])) <= CONTINUED_ERROR
    clear = both & (np.abs(fast.separation - 0.1) > CONTINUED_ERROR)
    assert np.array_equal(slow.separation[clear] <= 0.1, fast.separation[clear] <= 0.1)
    assert {True, False} <= set((fast.separation[clear] <= 0.1).tolist())


@pytest.mark.parametrize("model", sorted(MODELS))
def test_newton_on_the_structural_determinant_finds_the_eigenvalues_of_the_state_matrix(model):
    """The two structural roots of A(U) (from eigvals, an independent method) at several speeds, found again by
    Newton's method on the 2 x 2 determinant with the lag states eliminated from guesses 1e-4 off, to 1e-12."""
    from wingflutter.numerics.state_mechanism import _lag_form, _newton_roots

    aero = MODELS[model]
    sections, densities = random_sections(30, seed=11)
    f, (a0, a1, a2) = _state_matrices(aero, sections, densities)
    system = (a0, a1, a2) + _lag_form(a0, a1, a2)
    omega = np.array([s.pitch_frequency for s in sections])
    rest = np.linalg.eigvals(a0)
    rest = np.take_along_axis(rest, np.argsort(rest.imag, axis=1)[:, -2:], axis=1)  # the in-vacuo modes
    for fraction in (0.1, 0.3, 0.5):
        u = fraction * f["semichord"] * omega
        values = np.linalg.eigvals(a0 + u[:, None, None] * a1 + (u * u)[:, None, None] * a2)
        # The structural roots: the roots nearest the in-vacuo ones, at speeds well below any coalescence.
        nearest = np.argmin(np.abs(values[:, None, :] - rest[:, :, None]), axis=-1)
        want = np.take_along_axis(values, nearest, axis=1)
        got, converged = _newton_roots(system, u, want * (1.0 + 1e-4j))
        assert converged.all()
        assert np.max(np.abs(got - want) / np.abs(want)) < 1e-12


def _state_matrices(aero, sections, densities):
    """The sections' fields as arrays, and their stacked state matrices (A0, A1, A2) by the batch's assembly."""
    from wingflutter.structure.section import section_mass_matrix, section_stiffness_matrix

    f = {name: np.array([getattr(s, name) for s in sections]) for name in FIELDS}
    return f, aero.matrices(mass=section_mass_matrix(f["mass_per_span"], f["pitch_inertia"], f["semichord"],
                                                     f["cg_offset"]),
                            stiffness=section_stiffness_matrix(f["plunge_stiffness"], f["pitch_stiffness"]),
                            semichord=f["semichord"], elastic_axis=f["elastic_axis"], density=densities)


def _systems_and_pairs(model, count=60, seed=13):
    """Random systems, speeds up to 3 b omega_alpha, and their structural pairs from eigvals (nearest the in-vacuo
    modes, perturbed by 1e-4 as a prediction would be), with every root of A(U)."""
    from wingflutter.numerics.state_mechanism import _lag_form

    aero = MODELS[model]
    sections, densities = random_sections(count, seed=seed)
    f, (a0, a1, a2) = _state_matrices(aero, sections, densities)
    system = (a0, a1, a2) + _lag_form(a0, a1, a2)
    rest = np.linalg.eigvals(a0)
    rest = np.take_along_axis(rest, np.argsort(rest.imag, axis=1)[:, -2:], axis=1)
    u = np.linspace(0.05, 3.0, count) * f["semichord"] * np.array([s.pitch_frequency for s in sections])
    values = np.linalg.eigvals(a0 + u[:, None, None] * a1 + (u * u)[:, None, None] * a2)
    want = np.take_along_axis(values, np.argmin(np.abs(values[:, None, :] - rest[:, :, None]), axis=-1), axis=1)
    return system, u, values, want


@pytest.mark.parametrize("model", sorted(MODELS))
@pytest.mark.parametrize("compiled", [False, True])
def test_the_structural_pair_and_its_gap_bounds_against_the_whole_spectrum(model, compiled, monkeypatch):
    """The pair that Newton's method finds from guesses 1e-4 off, with the deflated lag block's lower bounds of
    its distances to every other root: against eigvals of A(U) (an independent method), each found root is a
    root of A(U) to 1e-11, and no bound exceeds the exact distance (to 1e-9 of it); the bounds decide most
    steps (at least half the exact distance for 80 % of the roots)."""
    from wingflutter.core.tolerances import DEFAULT_TOLERANCES
    from wingflutter.numerics import state_mechanism_fused
    from wingflutter.numerics.state_mechanism import _pair_near

    if compiled and not state_mechanism_fused.AVAILABLE:
        pytest.skip("the fast extra (numba) is not installed")
    # compiled whatever the call's size (state_mechanism_fused.worth)
    monkeypatch.setattr(state_mechanism_fused, "MIN_ROWS", 0)
    system, u, values, want = _systems_and_pairs(model)
    roots, bound, found = _pair_near(system, u, want * (1.0 + 1e-4j), DEFAULT_TOLERANCES, compiled=compiled)
    assert found.mean() >= 0.9
    distance = np.abs(values[:, None, :] - roots[:, :, None])
    rows = np.arange(u.size)
    nearest = np.argmin(distance, axis=-1)
    assert np.max((np.min(distance, axis=-1) / np.abs(roots))[found]) < 1e-11
    for m in range(2):
        distance[rows, :, nearest[:, m]] = np.inf
    exact = np.min(distance, axis=-1)
    assert np.all(bound[found] <= exact[found] * (1.0 + 1e-9))
    assert np.mean(bound[found] >= 0.5 * exact[found]) >= 0.8


@pytest.mark.parametrize("model", sorted(MODELS))
def test_the_compiled_structural_pair_equals_the_numpy_one(model, monkeypatch):
    """The fast extra's kernel (numerics/state_mechanism_fused.py) against the numpy path it transcribes:
    the same pairs found, roots and bounds equal to round-off (1e-10 relative), and the same Newton roots."""
    from wingflutter.core.tolerances import DEFAULT_TOLERANCES
    from wingflutter.numerics import state_mechanism_fused
    from wingflutter.numerics.state_mechanism import _newton_roots, _pair_near

    if not state_mechanism_fused.AVAILABLE:
        pytest.skip("the fast extra (numba) is not installed")
    monkeypatch.setattr(state_mechanism_fused, "MIN_ROWS", 0)
    system, u, _, want = _systems_and_pairs(model)
    guess = want * (1.0 + 1e-4j)
    fast, slow = (_pair_near(system, u, guess, DEFAULT_TOLERANCES, compiled=c) for c in (True, False))
    assert np.array_equal(fast[2], slow[2])
    both = fast[2]
    assert np.max(np.abs(fast[0] - slow[0])[both] / np.abs(slow[0][both])) < 1e-10
    assert np.max(np.abs(fast[1] - slow[1])[both] / slow[1][both]) < 1e-10
    fast, slow = (_newton_roots(system, u, guess, compiled=c) for c in (True, False))
    assert np.array_equal(fast[1], slow[1])
    assert np.max(np.abs(fast[0] - slow[0])[fast[1]] / np.abs(slow[0][fast[1]])) < 1e-10


def test_a_small_call_runs_numpy_until_the_kernels_are_loaded(monkeypatch):
    """numba's start (about 0.4 s) is paid only by calls large enough to recover it, or once it is paid."""
    from wingflutter.numerics import state_mechanism_fused

    monkeypatch.setattr(state_mechanism_fused, "_state", {"loaded": False})
    available = state_mechanism_fused.AVAILABLE
    assert not state_mechanism_fused.worth(16)
    assert state_mechanism_fused.worth(state_mechanism_fused.MIN_ROWS) == available
    monkeypatch.setattr(state_mechanism_fused, "_state", {"loaded": True})
    assert state_mechanism_fused.worth(16) == available
