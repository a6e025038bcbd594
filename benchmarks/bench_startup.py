"""Whole-process cost of short commands against the numerical stack's own import (issue 16, item 3).

Measured side by side in one run, each a new process, repeated in turns (one of each per round,
so that a busy spell of the machine falls on all of them) and reported as the best of the rounds:

1. ``python -c "import numpy, scipy"``: the baseline, the interpreter and the two libraries that
   every command needs;
2. ``wingflutter --version``: the command line's own start-up (click, the command modules);
3. ``wingflutter solve <demo> --json``: the built-in demo case (a quasi-steady typical section),
   from the case file to the JSON on stdout;
4. ``wingflutter solve examples/goland.toml --json``: the Goland wing (Theodorsen strip theory,
   p-k), which needs scipy.special (C(k)) and scipy.optimize (the beam's eigenvalues);
5. ``python -c "import scipy.optimize"``: the floor of the demo, whose computation needs
   scipy.optimize (Brent's root finder, the branch assignment, the standard atmosphere of
   ``ambiance``, which imports it), and scipy.optimize brings scipy.linalg, scipy.sparse and
   scipy.special with it.

Target (issue 16, "Done when"): the demo's ``solve --json`` at most 2x the baseline. The other
ratios are printed for reference. ``--importtime`` adds, for the demo, the ten costliest imports
of ``python -X importtime`` (cumulative, microseconds).

The commands run as ``python -m wingflutter`` with this checkout's ``src`` first on the path and
with compiled bytecode, as from an installed package: the bytecode goes to a temporary
``PYTHONPYCACHEPREFIX`` (the checkout stays clean), written by one warm-up round that is not
counted, and ``PYTHONDONTWRITEBYTECODE`` is dropped (with it every run would compile the package's
sources again, some 0.1 s that no installed copy pays). The CPU time (user + system) of each
process is printed beside its wall time: on a shared machine it is the steadier of the two.

Usage: ``python benchmarks/bench_startup.py [--repeat N] [--importtime]``.
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEMO = ROOT / "src" / "wingflutter" / "data" / "demo.toml"
GOLAND = ROOT / "examples" / "goland.toml"
TARGET = 2.0
COMMANDS = {
    "import numpy, scipy": ["-c", "import numpy, scipy"],
    "wingflutter --version": ["-m", "wingflutter", "--version"],
    "solve demo --json": ["-m", "wingflutter", "solve", str(DEMO), "--json"],
    "solve goland --json": ["-m", "wingflutter", "solve", str(GOLAND), "--json"],
    "import scipy.optimize": ["-c", "import scipy.optimize"],
}
BASELINE = "import numpy, scipy"
TARGETED = "solve demo --json"


def environment(pycache: str) -> dict[str, str]:
    """This process's environment with this checkout's ``src`` first on PYTHONPATH and bytecode
    cached under ``pycache``."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "src"), *filter(None, [env.get("PYTHONPATH")])])
    env["PYTHONPYCACHEPREFIX"] = pycache
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    return env


def run_times(args: list[str], env: dict[str, str]) -> tuple[float, float]:
    """Wall time and CPU time (user + system) [s] of ``python ARGS`` as a new process (its output discarded)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, *args], check=True, stdout=subprocess.DEVNULL, env=env)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def costliest_imports(args: list[str], env: dict[str, str], count: int = 10) -> list[str]:
    """The ``count`` lines of ``python -X importtime ARGS`` with the largest cumulative time."""
    run = subprocess.run([sys.executable, "-X", "importtime", *args], capture_output=True, text=True, env=env,
                         check=True)
    rows = [line for line in run.stderr.splitlines() if line.startswith("import time:") and "|" in line]
    rows = [row for row in rows if row.split("|")[1].strip().isdigit()]
    return sorted(rows, key=lambda row: int(row.split("|")[1]), reverse=True)[:count]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=15, help="rounds; the best of them is reported")
    parser.add_argument("--importtime", action="store_true", help="also list the demo's costliest imports")
    options = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="wingflutter-pycache-") as pycache:
        env = environment(pycache)
        for args in COMMANDS.values():
            run_times(args, env)
        walls: dict[str, list[float]] = {name: [] for name in COMMANDS}
        cpus: dict[str, list[float]] = {name: [] for name in COMMANDS}
        for _ in range(options.repeat):
            for name, args in COMMANDS.items():
                wall, cpu = run_times(args, env)
                walls[name].append(wall)
                cpus[name].append(cpu)
        base, base_cpu = min(walls[BASELINE]), min(cpus[BASELINE])
        print(f"best of {options.repeat} rounds, whole process, and ratio to `{BASELINE}`")
        print(f"  {'command':24s} {'wall [s]':>9s} {'ratio':>6s}  {'median [s]':>10s}  {'CPU [s]':>8s} {'ratio':>6s}")
        for name in COMMANDS:
            best, cpu = min(walls[name]), min(cpus[name])
            mark = f"   target <= {TARGET:g}x: {'met' if best / base <= TARGET else 'NOT met'}" if name == TARGETED else ""
            print(f"  {name:24s} {best:9.3f} {best / base:5.2f}x  {sorted(walls[name])[len(walls[name]) // 2]:10.3f}  "
                  f"{cpu:8.3f} {cpu / base_cpu:5.2f}x{mark}")
        if options.importtime:
            print("costliest imports of `solve demo --json` (-X importtime, cumulative [us]):")
            for row in costliest_imports(COMMANDS[TARGETED], env):
                print("  " + row)


if __name__ == "__main__":
    main()
