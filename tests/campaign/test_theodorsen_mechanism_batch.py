"""A Theodorsen sweep classifies hard / soft in its batch (issue 16, item 1: "the hard / soft
classification ... computed in the same batch").

The reference is the per-design path on the same definition (:func:`~wingflutter.campaign.per_design.analyse_designs`,
the classifier of :mod:`wingflutter.flutter.classify` on each design's tracked p-k sweep), an
independent computation of the same rule; the batch must not call it.
"""

from __future__ import annotations

import numpy as np
import pytest

from wingflutter.campaign import section_batch
from wingflutter.campaign.batch import MECHANISMS
from wingflutter.campaign.per_design import analyse_designs
from wingflutter.campaign.sweep_def import design_arrays, sweep_from_dict

SECTION = {"semichord": 1.0, "mass_ratio": 20.0, "radius_of_gyration_squared": 0.25, "elastic_axis": -0.2,
           "cg_offset": 0.1, "frequency_ratio": 0.5, "pitch_frequency": 50.0}
FLOW = {"density": 1.225, "speed_min": 0.0, "speed_max": 250.0, "speed_step": 1.0}
# 4 x 4 designs, hard and soft flutter among them (the per-design reference: about 1 s).
SWEEP = {"section.mass_ratio": {"start": 5.0, "stop": 100.0, "num": 4},
         "section.frequency_ratio": {"start": 0.2, "stop": 1.5, "num": 4}}


def test_theodorsen_chunk_classifies_without_the_per_design_analysis(monkeypatch):
    definition = sweep_from_dict({"section": dict(SECTION), "flow": dict(FLOW), "aero": {"model": "theodorsen"},
                                  "sweep": dict(SWEEP)})
    reference = analyse_designs(definition, 0, definition.size)["mechanism"].astype(str).tolist()
    assert {"hard", "soft", "none"} <= set(reference)

    def refuse(*args, **kwargs):
        raise AssertionError("the Theodorsen batch called the per-design analysis")

    monkeypatch.setattr(section_batch, "analyse_one", refuse)
    arrays, bad = design_arrays(definition, 0, definition.size)
    assert not bad.any()
    chunk = section_batch.solve_chunk(definition, arrays, 0)
    assert [MECHANISMS[i] for i in chunk.mechanism] == reference


def test_ambiguous_theodorsen_designs_fall_back_to_the_per_design_analysis(monkeypatch):
    from wingflutter.campaign import theodorsen_batch

    definition = sweep_from_dict({"section": dict(SECTION), "flow": dict(FLOW), "aero": {"model": "theodorsen"},
                                  "sweep": {"section.mass_ratio": [20.0, 50.0]}})
    reference = analyse_designs(definition, 0, definition.size)["mechanism"].astype(str).tolist()
    calls = []
    original = section_batch.analyse_one
    monkeypatch.setattr(section_batch, "analyse_one", lambda tables: calls.append(1) or original(tables))
    # A batch asked not to classify marks every design that flutters mechanism_ambiguous.
    solve = theodorsen_batch.solve_theodorsen_batch
    monkeypatch.setattr(theodorsen_batch, "solve_theodorsen_batch", lambda **kw: solve(**kw, mechanism=False))
    arrays, _ = design_arrays(definition, 0, definition.size)
    chunk = section_batch.solve_chunk(definition, arrays, 0)
    assert [MECHANISMS[i] for i in chunk.mechanism] == reference
    assert len(calls) == sum(m != "none" for m in reference) > 0


def test_the_runner_loads_the_compiled_tracking_before_its_workers_fork(monkeypatch, tmp_path):
    """A Theodorsen sweep asks theodorsen_batch.prepare_kernel, which loads the kernel for sweeps that run it."""
    from wingflutter.campaign import theodorsen_batch
    from wingflutter.campaign.runner import run_sweep

    calls = []
    monkeypatch.setattr(theodorsen_batch, "prepare_kernel", calls.append)
    definition = sweep_from_dict({"section": dict(SECTION), "flow": dict(FLOW), "aero": {"model": "theodorsen"},
                                  "sweep": {"section.mass_ratio": [20.0, 50.0]}})
    run_sweep(definition, tmp_path / "out", local=True)
    assert calls == [definition.size]
    calls.clear()
    steady = sweep_from_dict({"section": dict(SECTION), "flow": dict(FLOW), "aero": {"model": "steady"},
                              "sweep": {"section.mass_ratio": [20.0, 50.0]}})
    run_sweep(steady, tmp_path / "steady", local=True)
    assert calls == []
