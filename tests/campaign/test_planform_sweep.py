"""Planform-parameterised sweeps (``[planform_section]``): conversion, exactness, invalid designs, maps.

The batch boundary of a design equals the p-method's to 1e-9 relative (both are the closed-form
Routh-Hurwitz kernel, see test_batch.py); the array conversion of a wing into a section performs
the scalar conversion's operations in the same order, so the two agree to round-off (1e-12).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from hp_case import PLANFORM_SECTION_TOML
from wingflutter.core.validate import InputError
from wingflutter.campaign.planform_designs import sections_from_wing_arrays
from wingflutter.campaign.runner import compute_chunk, read_results
from wingflutter.campaign.sweep_def import load_sweep, sweep_from_dict
from wingflutter.cli.main import cli
from wingflutter.geometry import planform_from_dict
from wingflutter.io.case import case_from_dict, load_case
from wingflutter.structure.from_wing import section_from_wing
from wingflutter.structure.stiffness import Flexible

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "planform_sweep.toml"
RTOL = 1e-9
WING = {"planform": "rectangular", "area": 22.5, "aspect_ratio": 7.0, "wing_loading": 122.0, "elastic_axis": -0.2,
        "cg_offset": 0.1, "bending_stiffness": 8.0e6, "torsional_stiffness": 5.0e5,
        "trapezoidal": {"taper_ratio": 0.316}}
FLOW = {"density": 1.225, "speed_max": 300.0}
QS = {"model": "quasi-steady", "apparent_mass": True}
PLANFORMS = ["rectangular", "trapezoidal", "elliptical"]


def definition(sweep, wing=None, aero=None):
    return sweep_from_dict({"planform_section": dict(wing or WING), "flow": dict(FLOW), "aero": dict(aero or QS),
                            "sweep": sweep})


@pytest.mark.parametrize("mapping", ["cantilever", "paper"])
def test_array_conversion_equals_scalar_conversion(mapping):
    rng = np.random.default_rng(3)
    kinds = {"rectangular": {"semi_span": 4.57, "chord": 1.6},
             "trapezoidal": {"semi_span": 7.95, "root_chord": 2.833, "tip_chord": 0.895},
             "elliptical": {"area": 22.5, "aspect_ratio": 6.0}}
    for kind, inputs in kinds.items():
        p = planform_from_dict(kind, **inputs)
        n = 25
        wl, ei, gj, r2 = rng.uniform(50, 300, n), rng.uniform(1e6, 1e7, n), rng.uniform(1e5, 1e6, n), rng.uniform(0.1, 0.5, n)
        arrays = sections_from_wing_arrays(wing_loading=wl, area=p.area, semi_span=p.semi_span,
                                           mean_aerodynamic_chord=p.mean_aerodynamic_chord, bending_stiffness=ei,
                                           torsional_stiffness=gj, mapping=mapping, radius_of_gyration_squared=r2)
        for j in range(n):
            s = section_from_wing(wing_loading=wl[j], area=p.area, semi_span=p.semi_span,
                                  mean_aerodynamic_chord=p.mean_aerodynamic_chord, elastic_axis=-0.2, cg_offset=0.1,
                                  stiffness=Flexible(bending_stiffness=ei[j], torsional_stiffness=gj[j], mapping=mapping),
                                  radius_of_gyration_squared=r2[j])
            for name, value in arrays.items():
                assert value[j] == pytest.approx(getattr(s, name), rel=1e-12), (kind, name)


def test_rectangle_mass_and_inertia_by_hand():
    # Rectangle c = 1.6 m, b = 4.57 m (S = 14.624 m^2), W/S = 122 kg/m^2: m = 122 x 14.624 / 9.14
    # = 195.2 kg/m and I_alpha = m (c/2)^2 r^2 with r^2 = 0.25.
    a = sections_from_wing_arrays(wing_loading=122.0, area=14.624, semi_span=4.57, mean_aerodynamic_chord=1.6,
                                  bending_stiffness=1e6, torsional_stiffness=1e5)
    assert a["mass_per_span"] == pytest.approx(122.0 * 14.624 / 9.14, rel=1e-14)
    assert a["pitch_inertia"] == pytest.approx(a["mass_per_span"] * 0.64 * 0.25, rel=1e-14)


def reference(tables):
    try:
        case = case_from_dict(tables)
    except InputError as exc:
        return None, None, "", None, "invalid input: " + " ".join(str(exc).split())
    r = case.method.analyze(case.structure, case.aero, case.flow, case.classifier)
    div = r.divergence_speed
    if div is not None and div <= case.flow.grid.speed_max and (r.flutter_speed is None or div < r.flutter_speed):
        status = "divergence first"
    else:
        status = ("no flutter in envelope" if r.flutter_speed is None
                  else "unstable from zero" if r.flutter_speed == 0.0 else "flutter")
    return r.flutter_speed, r.flutter_frequency_hz, r.mechanism, div, status


def close(value, expected):
    if expected is None:
        return math.isnan(value)
    return abs(value - expected) <= RTOL * max(abs(expected), 1e-300)


def compare(d):
    table = compute_chunk(d, 0, d.size)
    for i in range(d.size):
        speed, freq, mech, div, status = reference(d.design_table(i))
        row = table.loc[i]
        assert row["status"] == status, (i, row["status"], status)
        assert row["mechanism"] == mech, i
        assert close(row["flutter_speed"], speed), (i, row["flutter_speed"], speed)
        assert close(row["flutter_frequency_hz"], freq), (i, row["flutter_frequency_hz"], freq)
        assert close(row["divergence_speed"], div), (i, row["divergence_speed"], div)
    return table


def test_planform_sweep_equals_analyze_with_an_invalid_design():
    # AR = -1 is refused by the geometry; 3 planforms x 5 AR x 4 GJ = 60 designs.
    d = definition({"planform_section.planform": PLANFORMS,
                    "planform_section.aspect_ratio": [-1.0, 4.0, 6.0, 8.0, 10.0],
                    "planform_section.torsional_stiffness": [1e5, 3e5, 6e5, 1e6]})
    table = compare(d)
    assert list(table.columns[:3]) == ["planform_section.planform", "planform_section.aspect_ratio",
                                       "planform_section.torsional_stiffness"]
    invalid = table["status"].str.startswith("invalid input: ")
    assert (table.loc[invalid, "planform_section.aspect_ratio"] == -1.0).all() and invalid.sum() == 12
    assert table.loc[invalid, "status"].str.contains("aspect_ratio must be positive").all()
    assert {"flutter", "divergence first"} <= set(table.loc[~invalid, "status"])
    # The planform changes the MAC, so the result, at equal area and aspect ratio.
    speeds = table[~invalid & (table["status"] == "flutter")].groupby("planform_section.planform")["flutter_speed"].sum()
    assert len(set(np.round(speeds.to_numpy(), 6))) == 3


def test_inconsistent_and_insufficient_planforms_are_marked_per_design():
    semi_span = 0.5 * math.sqrt(22.5 * 7.0)  # consistent with S = 22.5 m^2, AR = 7
    wing = {k: v for k, v in WING.items() if k != "trapezoidal"}  # trapezoid: no taper ratio, insufficient
    d = definition({"planform_section.planform": PLANFORMS, "planform_section.semi_span": [semi_span, 5.0],
                    "planform_section.wing_loading": [122.0, 0.0]}, wing=wing)
    table = compare(d)
    status = table["status"]
    rows = table["planform_section.planform"]
    assert status[rows == "trapezoidal"].str.contains("insufficient inputs for a trapezoidal planform").all()
    other = rows != "trapezoidal"
    mismatch = other & (table["planform_section.semi_span"] == 5.0)
    assert status[mismatch].str.contains("mismatch").all()
    assert status[other & ~mismatch & (table["planform_section.wing_loading"] == 0.0)].str.contains("wing_loading").all()
    assert (~status[other & ~mismatch & (table["planform_section.wing_loading"] == 122.0)].str.startswith("invalid")).all()


def test_vectorised_checks_agree_with_case_validation():
    d = definition({"planform_section.planform": ["rectangular", "elliptical"],
                    "planform_section.cg_offset": [0.1, 0.6], "planform_section.elastic_axis": [-0.2, 1.0],
                    "planform_section.radius_of_gyration_squared": [0.25, -0.1],
                    "planform_section.bending_stiffness": [8e6, 0.0], "flow.density": [1.225, -1.0]})
    table = compute_chunk(d, 0, d.size)
    for i in range(d.size):
        try:
            case_from_dict(d.design_table(i))
            expected = False
        except InputError:
            expected = True
        assert table.loc[i, "status"].startswith("invalid input: ") == expected, i
    assert (~table["status"].str.startswith("invalid")).sum() == 2


def test_planform_sweep_with_peters_runs_per_design():
    d = definition({"planform_section.planform": PLANFORMS, "planform_section.aspect_ratio": [5.0, 9.0]},
                   aero={"model": "peters"})
    table = compute_chunk(d, 0, d.size)
    for i in range(d.size):
        speed, *_ = reference(d.design_table(i))
        assert close(table.loc[i, "flutter_speed"], speed)


@pytest.mark.parametrize("sweep, message", [
    ({"planform_section.mapping": ["paper"]}, "string values are allowed only for planform_section.planform"),
    ({"planform_section.aspect_ratio": [4.0, "big"]}, "string values are allowed only"),
    ({"planform_section.planform": ["rectangular", "delta"]}, "must list planform names"),
    ({"planform_section.planform": {"start": 1, "stop": 2, "num": 2}}, "must be a list of planform names"),
    ({"section.mass_ratio": [10.0]}, "needs a \\[section\\] base"),
    ({"planform_section.aspect_raito": [4.0]}, "did you mean 'planform_section.aspect_ratio'"),
])
def test_bad_planform_sweeps_are_refused(sweep, message):
    with pytest.raises(InputError, match=message):
        definition(sweep)


def test_an_unknown_flow_key_of_a_planform_sweep_is_refused_with_the_nearest_key(tmp_path):
    """As for a [section] base: the misspelt key is named with the valid one, and the CLI writes nothing."""
    data = {"planform_section": dict(WING), "flow": {"density": 1.225, "speed_maxx": 300.0}, "aero": dict(QS),
            "sweep": {"planform_section.aspect_ratio": [4.0, 6.0]}}
    with pytest.raises(InputError, match="unknown key 'flow.speed_maxx' \\(did you mean 'speed_max'\\?\\)"):
        sweep_from_dict(data)
    path = tmp_path / "sweep.toml"
    path.write_text(EXAMPLE.read_text().replace("speed_max = 300.0", "speed_maxx = 300.0"))
    out = CliRunner().invoke(cli, ["sweep", str(path), "--out", str(tmp_path / "out")])
    assert out.exit_code == 2 and "did you mean 'speed_max'" in out.output
    assert not (tmp_path / "out").exists()


def test_planform_keys_need_a_planform_base():
    with pytest.raises(InputError, match="needs a \\[planform_section\\] base"):
        sweep_from_dict({"section": {"semichord": 1.0, "mass_ratio": 20.0, "radius_of_gyration_squared": 0.24,
                                     "elastic_axis": -0.2, "cg_offset": 0.1, "frequency_ratio": 0.4,
                                     "pitch_frequency": 50.0},
                         "sweep": {"planform_section.aspect_ratio": [4.0]}})
    with pytest.raises(InputError, match="missing key planform_section.wing_loading"):
        definition({"planform_section.aspect_ratio": [4.0]}, wing={k: v for k, v in WING.items() if k != "wing_loading"})


def test_example_sweep_command_writes_a_three_panel_map(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    from wingflutter.cli.sweep_cmd import map_axes
    from wingflutter.plotting.maps import plot_flutter_map

    text = EXAMPLE.read_text(encoding="utf-8").replace("num = 25", "num = 6")
    path = tmp_path / "planform_sweep.toml"
    path.write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    result = CliRunner().invoke(cli, ["sweep", str(path), "--out", str(out), "--local"])
    assert result.exit_code == 0, result.output
    assert "designs               : 108" in result.output and (out / "flutter_map.png").is_file()
    d = load_sweep(path)
    x, y = map_axes(d)
    assert (x, y) == ("planform_section.aspect_ratio", "planform_section.torsional_stiffness")
    fig = plot_flutter_map(read_results(out / "results.parquet"), x, y)
    assert len(fig.axes) == 4  # three planform panels and the colour bar
    assert [ax.get_title() for ax in fig.axes[:3]] == [f"planform = {p}" for p in PLANFORMS]


def test_solve_command_on_a_planform_case(tmp_path):
    path = tmp_path / "wing.toml"
    path.write_text(PLANFORM_SECTION_TOML + """
[flow]
speed_max = 300.0
[aero]
model = "quasi-steady"
apparent_mass = true
""", encoding="utf-8")
    case = load_case(path)
    span = 0.5 * math.sqrt(22.5 * 7.0)
    tip_root = 22.5 / span / 1.316
    mac = 2.0 / 3.0 * tip_root * (1 + 0.316 + 0.316**2) / 1.316
    assert case.structure.semichord == pytest.approx(mac / 2, rel=1e-12)
    assert case.structure.mass_per_span == pytest.approx(122.0 * 22.5 / (2 * span), rel=1e-12)
    result = CliRunner().invoke(cli, ["solve", str(path)])
    assert result.exit_code == 0, result.output
    bad = path.read_text(encoding="utf-8").replace("taper_ratio = 0.316", "taper_ratio = 0.316\narea_ratio = 1")
    path.write_text(bad, encoding="utf-8")
    result = CliRunner().invoke(cli, ["solve", str(path)])
    assert result.exit_code == 2 and "planform_section.area_ratio" in result.output
