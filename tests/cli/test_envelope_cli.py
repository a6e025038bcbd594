"""``wingflutter envelope`` (issue 15, item 7): outputs, verdict, every input kind and model, bad input.

The numbers of the clearance are checked against closed forms in tests/flutter/test_envelope.py;
here the command is checked to give the same numbers as the library, for a section, a wing and a
planform-section case with every aerodynamic model, and to refuse bad ``[envelope]`` tables with
one line and exit status 2, writing nothing.
"""

from __future__ import annotations

import csv
import io
import json
import math

import pytest
from click.testing import CliRunner

from hp_case import PLANFORM_SECTION_TOML, SECTION_TOML, goland_wing_toml
from wingflutter.cli.main import cli
from wingflutter.flutter.envelope import clear_envelope
from wingflutter.flutter.envelope_table import COLUMNS
from wingflutter.io.case import load_case

MODELS = ("steady", "quasi-steady", "theodorsen", "jones", "peters")
ENVELOPE = """
[envelope]
altitudes = [0.0, 9000.0]
dive_speed_eas = {dive}
dive_mach = 0.3
margin = "cs25"
"""
FLOW = "[flow]\naltitude = 0.0\nspeed_kind = \"eas\"\nspeed_min = 0.0\nspeed_max = {top}\nspeed_step = {step}\n"
CASES = {
    "section": SECTION_TOML + "\n" + FLOW.format(top=200.0, step=1.0),
    "wing": goland_wing_toml(modes=1, flow="").replace("[flow]\n", FLOW.format(top=250.0, step=5.0)),
    "planform_section": PLANFORM_SECTION_TOML + "\n" + FLOW.format(top=300.0, step=2.0),
}


def _case(kind: str, model: str, dive: float = 60.0) -> str:
    return CASES[kind] + f'\n[aero]\nmodel = "{model}"\n' + ENVELOPE.format(dive=dive)


def _write(tmp_path, text: str):
    path = tmp_path / "case.toml"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("kind", sorted(CASES))
def test_every_input_kind_and_model_runs_through_envelope(tmp_path, kind, model):
    path = _write(tmp_path, _case(kind, model))
    res = CliRunner().invoke(cli, ["envelope", str(path), "--json"])
    assert res.exit_code == 0, res.output
    summary = json.loads(res.output)
    case = load_case(path)
    direct = clear_envelope(case.structure, aero=case.aero, method=case.method, flow=case.flow, envelope=case.envelope,
                            classifier=case.classifier)
    assert summary["cleared"] is direct.cleared
    assert summary["verdict"].startswith("CLEARED: " if direct.cleared else "NOT CLEARED: ")
    assert [row["altitude_m"] for row in summary["altitudes"]] == [0.0, 9000.0]
    assert [row["critical"] for row in summary["altitudes"]] == ["flutter", "flutter"]
    if model == "steady":
        # Loads of the dynamic pressure alone: the same flutter EAS at every altitude.
        low, high = (row["flutter_speed_eas_m_s"] for row in summary["altitudes"])
        assert high == pytest.approx(low, rel=1e-9)
    for row, point in zip(summary["altitudes"], direct.points):
        assert row["margin_percent"] == pytest.approx(100.0 * point.margin, rel=1e-12)
        assert row["result"] == ("pass" if point.passed else "fail")
        if row["flutter_speed_eas_m_s"] is not None:
            # The matched point's EAS and TAS agree with the standard air of its altitude.
            ratio = row["flutter_speed_eas_m_s"] / row["flutter_speed_tas_m_s"]
            assert ratio == pytest.approx(math.sqrt(point.result.density / 1.225), rel=1e-12)
    # The second altitude is Mach-limited: M_D a sqrt(sigma) at 9,000 m (ICAO Doc 7488/3:
    # a = 303.79 m/s, rho = 0.46635 kg/m^3) is 56.2 m/s EAS, below V_D = 60 m/s.
    assert summary["altitudes"][1]["dive_limit"] == "M_D"
    assert summary["altitudes"][1]["dive_speed_eas_m_s"] == pytest.approx(0.3 * 303.79 * math.sqrt(0.46635 / 1.225),
                                                                           rel=2e-5)


def test_out_writes_the_table_the_figure_and_the_manifest(tmp_path):
    path = _write(tmp_path, _case("section", "theodorsen"))
    out = tmp_path / "out"
    res = CliRunner().invoke(cli, ["envelope", str(path), "--out", str(out)])
    assert res.exit_code == 0, res.output
    names = sorted(p.name for p in out.iterdir())
    assert names == ["envelope.csv", "envelope.json", "envelope.png", "wingflutter-output.json"]
    rows = list(csv.DictReader(io.StringIO((out / "envelope.csv").read_text(encoding="utf-8"))))
    assert list(rows[0]) == [name for name, _, _ in COLUMNS]
    summary = json.loads((out / "envelope.json").read_text(encoding="utf-8"))
    for row, saved in zip(rows, summary["altitudes"]):
        assert float(row["margin_percent"]) == pytest.approx(saved["margin_percent"], rel=1e-9)
    lines = res.output.splitlines()
    verdict = next(line for line in lines if "CLEARED" in line)
    assert verdict.startswith(("CLEARED: ", "NOT CLEARED: "))
    assert f"{summary['smallest_margin_percent']:+.1f} %" in verdict
    assert json.loads((out / "wingflutter-output.json").read_text(encoding="utf-8"))["command"] == "envelope"


def test_strict_exits_1_when_not_cleared(tmp_path):
    # H&P's section flutters near 108 m/s (SECTION_TOML): a V_D of 100 m/s leaves +8 % at most.
    path = _write(tmp_path, _case("section", "theodorsen", dive=100.0).replace("dive_mach = 0.3\n", ""))
    loose = CliRunner().invoke(cli, ["envelope", str(path)])
    strict = CliRunner().invoke(cli, ["envelope", str(path), "--strict"])
    assert loose.exit_code == 0 and "NOT CLEARED: " in loose.output
    assert strict.exit_code == 1 and "NOT CLEARED: " in strict.output


@pytest.mark.parametrize("change, needle", [
    (("dive_speed_eas = 60.0", "dive_speed_eas = 0.0"), "envelope.dive_speed_eas"),
    (("dive_speed_eas = 60.0", "dive_speed_eas = -60.0"), "envelope.dive_speed_eas"),
    (("dive_mach = 0.3", "dive_mach = 1.0"), "envelope.dive_mach"),
    (('margin = "cs25"', 'margin = "cs23"'), "envelope.margin"),
    (('margin = "cs25"', "margin = 15"), "envelope.margin"),
    (("altitudes = [0.0, 9000.0]", "altitudes = [-6000.0, 0.0]"), "outside the standard atmosphere"),
    (("altitudes = [0.0, 9000.0]", "altitudes = [0.0, 90000.0]"), "outside the standard atmosphere"),
    (("altitudes = [0.0, 9000.0]", 'altitudes = [0.0, "high"]'), "envelope.altitudes"),
    (("altitudes = [0.0, 9000.0]", "altitudes = {start = 0.0, stop = 9000.0}"), "missing num"),
    (("dive_mach = 0.3", "dive_mack = 0.3"), "did you mean 'dive_mach'"),
    (("[envelope]", "[envelop]"), "did you mean [envelope]"),
    (("dive_speed_eas = 60.0\ndive_mach = 0.3\n", ""), "needs a dive speed"),
])
def test_bad_envelope_input_exits_2_with_one_line_and_writes_nothing(tmp_path, change, needle):
    text = _case("section", "quasi-steady")
    assert change[0] in text
    path = _write(tmp_path, text.replace(*change))
    out = tmp_path / "out"
    res = CliRunner().invoke(cli, ["envelope", str(path), "--out", str(out)])
    assert res.exit_code == 2, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("wingflutter: error: "), res.stderr
    assert needle in lines[0]
    assert not out.exists()


def test_a_case_without_an_envelope_table_is_refused(tmp_path):
    path = _write(tmp_path, CASES["section"])
    res = CliRunner().invoke(cli, ["envelope", str(path)])
    assert res.exit_code == 2 and "has no [envelope] table" in res.stderr


def test_solve_accepts_a_case_with_an_envelope_table(tmp_path):
    path = _write(tmp_path, _case("section", "quasi-steady"))
    assert CliRunner().invoke(cli, ["solve", str(path)]).exit_code == 0
