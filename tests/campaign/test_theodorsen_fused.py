"""The compiled root tracking of the Theodorsen batch (``fast`` extra) against the numpy path (issue 16).

:mod:`wingflutter.campaign.theodorsen_fused` transcribes :func:`wingflutter.numerics.pk_batch.track_roots`
(and the C(k) of :func:`~wingflutter.aero.theodorsen_function.theodorsen` it evaluates) operation
for operation, up to the order of a few divisions, so the two agree to round-off: the same labels,
the same designs lost, the same roots and separations within a few hundred ulp.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from wingflutter.aero.theodorsen_function import theodorsen
from wingflutter.campaign import theodorsen_batch
from wingflutter.campaign.theodorsen_batch import section_arrays, solve_theodorsen_batch
from wingflutter.flutter.pk import ZERO_SPEED
from wingflutter.numerics import harmonic_batch
from wingflutter.numerics.pk_batch import step_floor, track_roots

pytest.importorskip("numba")
theodorsen_fused = pytest.importorskip("wingflutter.campaign.theodorsen_fused")
if not theodorsen_fused.AVAILABLE:
    pytest.skip("the compiled kernel is not available on this platform", allow_module_level=True)

# The same operations up to the order of a few divisions, and Newton steps that stop on the same
# iteration: roots and separations differ by round-off carried through ~100 operations (measured
# 3e-13). A stop decided differently on one iteration would move a root by up to its stop, 2^-26
# relative: 1e-9 separates the two.
ROUND_OFF = 1e-9
B, OMEGA_ALPHA, RHO = 1.0, 50.0, 1.225


def designs(n: int, seed: int) -> dict:
    """Random sections in the sweep examples' ranges, with lift slopes, damping and envelopes varied."""
    rng = np.random.default_rng(seed)
    mu = np.exp(rng.uniform(math.log(5.0), math.log(100.0), n))
    r2 = rng.uniform(0.1, 0.6, n)
    sigma = rng.uniform(0.2, 1.5, n)
    m = mu * math.pi * RHO * B * B
    inertia = r2 * m * B * B
    return dict(semichord=np.full(n, B), mass_per_span=m, pitch_inertia=inertia, elastic_axis=rng.uniform(-0.6, 0.2, n),
                cg_offset=np.minimum(rng.uniform(0.0, 0.4, n), 0.95 * np.sqrt(r2)),
                plunge_stiffness=m * (sigma * OMEGA_ALPHA) ** 2, pitch_stiffness=inertia * OMEGA_ALPHA**2,
                structural_damping=rng.uniform(0.0, 0.03, n), density=RHO, lift_slope=rng.uniform(5.0, 7.0, n),
                speed_min=np.where(rng.uniform(size=n) < 0.3, rng.uniform(5.0, 40.0, n), 0.0), speed_max=250.0)


def test_fused_classification_equals_the_numpy_path():
    inputs = designs(240, seed=5)
    numpy_path = solve_theodorsen_batch(**inputs, kernel="numpy")
    fused = solve_theodorsen_batch(**inputs, kernel="fused")
    assert {1, 2} <= set(numpy_path.mechanism.tolist())
    np.testing.assert_array_equal(fused.flutter_speed, numpy_path.flutter_speed)
    np.testing.assert_array_equal(fused.mechanism, numpy_path.mechanism)
    np.testing.assert_array_equal(fused.mechanism_ambiguous, numpy_path.mechanism_ambiguous)
    np.testing.assert_allclose(fused.closest_separation, numpy_path.closest_separation, rtol=0.0, atol=ROUND_OFF)


def past_flutter():
    """60 designs whose roots are followed past their flutter speeds to 250 m/s, where branches are lost:
    their section arrays, harmonic flutter onsets and the p-k continuation's first speeds."""
    inputs = designs(60, seed=8)
    for name in ("speed_min", "speed_max"):
        inputs.pop(name)
    arrays = section_arrays(**inputs)
    return arrays, harmonic_batch.harmonic_flutter(arrays, 0.0, 250.0), np.full(arrays.size, ZERO_SPEED * 250.0)


def test_fused_tracking_equals_the_numpy_path_where_designs_are_lost():
    """Roots followed past the flutter speed to 250 m/s: steps halved, branches lost, as in numpy."""
    arrays, onset, rest = past_flutter()
    start, slopes = harmonic_batch.rest_roots(arrays, onset.still_air, rest)
    grid = np.maximum(np.linspace(0.0, 250.0, 12), rest[:, None])
    expected = track_roots(arrays, start, slopes, grid, step_floor(grid[:, -1]))
    got = theodorsen_fused.track_roots(arrays, start, slopes, grid, step_floor(grid[:, -1]))
    assert expected.lost.any() and not expected.lost.all()
    np.testing.assert_array_equal(got.lost, expected.lost)
    np.testing.assert_array_equal(np.isnan(got.roots), np.isnan(expected.roots))
    np.testing.assert_allclose(got.last_speed, expected.last_speed, rtol=ROUND_OFF)
    for field in ("roots", "slopes", "last_roots"):
        np.testing.assert_allclose(getattr(got, field), getattr(expected, field), rtol=ROUND_OFF)


@pytest.mark.parametrize("k", [0.0, 1e-25, 1e-3, 0.5, 29.9, 30.1, 500.0, 999.0, 1e3, 1e6, -0.7])
def test_compiled_circulation_function_equals_theodorsen(k):
    """scipy's Bessel functions by address, in every range of theodorsen (series, Cephes, AMOS, asymptotic)."""
    got = theodorsen_fused._theodorsen(theodorsen_fused.ADDRESSES, k)
    np.testing.assert_allclose(got, theodorsen(k), rtol=4 * np.finfo(float).eps, atol=0.0)


@pytest.fixture(autouse=True)
def unloaded(monkeypatch):
    """Each test starts, and leaves the process, with the kernel counted as not loaded (``"auto"`` would run
    it on any batch after, where other tests patch the numpy path)."""
    monkeypatch.setitem(theodorsen_fused._state, "loaded", False)


def test_auto_picks_the_compiled_tracking_from_fused_min_designs(monkeypatch):
    assert theodorsen_batch._tracker("auto", 10) is track_roots
    monkeypatch.setattr(theodorsen_batch, "FUSED_MIN_DESIGNS", 10)
    assert theodorsen_batch._tracker("auto", 10) is theodorsen_fused.track_roots
    assert theodorsen_batch._tracker("numpy", 10) is track_roots
    with pytest.raises(ValueError, match="kernel"):
        theodorsen_batch._tracker("compiled", 10)


def test_prepare_kernel_loads_it_for_a_sweep_that_runs_it():
    """After prepare_kernel (the runner's call before its workers fork), "auto" runs the compiled tracking on any batch."""
    theodorsen_batch.prepare_kernel(theodorsen_batch.FUSED_MIN_DESIGNS - 1)
    assert not theodorsen_fused.loaded()
    assert theodorsen_batch._tracker("auto", 10) is track_roots
    theodorsen_batch.prepare_kernel(theodorsen_batch.FUSED_MIN_DESIGNS)
    assert theodorsen_fused.loaded()
    assert theodorsen_batch._tracker("auto", 10) is theodorsen_fused.track_roots
    assert theodorsen_batch._tracker("numpy", 10) is track_roots


def test_fused_tracking_equals_the_numpy_path_through_equal_grid_speeds():
    """A step of zero length (two equal grid speeds) is followed by the grid's own step, in both paths."""
    arrays = section_arrays(**theodorsen_batch.PROBE, structural_damping=0.0, lift_slope=2.0 * math.pi)
    onset = harmonic_batch.harmonic_flutter(arrays, 0.0, 100.0)
    rest = np.array([ZERO_SPEED * 100.0])
    start, slopes = harmonic_batch.rest_roots(arrays, onset.still_air, rest)
    grid = np.array([[rest[0], 20.0, 20.0, 40.0]])
    expected = track_roots(arrays, start, slopes, grid, step_floor(grid[:, -1]))
    got = theodorsen_fused.track_roots(arrays, start, slopes, grid, step_floor(grid[:, -1]))
    assert np.isfinite(expected.roots).all() and np.isfinite(got.roots).all()
    np.testing.assert_allclose(got.roots, expected.roots, rtol=ROUND_OFF)


def test_fused_tracking_reads_the_tests_constants_at_each_call(monkeypatch):
    """The tests' constants are arguments of the compiled kernel, not compiled into it (numba's cache of the kernel
    would not see another module's constant change): a Newton limit of 0 loses every branch there too."""
    from wingflutter.numerics import pk_batch

    arrays = section_arrays(**theodorsen_batch.PROBE, structural_damping=0.0, lift_slope=2.0 * math.pi)
    onset = harmonic_batch.harmonic_flutter(arrays, 0.0, 100.0)
    rest = np.array([ZERO_SPEED * 100.0])
    start, slopes = harmonic_batch.rest_roots(arrays, onset.still_air, rest)
    grid = np.array([[rest[0], 20.0, 40.0]])
    assert not theodorsen_fused.track_roots(arrays, start, slopes, grid, step_floor(grid[:, -1])).lost.any()
    monkeypatch.setattr(pk_batch, "NEWTON_LIMIT", 0)
    assert theodorsen_fused.track_roots(arrays, start, slopes, grid, step_floor(grid[:, -1])).lost.all()
    assert track_roots(arrays, start, slopes, grid, step_floor(grid[:, -1])).lost.all()


@pytest.mark.parametrize("before", [0, 3])
def test_compiled_search_equals_the_numpy_search_where_designs_are_lost(before):
    """The whole search of the closest separation (coarse grid, fine grid, Hermite closest approach) compiled,
    against theodorsen_batch._search: grids up to 250 m/s, past most flutter speeds, lose branches on the way,
    so the separations of lost designs, over the speeds where both roots were found, are compared too."""
    arrays, onset, rest = past_flutter()
    grid = np.maximum(np.linspace(0.0, 250.0, 12), rest[:, None])
    floor = step_floor(np.full(arrays.size, 250.0))
    expected = theodorsen_batch._search(arrays, onset.still_air, rest, grid, before, floor)
    got = theodorsen_fused.search(arrays, onset.still_air, rest, grid, before, theodorsen_batch._FINE_T, floor)
    np.testing.assert_allclose(got, expected, rtol=0.0, atol=ROUND_OFF)
