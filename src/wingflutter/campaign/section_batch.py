"""Which section sweeps a chunk solves as array operations, and the solve of one chunk.

A ``[section]`` or ``[planform_section]`` sweep is solved for a whole chunk at once when its
model has a batched exact boundary and the sweep asks nothing that boundary does not represent:

* steady and quasi-steady: :func:`wingflutter.campaign.batch.solve_batch` (the p-method's flutter
  point, divergence, status and the hard / soft mechanism, all batched);
* Theodorsen: :func:`wingflutter.campaign.theodorsen_batch.solve_theodorsen_batch` (the p-k
  method's flutter point and, but for the designs it leaves undecided, the mechanism);
* Jones and Peters: :func:`wingflutter.campaign.batch_state.solve_state_batch` (the p-method's).

Each batch solves its model's default method (:func:`~wingflutter.flutter.methods.default_method`)
with its default options, so an ``[aero]`` table that sets anything but :data:`BATCH_AERO_KEYS`
(another method, a p-k tolerance, compressibility) keeps the sweep design by design, and so does
a swept ``aero.lift_slope`` of a Jones or Peters model (its lift slope is an option of the model,
one per batch).

The hard / soft mechanism comes from each batch's own ``mechanism`` field: the Theodorsen batch
classifies on its batched p-k roots (:mod:`wingflutter.numerics.pk_batch`), the Jones and Peters
batch on its batched eigenvalues (:mod:`wingflutter.numerics.state_mechanism`). Each leaves to
the per-design analysis only the designs it marks ``mechanism_ambiguous``, those that flutter
without two oscillatory roots at rest (none of the benchmark's 100,000 random Theodorsen
sections, none of the 1,692 designs of ``examples/planform_sweep.toml`` with Peters aerodynamics
that flutter). Those designs take the label of the per-design analysis
(:func:`~wingflutter.campaign.per_design.analyse_one`, the classifier of
:mod:`wingflutter.flutter.classify` on the method's tracked sweep, the one ``wingflutter solve``
prints), at the per-design cost for those designs only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wingflutter.campaign.batch import MECHANISMS, MODELS, solve_batch
from wingflutter.campaign.per_design import analyse_one

UNSTEADY_MODELS = ("theodorsen", "jones", "peters")
BATCH_MODELS = MODELS + UNSTEADY_MODELS
#: The ``[aero]`` keys a batched sweep may set (a ``method`` only if it is the model's default).
BATCH_AERO_KEYS = ("model", "method", "lift_slope", "apparent_mass", "coalescence_tolerance", "peters_states")
STATE_MODELS = ("jones", "peters")


@dataclass(frozen=True)
class ChunkResult:
    """The batched results of a chunk's designs, arrays of shape (n,) (see :mod:`wingflutter.campaign.runner`).

    Attributes
    ----------
    flutter_speed, flutter_frequency, divergence_speed : float arrays
        U_F [m/s], omega_F [rad/s], U_D [m/s]; NaN where there is none.
    mechanism : int array
        Index into :data:`~wingflutter.campaign.batch.MECHANISMS`.
    status : int8 array
        Index into :data:`wingflutter.campaign.status.STATUSES`.
    """

    flutter_speed: np.ndarray
    flutter_frequency: np.ndarray
    divergence_speed: np.ndarray
    mechanism: np.ndarray
    status: np.ndarray


def batched(model: str, base: dict, keys) -> bool:
    """True when a section sweep of ``model`` (base case ``base``, swept ``keys``) is solved in batches (module docstring)."""
    if model not in BATCH_MODELS:
        return False
    if model in MODELS:
        return True
    aero = base.get("aero", {})
    if not isinstance(aero, dict) or any(k not in BATCH_AERO_KEYS for k in aero):
        return False
    if model in STATE_MODELS and "aero.lift_slope" in keys:
        return False
    return "method" not in aero or aero["method"] == _default_method(base)


def _default_method(base: dict) -> str:
    from wingflutter.flutter.methods import default_method
    from wingflutter.io.case import aero_from_table

    aero, _, _ = aero_from_table({k: v for k, v in base["aero"].items() if k != "method"})
    return default_method(aero).name


def solve_chunk(definition, arrays: dict, start: int) -> ChunkResult:
    """Batched results of the chunk's designs from ``start`` (``arrays``: :func:`~wingflutter.campaign.sweep_def.design_arrays`, valid)."""
    model = definition.model
    if model in MODELS:
        res = solve_batch(model=model, apparent_mass=definition.apparent_mass, **arrays)
        return ChunkResult(res.flutter_speed, res.flutter_frequency, res.divergence_speed, res.mechanism, res.status)
    if model == "theodorsen":
        from wingflutter.campaign.theodorsen_batch import solve_theodorsen_batch

        res = solve_theodorsen_batch(**arrays)
    else:
        from wingflutter.campaign.batch_state import solve_state_batch
        from wingflutter.io.case import aero_from_table

        aero, _, _ = aero_from_table(definition.base.get("aero", {}))
        res = solve_state_batch(aero, **{k: v for k, v in arrays.items() if k != "lift_slope"})
    return ChunkResult(res.flutter_speed, res.flutter_frequency, res.divergence_speed,
                       with_per_design(definition, start, res.mechanism, res.mechanism_ambiguous), res.status)


def with_per_design(definition, start: int, mechanism: np.ndarray, per_design: np.ndarray) -> np.ndarray:
    """``mechanism`` (indices into :data:`~wingflutter.campaign.batch.MECHANISMS`) with the per-design
    classifier's label where ``per_design`` is true (the chunk's designs from ``start``)."""
    out = np.array(mechanism, dtype=np.int8)
    for j in np.flatnonzero(per_design):
        out[j] = MECHANISMS.index(analyse_one(definition.design_table(start + int(j)))["mechanism"])
    return out


__all__ = ["BATCH_AERO_KEYS", "BATCH_MODELS", "ChunkResult", "UNSTEADY_MODELS", "batched", "solve_chunk", "with_per_design"]
