"""The p-method: exact eigenvalues of the state-space system at every speed.

Applies to every model with a state-space form (steady, quasi-steady, finite-state). The
tracked sweep gives the V-g / V-f diagrams; each damping crossing is refined by root finding;
the exact boundary (Routh-Hurwitz or bialternate sum, :mod:`wingflutter.numerics.boundary`) is
computed beside it and must agree with the refined sweep. Where the grid steps over a flutter
region narrower than one step, speeds bracketing the exact boundary points are added to the
grid, so the sweep resolves it too (and the result says so in its notes).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wingflutter.numerics.boundary import divergence_speeds, exact_boundary, first_flutter_speed_2dof
from wingflutter.flutter.detection import Coalescence, closest_approach, find_crossings, unstable_at_start
from wingflutter.flutter.result import FlutterResult, humps_from, reference_of
from wingflutter.numerics.eigen_sweep import eigen_sweep


# The bialternate-sum boundary solves a generalised eigenproblem of size n(n-1); past this many
# states it costs more than the sweep it checks, so the refined sweep stands alone.
MAX_EXACT_STATES = 40


@dataclass(frozen=True, kw_only=True)
class PMethod:
    """p-method eigen sweep with exact refinement (no options)."""

    name = "p"

    def describe(self) -> dict:
        """Method options for output files."""
        return {"method": self.name}

    def analyze(self, structure, aero, flow, classifier) -> FlutterResult:
        """Flutter analysis of ``structure`` with ``aero`` in ``flow``.

        Parameters
        ----------
        structure : TypicalSection or any object with ``reference_*`` methods
        aero : aerodynamic model with ``system(structure, density)``
        flow : Flow
        classifier : Classifier
        """
        system = aero.system(structure, flow.density)
        exact = _exact_flutter(system, flow)
        sweep, crossings, notes = _resolved_sweep(system, flow, exact)
        from_zero = unstable_at_start(sweep)
        flutter = [c for c in crossings if c.kind == "flutter" and c.direction > 0]
        first = flutter[0] if flutter else None
        speed = frequency = mode_name = None
        if from_zero or (_unstable_at_envelope_start(sweep) and (first is None or first.speed > sweep.speeds[0])):
            speed, frequency, mode_name, note = _unstable_start(sweep, from_zero)
            notes.append(note)
        elif first is not None:
            speed, frequency, mode_name = first.speed, first.frequency, first.mode_name
        mode_index = None if first is None else first.mode
        coal = closest_approach(sweep, mode_index if mode_index is not None and mode_index >= 0 else None)
        if system.undamped and first is not None and coal is not None:
            # Without damping the frequencies coalesce exactly where the damping departs from zero.
            coal = Coalescence(speed=first.speed, separation=0.0, relative_separation=0.0, modes=coal.modes)
        mechanism, mechanism_inputs = classifier.mechanism(sweep, speed, mode_name)
        divergence = divergence_speeds(system)
        return FlutterResult(
            flutter_speed=speed,
            flutter_frequency=frequency,
            flutter_mode=mode_name,
            mechanism=mechanism,
            coalescence=coal,
            divergence_speed=float(divergence[0]) if divergence.size else _divergence_crossing(crossings),
            crossings=crossings,
            humps=humps_from(crossings),
            unstable_from_zero=from_zero,
            exact_flutter_speed=exact,
            reference=reference_of(structure),
            sweep=sweep,
            model={**aero.describe(), **self.describe(), "coalescence_tolerance": classifier.coalescence_tolerance},
            notes=tuple(notes),
            mechanism_inputs=mechanism_inputs,
        )


def _resolved_sweep(system, flow, exact):
    """Tracked sweep, its refined crossings and notes, with the grid refined where it missed flutter.

    A flutter region narrower than one grid step (a hump that re-stabilises within it) leaves no
    sign change on the grid, though the exact boundary has it. Then speeds a relative 1e-6 on
    either side of every exact boundary point inside the envelope are added to the grid and the
    sweep is repeated, so that the refined sweep, the V-g data and the exact boundary agree.
    """
    speeds = flow.grid.speeds()
    sweep = eigen_sweep(system, speeds)
    crossings = tuple(find_crossings(system, sweep))
    onsets = [c.speed for c in crossings if c.kind == "flutter" and c.direction > 0]
    if exact is None or exact <= speeds[0] or (onsets and onsets[0] <= exact * (1.0 + 1e-6)):
        return sweep, crossings, []
    points = [p.speed for p in exact_boundary(system) if speeds[0] < p.speed < speeds[-1]]
    extra = np.concatenate([np.array(points) * (1.0 - 1e-6), np.array(points) * (1.0 + 1e-6)])
    sweep = eigen_sweep(system, np.union1d(speeds, extra[(extra > speeds[0]) & (extra < speeds[-1])]))
    note = (f"the grid (step {flow.grid.speed_step:.6g} m/s) stepped over a flutter region narrower than one step at "
            f"U = {exact:.6g} m/s, found by the exact boundary; speeds 1e-6 either side of every exact boundary point "
            "were added to the sweep")
    return sweep, tuple(find_crossings(system, sweep)), [note]


def _unstable_at_envelope_start(sweep) -> bool:
    """True if a branch is unstable at the first speed of an envelope that starts above U = 0."""
    from wingflutter.flutter.detection import _unstable_mask

    return bool(sweep.speeds[0] > 0.0 and np.any(_unstable_mask(sweep)[0]))


def _divergence_crossing(crossings):
    """First destabilising divergence crossing of the sweep, for systems where det A(U) = 0 at every
    speed (a free plunge, k_h = 0) and the exact divergence route has nothing to say."""
    found = [c.speed for c in crossings if c.kind == "divergence" and c.direction > 0]
    return found[0] if found else None


def _unstable_start(sweep, from_zero: bool):
    """Speed, frequency, mode name and note when the sweep starts unstable.

    The reported mode is the fastest-growing reported branch at the first unstable row (row 1
    for an instability from U -> 0+, where row 0 is the undamped still-air state), as in the
    batch solver of :mod:`wingflutter.campaign.batch`.
    """
    from wingflutter.flutter.detection import _unstable_mask

    row = 1 if from_zero else 0
    growth = np.where(_unstable_mask(sweep)[row, sweep.modes], sweep.damping[row], -np.inf)
    mode = int(np.argmax(growth))
    name = sweep.mode_names[mode] if np.isfinite(growth[mode]) else "lag state"
    speed = float(sweep.speeds[0])
    if from_zero:
        # The U -> 0+ limit of the unstable branch's frequency is its still-air value (row 0).
        frequency = float(abs(sweep.frequency[0, mode]))
    else:
        # Matches the batch solver, which has no branch identity: the largest frequency there.
        frequency = float(np.max(np.abs(sweep.frequency[0])))
    if from_zero:
        note = (
            "unstable from U -> 0+: a branch has positive damping at the lowest speeds of the sweep "
            "(with C(k) = 1 the aerodynamic pitch damping can be negative: without the non-circulatory "
            "terms this happens whenever the elastic axis lies aft of the quarter chord)"
        )
    else:
        # The envelope starts inside an unstable region: report speed_min rather than "no flutter".
        note = (
            f"unstable at the lowest speed of the envelope, {speed:.6g} m/s: the flutter speed is at or "
            "below it; lower speed_min to find it"
        )
    return speed, frequency, name, note


def _exact_flutter(system, flow):
    """First destabilising exact flutter boundary in the envelope (None if unavailable).

    2-DOF second-order systems use the closed form of
    :func:`~wingflutter.numerics.boundary.first_flutter_speed_2dof`; others the Kronecker sum.
    """
    lo, hi = flow.grid.speed_min, flow.grid.speed_max
    form = system.second_order
    if form is not None and form.mass.shape == (2, 2):
        found = first_flutter_speed_2dof(form, lo, hi)
        return None if found is None else found[0]
    if system.n_states > MAX_EXACT_STATES:
        return None
    try:
        points = exact_boundary(system)
    except ValueError:
        return None
    for p in points:
        if p.kind == "flutter" and p.direction > 0 and lo <= p.speed <= hi:
            return p.speed
    return None
