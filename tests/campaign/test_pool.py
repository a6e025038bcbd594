"""The sweep's embedded engine (issue 13, items 1 and 5): worker processes without Dask, optional
dependencies refused before anything is written, Ctrl-C as one line and exit status 130."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
from click.testing import CliRunner

from wingflutter.campaign.runner import read_results, run_sweep
from wingflutter.campaign.store import recorded_chunks
from wingflutter.campaign.sweep_def import sweep_from_dict
from wingflutter.cli.main import cli

from hp_case import case_toml

SECTION = {"semichord": 1.0, "mass_ratio": 20.0, "radius_of_gyration_squared": 0.24, "elastic_axis": -0.2,
           "cg_offset": 0.1, "frequency_ratio": 0.4, "pitch_frequency": 50.0}
SWEEP = case_toml(speed_max=250.0, speed_step=1.0) + """
[sweep]
"section.mass_ratio" = {start = 5.0, stop = 80.0, num = 12, scale = "log"}
"section.cg_offset" = [-0.1, 0.1, 0.3]
"""
# Analysed design by design (Theodorsen p-k with a method option, a fraction of a second each): slow enough chunks to
# interrupt a run before, and between, the chunk files.
SLOW_SWEEP = case_toml(speed_max=250.0, speed_step=1.0, aero='[aero]\nmodel = "theodorsen"\ntolerance = 1e-9\n') + """
[sweep]
"section.mass_ratio" = [10.0, 20.0, 30.0, 40.0]
"section.cg_offset" = [0.0, 0.1]
"""
OPTIONAL = ("dask", "distributed", "xarray", "h5netcdf", "h5py", "netCDF4")
# Runs the command line with the optional dependencies made unimportable, as on a plain `pip install .`.
WITHOUT_EXTRAS = ("import sys; sys.modules.update(dict.fromkeys({names!r})); "
                  "from wingflutter.cli.main import main; sys.argv[0] = 'wingflutter'; main()").format(names=OPTIONAL)
EXIT_INTERRUPTED = 130


def definition():
    return sweep_from_dict({"section": SECTION, "aero": {"model": "quasi-steady", "apparent_mass": True},
                            "sweep": {"section.mass_ratio": {"start": 5.0, "stop": 80.0, "num": 30},
                                      "section.frequency_ratio": {"start": 0.1, "stop": 1.4, "num": 7}}})


def test_worker_processes_give_the_table_of_one_process(tmp_path):
    d = definition()
    serial = read_results(run_sweep(d, tmp_path / "serial", chunk_size=7, local=True).table)
    summary = run_sweep(d, tmp_path / "pool", chunk_size=7, n_workers=3)
    assert summary.computed == summary.chunks == 30
    pd.testing.assert_frame_equal(read_results(summary.table), serial)


def test_default_sweep_runs_without_the_optional_dependencies(tmp_path):
    """`wingflutter sweep FILE --out D`, no flags, with Dask and xarray unimportable: exit 0, the table
    of `--local`; the same with two workers forced (the pool itself, on a one-core machine too)."""
    path = tmp_path / "SWEEP.toml"
    path.write_text(SWEEP, encoding="utf-8")
    local = CliRunner().invoke(cli, ["sweep", str(path), "--out", str(tmp_path / "local"), "--local"])
    assert local.exit_code == 0, local.output
    reference = read_results(tmp_path / "local" / "results.parquet")
    for name, extra in (("default", []), ("two", ["--workers", "2", "--chunk-size", "5"])):
        done = subprocess.run([sys.executable, "-c", WITHOUT_EXTRAS, "sweep", str(path), "--out", str(tmp_path / name),
                               *extra], capture_output=True, text=True, timeout=120)
        assert done.returncode == 0, done.stderr
        assert done.stderr == ""
        pd.testing.assert_frame_equal(read_results(tmp_path / name / "results.parquet"), reference)


@pytest.mark.parametrize("missing, args, extra", [
    ("distributed", ["--scheduler", "tcp://127.0.0.1:8786"], "wingflutter[distributed]"),
    ("xarray", ["--format", "netcdf"], "wingflutter[netcdf]"),
])
def test_a_missing_optional_dependency_is_one_line_and_writes_nothing(tmp_path, monkeypatch, missing, args, extra):
    monkeypatch.setitem(sys.modules, missing, None)
    path = tmp_path / "SWEEP.toml"
    path.write_text(SWEEP, encoding="utf-8")
    out = tmp_path / "out"
    result = CliRunner().invoke(cli, ["sweep", str(path), "--out", str(out), *args])
    assert result.exit_code == 2
    assert result.stderr.count("\n") == 1 and extra in result.stderr
    assert not out.exists()


@pytest.mark.parametrize("args, message", [
    (["--local", "--workers", "2"], "--workers"),
    (["--scheduler", "tcp://127.0.0.1:8786", "--workers", "2"], "--workers"),
    (["--local", "--scheduler", "tcp://127.0.0.1:8786"], "--local or --scheduler"),
])
def test_contradicting_engine_options_are_refused(tmp_path, args, message):
    path = tmp_path / "SWEEP.toml"
    path.write_text(SWEEP, encoding="utf-8")
    result = CliRunner().invoke(cli, ["sweep", str(path), "--out", str(tmp_path / "out"), *args])
    assert result.exit_code == 2 and message in result.stderr
    assert not (tmp_path / "out").exists()


def interrupt(tmp_path: Path, when) -> tuple[subprocess.CompletedProcess, Path, int]:
    """Start the default sweep of SLOW_SWEEP in its own process group, wait until ``when`` (a glob) appears
    in the output folder, or ``when(out)`` holds, then send SIGINT to the group, as Ctrl-C on a terminal does.

    Returns the finished process, the output folder and the number of chunks the manifest recorded
    (which a resume reuses) when the signal was sent.
    """
    path = tmp_path / "SLOW.toml"
    path.write_text(SLOW_SWEEP, encoding="utf-8")
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "wingflutter.cli.main", "sweep", str(path), "--out", str(out),
                             "--chunk-size", "2"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while not (when(out) if callable(when) else list(out.glob(when))):
            assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
            time.sleep(0.005)
        chunks_then = recorded_chunks(out)
        os.killpg(proc.pid, signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    with pytest.raises(ProcessLookupError):
        os.killpg(proc.pid, 0)  # no worker outlives the command
    return subprocess.CompletedProcess(proc.args, proc.returncode, stdout, stderr), out, chunks_then


def test_ctrl_c_during_start_up_is_one_line_naming_nothing_absent(tmp_path):
    done, out, _ = interrupt(tmp_path, "sweep.json")
    assert done.returncode == EXIT_INTERRUPTED
    assert done.stderr.count("\n") == 1 and done.stderr.startswith("wingflutter: interrupted"), done.stderr
    assert "Traceback" not in done.stderr and "Error" not in done.stderr
    kept = list(out.glob("chunks/chunk-*.parquet"))
    # The chunks folder is named only when it holds chunks to resume from.
    assert ("chunks" in done.stderr) == bool(kept)
    assert ("--resume" in done.stderr) == bool(kept)


def test_ctrl_c_during_a_sweep_is_one_line_and_the_run_resumes(tmp_path):
    done, out, chunks_then = interrupt(tmp_path, lambda out: recorded_chunks(out) >= 1)
    assert chunks_then >= 1
    assert done.returncode == EXIT_INTERRUPTED
    assert done.stderr.count("\n") == 1 and "interrupted" in done.stderr and "--resume" in done.stderr, done.stderr
    assert str(out / "chunks") in done.stderr and "Traceback" not in done.stderr
    assert not list((out / "chunks").glob(".chunk-*.tmp"))
    resumed = subprocess.run([sys.executable, "-m", "wingflutter.cli.main", "sweep", str(tmp_path / "SLOW.toml"),
                              "--out", str(out), "--chunk-size", "2", "--resume"], capture_output=True, text=True,
                             timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    assert len(read_results(out / "results.parquet")) == 8
    reused = int(re.search(r"chunks +: 4 \((\d+) computed, (\d+) reused\)", resumed.stdout).group(2))
    assert reused >= chunks_then
