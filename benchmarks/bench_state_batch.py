"""Batched exact flutter and hard / soft classification of Jones and Peters-6 sections (issue 16 item 1), side by side.

For random typical sections (mu in [5, 100], r^2 in [0.1, 0.6], a in [-0.6, 0.2], x_alpha in
[0, 0.4], sigma in [0.2, 1.5]; b = 1 m, omega_alpha = 50 rad/s, sea level, envelope 0-250 m/s)
prints, per model:

* designs per second of :func:`wingflutter.campaign.batch_state.solve_state_batch` (the exact
  boundary, divergence, status and the hard / soft classification of
  :mod:`wingflutter.numerics.state_mechanism`), and of the boundary alone
  (:func:`~wingflutter.numerics.state_batch.state_boundaries` with the state-matrix assembly), in one process
  (wall time, and the process's CPU time, which other programs on a busy machine inflate less),
  and in two worker processes, each solving half of the designs: wall time, and the larger of
  the two workers' CPU times, which is the wall time when each has a core to itself (the target
  is >= 10,000 designs/s on 2 cores);
* designs per second of the per-design loop: ``analyze(section, aero, method=PMethod())`` with
  the default 2,501-speed grid, and the per-design exact boundary alone
  (:func:`~wingflutter.numerics.boundary.exact_boundary` of the assembled system), on a few
  designs, and the ratios;
* the largest relative difference of U_F and U_D between the batch and the per-design loop on
  those designs, their mechanisms, and how many of all the designs the batch leaves to the
  per-design classifier (``mechanism_ambiguous``);
* where the batch's time goes: the processor time of its numpy calls, grouped (cProfile);
* for the choice of method, the processor time of the alternative's first step alone: a coarse
  scan of 16 speeds, one ``numpy.linalg.eigvals`` over the (designs x 16, n, n) stack of A(U)
  (it would still need the refinement, and cannot see a flutter region narrower than its step).

``--models`` picks the models (Jones, Peters-6 and Peters-10; the first two by default).

Measured before (main 895d28d: the classification's 16 coarse speeds by ``eigvals`` of the whole
spectrum, an ill-conditioned pencil re-solved whole on each candidate) and after (the structural
pair by Newton's method with the lag roots' distances bounded in closed form, compiled with the
``fast`` extra; the root nearest each such candidate re-solved alone by inverse and
Rayleigh-quotient iteration), one after the other in one run on a machine shared at a load average
of 1.7 to 2.8 on its 2 cores (``--designs 20000 --repeat 2 --few 4``; Peters-10 ``--designs 4000
--few 2 --models "peters 10"``). Designs/s with a core each on 2 processes: Jones 10,841 ->
17,818, Peters-6 4,504 -> 7,154, Peters-10 706 -> 1,413 (the target, 10,000, is met for Jones
only); one process, CPU: Jones 5,675 -> 9,173, Peters-6 2,267 -> 3,747, Peters-10 401 -> 828.
The boundary alone (CPU, one process): Jones 19,187 -> 18,948 and Peters-6 6,260 -> 6,402
(unchanged), Peters-10 509 -> 1,110. The hard / soft classification: Jones 124 -> 56 us per
design, Peters-6 281 -> 111 (of which the compiled pair and bounds 48 and the halvings' Newton 12).
The same labels as before on 8,192 designs of each of Jones and Peters-6 (separations equal to
1e-10 but at one sharp minimum, 1.4e-4) and as analyze on the designs compared; U_F, U_D equal
to per-design to 2.6e-8 (Peters-10, whose crossings are defined only to that round-off) and
5.8e-14 (Jones, Peters-6); none left to the per-design classifier. Without the ``fast`` extra (the numpy path, side by side in one run, 8,192
designs): Jones 5,664 -> 5,347 designs/s, Peters-6 2,221 -> 2,167 (every coarse step on the
whole spectrum, as before). Peters-6 stays below the target: its boundary alone (the bialternate
pencil's 45 x 45 ``solve`` and its condition estimate, 49 us per design; the ``eig`` of the
Hopf refinement and of A(0), 35; the pencil's ``eigvals``, about 27) is 156 us per design, 78 %
of the 200 us per core that 10,000 designs/s on 2 cores allow.

Usage: ``python benchmarks/bench_state_batch.py [--designs N] [--few K]`` (defaults 20,000 and 8;
about a minute on an idle machine). Set ``OPENBLAS_NUM_THREADS=1``: the matrices are small and
the kernel loops over them, so BLAS threads only add overhead; the script sets it for itself and
its workers when it is not set.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import cProfile  # noqa: E402
import math  # noqa: E402
import pstats  # noqa: E402
import time  # noqa: E402
from concurrent.futures import ProcessPoolExecutor  # noqa: E402

import numpy as np  # noqa: E402

from wingflutter import TypicalSection  # noqa: E402
from wingflutter.aero.finite_state import Jones, Peters  # noqa: E402
from wingflutter.campaign.batch import MECHANISMS  # noqa: E402
from wingflutter.campaign.batch_state import solve_state_batch  # noqa: E402
from wingflutter.flutter.analysis import Flow, analyze  # noqa: E402
from wingflutter.flutter.p_method import PMethod  # noqa: E402
from wingflutter.numerics.boundary import exact_boundary  # noqa: E402
from wingflutter.structure.section import section_mass_matrix, section_stiffness_matrix  # noqa: E402

RHO, SEMICHORD, OMEGA_A, SPEED_MAX = 1.225, 1.0, 50.0, 250.0
MODELS = {"jones": Jones(), "peters 6": Peters(states=6), "peters 10": Peters(states=10)}
# numpy.linalg entry points and the kernel's own helpers, for the breakdown of the batch's time.
GROUPS = {"solve": "np.linalg.solve", "eig": "np.linalg.eig", "eigvals": "np.linalg.eigvals", "inv": "np.linalg.inv",
          "qr": "np.linalg.qr", "bialternate_sum": "bialternate sums", "_balancing": "diagonal balancing",
          "matrices": "state-matrix assembly", "_kernel": "compiled pair and gap bounds (fast extra)",
          "_newton_kernel": "compiled Newton of the halvings (fast extra)"}


def random_designs(n: int, seed: int = 16) -> dict:
    """Section arrays of n designs in the ranges of the module docstring (r^2 > x_alpha^2 by rejection)."""
    rng = np.random.default_rng(seed)
    mu, r2, a, x, sigma = (rng.uniform(lo, hi, 2 * n) for lo, hi in ((5, 100), (0.1, 0.6), (-0.6, 0.2), (0, 0.4), (0.2, 1.5)))
    keep = np.flatnonzero(r2 > x * x)[:n]
    mu, r2, a, x, sigma = (v[keep] for v in (mu, r2, a, x, sigma))
    m = mu * math.pi * RHO * SEMICHORD**2
    inertia = r2 * m * SEMICHORD**2
    return dict(semichord=np.full(keep.size, SEMICHORD), mass_per_span=m, pitch_inertia=inertia, elastic_axis=a,
                cg_offset=x, plunge_stiffness=m * (sigma * OMEGA_A) ** 2, pitch_stiffness=inertia * OMEGA_A**2,
                density=np.full(keep.size, RHO))


def part(designs: dict, sl) -> dict:
    return {k: v[sl] for k, v in designs.items()}


def solve(args):
    """Worker entry: solve one part and return its wall and CPU seconds."""
    name, designs = args
    t0, c0 = time.perf_counter(), time.process_time()
    solve_state_batch(MODELS[name], **designs, speed_max=SPEED_MAX)
    return time.perf_counter() - t0, time.process_time() - c0


def boundary_alone(name: str, designs: dict) -> float:
    """CPU seconds of the assembly and the exact boundary alone (no classification)."""
    from wingflutter.numerics.state_batch import state_boundaries

    c0 = time.process_time()
    for start in range(0, designs["semichord"].size, 1024):
        part_ = part(designs, slice(start, start + 1024))
        a0, a1, a2 = MODELS[name].matrices(
            mass=section_mass_matrix(part_["mass_per_span"], part_["pitch_inertia"], part_["semichord"], part_["cg_offset"]),
            stiffness=section_stiffness_matrix(part_["plunge_stiffness"], part_["pitch_stiffness"]),
            semichord=part_["semichord"], elastic_axis=part_["elastic_axis"], density=part_["density"])
        state_boundaries(a0, a1, a2, n_dof=2, speed_min=0.0, speed_max=SPEED_MAX)
    return time.process_time() - c0


def single(name: str, designs: dict, repeats: int) -> tuple[float, float]:
    """Best wall and CPU seconds of the batch in this process."""
    runs = [solve((name, designs)) for _ in range(repeats)]
    return min(r[0] for r in runs), min(r[1] for r in runs)


def two_workers(name: str, designs: dict, pool: ProcessPoolExecutor, repeats: int) -> tuple[float, float]:
    """Best wall seconds of the batch split over the pool's two worker processes (already started and
    warm), and the best of the larger of the two workers' CPU seconds (the wall time with a core each)."""
    n = designs["semichord"].size
    halves = [(name, part(designs, slice(0, n // 2))), (name, part(designs, slice(n // 2, n)))]
    best, best_cpu = math.inf, math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        runs = list(pool.map(solve, halves))
        best = min(best, time.perf_counter() - t0)
        best_cpu = min(best_cpu, max(cpu for _, cpu in runs))
    return best, best_cpu


def section_of(designs: dict, i: int) -> TypicalSection:
    return TypicalSection(**{k: float(v[i]) for k, v in designs.items() if k != "density"})


def per_design(name: str, designs: dict, few: int) -> dict:
    """CPU seconds per design of analyze (default grid) and of the exact boundary alone, and the results."""
    aero = MODELS[name]
    sections = [section_of(designs, i) for i in range(few)]
    flow = Flow(density=RHO)
    c0 = time.process_time()
    results = [analyze(s, aero=aero, method=PMethod(), flow=flow) for s in sections]
    analyse = (time.process_time() - c0) / few
    c0 = time.process_time()
    for s in sections:
        exact_boundary(aero.system(s, RHO))
    exact = (time.process_time() - c0) / few
    return {"analyze": analyse, "exact": exact, "results": results}


def largest_difference(batch_values, results, field: str) -> float:
    ref = np.array([math.nan if getattr(r, field) is None else getattr(r, field) for r in results])
    same_none = np.array_equal(np.isnan(ref), np.isnan(batch_values))
    both = ~np.isnan(ref) & ~np.isnan(batch_values)
    error = float(np.max(np.abs(batch_values[both] - ref[both]) / ref[both])) if both.any() else 0.0
    return error if same_none else math.inf


def breakdown(name: str, designs: dict) -> list[tuple[str, float]]:
    """Processor time [s] of the batch's numpy calls, grouped, and the total, for one run."""
    profile = cProfile.Profile(time.process_time)
    profile.runcall(solve_state_batch, MODELS[name], **designs, speed_max=SPEED_MAX)
    stats = pstats.Stats(profile).stats
    total = sum(tt for (_, _, tt, _, _) in stats.values())
    grouped = {}
    for (_, _, function), (_, _, tt, ct, _) in stats.items():
        if function in GROUPS:
            # The helpers' own numpy calls are element-wise (cumulative time); numpy.linalg's
            # functions are leaves (their own time).
            grouped[GROUPS[function]] = grouped.get(GROUPS[function], 0.0) + (tt if GROUPS[function].startswith("np.") else ct)
    rows = sorted(grouped.items(), key=lambda kv: -kv[1])
    return rows + [("everything else (element-wise numpy, Python)", total - sum(v for _, v in rows)), ("total", total)]


def coarse_scan(name: str, designs: dict, speeds: int = 16) -> float:
    """CPU seconds of one eigvals over the (designs x speeds, n, n) stack of A(U) on 0..SPEED_MAX."""
    aero = MODELS[name]
    a0, a1, a2 = aero.matrices(mass=section_mass_matrix(designs["mass_per_span"], designs["pitch_inertia"],
                                                        designs["semichord"], designs["cg_offset"]),
                               stiffness=section_stiffness_matrix(designs["plunge_stiffness"], designs["pitch_stiffness"]),
                               semichord=designs["semichord"], elastic_axis=designs["elastic_axis"], density=designs["density"])
    u = np.linspace(0.0, SPEED_MAX, speeds)[None, :, None, None]
    c0 = time.process_time()
    stack = a0[:, None] + u * a1[:, None] + u * u * a2[:, None]
    np.linalg.eigvals(stack.reshape((-1,) + a0.shape[-2:]))
    return time.process_time() - c0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=20_000)
    parser.add_argument("--few", type=int, default=8, help="designs of the per-design loop (default 8)")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--models", default="jones,peters 6",
                        help=f"comma-separated, of {', '.join(MODELS)} (default 'jones,peters 6')")
    args = parser.parse_args()
    models = [name.strip() for name in args.models.split(",")]
    designs = random_designs(args.designs)
    n = designs["semichord"].size
    print(f"{n} random designs; load average before: {os.getloadavg()[0]:.2f} (2 cores)")
    with ProcessPoolExecutor(2) as pool:
        list(pool.map(solve, [(name, part(designs, slice(0, 64))) for name in models for _ in range(2)]))
        for name in models:
            solve((name, part(designs, slice(0, 64))))
            wall, cpu = single(name, designs, args.repeat)
            pair, pair_cpu = two_workers(name, designs, pool, args.repeat)
            loop = per_design(name, designs, args.few)
            batch_few = solve_state_batch(MODELS[name], **part(designs, slice(0, args.few)), speed_max=SPEED_MAX)
            print(f"\n{name}")
            print(f"  batch, 1 process      : {n / wall:10.0f} designs/s wall, {n / cpu:10.0f} designs/s CPU")
            print(f"  batch, 2 processes    : {n / pair:10.0f} designs/s wall, {n / pair_cpu:10.0f} designs/s with a core each"
                  "   (target >= 10,000)")
            alone = boundary_alone(name, designs)
            print(f"  boundary alone        : {n / alone:10.0f} designs/s CPU (no hard / soft); hard / soft "
                  f"{(cpu - alone) / n * 1e6:.0f} us/design CPU")
            full = solve_state_batch(MODELS[name], **designs, speed_max=SPEED_MAX)
            print(f"  left to the per-design classifier: {int(full.mechanism_ambiguous.sum())} of {n} designs "
                  f"({int(np.sum(~np.isnan(full.flutter_speed)))} with a flutter speed)")
            print(f"  per design, analyze   : {1.0 / loop['analyze']:10.1f} designs/s CPU (2,501 speeds, exact boundary, notes)")
            print(f"  per design, exact only: {1.0 / loop['exact']:10.1f} designs/s CPU")
            print(f"  ratio batch (1 process, CPU) / analyze loop   : {loop['analyze'] * n / cpu:10.0f}")
            print(f"  ratio batch (1 process, CPU) / exact boundary : {loop['exact'] * n / cpu:10.0f}")
            for field in ("flutter_speed", "divergence_speed"):
                diff = largest_difference(getattr(batch_few, field), loop["results"], field)
                print(f"  largest relative difference of {field} on the {args.few} designs: {diff:.1e}")
            same = sum(MECHANISMS[m] == r.mechanism for m, r in zip(batch_few.mechanism, loop["results"]))
            print(f"  same mechanism as analyze on {same} of the {args.few} designs")
            scan = coarse_scan(name, designs)
            print(f"  alternative's bracket alone, a 16-speed scan: {n / scan:10.0f} designs/s CPU")
            print("  where the batch's CPU time goes (one run):")
            rows = breakdown(name, designs)
            total = rows[-1][1]
            for label, seconds in rows:
                print(f"    {label:<46s} {seconds / n * 1e6:8.1f} us/design  {100 * seconds / total:5.1f} %")
    print(f"\nload average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
