"""Scale-out unchanged (issue 16, item 4): a cluster whose workers arrive after the sweep starts
(a batch system's jobs) gives the identical table, and the worked SLURM example builds a valid
job script and the documented sweep command."""

from __future__ import annotations

import importlib.util
import threading
from pathlib import Path

import pandas as pd
import pytest

distributed = pytest.importorskip("distributed")
pytest.importorskip("dask_jobqueue")

from wingflutter.campaign.runner import read_results, run_sweep  # noqa: E402

from test_distributed import definition  # noqa: E402

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "cluster" / "slurm_sweep.py"


def _example():
    spec = importlib.util.spec_from_file_location("slurm_sweep", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_workers_that_arrive_after_the_start_give_the_identical_table(tmp_path):
    reference = read_results(run_sweep(definition(), tmp_path / "local", chunk_size=10, local=True).table)
    cluster = distributed.LocalCluster(n_workers=0, threads_per_worker=1, processes=True, dashboard_address=":0",
                                       silence_logs=50)
    try:
        with distributed.Client(cluster) as client:
            # As a batch queue starts jobs: none at first, then one, then a second.
            timers = [threading.Timer(0.5, cluster.scale, args=(1,)), threading.Timer(2.0, cluster.scale, args=(2,))]
            for timer in timers:
                timer.start()
            try:
                table = read_results(run_sweep(definition(), tmp_path / "dask", chunk_size=10, client=client).table)
            finally:
                for timer in timers:
                    timer.join()
    finally:
        cluster.close()
    pd.testing.assert_frame_equal(table, reference)


def test_slurm_example_writes_a_job_script_and_the_sweep_command():
    example = _example()
    cluster = example.make_cluster(queue="compute", account="aero", cores=8, memory="16GB", walltime="00:30:00",
                                   dashboard=":0")
    try:
        script = cluster.job_script()
        address = cluster.scheduler_address
    finally:
        cluster.close()
    for line in ("#SBATCH -p compute", "#SBATCH -A aero", "#SBATCH --cpus-per-task=8", "#SBATCH -t 00:30:00"):
        assert line in script
    assert "--nthreads 1" in script and "--nworkers 8" in script
    assert f"--death-timeout {example.DEATH_TIMEOUT}" in script and address in script
    command = example.sweep_command("examples/sweep_demo.toml", "out", address, resume=True)
    assert command[1:] == ["-m", "wingflutter", "sweep", "examples/sweep_demo.toml", "--out", "out", "--scheduler",
                           address, "--resume"]
