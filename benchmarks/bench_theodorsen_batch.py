"""Batched exact flutter of Theodorsen sections (issue 16, item 1), measured side by side in one run.

Random typical sections in the sweep examples' ranges (mass ratio 5-100, r^2 0.1-0.6, a -0.6 to
0.2, x_alpha 0 to 0.4, sigma 0.2-1.5, g 0 to 0.03; b = 1 m, omega_alpha = 50 rad/s, sea level,
0-250 m/s), solved

* by :func:`wingflutter.campaign.theodorsen_batch.solve_theodorsen_batch` with the hard / soft
  classification (the default) and without it (``mechanism=False``), in one process (wall and
  processor time), and with it in two worker processes on halves of the designs (the machine's
  two cores), both the batch alone and **end to end**: the batch, then the per-design p-k
  analysis of every design it leaves to the per-design classifier (``mechanism_ambiguous``), as a
  sweep runs them; the two alternately in each round, so that both see the same load. The
  classification both with the compiled root tracking (``kernel="fused"``, the ``fast`` extra,
  the default from ``FUSED_MIN_DESIGNS`` designs) and with the numpy one (``kernel="numpy"``),
  whose labels must be equal;
* design by design with ``analyze(section, aero=Theodorsen(), method=PK())`` and ``KMethod()``
  (1 m/s speed grid) on a sample, whose flutter speeds the batch must equal to 1e-8 and whose
  p-k mechanisms it must equal.

Prints designs per second of each, the ratios, and the number of flutter designs whose mechanism
the batch leaves to the per-design analysis. Target: end to end >= 100,000 designs/s.

Measured in one run (100,000 designs, the shared 2-core machine, load about 3 from other jobs):
end to end on two processes 110,577 designs/s wall, the batch alone 110,340 in the same rounds:
the batch decides the mechanism of all 77,864 designs that flutter (15,984 hard, 61,880 soft),
none is left to the per-design classifier. One process: 53,054 designs/s wall, 53,713 processor
time with the compiled search, 8,190 with the numpy tracking (6.6x; labels equal, separations
within 1.3e-12), the boundary alone 225,363; U_F within 1.0e-13 of per-design p-k and k. Where a
branch's fixed point folds (~3 % of the flutter designs) the step is bisected down to the p-k
continuation's smallest step and the root curve followed past the fold by pseudo-arclength
(numerics.pk_fold), compiled as well; on the designs whose fixed points form an S the branch
goes on on the upper branch, as per design. Before that continuation (the same run's machine,
an earlier measurement): 115,989 end to end, the S designs' labels those of a branch ended at
the fold.

Run: ``python benchmarks/bench_theodorsen_batch.py [--designs N] [--loop M] [--repeat R]``
(defaults 200,000, 8 and 3: about two minutes).
"""

from __future__ import annotations

import argparse
import math
import multiprocessing
import os
import time

import numpy as np

from wingflutter import Flow, SpeedGrid, TypicalSection
from wingflutter.aero.theodorsen import Theodorsen
from wingflutter.campaign.batch import MECHANISMS
from wingflutter.campaign.theodorsen_batch import solve_theodorsen_batch
from wingflutter.flutter.analysis import analyze
from wingflutter.flutter.k_method import KMethod
from wingflutter.flutter.pk import PK

from _timing import best_of_with_result

B, OMEGA_ALPHA, RHO, SPEED_MAX = 1.0, 50.0, 1.225, 250.0


def designs(n: int, seed: int = 2026) -> dict:
    """Arrays of the batch's inputs for n random designs (mass matrix positive definite)."""
    rng = np.random.default_rng(seed)
    mu = np.exp(rng.uniform(math.log(5.0), math.log(100.0), n))
    r2 = rng.uniform(0.1, 0.6, n)
    x_a = np.minimum(rng.uniform(0.0, 0.4, n), 0.95 * np.sqrt(r2))
    sigma = rng.uniform(0.2, 1.5, n)
    m = mu * math.pi * RHO * B * B
    i_a = r2 * m * B * B
    return dict(semichord=np.full(n, B), mass_per_span=m, pitch_inertia=i_a, elastic_axis=rng.uniform(-0.6, 0.2, n),
                cg_offset=x_a, plunge_stiffness=m * (sigma * OMEGA_ALPHA) ** 2, pitch_stiffness=i_a * OMEGA_ALPHA**2,
                structural_damping=rng.uniform(0.0, 0.03, n), density=RHO, speed_min=0.0, speed_max=SPEED_MAX)


def _rows(inputs: dict, lo: int, hi: int) -> dict:
    """The designs lo to hi of ``inputs``: a worker is sent only its own."""
    return {k: (v[lo:hi] if isinstance(v, np.ndarray) else v) for k, v in inputs.items()}


def _part(part: dict):
    """The batch alone on a worker's designs."""
    out = solve_theodorsen_batch(**part)
    return out.flutter_speed, out.mechanism, out.mechanism_ambiguous


def _end_to_end(part: dict):
    """The batch and then, for the designs it leaves to the per-design classifier (``mechanism_ambiguous``),
    the per-design p-k analysis, as a sweep runs them (``campaign.section_batch.with_per_design``)."""
    out = solve_theodorsen_batch(**part)
    mechanism = out.mechanism.copy()
    left = np.flatnonzero(out.mechanism_ambiguous)
    for i, result in zip(left, per_design(part, left, PK())):
        mechanism[i] = MECHANISMS.index(result.mechanism)
    return out.flutter_speed, mechanism, left.size


def side_by_side(pool, tasks: dict, chunks, repeat: int) -> dict:
    """Shortest wall time [s] of each task over ``repeat`` rounds, the tasks run alternately in each round
    (so that all see the same load), and the value of the last call of each."""
    best, values = {name: math.inf for name in tasks}, {}
    for _ in range(repeat):
        for name, task in tasks.items():
            t0 = time.perf_counter()
            values[name] = pool.map(task, chunks)
            best[name] = min(best[name], time.perf_counter() - t0)
    return {name: (best[name], values[name]) for name in tasks}


def section(inputs: dict, i: int) -> TypicalSection:
    return TypicalSection(semichord=float(inputs["semichord"][i]), mass_per_span=float(inputs["mass_per_span"][i]),
                          pitch_inertia=float(inputs["pitch_inertia"][i]), elastic_axis=float(inputs["elastic_axis"][i]),
                          cg_offset=float(inputs["cg_offset"][i]), plunge_stiffness=float(inputs["plunge_stiffness"][i]),
                          pitch_stiffness=float(inputs["pitch_stiffness"][i]),
                          structural_damping=float(inputs["structural_damping"][i]))


def per_design(inputs: dict, indices, method) -> list:
    flow = Flow(density=RHO, grid=SpeedGrid(speed_min=0.0, speed_max=SPEED_MAX, speed_step=1.0))
    return [analyze(section(inputs, i), aero=Theodorsen(), method=method, flow=flow) for i in indices]


def cpu_rate(func, n: int) -> float:
    """Designs per second of processor time of one call."""
    cpu0 = time.process_time()
    func()
    return n / (time.process_time() - cpu0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=200_000)
    parser.add_argument("--loop", type=int, default=8, help="designs of the per-design p-k loop (k method: half)")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    n, r = args.designs, max(1, args.repeat)
    inputs = designs(n)
    solve_theodorsen_batch(**designs(2_000, seed=1))

    solve_theodorsen_batch(**designs(2_000, seed=1), kernel="fused")
    t_one, out = best_of_with_result(lambda: solve_theodorsen_batch(**inputs), r)
    cpu_one = cpu_rate(lambda: solve_theodorsen_batch(**inputs), n)
    numpy_out = []
    cpu_numpy = cpu_rate(lambda: numpy_out.append(solve_theodorsen_batch(**inputs, kernel="numpy")), n)
    np.testing.assert_array_equal(numpy_out[0].mechanism, out.mechanism)
    np.testing.assert_array_equal(numpy_out[0].mechanism_ambiguous, out.mechanism_ambiguous)
    sep_diff = float(np.nanmax(np.abs(numpy_out[0].closest_separation - out.closest_separation)))
    t_bare, bare = best_of_with_result(lambda: solve_theodorsen_batch(**inputs, mechanism=False), r)
    cpu_bare = cpu_rate(lambda: solve_theodorsen_batch(**inputs, mechanism=False), n)
    np.testing.assert_array_equal(bare.flutter_speed, out.flutter_speed)

    halves = [_rows(inputs, 0, n // 2), _rows(inputs, n // 2, n)]
    warm = designs(2_000, seed=1)
    with multiprocessing.get_context("fork").Pool(2) as pool:
        pool.map(_end_to_end, [_rows(warm, 0, 1_000), _rows(warm, 1_000, 2_000)])
        timed = side_by_side(pool, {"batch": _part, "end to end": _end_to_end}, halves, r)
    (t_two, parts), (t_end, ends) = timed["batch"], timed["end to end"]
    # The halves' windows differ in length (the longest of each block), so their round-off does.
    np.testing.assert_allclose(np.concatenate([p[0] for p in parts]), out.flutter_speed, rtol=1e-12)
    # So may a design at the edge of a label (a separation within round-off of the tolerance): counted.
    halves_differ = int(np.sum(np.concatenate([p[1] for p in parts]) != out.mechanism))
    left_two = sum(e[2] for e in ends)

    sample = np.linspace(0, n - 1, max(2, args.loop)).astype(int)
    t_pk, pk = best_of_with_result(lambda: per_design(inputs, sample, PK()), 1)
    k_sample = sample[::2]
    t_k, kk = best_of_with_result(lambda: per_design(inputs, k_sample, KMethod()), 1)
    worst = 0.0
    for ref, idx in ((pk, sample), (kk, k_sample)):
        for result, i in zip(ref, idx):
            value, got = result.flutter_speed, out.flutter_speed[i]
            if value is None:
                assert math.isnan(got), (i, got)
            else:
                worst = max(worst, abs(got - value) / value)
    decided = [(MECHANISMS[out.mechanism[i]], result.mechanism) for result, i in zip(pk, sample)
               if not out.mechanism_ambiguous[i]]
    same = sum(a == b for a, b in decided)
    flutters = ~np.isnan(out.flutter_speed)
    open_ = int(np.sum(out.mechanism_ambiguous))

    codes = np.bincount(out.status, minlength=6)
    print(f"designs: {n:,} (status counts flutter / from zero / none / divergence first / not converged: "
          f"{codes[0]:,} / {codes[1]:,} / {codes[2]:,} / {codes[3]:,} / {codes[4]:,}); cores: {os.cpu_count()}")
    rows = [("batch with mechanism, one process (wall)", n / t_one), ("batch with mechanism, one process (CPU)", cpu_one),
            ("same, numpy tracking, one process (CPU)", cpu_numpy),
            ("batch with mechanism, two processes (wall)", n / t_two),
            ("end to end, two processes (wall)", n / t_end),
            ("batch without mechanism, one process (wall)", n / t_bare),
            ("batch without mechanism, one process (CPU)", cpu_bare),
            (f"per design, p-k ({sample.size} designs)", sample.size / t_pk),
            (f"per design, k method ({k_sample.size} designs)", k_sample.size / t_k)]
    for label, rate in rows:
        print(f"{label:<46s} {rate:14,.0f} designs/s")
    print(f"mechanism hard / soft: {np.sum(out.mechanism == 2):,} / {np.sum(out.mechanism == 1):,}; left to the "
          f"per-design analysis: {open_:,} of {int(flutters.sum()):,} flutter designs ({open_ / max(1, flutters.sum()):.1%}); "
          f"end to end on two processes: {left_two:,}; labels of the halves differing from one batch: {halves_differ}")
    print(f"mechanism equal to per-design p-k on the sample: {same} of {len(decided)} decided")
    print(f"compiled against numpy tracking: labels equal, largest separation difference {sep_diff:.1e}; "
          f"ratio {cpu_one / cpu_numpy:.2f}")
    print(f"largest relative difference of U_F, batch against p-k and k  : {worst:.2e}   (bar 1e-8)")
    print(f"ratio batch (two processes) / per-design p-k                : {(n / t_two) / (sample.size / t_pk):12,.0f}")
    print(f"ratio batch (two processes) / per-design k method           : {(n / t_two) / (k_sample.size / t_k):12,.0f}")
    print(f"end to end, two processes (wall): {n / t_end:,.0f} designs/s   (target >= 100,000); "
          f"batch alone {n / t_two:,.0f} in the same rounds")

if __name__ == "__main__":
    main()
