"""What the README promises a user: every case key in a table, the wing API, shell completion, the demo template.

The Goland wing through the public API is checked against Goland (1945) as quoted in
docs/references.md, section 2: 137.2 m/s (label S, about 1 %: the strip-theory solutions of
the literature spread over 0.5 %) and coupled in-vacuo frequencies of 7.66 and 15.24 Hz (S, 3-4
digits, checked to 0.5 %).
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

import wingflutter
from wingflutter.cli.main import cli

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text(encoding="utf-8")


def _table_keys(heading: str) -> set[str]:
    """Keys named in the first column of the Markdown table under ``### `[heading]` ``."""
    start = README.index(f"### `[{heading}]`")
    lines = README[start:].splitlines()[1:]
    rows = []
    for line in lines:
        if line.startswith("#"):
            break
        if line.startswith("|"):
            rows.append(line)
        elif rows:
            break
    return {key for row in rows[2:] for key in re.findall(r"`([a-z_]+)`", row.split("|")[1])}


def _keys():
    from wingflutter.io.case import AERO_KEYS, FLOW_KEYS, SECTION_KEYS
    from wingflutter.io.planform_case import PLANFORM_SECTION_KEYS
    from wingflutter.io.envelope_case import ENVELOPE_KEYS
    from wingflutter.io.wing_case import WING_KEYS

    return {"section": SECTION_KEYS, "flow": FLOW_KEYS, "aero": AERO_KEYS, "wing": WING_KEYS,
            "planform_section": PLANFORM_SECTION_KEYS, "envelope": ENVELOPE_KEYS}


@pytest.mark.parametrize("table", ["section", "flow", "aero", "wing", "planform_section", "envelope"])
def test_every_case_key_is_in_its_readme_table(table):
    assert set(_keys()[table]) <= _table_keys(table)


def test_wing_api_is_exported_and_reproduces_goland():
    from wingflutter import Flow, RectangularPlanform, SpeedGrid, StripTheodorsen, Wing, WingAnalysis, analyze_wing

    for name in ("analyze_wing", "Wing", "WingAnalysis", "StripTheodorsen", "StripPeters", "ChordLaw", "SpanwiseTable",
                 "load_case"):
        assert name in wingflutter.__all__
    wing = Wing(planform=RectangularPlanform(semi_span=6.096, root_chord=1.8288), elastic_axis=-0.34, cg_offset=0.2,
                mass_per_span=35.71, pitch_inertia=8.64, bending_stiffness=9.77e6, torsional_stiffness=0.987e6)
    analysis = analyze_wing(wing, aero=StripTheodorsen(),
                            flow=Flow(grid=SpeedGrid(speed_min=1.0, speed_max=200.0, speed_step=4.0)))
    assert isinstance(analysis, WingAnalysis)
    assert analysis.result.flutter_speed == pytest.approx(137.2, rel=0.01)
    assert analysis.in_vacuo.frequency_hz[:2] == pytest.approx([7.66, 15.24], rel=0.005)
    assert analysis.mode_shape is not None


def test_readme_python_examples_run(monkeypatch):
    """Every ```python block of the README runs as written (from the repository root)."""
    blocks = re.findall(r"```python\n(.*?)```", README, flags=re.S)
    assert len(blocks) >= 2 and any("analyze_wing" in block for block in blocks)
    monkeypatch.chdir(ROOT)
    import matplotlib

    matplotlib.use("Agg")
    for block in blocks:
        exec(compile(block, "README.md", "exec"), {})


def test_bash_completion_script_and_completions():
    runner = CliRunner()
    script = runner.invoke(cli, [], prog_name="wingflutter", env={"_WINGFLUTTER_COMPLETE": "bash_source"})
    assert script.exit_code == 0 and "_wingflutter_completion" in script.output
    words = runner.invoke(cli, [], prog_name="wingflutter",
                          env={"_WINGFLUTTER_COMPLETE": "bash_complete", "COMP_WORDS": "wingflutter so", "COMP_CWORD": "1"})
    assert "solve" in words.output
    assert '_WINGFLUTTER_COMPLETE=bash_source wingflutter' in README


def test_demo_template_is_a_ready_case_file(tmp_path):
    runner = CliRunner()
    with runner.isolated_filesystem(temp_dir=tmp_path) as here:
        res = runner.invoke(cli, ["demo", "--template"])
        assert res.exit_code == 0, res.output
        assert list(Path(here).iterdir()) == []
    case = tmp_path / "my_case.toml"
    case.write_text(res.output)
    tomllib.loads(res.output)
    solved = runner.invoke(cli, ["solve", str(case), "--json"])
    assert solved.exit_code == 0, solved.output
    assert "wingflutter demo --template" in README


def _user_files():
    yield ROOT / "README.md"
    yield from sorted((ROOT / "docs").glob("*.md"))
    yield from sorted((ROOT / "src").rglob("*.py"))
    yield from sorted((ROOT / "src").rglob("*.toml"))
    yield from sorted(p for p in (ROOT / "examples").rglob("*") if p.is_file())


def test_user_documentation_cites_only_what_users_have():
    """No path outside the repository (../shared/...) and no tracker issue numbers in what users read."""
    bad = re.compile(r"shared/|\bissues? \d", re.IGNORECASE)
    found = [f"{path.relative_to(ROOT)}:{n}: {line.strip()}" for path in _user_files()
             for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1) if bad.search(line)]
    assert found == []
    references = (ROOT / "docs" / "references.md").read_text(encoding="utf-8")
    for value in ("2.165", "0.6545", "137.2 m/s", "70.7 rad/s", "7.66 Hz and 15.24 Hz", "NACA Report 496",
                  "Journal of Applied Mechanics", "Hodges, D. H. and Pierce, G. A."):
        assert value in references
    assert "docs/references.md" in README
