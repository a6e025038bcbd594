"""Sweeps of the flight-condition, damping and envelope keys, and the clearance columns (issue 15, item 8).

Every reference is computed on an independent path: the design's case file is written out as TOML
text here (never through the sweep's own ``design_tables``), read by ``load_case`` and solved as
``wingflutter solve`` solves it (``case.method.analyze``) or cleared as ``wingflutter envelope``
clears it (``clear_envelope``). The closed form: with the steady model and a fixed mass the
aerodynamic forces scale with the dynamic pressure alone, so the flutter EAS is the same at every
altitude, and the smallest clearance margin is 100 (V_F,EAS / max_H V_D,EAS(H) - 1), with V_F,EAS
the flutter speed of a sea-level solve (rho = 1.225 kg/m^3, TAS = EAS) and V_D,EAS(H) from the
standard atmosphere of the library ambiance.
"""

from __future__ import annotations

import math
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from ambiance import Atmosphere
from click.testing import CliRunner

from hp_case import goland_wing_table
from wingflutter.campaign.runner import compute_chunk, read_results, run_sweep
from wingflutter.campaign.sweep_def import load_sweep, sweep_from_dict
from wingflutter.cli.main import cli
from wingflutter.core.validate import InputError
from wingflutter.flutter.envelope import clear_envelope
from wingflutter.io.case import load_case
from wingflutter.plotting.maps import plot_flutter_map

from figure_checks import artists_by_gid

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

RTOL = 1e-12
"""The sweep runs the very path of ``solve``: only the order of floating-point operations may differ."""
CLOSED_FORM_RTOL = 1e-9
"""Flutter crossings are refined to 2**-40 relative (core/tolerances.py), at every altitude alike."""
SEA_LEVEL_DENSITY = 1.225
EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "envelope_sweep.toml"

# The Hodges & Pierce section (docs/references.md) with a fixed mass, mu = 20 at sea level.
SECTION = {"semichord": 1.0, "mass_per_span": 77.0, "radius_of_gyration_squared": 0.24, "elastic_axis": -0.2,
           "cg_offset": 0.1, "frequency_ratio": 0.4, "pitch_frequency": 50.0}
SECTION_TEXT = """\
[section]
semichord = 1.0
mass_per_span = 77.0
radius_of_gyration_squared = 0.24
elastic_axis = -0.2
cg_offset = {cg_offset!r}
frequency_ratio = 0.4
pitch_frequency = 50.0
"""
FLOW = {"speed_min": 1.0, "speed_max": 250.0, "speed_step": 2.0}
FLOW_LINES = "speed_min = 1.0\nspeed_max = 250.0\nspeed_step = 2.0\n"
PLANFORM = {"planform": "rectangular", "aspect_ratio": 8.0, "chord": 1.5, "wing_loading": 122.0, "elastic_axis": -0.2,
            "cg_offset": 0.1, "bending_stiffness": 2.0e6, "torsional_stiffness": 1.0e6}
PLANFORM_TEXT = """\
[planform_section]
planform = "rectangular"
aspect_ratio = 8.0
chord = 1.5
wing_loading = 122.0
elastic_axis = -0.2
cg_offset = 0.1
bending_stiffness = 2.0e6
torsional_stiffness = 1.0e6
"""
WING = {"planform": "rectangular", "semi_span": 6.096, "chord": 1.8288, "elastic_axis": -0.34, "cg_offset": 0.2,
        "mass_per_span": 35.71, "pitch_inertia": 8.64, "bending_stiffness": 9.77e6, "torsional_stiffness": 0.987e6,
        "bending_modes": 2, "torsion_modes": 1}
WING_TEXT = goland_wing_table(bending_modes=2, torsion_modes=1)


def _loaded(tmp_path, text: str, name: str = "case.toml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return load_case(path)


def _solved(case):
    return case.method.analyze(case.structure, case.aero, case.flow, case.classifier)


def _cleared(case):
    return clear_envelope(case.structure, aero=case.aero, method=case.method, flow=case.flow, envelope=case.envelope,
                          classifier=case.classifier)


def _same(row, result) -> None:
    for column, value in (("flutter_speed", result.flutter_speed), ("flutter_frequency_hz", result.flutter_frequency_hz),
                          ("divergence_speed", result.divergence_speed)):
        assert row[column] == pytest.approx(value, rel=RTOL, abs=0.0), column
    assert row["mechanism"] == result.mechanism


def _section_case(*, flow: str = "", structure: str = "", aero: str = 'model = "steady"\n', cg_offset: float = 0.1):
    text = SECTION_TEXT.format(cg_offset=cg_offset) + f"\n[flow]\n{flow}{FLOW_LINES}\n[aero]\n{aero}"
    return text + (f"\n[structure]\n{structure}" if structure else "")


# Each: base tables, the swept key and values, and the case text of one design's value.
KEY_CASES = {
    "flow.altitude": ({"section": SECTION, "flow": FLOW, "aero": {"model": "steady"}}, [0.0, 4000.0, 9000.0],
                      lambda h: _section_case(flow=f"altitude = {h!r}\n")),
    "flow.altitude_ft": ({"section": SECTION, "flow": FLOW, "aero": {"model": "quasi-steady"}}, [0.0, 25000.0],
                         lambda h: _section_case(flow=f"altitude_ft = {h!r}\n", aero='model = "quasi-steady"\n')),
    "structure.damping": ({"section": SECTION, "flow": FLOW, "aero": {"model": "steady"}}, [0.0, 0.02, 0.05],
                          lambda g: _section_case(structure=f"damping = {g!r}\n")),
    "aero.mach": ({"section": SECTION, "flow": FLOW, "aero": {"model": "steady", "compressibility": "prandtl-glauert"}},
                  [0.0, 0.3, 0.6],
                  lambda m: _section_case(aero=f'model = "steady"\ncompressibility = "prandtl-glauert"\nmach = {m!r}\n')),
}


@pytest.mark.parametrize("key", list(KEY_CASES))
def test_each_swept_value_gives_what_solve_gives_on_its_case_file(key, tmp_path):
    base, values, text = KEY_CASES[key]
    definition = sweep_from_dict({**base, "sweep": {key: values}})
    assert not definition.vectorised
    table = compute_chunk(definition, 0, definition.size)
    for i, value in enumerate(values):
        _same(table.loc[i], _solved(_loaded(tmp_path, text(value))))
    assert table["flutter_speed"].nunique() == len(values)


def test_structural_damping_of_planform_sections_and_wings_gives_what_solve_gives(tmp_path):
    values = [0.0, 0.03]
    planform = sweep_from_dict({"planform_section": PLANFORM, "flow": FLOW, "aero": {"model": "quasi-steady"},
                                "sweep": {"structure.damping": values}})
    wing_flow = {"speed_min": 1.0, "speed_max": 250.0, "speed_step": 5.0}
    wing = sweep_from_dict({"wing": WING, "flow": wing_flow, "aero": {"model": "steady"},
                            "sweep": {"structure.damping": values}})
    for definition, head, flow, aero in ((planform, PLANFORM_TEXT, FLOW_LINES, "quasi-steady"),
                                         (wing, WING_TEXT, "speed_min = 1.0\nspeed_max = 250.0\nspeed_step = 5.0\n",
                                          "steady")):
        assert not definition.vectorised
        table = compute_chunk(definition, 0, 2)
        for i, g in enumerate(values):
            text = f'{head}\n[flow]\n{flow}\n[aero]\nmodel = "{aero}"\n\n[structure]\ndamping = {g!r}\n'
            _same(table.loc[i], _solved(_loaded(tmp_path, text)))
        assert table.loc[0, "flutter_speed"] != table.loc[1, "flutter_speed"]


def test_undamped_structure_table_keeps_the_vectorised_boundary_and_damping_leaves_it():
    base = {"section": SECTION, "flow": FLOW, "aero": {"model": "steady"}}
    zero = sweep_from_dict({**base, "structure": {"damping": 0.0}, "sweep": {"section.cg_offset": [0.05, 0.15]}})
    swept_zero = sweep_from_dict({**base, "sweep": {"structure.damping": [0.0, 0.0]}})
    damped = sweep_from_dict({**base, "sweep": {"structure.damping": [0.0, 0.02]}})
    based = sweep_from_dict({**base, "structure": {"damping": 0.02}, "sweep": {"section.cg_offset": [0.05, 0.15]}})
    assert zero.vectorised and swept_zero.vectorised
    assert not damped.vectorised and not based.vectorised
    # K(1 + i g) with g = 0 is K: the batch result of g = 0 is the per-design one of g = 0.
    assert compute_chunk(swept_zero, 0, 1).loc[0, "flutter_speed"] == pytest.approx(
        compute_chunk(damped, 0, 1).loc[0, "flutter_speed"], rel=1e-9)


def test_required_damping_speed_column_is_solves(tmp_path):
    values = [0.02, 0.05]
    definition = sweep_from_dict({"section": SECTION, "flow": FLOW, "aero": {"model": "steady", "required_damping": -0.01},
                                  "sweep": {"structure.damping": values}})
    table = compute_chunk(definition, 0, 2)
    assert list(table.columns[-2:]) == ["required_damping_speed", "notes"]
    for i, g in enumerate(values):
        result = _solved(_loaded(tmp_path, _section_case(structure=f"damping = {g!r}\n",
                                                         aero='model = "steady"\nrequired_damping = -0.01\n')))
        assert table.loc[i, "required_damping_speed"] == pytest.approx(result.required_damping_speed, rel=RTOL, abs=0.0)
        assert 0.0 < table.loc[i, "required_damping_speed"] < table.loc[i, "flutter_speed"]


ENVELOPE = {"altitudes": [0.0, 5000.0, 10000.0], "dive_speed_eas": 80.0, "dive_mach": 0.45, "margin": "cs25"}
CLEARANCE = ["clearance_margin", "clearance_altitude", "clearance_critical", "cleared"]


def test_clearance_columns_are_the_clearance_of_each_design_case_file(tmp_path):
    sweep = {"envelope.dive_speed_eas": [70.0, 95.0], "envelope.margin": [1.15, 1.4]}
    definition = sweep_from_dict({"section": SECTION, "flow": FLOW, "aero": {"model": "steady"}, "envelope": ENVELOPE,
                                  "sweep": sweep})
    assert definition.clearance and not definition.vectorised
    table = compute_chunk(definition, 0, definition.size)
    assert list(table.columns[-5:]) == [*CLEARANCE, "notes"]
    passed = set()
    for i in range(definition.size):
        dive, margin = float(table.loc[i, "envelope.dive_speed_eas"]), float(table.loc[i, "envelope.margin"])
        text = _section_case() + (f"\n[envelope]\naltitudes = [0.0, 5000.0, 10000.0]\ndive_speed_eas = {dive!r}\n"
                                  f"dive_mach = 0.45\nmargin = {margin!r}\n")
        case = _loaded(tmp_path, text)
        clearance = _cleared(case)
        row = table.loc[i]
        assert row["clearance_margin"] == pytest.approx(100.0 * clearance.smallest_margin, rel=RTOL, abs=0.0)
        assert row["clearance_altitude"] == clearance.smallest.altitude
        assert row["clearance_critical"] == clearance.smallest.critical == "flutter"
        assert bool(row["cleared"]) is clearance.cleared
        passed.add(clearance.cleared)
        _same(row, _solved(case))
    assert passed == {True, False}


def _dive_eas(altitude: float, dive_mach: float) -> float:
    """V_D,EAS(H) [m/s] of the test's envelope: the dive-speed table 70 -> 90 m/s EAS over 0-10 km, or
    M_D a(H) sqrt(rho(H) / rho_0) where lower (ambiance, at the geometric height of the geopotential H)."""
    air = Atmosphere(Atmosphere.geop2geom_height(altitude))
    table = 70.0 + 20.0 * altitude / 10000.0
    return min(table, dive_mach * float(air.speed_of_sound[0]) * math.sqrt(float(air.density[0]) / SEA_LEVEL_DENSITY))


def test_steady_clearance_margin_is_the_closed_form_of_an_altitude_independent_flutter_eas(tmp_path):
    envelope = {"altitudes": [0.0, 5000.0, 10000.0], "dive_speed_table": {"altitudes": [0.0, 10000.0],
                                                                          "speeds": [70.0, 90.0]}}
    sweep = {"section.cg_offset": [0.05, 0.15], "envelope.dive_mach": [0.3, 0.45]}
    definition = sweep_from_dict({"section": SECTION, "flow": FLOW, "aero": {"model": "steady"}, "envelope": envelope,
                                  "sweep": sweep})
    table = compute_chunk(definition, 0, definition.size)
    for i in range(definition.size):
        row = table.loc[i]
        sea_level = _solved(_loaded(tmp_path, _section_case(flow=f"density = {SEA_LEVEL_DENSITY!r}\n",
                                                            cg_offset=float(row["section.cg_offset"]))))
        assert sea_level.flutter_speed < sea_level.divergence_speed
        dives = {h: _dive_eas(h, row["envelope.dive_mach"]) for h in envelope["altitudes"]}
        worst = max(dives, key=dives.get)
        assert sorted(dives.values())[-2] < dives[worst] * (1.0 - 1e-3)
        assert 1.0 + row["clearance_margin"] / 100.0 == pytest.approx(sea_level.flutter_speed / dives[worst],
                                                                      rel=CLOSED_FORM_RTOL)
        assert row["clearance_altitude"] == worst and row["clearance_critical"] == "flutter"
        assert bool(row["cleared"]) is bool(sea_level.flutter_speed >= 1.15 * dives[worst])
    assert table["cleared"].nunique() == 2


def test_a_range_without_a_critical_speed_gives_its_lower_bound(tmp_path):
    # Nothing is critical up to 60 m/s EAS: the margin is only known to exceed 60 / V_D,EAS - 1.
    definition = sweep_from_dict({"section": SECTION, "flow": {**FLOW, "speed_max": 60.0}, "aero": {"model": "steady"},
                                  "envelope": {"altitudes": [0.0, 5000.0], "dive_speed_eas": 50.0},
                                  "sweep": {"section.cg_offset": [0.05, 0.15]}})
    table = compute_chunk(definition, 0, 2)
    assert (table["clearance_critical"] == "none").all()
    np.testing.assert_allclose(table["clearance_margin"], 100.0 * (60.0 / 50.0 - 1.0), rtol=1e-12)
    assert table["cleared"].all()


def test_invalid_designs_and_the_clearance_columns_survive_every_format(tmp_path):
    # x_alpha = 0.6 > r = 0.49: the mass matrix is not positive definite.
    definition = sweep_from_dict({"section": SECTION, "flow": FLOW, "aero": {"model": "steady"}, "envelope": ENVELOPE,
                                  "sweep": {"section.cg_offset": [0.1, 0.6]}})
    frames = {}
    for fmt in ("parquet", "csv", "netcdf"):
        summary = run_sweep(definition, tmp_path / fmt, fmt=fmt, local=True)
        frames[fmt] = read_results(summary.table)
    assert summary.clearance["valid"] == 1 and summary.clearance["design"] == 0
    first = frames["parquet"]
    assert first.loc[1, "status"].startswith("invalid input: ")
    assert first.loc[1, "clearance_critical"] == "" and not first.loc[1, "cleared"]
    assert math.isnan(first.loc[1, "clearance_margin"]) and math.isnan(first.loc[1, "clearance_altitude"])
    for fmt, frame in frames.items():
        assert frame["cleared"].dtype == bool, fmt
        pd.testing.assert_frame_equal(frame[CLEARANCE], first[CLEARANCE], check_dtype=False, obj=fmt)


def _write(tmp_path, text: str) -> Path:
    path = tmp_path / "sweep.toml"
    path.write_text(text, encoding="utf-8")
    return path


BASE_TEXT = SECTION_TEXT.format(cg_offset=0.1) + '\n[aero]\nmodel = "steady"\n'
REFUSALS = {
    "altitude over a density": ("[flow]\ndensity = 1.0\n[sweep]\n\"flow.altitude\" = [0.0, 1000.0]\n",
                                ("flow.altitude", "flow.density")),
    "altitude and feet": ('[sweep]\n"flow.altitude" = [0.0, 1000.0]\n"flow.altitude_ft" = [0.0, 3000.0]\n',
                          ("flow.altitude", "flow.altitude_ft")),
    "density over an altitude": ("[flow]\naltitude_ft = 10000.0\n[sweep]\n\"flow.density\" = [1.0, 1.1]\n",
                                 ("flow.density", "flow.altitude_ft")),
    "Mach without compressibility": ('[sweep]\n"aero.mach" = [0.2, 0.4]\n', ("aero.mach", "prandtl-glauert")),
    "envelope key without an envelope": ('[sweep]\n"envelope.dive_mach" = [0.4, 0.5]\n', ("envelope.dive_mach",
                                                                                           "[envelope]")),
    "dive speed over a dive-speed table": ("[envelope]\naltitudes = [0.0]\ndive_speed_table = {altitudes = [0.0, 1.0], "
                                           "speeds = [80.0, 80.0]}\n[sweep]\n\"envelope.dive_speed_eas\" = [80.0, 90.0]\n",
                                           ("envelope.dive_speed_eas", "envelope.dive_speed_table")),
    "a bad envelope": ('[envelope]\naltitudes = [0.0]\ndive_mach = 1.2\n[sweep]\n"section.cg_offset" = [0.1, 0.2]\n',
                       ("envelope.dive_mach",)),
    "per-mode damping swept": ('[sweep]\n"structure.modal_damping" = [0.01, 0.02]\n', ("structure.modal_damping",
                                                                                       "structure.damping")),
    "a section's modal damping": ('[structure]\nmodal_damping = [0.01]\n[sweep]\n"section.cg_offset" = [0.1, 0.2]\n',
                                  ("structure.modal_damping",)),
}


@pytest.mark.parametrize("name", list(REFUSALS))
def test_conflicting_or_inapplicable_keys_exit_2_with_one_line_naming_them(name, tmp_path):
    extra, named = REFUSALS[name]
    out = tmp_path / "out"
    result = CliRunner().invoke(cli, ["sweep", str(_write(tmp_path, BASE_TEXT + extra)), "--out", str(out)])
    assert result.exit_code == 2, result.output
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("wingflutter: error: "), result.stderr
    for part in named:
        assert part in lines[0], (part, lines[0])
    assert not out.exists()


def test_swept_damping_over_a_wing_modal_damping_is_refused_naming_both():
    with pytest.raises(InputError, match="structure.damping.*structure.modal_damping") as error:
        sweep_from_dict({"wing": WING, "structure": {"modal_damping": [0.01, 0.02, 0.03]},
                         "sweep": {"structure.damping": [0.0, 0.02]}})
    assert "\n" not in str(error.value)


def test_sweep_command_summarises_the_clearance_and_maps_the_margin(tmp_path):
    text = BASE_TEXT + (f"[flow]\n{FLOW_LINES}[envelope]\naltitudes = [0.0, 10000.0]\ndive_speed_eas = 80.0\n"
                        '[sweep]\n"section.cg_offset" = [0.05, 0.15]\n"section.pitch_frequency" = [40.0, 60.0]\n')
    out = tmp_path / "out"
    result = CliRunner().invoke(cli, ["sweep", str(_write(tmp_path, text)), "--out", str(out), "--local"])
    assert result.exit_code == 0, result.output
    table = read_results(out / "results.parquet")
    cleared = int(table["cleared"].sum())
    assert 0 < cleared < 4
    assert f"cleared               : {cleared} of the 4 designs with a clearance margin" in result.output
    worst = int(table["clearance_margin"].idxmin())
    assert re.search(rf"smallest margin\s+: {table.loc[worst, 'clearance_margin']:+.1f} % at .*\(design {worst}\)",
                     result.output)
    assert (out / "flutter_map.png").is_file() and (out / "clearance_map.png").is_file()


def _margin_table() -> pd.DataFrame:
    rows = []
    for i, x in enumerate([1.0, 2.0, 3.0]):
        for j, y in enumerate([10.0, 20.0]):
            margin = -20.0 + 20.0 * i + 5.0 * j
            rows.append({"k.x": x, "k.y": y, "flutter_speed": 100.0, "status": "flutter", "clearance_margin": margin,
                         "clearance_critical": "none" if (i, j) == (2, 1) else "flutter", "cleared": margin >= 15.0})
    table = pd.DataFrame(rows)
    table.loc[0, ["status", "clearance_margin", "clearance_critical", "cleared"]] = ["invalid input: bad", np.nan, "", False]
    return table.astype({"status": "string", "clearance_critical": "string", "cleared": bool})


def test_the_map_colours_the_clearance_margin_red_below_the_required_margin_green_above():
    table = _margin_table()
    figure = plot_flutter_map(table, "k.x", "k.y", quantity="clearance_margin", threshold=15.0)
    artists = artists_by_gid(figure)
    (cells,) = artists["clearance margin cells"]
    drawn = np.ma.filled(cells.get_array(), np.nan).reshape(2, 3)
    expected = table["clearance_margin"].to_numpy().reshape(3, 2).T
    np.testing.assert_array_equal(drawn, expected)
    colours = cells.cmap(cells.norm(drawn.ravel()))
    for margin, (red, green, _, _) in zip(drawn.ravel(), colours):
        if np.isfinite(margin):
            assert (green > red) is (margin >= 15.0), (margin, red, green)
    assert "smallest clearance margin [%]" in [a.get_ylabel() for a in figure.axes]
    (lower_bound,) = artists["marks:margin a lower bound (nothing critical in the speeds analysed)"]
    np.testing.assert_array_equal(lower_bound.get_offsets(), [[3.0, 20.0]])
    assert "invalid input (no clearance margin)" in [t.get_text() for t in figure.legends[0].get_texts()]


def test_without_a_required_margin_the_designs_not_cleared_are_crossed():
    table = _margin_table()
    figure = plot_flutter_map(table, "k.x", "k.y", quantity="clearance_margin")
    (crossed,) = artists_by_gid(figure)["marks:not cleared"]
    expected = table.loc[~table["cleared"] & table["clearance_margin"].notna(), ["k.x", "k.y"]].to_numpy()
    np.testing.assert_array_equal(crossed.get_offsets(), expected)


def test_envelope_sweep_example_gives_what_its_comment_says():
    text = EXAMPLE.read_text(encoding="utf-8")
    definition = load_sweep(EXAMPLE)
    table = compute_chunk(definition, 0, definition.size)
    cleared, total = (int(n) for n in re.search(r"Expected: (\d+) of the (\d+) designs cleared", text).groups())
    assert (int(table["cleared"].sum()), definition.size) == (cleared, total)
    worst = float(re.search(r"down to (-[\d.]+) % at sigma = 0.8, a = 0 \(at sea level\)", text).group(1))
    i = table["clearance_margin"].idxmin()
    assert round(table.loc[i, "clearance_margin"], 1) == worst
    assert (table.loc[i, "section.frequency_ratio"], table.loc[i, "section.elastic_axis"], table.loc[i, "clearance_altitude"]) \
        == (0.8, 0.0, 0.0)
    grid = table["clearance_margin"].to_numpy().reshape(3, 3)      # sigma slowest, a fastest
    assert (np.diff(grid, axis=0) < 0).all() and (np.diff(grid, axis=1) < 0).all()
    centre = table[(table["section.frequency_ratio"] == 0.4) & (table["section.elastic_axis"] == -0.2)].iloc[0]
    speed, ratio, margin, height = re.search(r"flutter at ([\d.]+) m/s at sea level,\n# U_F / \(b omega_alpha\) = ([\d.]+)\): "
                                             r"smallest margin \+([\d.]+) % at ([\d,]+) m", text).groups()
    assert round(centre["flutter_speed"], 1) == float(speed) and round(centre["flutter_speed"] / 50.0, 3) == float(ratio)
    assert round(centre["clearance_margin"], 1) == float(margin)
    assert centre["clearance_altitude"] == float(height.replace(",", ""))
    counts = table["clearance_altitude"].value_counts().to_dict()
    assert counts == {10000.0: 4, 5000.0: 4, 0.0: 1}
    crossover = float(re.search(r"sets V_D,EAS above about ([\d,]+) m", text).group(1).replace(",", ""))
    envelope = tomllib.loads(text)["envelope"]
    air = Atmosphere(Atmosphere.geop2geom_height(crossover))
    mach_line = envelope["dive_mach"] * float(air.speed_of_sound[0]) * math.sqrt(float(air.density[0]) / SEA_LEVEL_DENSITY)
    assert mach_line == pytest.approx(envelope["dive_speed_eas"], rel=5e-3)


def test_sensitivities_refuse_a_damped_section():
    from wingflutter.campaign.sensitivity import flutter_speed_sensitivity

    tables = {"section": SECTION, "flow": {**FLOW, "density": SEA_LEVEL_DENSITY}, "aero": {"model": "steady"}}
    assert math.isfinite(flutter_speed_sensitivity(tables, "section.cg_offset"))
    with pytest.raises(InputError, match="structure.damping"):
        flutter_speed_sensitivity({**tables, "structure": {"damping": 0.02}}, "section.cg_offset")
