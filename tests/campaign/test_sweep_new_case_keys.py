"""The inputs of issue 17 as sweep keys (item 4): concentrated masses, wing sweep, flap sections.

Each row of a results table is checked against its design written out by hand as a case file and
solved as ``wingflutter solve`` solves it (``case.method.analyze``), or cleared as ``wingflutter
envelope`` clears it (``clear_envelope``): the case text here never passes through the sweep's
design tables.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr
from click.testing import CliRunner

from hp_case import goland_wing_table
from wingflutter.campaign import per_design, wing_designs
from wingflutter.campaign.runner import compute_chunk, default_chunk_size, read_results, run_sweep
from wingflutter.campaign.sweep_def import sweep_from_dict
from wingflutter.cli.main import cli
from wingflutter.flutter.envelope import clear_envelope
from wingflutter.io.case import load_case

# The batch and the per-design p-method reach the exact boundary to round-off (2e-10 measured);
# the per-design route of a sweep is solve's own path (only the order of operations may differ).
BATCH = 1e-9
SAME_PATH = 1e-12
# The per-design divergence speed of a swept wing, from the companion eigenproblem of its state
# matrices, is good to a few 1e-9 (1.6e-9 measured here); the batch's is exact to round-off
# against Brent's root of the determinant (tests/numerics/test_wing_batch_swept_stores.py).
SWEPT_DIVERGENCE = 1e-8


def wing_text(*, modes: int, flow: str, sweep: float, station: float, offset: float, mass: float) -> str:
    """The Goland wing (hp_case.goland_wing_table) swept by ``sweep`` [deg] with one store, quasi-steady."""
    return goland_wing_table(bending_modes=modes, torsion_modes=modes) + f"""\
sweep = {sweep!r}

[[wing.masses]]
station = {station!r}
offset = {offset!r}
mass = {mass!r}
inertia = 12.64

[flow]
{flow}speed_min = 0.0
speed_max = 250.0
speed_step = 10.0

[aero]
model = "quasi-steady"
apparent_mass = true
"""


WING = {"planform": "rectangular", "semi_span": 6.096, "chord": 1.8288, "elastic_axis": -0.34, "cg_offset": 0.2,
        "mass_per_span": 35.71, "pitch_inertia": 8.64, "bending_stiffness": 9.77e6, "torsional_stiffness": 0.987e6,
        "masses": [{"station": 6.096, "offset": 0.2, "mass": 45.36, "inertia": 12.64}]}
FLOW = {"speed_min": 0.0, "speed_max": 250.0, "speed_step": 10.0}
QUASI_STEADY = {"model": "quasi-steady", "apparent_mass": True}
ENVELOPE = {"altitudes": [0.0, 6000.0], "dive_speed_eas": 60.0, "dive_mach": 0.4, "margin": "cs25"}
ENVELOPE_TEXT = "\n[envelope]\naltitudes = [0.0, 6000.0]\ndive_speed_eas = 60.0\ndive_mach = 0.4\nmargin = \"cs25\"\n"


def _case(tmp_path, text: str):
    path = tmp_path / "design.toml"
    path.write_text(text, encoding="utf-8")
    return load_case(path)


def _solved(case):
    return case.method.analyze(case.structure, case.aero, case.flow, case.classifier)


def _wing_text(row, *, modes: int = 3, flow: str = "density = 1.225\n") -> str:
    values = {"sweep": 0.0, "station": 6.096, "offset": 0.2, "mass": 45.36}
    values.update({key.rsplit(".", 1)[1]: float(row[key]) for key in row.index if key.startswith("wing.")})
    return wing_text(modes=modes, flow=flow, **values)


def _same(row, result, rel, divergence_rel=None) -> None:
    for column, value, tolerance in (("flutter_speed", result.flutter_speed, rel),
                                     ("flutter_frequency_hz", result.flutter_frequency_hz, rel),
                                     ("divergence_speed", result.divergence_speed, divergence_rel or rel)):
        expected = math.nan if value is None else value
        assert row[column] == pytest.approx(expected, rel=tolerance, abs=0.0, nan_ok=True), column


def test_a_sweep_of_store_and_sweep_keys_is_batched_and_each_row_is_its_case_file(tmp_path, monkeypatch):
    sample = {"latin_hypercube": 8, "seed": 3}
    sweep = {"wing.masses.0.mass": {**sample, "low": 0.0, "high": 90.0},
             "wing.masses.0.offset": {**sample, "low": -0.6, "high": 0.8},
             "wing.masses.0.station": {**sample, "low": 2.0, "high": 6.096},
             "wing.sweep": {**sample, "low": -30.0, "high": 45.0}}
    definition = sweep_from_dict({"wing": WING, "flow": {"density": 1.225, **FLOW}, "aero": QUASI_STEADY, "sweep": sweep})
    assert wing_designs.batched(definition)
    alone = []
    monkeypatch.setattr(per_design, "analyse_one", lambda tables: alone.append(tables))
    table = compute_chunk(definition, 0, definition.size)
    # Every design in one stack: none was left to the per-design analysis.
    assert alone == [] and len(table) == 8 and set(table["notes"]) == {""}
    monkeypatch.undo()
    seen = set()
    for i in range(definition.size):
        row = table.loc[i]
        _same(row, _solved(_case(tmp_path, _wing_text(row))), BATCH, SWEPT_DIVERGENCE)
        seen.add(row["status"])
    assert "flutter" in seen


def test_the_new_keys_have_names_and_units_in_every_format(tmp_path):
    sweep = {"wing.masses.0.mass": [20.0, 45.36], "wing.sweep": [0.0, 30.0], "wing.masses.0.inertia": [0.0, 12.64]}
    definition = sweep_from_dict({"wing": WING, "flow": {"density": 1.225, **FLOW}, "aero": QUASI_STEADY, "sweep": sweep})
    frames = {fmt: read_results(run_sweep(definition, tmp_path / fmt, fmt=fmt, local=True).table)
              for fmt in ("parquet", "csv", "netcdf")}
    for fmt, frame in frames.items():
        assert list(frame.columns[:3]) == list(sweep), fmt
        np.testing.assert_allclose(frame["flutter_speed"], frames["parquet"]["flutter_speed"], rtol=1e-15)
    with xr.open_dataset(tmp_path / "netcdf" / "results.nc") as data:
        assert data["wing_masses_0_mass"].attrs["units"] == "kg"
        assert data["wing_masses_0_inertia"].attrs["units"] == "kg m2"
        assert data["wing_sweep"].attrs["units"] == "degree"
        assert data["wing_masses_0_mass"].attrs["case_key"] == "wing.masses.0.mass"


def test_a_cleared_sweep_of_store_and_sweep_keys_gives_what_envelope_gives(tmp_path):
    sweep = {"wing.masses.0.offset": [-0.4, 0.6], "wing.sweep": [0.0, 30.0]}
    definition = sweep_from_dict({"wing": {**WING, "bending_modes": 2, "torsion_modes": 2},
                                  "flow": {"altitude": 0.0, "speed_kind": "eas", **FLOW}, "aero": QUASI_STEADY,
                                  "envelope": ENVELOPE, "sweep": sweep})
    table = compute_chunk(definition, 0, definition.size)
    verdicts = set()
    for i in range(definition.size):
        row = table.loc[i]
        case = _case(tmp_path, _wing_text(row, modes=2, flow="altitude = 0.0\nspeed_kind = \"eas\"\n") + ENVELOPE_TEXT)
        clearance = clear_envelope(case.structure, aero=case.aero, method=case.method, flow=case.flow,
                                   envelope=case.envelope, classifier=case.classifier)
        assert row["clearance_margin"] == pytest.approx(100.0 * clearance.smallest_margin, rel=SAME_PATH, abs=0.0)
        assert row["clearance_altitude"] == clearance.smallest.altitude
        assert bool(row["cleared"]) is clearance.cleared
        verdicts.add(clearance.cleared)
    assert verdicts == {True, False}


AILERON_TEXT = """\
[section]
semichord = 0.6
mass_per_span = 30.0
radius_of_gyration_squared = 0.25
elastic_axis = -0.3
cg_offset = 0.15
plunge_frequency = 18.85
pitch_frequency = 50.27
flap_hinge = {flap_hinge!r}
flap_frequency = {flap_frequency!r}
flap_radius_of_gyration_squared = 0.004
flap_cg_offset = {flap_cg_offset!r}

[flow]
density = 1.225
speed_max = 60.0
speed_step = 0.5

[aero]
model = "{model}"
"""
AILERON = {"semichord": 0.6, "mass_per_span": 30.0, "radius_of_gyration_squared": 0.25, "elastic_axis": -0.3,
           "cg_offset": 0.15, "plunge_frequency": 18.85, "pitch_frequency": 50.27, "flap_hinge": 0.6,
           "flap_frequency": 37.7, "flap_radius_of_gyration_squared": 0.004, "flap_cg_offset": 0.002}


@pytest.mark.parametrize("model", ["theodorsen", "jones"])
def test_a_sweep_of_flap_keys_gives_each_rows_case_file(model, tmp_path):
    sweep = {"section.flap_frequency": [25.0, 60.0], "section.flap_hinge": [0.5, 0.7], "section.flap_cg_offset": [0.0, 0.01]}
    definition = sweep_from_dict({"section": AILERON, "flow": {"density": 1.225, "speed_max": 60.0, "speed_step": 0.5},
                                  "aero": {"model": model}, "sweep": sweep})
    assert not definition.vectorised
    table = compute_chunk(definition, 0, definition.size)
    speeds = set()
    for i in range(definition.size):
        row = table.loc[i]
        text = AILERON_TEXT.format(model=model, **{k.split(".")[1]: float(row[k]) for k in sweep})
        result = _solved(_case(tmp_path, text))
        _same(row, result, SAME_PATH)
        assert row["mechanism"] == result.mechanism
        speeds.add(round(float(row["flutter_speed"]), 6))
    assert len(speeds) == definition.size


@pytest.mark.parametrize("key, message", [
    ("wing.masses.mass", "sweep.wing.masses.mass: a concentrated mass is swept by its entry of [[wing.masses]] (from 0, "
                         "in file order) and field: 'wing.masses.0.station', 'wing.masses.0.mass', 'wing.masses.0.offset', "
                         "'wing.masses.0.inertia'"),
    ("wing.masses.0.weight", "sweep.wing.masses.0.weight: a concentrated mass is swept by its entry"),
    ("wing.masses.1.mass", "sweep.wing.masses.1.mass: the base case has 1 [[wing.masses]] entry: sweep entry 0, e.g. "
                           "'wing.masses.0.station'"),
])
def test_bad_mass_keys_exit_2_with_one_line_naming_the_key_and_the_valid_ones(key, message, tmp_path):
    text = wing_text(modes=3, flow="density = 1.225\n", sweep=0.0, station=6.096, offset=0.2, mass=45.36)
    path = tmp_path / "sweep.toml"
    path.write_text(text + f'\n[sweep]\n"{key}" = [10.0, 20.0]\n', encoding="utf-8")
    result = CliRunner().invoke(cli, ["sweep", str(path), "--out", str(tmp_path / "out")])
    assert result.exit_code == 2
    assert result.stderr.count("\n") == 1 and message in result.stderr
    assert not (tmp_path / "out").exists()


def test_a_store_swept_off_the_span_is_an_invalid_row_with_solves_message(tmp_path):
    definition = sweep_from_dict({"wing": WING, "flow": {"density": 1.225, **FLOW}, "aero": QUASI_STEADY,
                                  "sweep": {"wing.masses.0.station": [3.0, 7.0]}})
    table = compute_chunk(definition, 0, definition.size)
    assert not table.loc[0, "status"].startswith("invalid")
    assert table.loc[1, "status"].startswith("invalid input: ") and "station" in table.loc[1, "status"]
    assert math.isnan(table.loc[1, "flutter_speed"])


def test_a_batched_wing_sweep_takes_chunks_of_many_designs():
    # Chunks of one design each (the per-design rule for a sweep of under 64 x 50 designs) would
    # leave every stack a single wing.
    definition = sweep_from_dict({"wing": WING, "flow": {"density": 1.225, **FLOW}, "aero": QUASI_STEADY,
                                  "sweep": {"wing.masses.0.mass": [0.0, 20.0, 45.36, 90.0], "wing.sweep": [0.0, 15.0, 30.0],
                                            "wing.masses.0.offset": [-0.6, -0.2, 0.2, 0.6]}})
    assert default_chunk_size(definition) == 48 // 8
