"""Tests of Peters' finite-state inflow model."""

import warnings

import numpy as np
import pytest

from tests.validation_registry import validation
from wingflutter.core.validate import InputError
from wingflutter.aero.peters import peters_circulation, peters_matrices
from wingflutter.aero.theodorsen_function import theodorsen

K_GRID = np.logspace(np.log10(0.02), np.log10(2.0), 401)


def max_error(n: int) -> float:
    return float(np.max(np.abs(peters_circulation(K_GRID, n) - theodorsen(K_GRID))))


@pytest.mark.parametrize("n", range(1, 11))
def test_shapes(n):
    A, b, c, d = peters_matrices(n)
    assert A.shape == (n, n)
    assert b.shape == c.shape == d.shape == (n,)


def test_two_state_matrices_by_hand():
    # N = 2: b = (3!/(0! 1!^2), -1) = (2, -1), c = (2, 1), d = (1/2, 0),
    # D = [[0, -1/2], [1/4, 0]], A = D + d b^T + c d^T + c b^T / 2.
    A, b, c, d = peters_matrices(2)
    assert np.array_equal(b, [2.0, -1.0])
    assert np.array_equal(c, [2.0, 1.0])
    assert np.array_equal(d, [0.5, 0.0])
    expected = np.array([[0.0, -0.5], [0.25, 0.0]])
    expected += np.outer(d, b) + np.outer(c, d) + 0.5 * np.outer(c, b)
    assert np.array_equal(A, expected)
    assert np.array_equal(A, [[4.0, -2.0], [1.75, -0.5]])


def test_six_state_coefficients():
    # b_n = (-1)^(n-1) (N+n-1)!/((N-n-1)! (n!)^2), b_N = (-1)^(N+1), for N = 6.
    _, b, _, _ = peters_matrices(6)
    assert np.array_equal(b, [30.0, -210.0, 560.0, -630.0, 252.0, -1.0])


@pytest.mark.parametrize("n", range(1, 11))
def test_steady_limit_is_exact(n):
    assert abs(peters_circulation(0.0, n) - 1.0) < 1e-9
    assert abs(peters_circulation(1e-9, n) - 1.0) < 1e-6


def test_high_frequency_limit():
    # C_N(inf) = 1 - b^T A^-1 c / 2, which tends to 1/2.
    for n, expected in [(1, 0.6), (2, 0.5), (6, 0.50102), (10, 0.50000)]:
        A, b, c, _ = peters_matrices(n)
        limit = 1 - 0.5 * b @ np.linalg.solve(A, c)
        # Round-off: the alternating b_n reach 4e5 at N = 10 and cost about 7 digits.
        assert peters_circulation(np.inf, n) == pytest.approx(limit, abs=1e-9)
        assert peters_circulation(np.inf, n).real == pytest.approx(expected, abs=1e-5)


def test_both_solution_branches_agree():
    # |k| <= 1 and |k| > 1 use different but equivalent linear systems; they agree to the
    # round-off of each (about 1e-14 at N = 6, 1e-9 at N = 10, checked against 50-digit
    # arithmetic).
    for n, tolerance in [(3, 1e-13), (6, 1e-13), (10, 5e-9)]:
        below = peters_circulation(1.0, n)
        above = peters_circulation(1.0 + 1e-13, n)
        assert abs(above - below) < tolerance


@validation(kind="regression", source="wingflutter's measured max |C_N(k) - C(k)| over 0.02 <= k <= 2: 0.0158 at N = 6 (module notes)",
            tolerance="monotone per parity; N = 6 within 2e-4 of the recorded 0.0158, bounds 0.017, 0.010, 0.009 at N = 6, 8, 10")
def test_converges_to_theodorsen():
    errors = {n: max_error(n) for n in range(1, 11)}
    # Measured maxima (module notes): 0.196, 0.144, 0.073, 0.035, 0.037, 0.016, 0.020,
    # 0.0097, 0.013, 0.0085.  Each parity converges monotonically.
    for parity in (1, 2):
        sequence = [errors[n] for n in range(parity, 11, 2)]
        assert all(later < earlier for earlier, later in zip(sequence, sequence[1:]))
    assert errors[6] < 0.017
    assert errors[8] < 0.010
    assert errors[10] < 0.009
    assert errors[6] == pytest.approx(0.0158, abs=2e-4)


def test_negative_k_is_conjugate_and_shape_kept():
    k = np.linspace(0.05, 1.5, 6).reshape(2, 3)
    value = peters_circulation(k, 6)
    assert value.shape == (2, 3)
    assert np.allclose(peters_circulation(-k, 6), np.conj(value), rtol=0, atol=1e-15)
    assert np.ndim(peters_circulation(0.3, 6)) == 0


def test_no_warnings():
    k = np.array([0.0, 1e-300, 0.5, 1.0, 2.0, 1e300, np.inf, -np.inf])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        value = peters_circulation(k, 8)
    assert np.all(np.isfinite(value))


@pytest.mark.parametrize("bad", [0, -1, 2.0, True])
def test_refuses_bad_state_count(bad):
    with pytest.raises(InputError, match="n"):
        peters_matrices(bad)


def test_refuses_nan_frequency():
    with pytest.raises(InputError, match="k"):
        peters_circulation([0.1, np.nan], 4)
