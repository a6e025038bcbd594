"""Run a wingflutter sweep on a SLURM batch system: dask-jobqueue starts the Dask cluster, and
``wingflutter sweep --scheduler`` runs the same chunks on it that it runs on one machine.

Needs the ``cluster`` extra on the login node and the same wingflutter on the compute nodes
(one shared Python environment, or the same versions installed on each)::

    pip install ".[cluster]"
    python examples/cluster/slurm_sweep.py examples/sweep_demo.toml --out demo-sweep \\
        --queue compute --account aero --jobs 4 --cores 32 --memory 64GB --walltime 01:00:00

Each of the ``--jobs`` SLURM jobs runs ``--cores`` single-threaded Dask workers (one chunk each at
a time); the script waits for the first worker to start, then the sweep streams its chunks to
whichever workers are up, more of them in flight as more jobs start.
Workers that the batch system ends or pre-empts cost only time: their chunks run again
elsewhere. A run whose cluster disappears stops with its finished chunks kept, and the same
command with ``--resume`` continues it. The table is the one ``wingflutter sweep`` writes on one
machine, identical to the bit (docs/cluster.md). For PBS, LSF or SGE use ``PBSCluster``,
``LSFCluster`` or ``SGECluster`` with the same arguments.
"""

from __future__ import annotations

import argparse
import subprocess
import sys

from dask_jobqueue import SLURMCluster
from distributed import Client

# Workers started by a batch job give up after this long without a scheduler [s]: a sweep that
# ends (or crashes) leaves no job idling on the queue for its whole wall time.
DEATH_TIMEOUT = 120


def make_cluster(*, queue: str, account: str | None, cores: int, memory: str, walltime: str,
                 python: str = sys.executable, dashboard: str = ":8787") -> SLURMCluster:
    """A SLURM-backed Dask cluster whose every job runs ``cores`` one-thread worker processes.

    One thread per worker: each chunk is numpy work that releases little of the GIL, so processes,
    not threads, use the cores. ``memory`` is the job's (split evenly between its workers).
    """
    return SLURMCluster(queue=queue, account=account, cores=cores, processes=cores, memory=memory,
                        walltime=walltime, python=python, scheduler_options={"dashboard_address": dashboard},
                        worker_extra_args=["--death-timeout", str(DEATH_TIMEOUT)])


def sweep_command(sweep_file: str, out: str, scheduler: str, resume: bool = False) -> list[str]:
    """The ``wingflutter sweep`` command line that runs ``sweep_file`` on the scheduler at ``scheduler``."""
    return [sys.executable, "-m", "wingflutter", "sweep", sweep_file, "--out", out, "--scheduler", scheduler,
            *(["--resume"] if resume else [])]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep_file")
    parser.add_argument("--out", required=True)
    parser.add_argument("--queue", required=True, help="SLURM partition (sbatch -p)")
    parser.add_argument("--account", default=None, help="SLURM account (sbatch -A)")
    parser.add_argument("--jobs", type=int, default=2, help="SLURM jobs to start (default 2)")
    parser.add_argument("--cores", type=int, default=16, help="cores, and so workers, per job (default 16)")
    parser.add_argument("--memory", default="32GB", help="memory per job (default 32GB)")
    parser.add_argument("--walltime", default="01:00:00", help="wall time per job (default 01:00:00)")
    parser.add_argument("--resume", action="store_true", help="continue a sweep whose cluster was lost")
    args = parser.parse_args(argv)
    with make_cluster(queue=args.queue, account=args.account, cores=args.cores, memory=args.memory,
                      walltime=args.walltime) as cluster:
        cluster.scale(jobs=args.jobs)
        print(f"Dask scheduler {cluster.scheduler_address}, dashboard {cluster.dashboard_link}", flush=True)
        # The queue may hold the jobs for a while; the sweep starts once a worker is up (it then
        # waits at most a minute for a worker, docs/cluster.md), and uses the others as they come.
        with Client(cluster) as client:
            client.wait_for_workers(1)
        return subprocess.call(sweep_command(args.sweep_file, args.out, cluster.scheduler_address, args.resume))


if __name__ == "__main__":
    sys.exit(main())
