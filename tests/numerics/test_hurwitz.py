"""One design and a batch of designs run the same Hurwitz kernel: their results agree to the bit.

The kernel keeps one design's values numpy scalars, with scalar-cheap paths for its few helpers
(choices, maxima, powers of two); a design alone and the same design inside an array must give
identical results, so the per-design analysis and the batch solver are one computation.
"""

import math

import numpy as np
import pytest

from wingflutter.numerics.hurwitz import _maximum, _power_of_two, _where, first_flutter, normalised


EDGES = [0.0, 5e-324, 2.2250738585072014e-308, 2.2e-308, 1e-300, 0.3, 0.5, 1.0, 1.5, 2.0, 3.9999999, 4.0, 1e300,
         1.7976931348623157e308, math.inf, math.nan]


def _same(a, b) -> bool:
    return bool(a == b or (a != a and b != b))


@pytest.mark.parametrize("root", [1, 2])
def test_power_of_two_of_a_scalar_equals_that_of_an_array(root):
    values = EDGES + list(10.0 ** np.random.default_rng(1).uniform(-300.0, 300.0, 500))
    for v in values:
        assert _same(_power_of_two(np.float64(v), root), _power_of_two(np.array([v]), root)[0]), v


def test_scalar_choices_and_maxima_follow_numpy():
    for a in EDGES:
        for b in (0.0, 1.0, math.nan, math.inf):
            x, y = np.float64(a), np.float64(b)
            assert _same(_maximum(x, y), np.maximum(np.array([a]), np.array([b]))[0]), (a, b)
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
