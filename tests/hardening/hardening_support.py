"""Helpers shared by the hardening tests: sections in reduced units, sweeps, tracking references."""

from __future__ import annotations

import os

import json
import math

import numpy as np
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from wingflutter import Flow, QuasiSteady, SpeedGrid, Steady, TypicalSection, analyze
from wingflutter.numerics.boundary import _quadratic_roots, exact_boundary, hurwitz_quadratic
from wingflutter.numerics.eigen_sweep import eigen_sweep

# Derandomised so CI replays the same examples; no deadline because the first example pays for
# imports and warm-up; no example database, so runs leave no files behind.
# WINGFLUTTER_FUZZ_SCALE=N runs N times as many examples, randomised: a deep local hunt for bugs.
DEEP = float(os.environ.get("WINGFLUTTER_FUZZ_SCALE", "1"))

PROPERTY = settings(
    max_examples=int(40 * DEEP),
    deadline=None,
    derandomize=DEEP == 1,
    database=None,
    suppress_health_check=[HealthCheck.too_slow],
)

MODELS = {
    "steady": Steady(),
    "quasi-steady": QuasiSteady(),
    "quasi-steady+apparent-mass": QuasiSteady(apparent_mass=True),
}


@st.composite
def reduced_sections(draw, *, elastic_axis=None, cg_offset=None):
    """Nondimensional parameter sets of physically valid sections (mass matrix positive definite)."""
    x_alpha = draw(st.floats(-0.2, 0.5)) if cg_offset is None else cg_offset
    return {
        "mass_ratio": draw(st.floats(2.0, 200.0)),
        # omega_h = omega_alpha exactly (repeated eigenvalues at U = 0) is an edge case of its own
        "frequency_ratio": draw(st.floats(0.1, 2.0).filter(lambda s: abs(s - 1.0) > 1e-3)),
        "elastic_axis": draw(st.floats(-0.7, 0.6)) if elastic_axis is None else elastic_axis,
        "cg_offset": x_alpha,
        "radius_of_gyration_squared": x_alpha**2 + draw(st.floats(0.02, 0.6)),
    }


def section(params: dict, *, semichord=1.0, pitch_frequency=1.0, density=1.0) -> TypicalSection:
    """Dimensional section of a nondimensional parameter set."""
    return TypicalSection.from_nondimensional(**params, semichord=semichord, pitch_frequency=pitch_frequency, density=density)


def reduced_envelope(params: dict, points: int = 400) -> tuple[float, float]:
    """(V_max, step) in units of b omega_alpha: up to 4 sqrt(mu), past most flutter and divergence."""
    top = 4.0 * math.sqrt(params["mass_ratio"])
    return top, top / points


def steady_divergence(params: dict) -> float:
    """U_D / (b omega_alpha) = sqrt(mu r^2 / (2 (1/2 + a))) (inf for a <= -1/2).

    Past divergence the steady model is statically unstable and its branches coalesce on the
    real axis as well; the property tests stop short of it (the edge cases go beyond).
    """
    arm = 0.5 + params["elastic_axis"]
    return math.inf if arm <= 0 else math.sqrt(params["mass_ratio"] * params["radius_of_gyration_squared"] / (2 * arm))


def run(params: dict, model: str, *, semichord=1.0, pitch_frequency=1.0, density=1.0, points=400, top=None):
    """Analysis of ``params`` over the reduced envelope, scaled by b omega_alpha."""
    v_top, _ = reduced_envelope(params)
    v_top = v_top if top is None else top
    if model == "steady" and top is None:
        v_top = min(v_top, 0.98 * steady_divergence(params))
    scale = semichord * pitch_frequency
    grid = SpeedGrid(speed_min=0.0, speed_max=v_top * scale, speed_step=v_top * scale / points)
    return analyze(section(params, semichord=semichord, pitch_frequency=pitch_frequency, density=density),
                   aero=MODELS[model], flow=Flow(density=density, grid=grid))


def strict_json(text: str) -> dict:
    """Parse JSON refusing NaN and infinities (which json.dumps would emit as bare words)."""
    def refuse(constant):
        raise AssertionError(f"non-JSON constant {constant} in output")

    return json.loads(text, parse_constant=refuse)


def tracking_mismatch(system, coarse_speeds: np.ndarray, refine: int = 50) -> float:
    """Largest relative difference between coarse-step branches and a fine-step reference.

    The fine sweep has ``refine`` steps per coarse step; its branches, sampled at the coarse
    speeds, are the reference. The coarse branches are matched to the fine ones at the first
    speed (where both orderings come from the same matrix), so a swap anywhere later shows up
    as a difference of the order of the branch separation.
    """
    fine_speeds = np.linspace(coarse_speeds[0], coarse_speeds[-1], (coarse_speeds.size - 1) * refine + 1)
    coarse = eigen_sweep(system, coarse_speeds).eigenvalues
    every = eigen_sweep(system, fine_speeds).eigenvalues
    fine = every[::refine]
    scale = np.max(np.abs(fine), axis=1, keepdims=True)
    # Where a pair meets on the real axis and splits, which real root continues which branch is
    # a convention, not a swap; so is the split of two undamped branches that coalesce, and the
    # labelling of a repeated eigenvalue. Compare from the first speed free of such an event
    # (repeated eigenvalues at U = 0) up to the next one. Events are looked for at every fine
    # speed: a flutter bubble narrower than a coarse step is such an event too, and a coarse
    # speed is flagged if one happened since the previous coarse speed.
    fine_scale = np.max(np.abs(every), axis=1, keepdims=True)
    at_fine = np.any(np.abs(every.imag) <= 1e-6 * fine_scale, axis=1)
    gaps = np.where(np.eye(every.shape[1], dtype=bool), np.inf, np.abs(every.imag[:, :, None] - every.imag[:, None, :]))
    at_fine |= np.any(gaps <= 1e-6 * fine_scale[:, :, None], axis=(1, 2))
    event = at_fine[::refine].copy()
    event[1:] |= at_fine[1:].reshape(-1, refine).any(axis=1)
    first = int(np.argmin(event)) if not np.all(event) else 0
    later = np.flatnonzero(event[first:])
    stop = first + int(later[0]) if later.size else fine.shape[0]
    start = [int(np.argmin(np.abs(fine[first] - value))) for value in coarse[first]]
    fine = fine[:, start]
    rows = slice(first, max(stop, first + 1))
    return float(np.max(np.abs(coarse[rows] - fine[rows]) / scale[rows]))


def resolved(result, system) -> bool:
    """True if the sweep's grid resolves every exact boundary point of ``system``.

    A sweep cannot separate two events (a hump re-stabilising and a divergence, say) that lie
    within one grid step; such cases are tested separately (test_edge_cases.py). Here two exact
    boundary points must be more than two steps apart, and none within two steps of the ends.
    """
    speeds = result.sweep.speeds
    step = float(np.max(np.diff(speeds)))
    events = [p.speed for p in exact_boundary(system)]
    # Every root of the boundary polynomial P(U^2) marks an event (a coalescence onto the real
    # axis, a touch), whether or not it is a stability boundary.
    (p0, p1, p2), _ = hurwitz_quadratic(system.second_order)
    events += [math.sqrt(w) for w in _quadratic_roots(p0, p1, p2)]
    points = sorted(u for u in events if speeds[0] - 2 * step < u < speeds[-1] + 2 * step)
    edges = [speeds[0], speeds[-1]]
    if any(abs(p - e) <= 2 * step for p in points for e in edges if e > 0.0):
        return False
    return all(b - a > 2 * step for a, b in zip(points, points[1:]))
