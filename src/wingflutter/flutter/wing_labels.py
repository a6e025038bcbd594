"""Names of the tracked branches of a wing analysis, from the labels of the in-vacuo modes.

Every method names its reported branches ``"mode r (...)"``, r ranking them by frequency where the
sweep starts. For a wing the parenthesis is the label of the in-vacuo mode the branch starts as
(:func:`~wingflutter.structure.wing.mode_labels`: bending or torsion by strain-energy share,
numbered per family), so that the V-g legend, the sweep CSV headers, the text output and
``modes.csv`` use one set of labels.

Which in-vacuo mode a branch starts as is decided by its shape at the lowest speed where it has
one, not by its rank: a sweep that starts at a high speed may order two close modes differently
from the in-vacuo order. The match is the mass-weighted modal assurance criterion

.. math::

    \\mathrm{MAC}_{jr} = \\frac{|\\phi_r^T M v_j|^2}{(\\phi_r^T M \\phi_r)(v_j^H M v_j)},

assigned one to one (:func:`scipy.optimize.linear_sum_assignment`, largest total MAC), so that no
two branches carry the same label.
"""

from __future__ import annotations

import re
from dataclasses import replace

import numpy as np
import scipy

from wingflutter.flutter.result import FlutterResult
from wingflutter.structure.wing import InVacuoModes


RANK_WEIGHT = 1e-6
"""MAC given to the in-vacuo mode of the same rank for a branch without a shape at any speed (a
k-method mode outside the grid): far below the correlation of a real match, so the branches with
shapes claim their modes first and such a branch takes a mode left over, by rank where it can."""


def branch_labels(sweep, modes: InVacuoModes) -> tuple[str, ...]:
    """The in-vacuo label of every reported branch of ``sweep`` (module notes).

    Parameters
    ----------
    sweep : Sweep
        Tracked sweep of the wing whose in-vacuo modes are ``modes``.
    modes : InVacuoModes

    Returns
    -------
    tuple of str
        One label per entry of ``sweep.mode_names``.
    """
    mass = modes.modal.mass
    vacuo = modes.vectors  # mass-normalised: phi^T M phi = 1
    n = len(sweep.mode_names)
    mac = np.zeros((n, vacuo.shape[1]))
    for j, column in enumerate(sweep.modes):
        shapes = sweep.shapes[:, :, column]
        rows = np.flatnonzero(np.all(np.isfinite(shapes), axis=1))
        if rows.size == 0:
            mac[j, min(j, vacuo.shape[1] - 1)] = RANK_WEIGHT
            continue
        v = shapes[rows[0]]
        mac[j] = np.abs(vacuo.T @ mass @ v) ** 2 / np.real(v.conj() @ mass @ v)
    branch, vacuum = scipy.optimize.linear_sum_assignment(mac, maximize=True)
    labels = modes.labels
    out = [""] * n
    for j, r in zip(branch, vacuum):
        out[j] = labels[r]
    return tuple(out)


def relabelled(result: FlutterResult, modes: InVacuoModes) -> FlutterResult:
    """``result`` with every branch name ``"mode r (...)"`` carrying its in-vacuo label.

    The names change everywhere they appear: the sweep's mode and aperiodic names, the flutter
    mode, the crossings, the humps, the mechanism inputs, the notes and the mode of the
    required-damping crossing.
    """
    sweep = result.sweep
    new = tuple(f"mode {r} ({label})" for r, label in enumerate(branch_labels(sweep, modes), start=1))
    mapping = dict(zip(sweep.mode_names, new))
    # Longest first, so that no name is replaced inside a longer one.
    pattern = re.compile("|".join(re.escape(name) for name in sorted(mapping, key=len, reverse=True)))

    def renamed(text):
        return None if text is None else pattern.sub(lambda match: mapping[match.group(0)], text)

    inputs = result.mechanism_inputs
    if inputs is not None and inputs.modes is not None:
        inputs = replace(inputs, modes=tuple(renamed(name) for name in inputs.modes))
    return replace(
        result,
        sweep=replace(sweep, mode_names=new, aperiodic_names=tuple(renamed(name) for name in sweep.aperiodic_names)),
        flutter_mode=renamed(result.flutter_mode),
        crossings=tuple(replace(c, mode_name=renamed(c.mode_name)) for c in result.crossings),
        humps=tuple((onset, end, renamed(name)) for onset, end, name in result.humps),
        mechanism_inputs=inputs,
        notes=tuple(renamed(note) for note in result.notes),
        required_damping_mode=renamed(result.required_damping_mode),
    )


__all__ = ["branch_labels", "relabelled"]
