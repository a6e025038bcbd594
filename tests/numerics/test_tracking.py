"""Mode tracking by tangents where the eigenvectors cannot decide (issue 7: one-way coupled crossings)."""

import warnings

import numpy as np
import pytest

from wingflutter import Jones, QuasiSteady, Steady, TypicalSection
from wingflutter.core.state_space import PolynomialSystem
from wingflutter.numerics.eigen_sweep import SPLIT_STEP, _slopes, _slopes_2dof, _split_double_roots, eigen_sweep
from wingflutter.numerics.tracking import tangent_permutations

# Parallel eigenvectors: every root correlates perfectly with every root of its own half-plane.
PARALLEL = np.array([[[1.0, 0.0, 1.0, 0.0], [0.0, 1.0, 0.0, 1.0], [1.0, 0.0, 1.0, 0.0], [0.0, 1.0, 0.0, 1.0]]])


def _pair(omega_from, omega_to, slope_from, slope_to, step):
    """tangent_permutations of one step of two undamped branches with their conjugates."""
    def roots(omega):
        return np.array([[1j * omega[0], -1j * omega[0], 1j * omega[1], -1j * omega[1]]])

    def slopes(rate):
        return np.array([[1j * rate[0], -1j * rate[0], 1j * rate[1], -1j * rate[1]]])

    return tangent_permutations(roots(omega_from), roots(omega_to), slopes(slope_from), slopes(slope_to), np.array([step]), PARALLEL)


def test_crossing_at_the_start_of_a_step_is_kept():
    """omega_1 = 0.5 and omega_2 = 0.6 - U cross at U = 0.1, just after the step start U = 0.099.

    At the start the nearest root of branch 2 (0.501) is branch 1 (0.5); the tangents (slopes 0
    and -1) still pair each branch with itself, decisively.
    """
    perm, decisive = _pair((0.5, 0.501), (0.5, 0.4), (0.0, -1.0), (0.0, -1.0), 0.101)
    assert perm[0].tolist() == [0, 1, 2, 3]
    assert decisive[0]


def test_tangents_do_not_decide_next_to_a_coalescence():
    """omega = 0.5 +- sqrt(1 - U) from U = 0.99 to 0.9999: the slopes grow like 1/sqrt(1 - U).

    First-order predictions overshoot for both candidates alike (miss ratio 0.67 > 0.25), so the
    step is left to the fallback rule.
    """
    root = np.sqrt(1.0 - np.array([0.99, 0.9999]))
    rate = 0.5 / root
    perm, decisive = _pair((0.5 + root[0], 0.5 - root[0]), (0.5 + root[1], 0.5 - root[1]),
                           (-rate[0], rate[0]), (-rate[1], rate[1]), 0.0099)
    assert not decisive[0]
    assert sorted(perm[0].tolist()) == [0, 1, 2, 3]


def test_conjugate_is_never_a_continuation():
    """A tangent overshooting across the real axis (omega = 0.01, slope -50, h = 0.0016) points at
    the conjugate of the root's own continuation; the half-plane rule keeps the pairing in the
    upper half-plane (without it the conjugate costs less: 0.08 against 0.2).
    """
    perm, _ = _pair((0.8, 0.01), (0.8, 0.07), (0.0, -50.0), (0.0, 0.0), 0.0016)
    assert perm[0].tolist() == [0, 1, 2, 3]


def _section():
    return TypicalSection.from_nondimensional(mass_ratio=20.0, frequency_ratio=0.4, radius_of_gyration_squared=0.24,
                                              elastic_axis=-0.2, cg_offset=0.1, semichord=1.0, pitch_frequency=1.0, density=1.0)


@pytest.mark.parametrize("aero", [Steady(), QuasiSteady(apparent_mass=True), Jones()])
def test_eigenvalue_derivatives_equal_central_differences(aero):
    """d lambda / dU from the perturbation formula equals a central difference (h = 1e-6) to 1e-8.

    The difference is accurate to O(h^2 lambda''') plus round-off eps |lambda| / h, about 1e-10.
    """
    system = aero.system(_section(), 1.0)
    speeds, h = np.array([0.7, 1.3, 2.1]), 1e-6
    values = np.linalg.eigvals(system.matrix(speeds))
    ahead, behind = np.linalg.eigvals(system.matrix(speeds + h)), np.linalg.eigvals(system.matrix(speeds - h))

    def nearest(roots):
        return np.take_along_axis(roots, np.argmin(np.abs(values[:, :, None] - roots[:, None, :]), axis=-1), axis=-1)

    central = (nearest(ahead) - nearest(behind)) / (2.0 * h)
    assert np.max(np.abs(_slopes(system, speeds, values) - central)) < 1e-8
    if system.second_order is not None:
        assert np.max(np.abs(_slopes_2dof(system.second_order, speeds, values) - central)) < 1e-8


@pytest.mark.parametrize("top, points", [(0.962, 21), (0.962, 41), (0.973, 101), (0.979, 41), (0.986, 41)])
def test_general_path_keeps_a_one_way_coupled_crossing(top, points):
    """omega_1^2 = 1/4 (x1 forced by x2, not the reverse) and omega_2^2 = 1 - U^2 cross at U = sqrt(3)/2.

    A state-space system without second-order form takes the eigenvector path; on these grids the
    crossing fell in the first sub-step of a refined step, where linear extrapolation had no
    previous speed and the branches swapped. Branch 1 must stay at omega = 1/2 (1e-9).
    """
    zero, eye = np.zeros((2, 2)), np.eye(2)
    a0 = np.block([[zero, eye], [-np.diag([0.25, 1.0]), zero]])
    a2 = np.block([[zero, zero], [-np.array([[0.0, 3.0], [0.0, -1.0]]), zero]])
    system = PolynomialSystem(a0=a0, a1=np.zeros((4, 4)), a2=a2, dof_names=("x1", "x2"))
    sweep = eigen_sweep(system, np.linspace(0.0, top, points))
    assert sweep.frequency[:, 0] == pytest.approx(np.full(points, 0.5), rel=1e-9)
    assert np.all(np.diff(sweep.frequency[:, 1]) < 0.0)


def test_crossing_exactly_on_a_sub_step_speed():
    """x_alpha = 0, a = 1/4, steady, mu = 2, omega_h / omega_alpha = 1/2, r^2 = 1/8: pitch meets plunge at U = 1/(2 sqrt 2).

    That speed is a quarter of the way through a step of the 101-point sweep to 4 sqrt(mu), i.e.
    a sub-step speed of the refinement: the matrix is defective there and the perturbation
    derivative meaningless, so the two branches' one-sided slopes are used. Plunge stays at
    omega = 1/2 (1e-9) through and past the pitch divergence.
    """
    section = TypicalSection.from_nondimensional(mass_ratio=2.0, frequency_ratio=0.5, radius_of_gyration_squared=0.125,
                                                 elastic_axis=0.25, cg_offset=0.0, semichord=1.0, pitch_frequency=1.0, density=1.0)
    sweep = eigen_sweep(Steady().system(section, 1.0), np.linspace(0.0, 4.0 * np.sqrt(2.0), 101))
    assert sweep.frequency[:, 0] == pytest.approx(np.full(101, 0.5), rel=1e-9)


def test_double_root_split_of_an_all_real_spectrum_is_complex():
    """s^2 + 2 s + U^2 = 0 has the double root s = -1 at U = 1 and complex roots just above it.

    Eigenvalues that are all real come as a real array; the one-sided slopes of their double
    root are complex and must not be cast to real (a ComplexWarning on stderr, found by the wing
    fuzzers). Here they are +- i sqrt(2 / delta + 1), a conjugate pair.
    """
    system = PolynomialSystem(a0=np.array([[0.0, 1.0], [0.0, -2.0]]), a1=np.zeros((2, 2)),
                              a2=np.array([[0.0, 0.0], [-1.0, 0.0]]), dof_names=("x",))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        split = _split_double_roots(system, np.array([1.0]), np.array([[-1.0, -1.0]]), np.zeros((1, 2)))
    assert split[0, 0] == pytest.approx(np.conj(split[0, 1]), rel=1e-12)
    assert abs(split[0, 0].imag) == pytest.approx(np.sqrt(2.0 / SPLIT_STEP), rel=1e-3)
