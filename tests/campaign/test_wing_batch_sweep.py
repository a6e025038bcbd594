"""Wing sweeps solved in batches (issue 16, item 2): the table of a batched chunk against each
design analysed on its own.

:func:`wingflutter.campaign.wing_designs.analyse_batched` stacks the designs of a chunk and solves
them with :func:`~wingflutter.campaign.wing_batch.solve_wing_batch`; the reference is the
per-design path of every other sweep (:func:`~wingflutter.campaign.per_design.analyse_designs`:
``case_from_dict`` and the p-method's tracked sweep and exact boundary, design by design).
"""

from __future__ import annotations

import numpy as np
import pytest

from wingflutter.campaign import wing_designs
from wingflutter.campaign.per_design import analyse_designs
from wingflutter.campaign.runner import compute_chunk
from wingflutter.campaign.sweep_def import sweep_from_dict

GOLAND = {"planform": "rectangular", "semi_span": 6.096, "chord": 1.8288, "elastic_axis": -0.34, "cg_offset": 0.2,
          "mass_per_span": 35.71, "pitch_inertia": 8.64, "bending_stiffness": 9.77e6, "torsional_stiffness": 0.987e6}
FLOW = {"density": 1.225, "speed_min": 0.0, "speed_max": 250.0, "speed_step": 10.0}
# Both routes reach the exact boundary to round-off (1e-12 measured on these designs).
REL = 1e-9


def sweep(aero: dict, extra: dict | None = None, cg_offsets=(0.1, 0.3)):
    return sweep_from_dict({"wing": dict(GOLAND), "flow": dict(FLOW), "aero": aero,
                            "sweep": {"wing.torsional_stiffness": [0.8e6, 1.2e6], "wing.cg_offset": list(cg_offsets),
                                      "wing.pitch_inertia": [8.64, 0.1], **(extra or {})}})


@pytest.mark.parametrize("aero, cg_offsets", [({"model": "quasi-steady", "apparent_mass": True}, (0.1, 0.3)),
                                              ({"model": "quasi-steady", "apparent_mass": False}, (0.1, 0.3)),
                                              ({"model": "jones", "method": "p"}, (0.2,))])
def test_a_batched_chunk_equals_the_designs_analysed_one_by_one(aero, cg_offsets):
    d = sweep(aero, cg_offsets=cg_offsets)
    assert wing_designs.batched(d) and not d.vectorised
    table = compute_chunk(d, 0, d.size)
    alone = analyse_designs(d, 0, d.size)
    valid = ~table["status"].str.startswith("invalid input").to_numpy()
    # I_alpha = 0.1 kg m^2/m is below m x_theta^2: those designs are refused, with solve's message.
    assert valid.sum() == 2 * len(cg_offsets)
    np.testing.assert_array_equal(table["status"].to_numpy(dtype=str), alone["status"].astype(str))
    for name in ("flutter_speed", "flutter_frequency_hz", "divergence_speed"):
        np.testing.assert_allclose(table[name].to_numpy(), alone[name], rtol=REL, equal_nan=True)
    # The batch does not classify the mechanism; the refused designs' is empty either way.
    assert set(table["mechanism"]) == {""}


def test_sweeps_the_batch_does_not_solve_stay_design_by_design():
    assert not wing_designs.batched(sweep({"model": "jones"}))  # the p-k method, Jones's default
    assert not wing_designs.batched(sweep({"model": "theodorsen"}))
    assert not wing_designs.batched(sweep({"model": "steady"}))
    assert not wing_designs.batched(sweep({"model": "quasi-steady", "required_damping": -0.03}))
    assert not wing_designs.batched(sweep({"model": "quasi-steady"}, {"structure.damping": [0.0, 0.02]}))
