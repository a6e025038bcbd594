"""Hard / soft classification of the steady batch decided in closed form where it can be (issue 16).

:func:`~wingflutter.campaign.batch.separated_throughout` is a proof that the two branch
frequencies stay apart by more than the tolerance over a whole speed range; it is checked here
against the eigenvalues of A(U) at many speeds (an independent method), and the decision of
:func:`~wingflutter.campaign.batch.coalesces` against the search it short-cuts
(:func:`~wingflutter.campaign.batch.closest_relative_separation`, the rule before it).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from wingflutter.campaign import batch
from wingflutter.campaign.batch import (closest_relative_separation, coalesces, section_matrices,
                                        separated_throughout, solve_batch)
from wingflutter.core.state_space import second_order_matrices
from wingflutter.numerics.hurwitz import first_flutter, normalised

RHO, OMEGA_A = 1.225, 50.0
SPEEDS = 300
# Eigenvalues at the sampled speeds are accurate to ~1e-13 relative; a proven separation may be
# exactly the tolerance at one speed, so the sampled one may undershoot by that much.
ROUND_OFF = 1e-9


def designs(n: int, seed: int) -> dict:
    """Random sections over mass ratio, frequency ratio, elastic axis and centre of gravity (valid ones)."""
    rng = np.random.default_rng(seed)
    mu, sigma = rng.uniform(3.0, 60.0, n), rng.uniform(0.1, 1.6, n)
    a, x_a = rng.uniform(-0.7, 0.3, n), rng.uniform(-0.1, 0.4, n)
    m = mu * math.pi * RHO
    inertia = 0.24 * m
    return dict(semichord=np.ones(n), mass_per_span=m, pitch_inertia=inertia, elastic_axis=a, cg_offset=x_a,
                plunge_stiffness=m * (sigma * OMEGA_A) ** 2, pitch_stiffness=inertia * OMEGA_A**2,
                density=np.full(n, RHO), lift_slope=np.full(n, 2.0 * math.pi))


def scaled_problem(sections: dict, apparent_mass: bool, speed_max: float = 250.0):
    """The normalised quartics, and the flutter range [0, max(U_F, 0)] of each design in scaled speeds."""
    form = normalised(*section_matrices(**sections, model="quasi-steady", apparent_mass=apparent_mass))
    lo = np.zeros(form.speed_unit.shape)
    speed, _, _ = first_flutter(form, lo, speed_max / form.speed_unit)
    hi = np.where(np.isnan(speed), speed_max / form.speed_unit, np.maximum(speed, lo))
    return form, lo, hi


def sampled_separation(sections: dict, apparent_mass: bool, speeds: np.ndarray) -> np.ndarray:
    """|omega_1 - omega_2| / mean at each speed [m/s] (designs x speeds), from the eigenvalues of A(U); inf where
    the roots are not two oscillating pairs."""
    a0, a1, a2 = second_order_matrices(*section_matrices(**sections, model="quasi-steady",
                                                         apparent_mass=apparent_mass))
    u = speeds[..., None, None]
    lam = np.linalg.eigvals(a0[:, None] + u * a1[:, None] + u * u * a2[:, None])
    omega = np.sort(np.abs(lam.imag), axis=-1)[..., ::2]  # each pair once: the two frequencies
    oscillating = omega[..., 0] > 1e-9 * omega[..., 1]
    return np.where(oscillating, 2.0 * np.abs(omega[..., 1] - omega[..., 0]) / (omega[..., 0] + omega[..., 1]),
                    np.inf)


# With apparent mass (the demo sweep's model) certificate 2 proves many designs that certificate 1 cannot.
@pytest.mark.parametrize("apparent_mass, damped", [(True, 20), (False, 0)])
def test_a_proven_separation_holds_at_every_sampled_speed(apparent_mass, damped):
    sections = designs(400, seed=21)
    tol = np.random.default_rng(5).uniform(0.05, 0.9, 400)
    form, lo, hi = scaled_problem(sections, apparent_mass)
    g_tol = (0.5 * tol) ** 2
    proven = separated_throughout(form.quartic, lo, hi, g_tol)
    undamped = batch._ResolventPolynomials(form.quartic, g_tol).apart_undamped(lo * lo, hi * hi)
    # Both certificates at work, and not everything proven (the tolerances reach past the designs' separations).
    assert undamped.sum() >= 20 and (proven & ~undamped).sum() >= damped and (~proven).sum() >= 20
    fraction = np.linspace(0.0, 1.0, SPEEDS)
    speeds = (lo + (hi - lo) * fraction[:, None]).T * form.speed_unit[:, None]
    separation = sampled_separation(sections, apparent_mass, speeds)
    closest = np.min(separation, axis=1)
    assert np.all(closest[proven] > tol[proven] * (1.0 - ROUND_OFF))


@pytest.mark.parametrize("apparent_mass", [True, False])
def test_the_shortcuts_decide_as_the_search(apparent_mass):
    """Regression: the label of every design is the one of the search over the whole range."""
    n = 600
    sections = designs(n, seed=8)
    tol = np.random.default_rng(9).uniform(0.02, 0.6, n)
    form, lo, hi = scaled_problem(sections, apparent_mass)
    hard = coalesces(form.quartic, lo, hi, tol)
    searched = closest_relative_separation(form.quartic, lo, hi) <= tol
    np.testing.assert_array_equal(hard, searched)
    assert 50 <= hard.sum() <= n - 50


def test_solve_batch_labels_with_a_fused_kernel_refused_without_numba(monkeypatch):
    from wingflutter.campaign import batch_fused

    monkeypatch.setattr(batch_fused, "AVAILABLE", False)
    sections = designs(50, seed=2)
    with pytest.raises(ValueError, match="numba"):
        solve_batch(**sections, kernel="fused")
    # "auto" falls back to numpy, which "numpy" names.
    auto, numpy_path = solve_batch(**sections), solve_batch(**sections, kernel="numpy")
    np.testing.assert_array_equal(auto.mechanism, numpy_path.mechanism)
