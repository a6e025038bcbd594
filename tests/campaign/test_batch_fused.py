"""The compiled steady / quasi-steady kernel (``fast`` extra) against the numpy path (issue 16).

:mod:`wingflutter.campaign.batch_fused` transcribes the numpy kernel operation for operation, so
the two agree to round-off: the only operations that may differ are ``acos`` and ``cos`` (numpy's
loops and the C library may round the last bit differently). Checked on random designs of every
status, with envelopes that start above zero (the growing mode at speed_min: numpy's eigenvalues
in both), for the three model variants.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from wingflutter.campaign.batch import solve_batch
from wingflutter.campaign.status import STATUSES

pytest.importorskip("numba")

# Equal operations in equal order: the results differ at most by the last bits of acos and cos,
# carried through a few operations (1e-13 relative is ~500 ulp, far below the 1e-9 of the batch
# against per-design analyze).
ROUND_OFF = 1e-13
FLOATS = ("flutter_speed", "flutter_frequency", "divergence_speed")
CODES = ("mechanism", "status", "unstable_from_zero")


def designs(n: int, seed: int) -> dict:
    rng = np.random.default_rng(seed)
    b = rng.uniform(0.3, 2.0, n)
    rho = rng.uniform(0.3, 1.3, n)
    mu, sigma, r2 = rng.uniform(2.0, 80.0, n), rng.uniform(0.05, 2.0, n), rng.uniform(0.15, 0.4, n)
    m = mu * math.pi * rho * b * b
    inertia = r2 * m * b * b
    omega = rng.uniform(10.0, 100.0, n)
    return dict(semichord=b, mass_per_span=m, pitch_inertia=inertia, elastic_axis=rng.uniform(-0.9, 0.6, n),
                cg_offset=rng.uniform(-0.3, 0.35, n) * np.sqrt(r2) / 0.5, plunge_stiffness=m * (sigma * omega) ** 2,
                pitch_stiffness=inertia * omega**2, density=rho, lift_slope=rng.uniform(4.0, 7.0, n),
                speed_min=np.where(rng.random(n) < 0.3, rng.uniform(0.0, 60.0, n), 0.0),
                speed_max=rng.uniform(80.0, 400.0, n), coalescence_tolerance=rng.uniform(0.02, 0.5, n))


@pytest.mark.parametrize("model, apparent_mass, seed", [("quasi-steady", True, 1), ("quasi-steady", False, 2),
                                                       ("steady", False, 3)])
def test_fused_kernel_equals_the_numpy_path(model, apparent_mass, seed):
    inputs = designs(4000, seed=seed)
    numpy_path = solve_batch(**inputs, model=model, apparent_mass=apparent_mass, kernel="numpy")
    fused = solve_batch(**inputs, model=model, apparent_mass=apparent_mass, kernel="fused")
    for name in FLOATS:
        expected, got = getattr(numpy_path, name), getattr(fused, name)
        np.testing.assert_array_equal(np.isnan(got), np.isnan(expected), err_msg=name)
        np.testing.assert_allclose(got, expected, rtol=ROUND_OFF, atol=0.0, err_msg=name)
    for name in CODES:
        np.testing.assert_array_equal(getattr(fused, name), getattr(numpy_path, name), err_msg=name)
    statuses = {STATUSES[k] for k in np.unique(numpy_path.status)}
    assert {"flutter", "no flutter in envelope", "divergence first"} <= statuses
    if model == "quasi-steady":
        assert "unstable from zero" in statuses
        assert set(np.unique(numpy_path.mechanism)) == {0, 1, 2}  # none, soft, hard
    # Envelopes starting inside an unstable region: U_F = speed_min, the growing mode by eigenvalues.
    assert np.any((numpy_path.flutter_speed == inputs["speed_min"]) & (inputs["speed_min"] > 0.0))
