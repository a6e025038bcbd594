"""Typical-section engine benchmark (issue 2), measured side by side in one run.

Prints, for one quasi-steady section on the paper's 2,501-speed grid (0-250 m/s, 0.1 m/s):

* the paper's procedure: a Python loop assembling A(U) and calling ``numpy.linalg.eig`` per speed;
* one batched ``numpy.linalg.eigvals`` call on the same 2,501 matrices (the floor);
* wingflutter's tracked sweep (batched ``eigvals`` + continuation in U, every root a branch);
* wingflutter's exact Routh-Hurwitz boundary of the one design, and per design inside a batch of
  copies of it (the same kernel, :mod:`wingflutter.numerics.hurwitz`, on arrays);
* the refined full analysis;

and the ratios the issue sets targets for: tracked sweep / batched eigvals (target <= 2) and
paper procedure / exact boundary (target >= 1,000).

Run: ``python benchmarks/bench_engine.py [--repeat N]``.
"""

from __future__ import annotations

import argparse

import numpy as np

from wingflutter import Flow, QuasiSteady, TypicalSection, analyze
from wingflutter.numerics.boundary import first_flutter_speed_2dof
from wingflutter.numerics.hurwitz import first_flutter, normalised
from wingflutter.core.sweep import SpeedGrid
from wingflutter.numerics.eigen_sweep import eigen_sweep

from _timing import best_of, paper_procedure

BATCH = 16384


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    section = TypicalSection.from_frequencies(
        semichord=1.0, mass_per_span=77.0, elastic_axis=-0.2, cg_offset=0.1,
        plunge_frequency=20.0, pitch_frequency=50.0, radius_of_gyration_squared=0.24,
    )
    aero = QuasiSteady(apparent_mass=True)
    system = aero.system(section, 1.225)
    speeds = SpeedGrid().speeds()
    stack = system.matrix(speeds)
    r = args.repeat
    t_paper = best_of(lambda: paper_procedure(system, speeds), max(1, r // 2))
    t_eigvals = best_of(lambda: np.linalg.eigvals(stack), r)
    t_sweep = best_of(lambda: eigen_sweep(system, speeds), r)
    t_exact = best_of(lambda: [first_flutter_speed_2dof(system.second_order) for _ in range(100)], r) / 100
    form = system.second_order
    copies = [np.repeat(x[None], BATCH, axis=0) for x in (form.mass, form.damping, form.stiffness, form.aero_stiffness)]
    t_batch = best_of(lambda: first_flutter(normalised(*copies), 0.0, np.inf), r) / BATCH
    t_full = best_of(lambda: analyze(section, aero=aero, flow=Flow()), max(1, r // 2))
    print(f"speeds: {speeds.size}, states: {system.n_states}")
    rows = [
        ("paper procedure (loop of eig)", t_paper),
        ("one batched eigvals call", t_eigvals),
        ("wingflutter tracked sweep", t_sweep),
        ("wingflutter exact boundary", t_exact),
        ("wingflutter full analysis (sweep + refine + exact)", t_full),
    ]
    for name, t in rows:
        print(f"{name:<52s} {t * 1e3:10.3f} ms")
        if name == "wingflutter exact boundary":
            print(f"{f'  per design in a batch of {BATCH:,} copies':<52s} {t_batch * 1e6:10.3f} us")
    print(f"ratio tracked sweep / batched eigvals : {t_sweep / t_eigvals:8.2f}   (target <= 2)")
    print(f"ratio paper procedure / exact boundary: {t_paper / t_exact:8.0f}   (target >= 1000)")
    print(f"ratio paper procedure / full analysis : {t_paper / t_full:8.1f}")


if __name__ == "__main__":
    main()
