"""p-k roots past a fold of their fixed point (numerics.pk_fold), on a section whose two modes
coalesce through one.

The section (from the random designs of benchmarks/check_batch_agreement.py) flutters at
236.003 m/s by the k-method; near 231.8 m/s the plunge mode's p-k fixed point meets another and
vanishes, and the mode's root continues on the upper branch of the S of fixed points. Before the
fold was followed, both modes were declared lost there and p-k reported no flutter.
"""

import numpy as np
import pytest

from wingflutter import SpeedGrid, TypicalSection
from wingflutter.aero.theodorsen import Theodorsen
from wingflutter.flutter.analysis import Flow, analyze
from wingflutter.flutter.k_method import KMethod
from wingflutter.flutter.pk import PK

RHO = 1.225
FOLD_SECTION = TypicalSection(semichord=1.0, mass_per_span=300.1082779138473, pitch_inertia=158.68398943745,
                              elastic_axis=-0.4966183084001085, cg_offset=0.3417039594643303,
                              plunge_stiffness=298037.3083346277, pitch_stiffness=396709.973593625)


@pytest.fixture(scope="module")
def pk_result():
    flow = Flow(density=RHO, grid=SpeedGrid(speed_min=0.0, speed_max=240.0, speed_step=0.5))
    return analyze(FOLD_SECTION, aero=Theodorsen(), method=PK(), flow=flow)


def test_pk_flutter_past_the_fold_equals_the_k_method(pk_result):
    k = analyze(FOLD_SECTION, aero=Theodorsen(), method=KMethod(), flow=Flow(density=RHO))
    assert pk_result.flutter_speed == pytest.approx(k.flutter_speed, rel=1e-9)
    assert pk_result.flutter_frequency == pytest.approx(k.flutter_frequency, rel=1e-9)
    assert not pk_result.notes


def _fixed_points(fd, speed: float) -> np.ndarray:
    """p-k roots at ``speed`` found independently of Newton's method: the sign changes of
    omega_i(k) b / U - k over a fine k scan of the frozen-k eigenvalues (upper half plane, ordered
    by frequency), each refined by bisection in k."""
    b = float(fd.reference_length)
    n = fd.mass.shape[0]

    def frozen(k):
        q = np.asarray(fd.aero(np.atleast_1d(k)))
        qi = q.imag / np.atleast_1d(k)[:, None, None]
        c = fd.damping - 0.5 * RHO * b * speed * qi
        s = fd.complex_stiffness - 0.5 * RHO * speed**2 * q.real
        a = np.zeros((q.shape[0], 2 * n, 2 * n), complex)
        a[:, :n, n:] = np.eye(n)
        a[:, n:, :n] = -np.linalg.solve(fd.mass, s)
        a[:, n:, n:] = -np.linalg.solve(fd.mass, c)
        lam = np.linalg.eigvals(a)
        upper = np.where(lam.imag > 0.0, lam.imag, np.inf)
        return np.take_along_axis(lam, np.argsort(upper, axis=1), axis=1)[:, :n]

    ks = np.linspace(0.05, 0.5, 9001)
    lam = frozen(ks)
    gap = lam.imag * b / speed - ks[:, None]
    found = []
    for col in range(n):
        for i in np.flatnonzero(np.sign(gap[1:, col]) != np.sign(gap[:-1, col])):
            lo, hi = ks[i], ks[i + 1]
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                g = frozen(mid)[0, col].imag * b / speed - mid
                if np.sign(g) == np.sign(gap[i, col]):
                    lo = mid
                else:
                    hi = mid
            found.append(frozen(0.5 * (lo + hi))[0, col])
    return np.array(found)


def test_both_modes_roots_past_the_fold_are_p_k_fixed_points(pk_result):
    sweep = pk_result.sweep
    at = int(np.flatnonzero(sweep.speeds == 233.0)[0])
    roots = sweep.eigenvalues[at, :2]
    assert sweep.converged[at].all()
    fd = Theodorsen().frequency_domain(FOLD_SECTION, RHO)
    reference = _fixed_points(fd, 233.0)
    # matched, not sorted: each tracked root is the nearest independent fixed point, distinct ones
    nearest = np.argmin(np.abs(roots[:, None] - reference[None, :]), axis=1)
    assert len(set(nearest)) == 2
    assert np.abs(roots - reference[nearest]) == pytest.approx(np.zeros(2), abs=1e-6 * abs(roots[0]))
