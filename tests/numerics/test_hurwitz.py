"""One design and a batch of designs run the same Hurwitz kernel: their results agree to the bit.

The kernel keeps one design's values numpy scalars, with scalar-cheap paths for its few helpers
(choices, maxima, powers of two); a design alone and the same design inside an array must give
identical results, so the per-design analysis and the batch solver are one computation.
"""

import math

import numpy as np
import pytest

from wingflutter.numerics.hurwitz import (
    _copysign, _count, _fmin, _maximum, _power_of_two, _sign, _sqrt, _where, cancelled, first_flutter, normalised, quartic)


EDGES = [0.0, -0.0, 5e-324, -5e-324, 2.2250738585072014e-308, 2.2e-308, 1e-300, 0.3, 0.5, 1.0, 1.5, 2.0, 3.9999999, 4.0, 1e300,
         1.7976931348623157e308, math.inf, math.nan]


def _same(a, b) -> bool:
    """Equal to the bit for numbers (the sign of a zero counts), or both NaN."""
    return bool((a == b and math.copysign(1.0, a) == math.copysign(1.0, b)) or (a != a and b != b))


def _equal(a, b) -> bool:
    """Equal as numbers, or both NaN."""
    return bool(a == b or (a != a and b != b))


# Edge values of both signs and random ones over the whole exponent range.
SIGNED = EDGES + [-v for v in EDGES] + list(
    np.random.default_rng(2).normal(size=50) * 10.0 ** np.random.default_rng(4).uniform(-300.0, 300.0, 50))


@pytest.mark.parametrize("root", [1, 2])
def test_power_of_two_of_a_scalar_equals_that_of_an_array(root):
    values = [v for v in EDGES if v >= 0.0 or v != v] + list(10.0 ** np.random.default_rng(1).uniform(-300.0, 300.0, 500))
    for v in values:
        assert _same(_power_of_two(np.float64(v), root), _power_of_two(np.array([v]), root)[0]), v


def test_scalar_choices_and_maxima_follow_numpy():
    for a in EDGES:
        for b in (0.0, 1.0, math.nan, math.inf):
            x, y = np.float64(a), np.float64(b)
            # The kernel takes maxima of magnitudes only, where the sign of a zero cannot differ.
            assert _equal(_maximum(x, y), np.maximum(np.array([a]), np.array([b]))[0]), (a, b)
            assert _same(_where(x > y, x, y), np.where(np.array([a]) > np.array([b]), a, b)[0]), (a, b)


def test_one_design_equals_the_same_design_in_a_batch():
    rng = np.random.default_rng(3)
    for _ in range(200):
        m = np.diag(rng.uniform(0.5, 2.0, 2)) + rng.uniform(-0.2, 0.2) * np.array([[0.0, 1.0], [1.0, 0.0]])
        c = rng.normal(size=(2, 2))
        k = np.diag(rng.uniform(0.1, 10.0, 2))
        q = rng.normal(size=(2, 2))
        alone = first_flutter(normalised(m, c, k, q), 0.0, math.inf)
        batch = first_flutter(normalised(*(np.broadcast_to(x, (3, 2, 2)) for x in (m, c, k, q))), np.zeros(3), np.full(3, math.inf))
        for one, many in zip(alone, batch):
            assert all(_same(one, v) for v in np.asarray(many)), (one, many)


def test_scalar_sign_copysign_sqrt_and_fmin_follow_numpy():
    with np.errstate(invalid="ignore"):
        for a in SIGNED:
            x, ax = np.float64(a), np.array([a])
            assert type(_sign(x)) is np.float64 and _same(_sign(x), np.sign(ax)[0]), a
            assert type(_sqrt(x)) is np.float64 and _same(_sqrt(x), np.sqrt(ax)[0]), a
            for b in (0.0, -0.0, 1.0, -2.5, 5e-324, math.nan, math.inf, -math.inf, a):
                y, by = np.float64(b), np.array([b])
                assert type(_copysign(x, y)) is np.float64 and _same(_copysign(x, y), np.copysign(ax, by)[0]), (a, b)
                assert type(_fmin(x, y)) is np.float64 and _same(_fmin(x, y), np.fmin(ax, by)[0]), (a, b)


def test_scalar_count_follows_numpy():
    for v in (True, False):
        assert _count(np.bool_(v)) == np.count_nonzero(np.array([v]))


def test_cancelled_of_scalars_equals_that_of_arrays():
    rng = np.random.default_rng(5)
    terms = [np.float64(v) for v in SIGNED]
    for _ in range(2000):
        plus = tuple(rng.choice(terms, rng.integers(1, 4)))
        minus = tuple(rng.choice(terms, rng.integers(1, 4)))
        if rng.uniform() < 0.3:
            minus = minus[:len(plus)]
            plus = tuple(p for p in minus) if rng.uniform() < 0.5 else plus
        with np.errstate(all="ignore"):
            alone = cancelled(plus, minus)
            batch = cancelled(tuple(np.array([t]) for t in plus), tuple(np.array([t]) for t in minus))
        assert type(alone) is np.float64 and _same(alone, batch[0]), (plus, minus)


def test_cancelled_snaps_only_the_real_part_of_complex_terms():
    step = 1e-30j
    value = cancelled((np.complex128(0.1 + step),), (np.complex128(0.1),))
    assert value.real == 0.0 and value.imag == 1e-30
    batch = cancelled((np.array([0.1 + step]),), (np.array([0.1 + 0j]),))
    assert batch[0] == value


def test_one_matrix_quartic_equals_the_same_matrix_in_a_batch():
    rng = np.random.default_rng(6)
    for _ in range(100):
        mats = [rng.normal(size=(2, 2)) for _ in range(4)]
        alone = quartic(*mats)
        batch = quartic(*(np.broadcast_to(x, (2, 2, 2)) for x in mats))
        for name in vars(alone):
            one, many = getattr(alone, name), getattr(batch, name)
            assert type(one) is np.float64 and all(_same(one, v) for v in many), name
