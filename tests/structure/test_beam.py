"""Tests for the clamped-free assumed-mode shape functions (wingflutter.structure.beam).

Reference roots of 1 + cos(x) cosh(x) = 0: Blevins, *Formulas for Natural Frequency and Mode
Shape* (1979), table 8-1, and Meirovitch, *Elements of Vibration Analysis* (1986), sec. 5.10,
both quoted to 7-8 significant figures, hence the 1e-6 tolerance.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from wingflutter.core.validate import InputError
from wingflutter.structure.beam import bending_roots, bending_shapes, gauss_points, torsion_shapes

LENGTH = 2.5


def test_bending_roots_match_tabulated_values():
    roots = bending_roots(3)
    np.testing.assert_allclose(roots, [1.8751041, 4.6940911, 7.8547574], atol=1e-6)


def test_bending_roots_solve_frequency_equation_and_approach_asymptote():
    roots = bending_roots(20)
    np.testing.assert_allclose(np.cos(roots) + 1.0 / np.cosh(roots), 0.0, atol=1e-14)
    # Beyond the first few, the roots sit on (2i - 1) pi / 2 to within ~2 exp(-lambda).
    np.testing.assert_allclose(roots[9:], (2 * np.arange(10, 21) - 1) * math.pi / 2, atol=1e-12)


@pytest.mark.parametrize("n_points", [60, 90])
def test_bending_shapes_are_orthonormal_for_uniform_mass(n_points):
    y, w = gauss_points(LENGTH, n_points)
    phi = bending_shapes(y, LENGTH, 12)
    gram = (phi * w) @ phi.T / LENGTH
    np.testing.assert_allclose(gram, np.eye(12), atol=1e-9)


def test_bending_curvatures_are_orthogonal_with_eigenvalue_norm():
    # Integrating by parts twice with the clamped-free conditions gives
    # int phi_i'' phi_k'' dy = beta_i^4 L delta_ik.
    y, w = gauss_points(LENGTH, 80)
    d2 = bending_shapes(y, LENGTH, 10, derivative=2)
    beta = bending_roots(10) / LENGTH
    np.testing.assert_allclose((d2 * w) @ d2.T / LENGTH / np.outer(beta**2, beta**2), np.eye(10), atol=1e-9)


@pytest.mark.parametrize("n_modes", [3, 10, 40])
def test_bending_boundary_conditions(n_modes):
    beta = bending_roots(n_modes) / LENGTH
    ends = np.array([0.0, LENGTH])
    values = [bending_shapes(ends, LENGTH, n_modes, derivative=d) / beta[:, None] ** d for d in range(4)]
    np.testing.assert_allclose(values[0][:, 0], 0.0, atol=1e-13)  # phi(0) = 0
    np.testing.assert_allclose(values[1][:, 0], 0.0, atol=1e-13)  # phi'(0) = 0
    np.testing.assert_allclose(values[2][:, 1], 0.0, atol=1e-12)  # phi''(L) = 0
    np.testing.assert_allclose(values[3][:, 1], 0.0, atol=1e-12)  # phi'''(L) = 0
    np.testing.assert_allclose(values[0][:, 1], 2.0, atol=1e-12)  # the documented tip normalisation


def test_stable_form_equals_classic_form_for_low_modes():
    y = np.linspace(0.0, LENGTH, 11)
    lam = bending_roots(4)
    u = np.outer(lam / LENGTH, y)
    sigma = ((np.cosh(lam) + np.cos(lam)) / (np.sinh(lam) + np.sin(lam)))[:, None]
    classic = np.cosh(u) - np.cos(u) - sigma * (np.sinh(u) - np.sin(u))
    classic *= np.array([1.0, -1.0, 1.0, -1.0])[:, None]
    np.testing.assert_allclose(bending_shapes(y, LENGTH, 4), classic, atol=1e-12)


def test_mode_10_is_bounded_and_satisfies_the_beam_equation():
    # phi'''' = beta^4 phi; check it by differencing phi'' twice (central, h^2 accurate).
    n, h = 10, 1e-4
    beta = bending_roots(n)[-1] / LENGTH
    y = np.linspace(0.2, LENGTH - 0.2, 9)
    d2 = lambda s: bending_shapes(s, LENGTH, n, derivative=2)[-1]  # noqa: E731
    d4 = (d2(y + h) - 2 * d2(y) + d2(y - h)) / h**2
    phi = bending_shapes(y, LENGTH, n)[-1]
    np.testing.assert_allclose(d4 / beta**4, phi, atol=1e-4)
    assert np.max(np.abs(bending_shapes(np.linspace(0, LENGTH, 501), LENGTH, n))) < 2.0 + 1e-9


@pytest.mark.parametrize("derivative", [0, 1, 2])
def test_bending_derivatives_match_finite_differences(derivative):
    h = 1e-6
    y = np.linspace(0.1, LENGTH - 0.1, 7)
    fd = (
        bending_shapes(y + h, LENGTH, 6, derivative=derivative)
        - bending_shapes(y - h, LENGTH, 6, derivative=derivative)
    ) / (2 * h)
    exact = bending_shapes(y, LENGTH, 6, derivative=derivative + 1)
    np.testing.assert_allclose(fd, exact, atol=1e-7 * np.max(np.abs(exact)))


def test_shapes_broadcast_over_y():
    y = np.linspace(0.0, LENGTH, 12).reshape(3, 4)
    assert bending_shapes(y, LENGTH, 5, derivative=1).shape == (5, 3, 4)
    assert torsion_shapes(y, LENGTH, 2).shape == (2, 3, 4)
    assert bending_shapes(1.0, LENGTH, 3).shape == (3,)


def test_torsion_shapes_values_orthonormality_and_bcs():
    y, w = gauss_points(LENGTH, 40)
    theta = torsion_shapes(y, LENGTH, 6)
    np.testing.assert_allclose((theta * w) @ theta.T / LENGTH, np.eye(6), atol=1e-12)
    np.testing.assert_allclose(torsion_shapes(0.0, LENGTH, 6), 0.0, atol=1e-15)
    np.testing.assert_allclose(torsion_shapes(LENGTH, LENGTH, 6, derivative=1), 0.0, atol=1e-13)
    gamma = (2 * np.arange(1, 7) - 1) * math.pi / (2 * LENGTH)
    np.testing.assert_allclose(torsion_shapes(0.7, LENGTH, 6), math.sqrt(2) * np.sin(gamma * 0.7))
    np.testing.assert_allclose(
        torsion_shapes(0.7, LENGTH, 6, derivative=1), math.sqrt(2) * gamma * np.cos(gamma * 0.7)
    )


def test_gauss_points_integrate_polynomials_exactly():
    y, w = gauss_points(3.0, 5)
    assert np.all(np.diff(y) > 0) and 0.0 < y[0] and y[-1] < 3.0
    np.testing.assert_allclose(w.sum(), 3.0, rtol=1e-14)
    np.testing.assert_allclose(np.sum(w * y**9), 3.0**10 / 10, rtol=1e-13)


def test_bad_inputs_name_the_parameter():
    with pytest.raises(InputError, match="length"):
        bending_shapes(0.5, -1.0, 3)
    with pytest.raises(InputError, match="y must lie"):
        bending_shapes([0.0, 3.0], LENGTH, 3)
    with pytest.raises(InputError, match="derivative"):
        torsion_shapes(0.5, LENGTH, 3, derivative=3)
    with pytest.raises(InputError, match="n_modes"):
        bending_roots(0)
    with pytest.raises(InputError, match="n"):
        gauss_points(1.0, 0)
