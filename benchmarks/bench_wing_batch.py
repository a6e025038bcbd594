"""Wings in batches (issue 16, item 2), measured side by side in one run.

Random Goland-like wings (3 + 3 modes; EI, GJ, m, I_alpha, x_alpha and a each varied by +-30 %
about Goland's values; sea level, 0-250 m/s) with quasi-steady (apparent mass), Jones and
Peters-6 strip theory, solved

* by :func:`wingflutter.campaign.wing_batch.solve_wing_batch` from arrays
  (:meth:`~wingflutter.structure.wing_stack.WingStack.from_arrays`: assembly included), in one
  process and in two worker processes on halves of the designs (the machine's two cores);
* design by design with ``analyze_wing`` on a sample: the p-method (0-250 m/s at 0.1 m/s, 2,501
  speeds; the batch must equal its exact flutter speed and divergence speed to 1e-9) for the
  quasi-steady and Jones models, and the p-k method (the default of Jones and Peters; its flutter
  point is the p-method's) for Jones and Peters.

First it breaks one per-design p-method analysis of the quasi-steady Goland wing into its parts
(the wing and its Rayleigh-Ritz reduction, the strip assembly, the eigen sweep of 2,501 speeds
with its tracking, the exact boundary). Prints designs per second of each route and the ratios.
Target: quasi-steady and Jones strip wings >= 200 designs/s on 2 cores.

Run: ``python benchmarks/bench_wing_batch.py [--designs N] [--loop M] [--repeat R]``
(defaults 1,000, 3 and 3: a few minutes, most of it the per-design loops).
"""

from __future__ import annotations

import argparse
import math
import multiprocessing
import os
import time

import numpy as np

from wingflutter.aero.strip import StripJones, StripPeters, StripQuasiSteady
from wingflutter.campaign.wing_batch import solve_wing_batch
from wingflutter.flutter.analysis import Flow
from wingflutter.flutter.detection import find_crossings
from wingflutter.flutter.p_method import PMethod
from wingflutter.flutter.pk import PK
from wingflutter.flutter.wing_analysis import analyze_wing
from wingflutter.geometry import RectangularPlanform
from wingflutter.numerics.boundary import exact_boundary
from wingflutter.numerics.eigen_sweep import eigen_sweep
from wingflutter.structure.wing_model import Wing
from wingflutter.structure.wing_stack import WingStack

from _timing import best_of_with_result

RHO, SPEED_MAX = 1.225, 250.0
GOLAND = dict(elastic_axis=-0.34, cg_offset=0.2, mass_per_span=35.71, pitch_inertia=8.64, bending_stiffness=9.77e6,
              torsional_stiffness=0.987e6)
SPAN, CHORD = 6.096, 1.8288
MODELS = {"quasi-steady": StripQuasiSteady(apparent_mass=True), "Jones": StripJones(), "Peters-6": StripPeters(states=6)}


def factors(n: int, seed: int = 2026) -> np.ndarray:
    return np.random.default_rng(seed).uniform(0.7, 1.3, (n, len(GOLAND)))


def arrays(f: np.ndarray) -> dict:
    return dict(semi_span=np.full(f.shape[0], SPAN), root_chord=CHORD,
                **{name: value * f[:, i] for i, (name, value) in enumerate(GOLAND.items())})


def wing(row) -> Wing:
    return Wing(planform=RectangularPlanform(semi_span=SPAN, chord=CHORD),
                **{name: value * row[i] for i, (name, value) in enumerate(GOLAND.items())})


def batch(f: np.ndarray, model: str):
    stack = WingStack.from_arrays(**arrays(f))
    return solve_wing_batch(stack, MODELS[model], density=RHO, speed_min=0.0, speed_max=SPEED_MAX)


def _part(args):
    f, model = args
    return batch(f, model).flutter_speed


def breakdown(repeat: int) -> list[tuple[str, float]]:
    """Wall time [s] of the parts of one p-method analysis of the quasi-steady Goland wing."""
    aero = StripQuasiSteady(apparent_mass=True)
    speeds = Flow().grid.speeds()
    row = np.ones(len(GOLAND))
    t_wing, w = best_of_with_result(lambda: wing(row), repeat)
    t_system, system = best_of_with_result(lambda: aero.system(w, RHO), repeat)
    t_sweep, sweep = best_of_with_result(lambda: eigen_sweep(system, speeds), repeat)
    t_cross, _ = best_of_with_result(lambda: find_crossings(system, sweep), repeat)
    t_exact, _ = best_of_with_result(lambda: exact_boundary(system), repeat)
    t_all, _ = best_of_with_result(lambda: analyze_wing(wing(row), aero=aero, method=PMethod()), repeat)
    return [("wing, Rayleigh-Ritz reduction, checks", t_wing), ("strip assembly (state matrices)", t_system),
            (f"eigen sweep of {speeds.size:,} speeds, tracked", t_sweep), ("crossings refined on the sweep", t_cross),
            ("exact boundary (bialternate)", t_exact), ("whole analyze_wing (p-method)", t_all)]


def per_design(f: np.ndarray, model: str, method) -> tuple[float, list]:
    t0 = time.perf_counter()
    out = [analyze_wing(wing(row), aero=MODELS[model], method=method).result for row in f]
    return (time.perf_counter() - t0) / f.shape[0], out


def worst_difference(got, results, field: str) -> float:
    worst = 0.0
    for i, res in enumerate(results):
        ref = getattr(res, field)
        value = got[i]
        if ref is None:
            worst = max(worst, 0.0 if math.isnan(value) else math.inf)
        elif ref == 0.0:
            worst = max(worst, abs(value))
        else:
            worst = max(worst, abs(value - ref) / abs(ref))
    return worst


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=1_000)
    parser.add_argument("--loop", type=int, default=3, help="designs of each per-design loop")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    n, r = args.designs, max(1, args.repeat)
    f = factors(n)
    print(f"Goland-like strip wings, 3 + 3 modes, {n:,} designs; cores: {os.cpu_count()}")
    print("one per-design p-method analysis of the quasi-steady Goland wing:")
    for label, seconds in breakdown(r):
        print(f"  {label:<42s} {1e3 * seconds:9.2f} ms")
    sample = f[np.linspace(0, n - 1, max(1, args.loop)).astype(int)]
    index = np.linspace(0, n - 1, max(1, args.loop)).astype(int)
    with multiprocessing.get_context("fork").Pool(2) as pool:
        for model in MODELS:
            batch(factors(16, seed=1), model)
            t_one, out = best_of_with_result(lambda: batch(f, model), r)
            halves = [(f[: n // 2], model), (f[n // 2:], model)]
            t_two, parts = best_of_with_result(lambda: pool.map(_part, halves), r)
            np.testing.assert_allclose(np.concatenate(parts), out.flutter_speed, rtol=1e-12)
            undecided = int(np.count_nonzero(out.undecided))
            print(f"{model}: batch {n / t_one:10,.0f} designs/s one process, {n / t_two:10,.0f} designs/s two "
                  f"processes ({undecided} undecided)")
            references = []
            if model != "Peters-6":
                references.append(("p-method", PMethod()))
            if model != "quasi-steady":
                references.append(("p-k", PK()))
            for name, method in references:
                seconds, results = per_design(sample, model, method)
                got_u = out.flutter_speed[index]
                worst_u = worst_difference(got_u, results, "flutter_speed")
                line = (f"  per design, {name:<9s} {1.0 / seconds:10,.2f} designs/s ({1e3 * seconds:8.1f} ms a design); "
                        f"batch on 2 cores / this: {(n / t_two) * seconds:10,.0f}; largest relative difference of U_F "
                        f"{worst_u:.1e}")
                if name == "p-method":
                    worst_e = worst_difference(out.exact_flutter_speed[index], results, "exact_flutter_speed")
                    worst_d = worst_difference(out.divergence_speed[index], results, "divergence_speed")
                    line += f", of the exact U_F {worst_e:.1e}, of U_D {worst_d:.1e}"
                print(line)


if __name__ == "__main__":
    main()
