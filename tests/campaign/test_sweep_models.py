"""Sweeps of models without the vectorised boundary: each design analysed by ``analyze`` in its chunk.

The chunk computes every design with the very code path of ``wingflutter solve`` (case_from_dict,
then ``case.method.analyze``), so the table must equal the per-design results exactly.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from wingflutter.core.validate import InputError
from wingflutter.campaign.runner import compute_chunk, read_results, run_sweep
from wingflutter.campaign.sweep_def import sweep_from_dict
from wingflutter.cli.main import cli
from wingflutter.io.case import case_from_dict
from tests.hp_case import SECTION_TOML

SECTION = {"semichord": 1.0, "mass_ratio": 20.0, "radius_of_gyration_squared": 0.24, "elastic_axis": -0.2,
           "cg_offset": 0.1, "frequency_ratio": 0.4, "pitch_frequency": 50.0}
# A coarse grid (2 m/s) keeps the p-k runs short; 3 x 4 = 12 designs, x_alpha = 0.6 > r = 0.49 invalid.
FLOW = {"speed_max": 150.0, "speed_step": 2.0}
SWEEP = {"section.mass_ratio": [5.0, 20.0, 60.0], "section.cg_offset": [-0.1, 0.1, 0.3, 0.6]}


def definition(aero):
    return sweep_from_dict({"section": dict(SECTION), "flow": dict(FLOW), "aero": aero, "sweep": dict(SWEEP)})


def reference(tables):
    """The row ``wingflutter solve`` would give for one design."""
    try:
        case = case_from_dict(tables)
    except InputError as exc:
        return math.nan, math.nan, "", math.nan, "invalid input: " + " ".join(str(exc).split()), ""
    r = case.method.analyze(case.structure, case.aero, case.flow, case.classifier)
    div, speed = r.divergence_speed, r.flutter_speed
    if speed is None and r.model.get("converged") is False:
        status = "not converged"
    elif div is not None and div <= case.flow.grid.speed_max and (speed is None or div < speed):
        status = "divergence first"
    else:
        status = "no flutter in envelope" if speed is None else "unstable from zero" if speed == 0.0 else "flutter"
    nan = (lambda v: math.nan if v is None else v)
    return nan(speed), nan(r.flutter_frequency_hz), r.mechanism, nan(div), status, "; ".join(r.notes)


def same(a, b) -> bool:
    return (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b)) or a == b


# A method other than the model's default, or a method option, keeps a sweep off the batches.
PETERS_PK, THEODORSEN_PK = {"model": "peters", "method": "pk"}, {"model": "theodorsen", "tolerance": 1e-9}


@pytest.mark.parametrize("aero", [PETERS_PK, THEODORSEN_PK])
def test_per_design_sweep_equals_analyze_exactly(aero):
    d = definition(aero)
    assert not d.vectorised
    table = compute_chunk(d, 0, d.size)
    assert list(table.columns) == ["section.mass_ratio", "section.cg_offset", "flutter_speed", "flutter_frequency_hz",
                                   "mechanism", "divergence_speed", "status", "notes"]
    columns = ("flutter_speed", "flutter_frequency_hz", "mechanism", "divergence_speed", "status", "notes")
    for i in range(d.size):
        expected = reference(d.design_table(i))
        got = tuple(float(v) if isinstance(v, (float, np.floating)) else str(v) for v in table.loc[i, list(columns)])
        for name, g, e in zip(columns, got, expected):
            assert same(g, e), (aero, i, name, g, e)
    status = table["status"].str.split(":").str[0]
    assert {"flutter", "invalid input"} <= set(status)
    assert set(status) <= {"flutter", "divergence first", "no flutter in envelope", "not converged", "invalid input"}
    invalid = table["status"].str.startswith("invalid input: ")
    assert invalid.sum() == 3 and (table.loc[invalid, "section.cg_offset"] == 0.6).all()
    assert table.loc[invalid, "status"].str.contains("mass matrix is not positive definite").all()


def test_low_mass_ratio_pk_designs_converge_or_go_aperiodic():
    # Low mass ratio: the heavily damped plunge root has no oscillatory p-k root at high speed. It is
    # reported as aperiodic (real roots at k -> 0, NASTRAN's convention), never "not converged".
    table = compute_chunk(definition(THEODORSEN_PK), 0, 12)
    assert not (table["status"] == "not converged").any()
    assert not table["notes"].str.contains("unconverged").any()
    assert table["notes"].str.contains("aperiodic roots").any()


def test_chunked_run_equals_one_chunk(tmp_path):
    d = definition(PETERS_PK)
    whole = compute_chunk(d, 0, d.size)
    summary = run_sweep(d, tmp_path / "out", chunk_size=5, local=True)
    pd.testing.assert_frame_equal(read_results(summary.table), whole, check_index_type=False)
    assert summary.counts["invalid input"] == 3 and summary.extra["with notes"] == int((whole["notes"] != "").sum())


def test_sweep_command_with_peters(tmp_path):
    path = tmp_path / "SWEEP.toml"
    path.write_text("\n" + SECTION_TOML + """[flow]
speed_max = 150.0
speed_step = 2.0
[aero]
model = "peters"
method = "pk"
[sweep]
"section.mass_ratio" = [5.0, 20.0, 60.0]
"section.cg_offset" = [-0.1, 0.1, 0.3, 0.6]
""", encoding="utf-8")
    out = tmp_path / "out"
    result = CliRunner().invoke(cli, ["sweep", str(path), "--out", str(out), "--local"])
    assert result.exit_code == 0, result.output
    assert "analysed design by design" in result.output and "invalid input         : 3" in result.output
    assert "chunks                : 12 " in result.output  # under 64 designs: one design per chunk by default
    assert (out / "flutter_map.png").is_file()
