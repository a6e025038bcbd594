"""The batched section solvers against per-design ``analyze`` on 1,000 random designs (issue 16, "Done when").

For each model, random typical sections in the ranges of ``bench_state_batch.py`` (mu in [5, 100],
r^2 in [0.1, 0.6], a in [-0.6, 0.2], x_alpha in [0, 0.4], sigma in [0.2, 1.5]; b = 1 m,
omega_alpha = 50 rad/s, sea level, envelope 0-250 m/s; the same designs for a seed) are solved twice:

* by the batch: :func:`~wingflutter.campaign.theodorsen_batch.solve_theodorsen_batch` (Theodorsen)
  or :func:`~wingflutter.campaign.batch_state.solve_state_batch` (Jones, Peters with 6 inflow
  states);
* one by one: ``analyze(section, aero=..., method=...)`` with the model's default method (p-k for
  Theodorsen, the p-method for Jones and Peters), on the default 2,501-speed grid, in two worker
  processes.

It prints, per model, the largest relative difference of U_F and of U_D over the designs where
both give one, the designs where only one gives one, and the hard / soft labels: equal, different
(each listed with its closest separation and tolerance), and left by the batch to the per-design
classifier. The targets: U_F equal to 1e-8 relative (Theodorsen) and 1e-9 (state space). A
state-space crossing is itself defined only to the round-off of its eigenvalue over the growth's
slope (``tests/spectra.crossing_round_off``): a section that flutters at 0.8 m/s, where the
aerodynamic damping barely changes with U, has its crossing defined to 3e-8 only. So the U_F
difference is also given in units of the larger of the target and that width, which must be at
most 1.

The per-design U_F is the method's exact point (the p-k method's polished root crossing, the
p-method's exact boundary), so both are the same number to the methods' own convergence, not to
a grid step. A label can differ where the closest separation lies within the per-design grid's
resolution of the tolerance (the batch reads the minimum on the continuous speed range, the
per-design classifier on its grid); each difference is printed with both numbers for that check.

Usage: ``python benchmarks/check_batch_agreement.py [--designs N] [--models theodorsen jones peters]``
(defaults 1,000 and all three: about ten minutes on 2 idle cores, most of it the per-design loop).
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import math  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from concurrent.futures import ProcessPoolExecutor  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from wingflutter import TypicalSection  # noqa: E402
from wingflutter.aero.finite_state import Jones, Peters  # noqa: E402
from wingflutter.aero.theodorsen import Theodorsen  # noqa: E402
from wingflutter.campaign.batch import MECHANISMS  # noqa: E402
from wingflutter.campaign.batch_state import solve_state_batch  # noqa: E402
from wingflutter.campaign.theodorsen_batch import solve_theodorsen_batch  # noqa: E402
from wingflutter.flutter.analysis import Flow, analyze  # noqa: E402
from wingflutter.flutter.methods import default_method  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from spectra import crossing_round_off  # noqa: E402

from bench_state_batch import RHO, SPEED_MAX, random_designs  # noqa: E402

MODELS = {"theodorsen": Theodorsen(), "jones": Jones(), "peters": Peters(states=6)}
TARGET = {"theodorsen": 1e-8, "jones": 1e-9, "peters": 1e-9}


def batch(name: str, designs: dict):
    """U_F, U_D, mechanism labels and the mask of designs left to the per-design classifier."""
    if name == "theodorsen":
        r = solve_theodorsen_batch(**designs, density=RHO, speed_max=SPEED_MAX)
    else:
        r = solve_state_batch(MODELS[name], **designs, density=RHO, speed_max=SPEED_MAX)
    left = r.mechanism_ambiguous & ~np.isnan(r.flutter_speed)
    return r.flutter_speed, r.divergence_speed, np.asarray(MECHANISMS)[r.mechanism], left, r.closest_separation


def one(args):
    """Worker: per-design analyze of one design -> (U_F, U_D, mechanism, the crossing's round-off width)."""
    name, fields = args
    aero = MODELS[name]
    section = TypicalSection(**fields)
    result = analyze(section, aero=aero, method=default_method(aero), flow=Flow(density=RHO))
    none = math.nan
    mechanism = result.mechanism if result.flutter_speed is not None else "none"
    width = 0.0
    if name != "theodorsen" and result.flutter_speed:
        width = crossing_round_off(aero.system(section, RHO), result.flutter_speed, result.flutter_frequency)
    return (none if result.flutter_speed is None else result.flutter_speed,
            none if result.divergence_speed is None else result.divergence_speed, str(mechanism), width)


def relative(a: np.ndarray, b: np.ndarray) -> tuple[float, int, int]:
    """Largest |a - b| / |b| where both are finite, the design where it is, and the count where only one is."""
    both = np.isfinite(a) & np.isfinite(b)
    one_only = int(np.count_nonzero(np.isfinite(a) != np.isfinite(b)))
    error = np.zeros(a.shape)
    error[both] = np.abs(a[both] - b[both]) / np.where(b[both] == 0.0, 1.0, np.abs(b[both]))
    return float(error.max(initial=0.0)), int(np.argmax(error)), one_only


def check(name: str, n: int, pool: ProcessPoolExecutor, seed: int) -> None:
    designs = random_designs(n, seed)
    designs.pop("density")
    t0 = time.perf_counter()
    uf, ud, mech, left, sep = batch(name, designs)
    t_batch = time.perf_counter() - t0
    jobs = [(name, {k: float(v[i]) for k, v in designs.items()}) for i in range(uf.size)]
    t0 = time.perf_counter()
    ref = list(pool.map(one, jobs, chunksize=8))
    t_each = time.perf_counter() - t0
    ref_uf = np.array([r[0] for r in ref])
    ref_ud = np.array([r[1] for r in ref])
    ref_mech = np.array([r[2] for r in ref])
    width = np.maximum(np.array([r[3] for r in ref]), TARGET[name])
    e_uf, at_uf, only_uf = relative(uf, ref_uf)
    e_ud, at_ud, only_ud = relative(ud, ref_ud)
    both = np.isfinite(uf) & np.isfinite(ref_uf) & (ref_uf > 0.0)
    e_width = float(np.max(np.abs(uf[both] - ref_uf[both]) / ref_uf[both] / width[both], initial=0.0))
    decided = np.isfinite(uf) & ~left
    differ = np.flatnonzero(decided & (mech != ref_mech))
    print(f"{name}: {uf.size} designs, batch {t_batch:.2f} s, per design {t_each:.1f} s (2 processes)")
    print(f"  U_F: largest relative difference {e_uf:.2e} (design {at_uf}, target {TARGET[name]:.0e}: "
          f"{'met' if e_uf <= TARGET[name] and only_uf == 0 else 'NOT met'}), designs where only one has U_F: {only_uf}")
    print(f"  U_F: largest difference in units of max(target, the crossing's round-off width): {e_width:.2f} "
          f"({'met' if e_width <= 1.0 and only_uf == 0 else 'NOT met'})")
    print(f"  U_D: largest relative difference {e_ud:.2e} (design {at_ud}), designs where only one has U_D: {only_ud}")
    print(f"  mechanism: {int(np.count_nonzero(decided)) - differ.size} equal, {differ.size} different, "
          f"{int(np.count_nonzero(left))} left to the per-design classifier, of {int(np.count_nonzero(np.isfinite(uf)))} that flutter")
    for i in differ:
        print(f"    design {i}: batch {mech[i]} (closest separation {sep[i]:.5f}), per design {ref_mech[i]}")
    for label, a, b in (("U_F", uf, ref_uf), ("U_D", ud, ref_ud)):
        for i in np.flatnonzero(np.isfinite(a) != np.isfinite(b)):
            print(f"    design {i}: {label} batch {a[i]:.6g}, per design {b[i]:.6g} m/s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=1000)
    parser.add_argument("--models", nargs="+", choices=list(MODELS), default=list(MODELS))
    parser.add_argument("--seed", type=int, default=1000)
    args = parser.parse_args()
    with ProcessPoolExecutor(2) as pool:
        for name in args.models:
            check(name, args.designs, pool, args.seed)


if __name__ == "__main__":
    main()
