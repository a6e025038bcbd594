"""One run at a time in an output folder (issue 14, item 2): a second process holding the folder's
lock makes a sweep refuse in one line naming the holder, and writes nothing; a holder killed with
SIGKILL blocks nobody."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time

import pandas as pd
from click.testing import CliRunner

from wingflutter.campaign.runner import read_results
from wingflutter.cli.main import cli

from hp_case import case_toml

SWEEP = case_toml(speed_max=250.0, speed_step=1.0) + """
[sweep]
"section.mass_ratio" = {start = 5.0, stop = 80.0, num = 12}
"section.cg_offset" = [-0.1, 0.1, 0.3]
"""
# Analysed design by design (Theodorsen p-k with a method option), on worker processes: a sweep with chunks to write.
SLOW = case_toml(speed_max=250.0, speed_step=1.0, aero='[aero]\nmodel = "theodorsen"\ntolerance = 1e-9\n') + """
[sweep]
"section.mass_ratio" = [10.0, 20.0, 30.0, 40.0]
"section.cg_offset" = [0.0, 0.1]
"""
HOLD = ("import sys; from wingflutter.campaign.store import lock_folder\n"
        "with lock_folder(sys.argv[1]):\n    print('locked', flush=True); sys.stdin.read()")


def hold(out):
    """A process holding ``out``'s lock until its standard input closes."""
    proc = subprocess.Popen([sys.executable, "-c", HOLD, str(out)], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            text=True, env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)))
    assert proc.stdout.readline() == "locked\n"
    return proc


def test_a_folder_locked_by_another_process_is_refused_naming_it(tmp_path):
    path = tmp_path / "SWEEP.toml"
    path.write_text(SWEEP, encoding="utf-8")
    out = tmp_path / "out"
    holder = hold(out)
    try:
        result = CliRunner().invoke(cli, ["sweep", str(path), "--out", str(out), "--local"])
        assert result.exit_code == 2 and result.stdout == ""
        line = result.stderr
        assert line.count("\n") == 1 and "is in use by another sweep" in line, line
        assert f"pid {holder.pid} on {socket.gethostname()}, started 20" in line and " UTC" in line
        assert sorted(p.name for p in out.iterdir()) == [".wingflutter-sweep.lock"]
    finally:
        holder.kill()
        holder.wait()
    # SIGKILL released the lock with the process; its file stays, and the next run takes it.
    result = CliRunner().invoke(cli, ["sweep", str(path), "--out", str(out), "--local"])
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in out.iterdir()) == ["chunks", "flutter_map.png", "results.parquet", "sweep.json"]


def test_two_sweeps_into_one_folder(tmp_path):
    """The second of two different sweeps into one --out refuses; the first's table and summary are its own."""
    slow, other = tmp_path / "SLOW.toml", tmp_path / "OTHER.toml"
    slow.write_text(SLOW, encoding="utf-8")
    other.write_text(SWEEP, encoding="utf-8")
    out, alone = tmp_path / "out", tmp_path / "alone"
    args = ["--chunk-size", "2", "--workers", "2", "--quiet"]
    first = subprocess.Popen([sys.executable, "-m", "wingflutter.cli.main", "sweep", str(slow), "--out", str(out),
                              *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while not (out / "sweep.json").exists():
            assert first.poll() is None and time.monotonic() < deadline, first.communicate()
            time.sleep(0.01)
        # Stopped while it holds the lock, the first sweep cannot finish before the second asks for it,
        # however fast the machine; continued, it completes as if nothing had happened.
        first.send_signal(signal.SIGSTOP)
        try:
            second = subprocess.run([sys.executable, "-m", "wingflutter.cli.main", "sweep", str(other), "--out", str(out),
                                     "--resume", "--quiet"], capture_output=True, text=True, timeout=120)
        finally:
            first.send_signal(signal.SIGCONT)
        stdout, stderr = first.communicate(timeout=120)
    finally:
        if first.poll() is None:
            first.send_signal(signal.SIGKILL)
    assert second.returncode == 2 and second.stdout == ""
    assert second.stderr.count("\n") == 1 and f"pid {first.pid}" in second.stderr, second.stderr
    assert first.returncode == 0 and stderr == "", stderr
    assert "designs               : 8 (section.mass_ratio, section.cg_offset)" in stdout
    ran_alone = CliRunner().invoke(cli, ["sweep", str(slow), "--out", str(alone), *args])
    assert ran_alone.exit_code == 0
    pd.testing.assert_frame_equal(read_results(out / "results.parquet"), read_results(alone / "results.parquet"))
    summary_rows = [line for line in stdout.splitlines() if not line.startswith(("time", "wrote"))]
    assert summary_rows == [line for line in ran_alone.stdout.splitlines() if not line.startswith(("time", "wrote"))]
