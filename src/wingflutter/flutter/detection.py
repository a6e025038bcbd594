"""Damping crossings, frequency coalescence and divergence on a tracked sweep.

A *crossing* is a speed at which the real part :math:`\\sigma` of a tracked branch changes sign:
where the branch changes :func:`~wingflutter.core.tolerances.is_unstable` between two grid
speeds, :func:`~wingflutter.numerics.boundary.refine_crossing` finds it to round-off, so the
speed does not depend on the grid. Where the exact boundary of the system is known
(:mod:`wingflutter.numerics.boundary`) the crossings are its points, matched to the branches of
the sweep (:func:`on_boundary`): the sweep names the branch and is the cross-check.

A *damping-level crossing* is the same for a required level :math:`g_{req}` instead of zero:
the first speed at which the damping :math:`g = 2\\sigma/\\omega` of a reported mode rises above
:math:`g_{req}` (:func:`first_above_level`). Each method finds the grid steps where it happens
(:func:`level_steps`) and refines them with :func:`~wingflutter.numerics.boundary.bracketed_root`
on :math:`g(U) - g_{req}` of its own roots (:func:`refine_level` for the p-method).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import minimize_scalar

from wingflutter.core.state_space import PolynomialSystem
from wingflutter.core.sweep import Sweep
from wingflutter.core.tolerances import DEFAULT_TOLERANCES, Tolerances, eigenvalue_scale, is_real_root, is_unstable
from wingflutter.numerics.boundary import TINY, BoundaryPoint, bracketed_root, refine_crossing
from wingflutter.numerics.eigen_sweep import eigenvalues_and_slopes


@dataclass(frozen=True)
class Crossing:
    """A refined damping sign change of one tracked branch.

    Attributes
    ----------
    speed : float
        U [m/s].
    frequency : float
        omega [rad/s] of the branch at the crossing (0 for a real eigenvalue: divergence).
    mode : int
        Index into the sweep's reported modes (-1 for a branch that is not reported).
    mode_name : str
    direction : int
        +1 destabilising, -1 re-stabilising.
    kind : str
        ``"flutter"`` (oscillatory) or ``"divergence"`` (real eigenvalue through zero).
    sweep_speed : float or None
        U [m/s] of the same crossing refined on the sweep alone, where ``speed`` is an exact
        boundary point (the cross-check of the two routes); None where the sweep has no sign
        change for it (a flutter region narrower than one grid step), and equal to ``speed``
        where there is no exact boundary.
    """

    speed: float
    frequency: float
    mode: int
    mode_name: str
    direction: int
    kind: str
    sweep_speed: float | None = None


def find_crossings(system: PolynomialSystem, sweep: Sweep, tolerances: Tolerances = DEFAULT_TOLERANCES) -> list[Crossing]:
    """Every refined damping sign change of every branch in the sweep, ascending in speed.

    Each change of :func:`~wingflutter.core.tolerances.is_unstable` of a branch between two grid
    speeds is refined by :func:`~wingflutter.numerics.boundary.refine_crossing`. Conjugate
    partners of reported modes are skipped (they cross at the same speed); a crossing whose root
    has :math:`|\\omega| \\le` ``tolerances.zero_frequency`` :math:`|\\lambda|_{max}` there is a
    ``"divergence"``. ``sweep_speed`` of each crossing equals its ``speed``.
    """
    unstable = is_unstable(sweep.eigenvalues, tolerances)
    lam = sweep.eigenvalues
    out: list[Crossing] = []
    for branch in range(lam.shape[1]):
        for k in np.flatnonzero(unstable[1:, branch] != unstable[:-1, branch]):
            changed = unstable[k + 1] != unstable[k]
            if _is_conjugate_partner(lam[k + 1, branch], lam[k + 1], sweep.modes, branch, tolerances, changed):
                continue
            speed, value = refine_crossing(system, sweep.speeds[k], sweep.speeds[k + 1], _interpolated(sweep, branch, k), tolerances)
            # The kind is read at the refined root, not at the next grid speed: a real root that
            # crosses zero and pairs up with another within the same step is still a divergence.
            # Against the scale of the step's ends: at the root itself every root may be near zero
            # (a free plunge's pitch divergence).
            real = abs(value.imag) <= tolerances.zero_frequency * float(np.max(eigenvalue_scale(lam[k:k + 2])))
            mode, name = branch_name(sweep, branch)
            direction = 1 if unstable[k + 1, branch] else -1
            kind = "divergence" if real else "flutter"
            out.append(Crossing(speed, 0.0 if real else abs(value.imag), mode, name, direction, kind, speed))
    out.sort(key=lambda c: (c.speed, c.mode))
    return _dedupe(out, tolerances)


def _interpolated(sweep: Sweep, branch: int, k: int):
    """The branch's eigenvalue [1/s] interpolated linearly in U inside grid step k."""
    u0, u1 = sweep.speeds[k], sweep.speeds[k + 1]
    l0, l1 = sweep.eigenvalues[k, branch], sweep.eigenvalues[k + 1, branch]
    return lambda u: l0 + (u - u0) / (u1 - u0) * (l1 - l0)


def branch_name(sweep: Sweep, branch: int) -> tuple[int, str]:
    """(index into the reported modes or -1, name) of a branch (column of the sweep).

    A reported mode has its own name; the conjugate partner of a mode, reported where it is an
    aperiodic root, has its aperiodic name (``"<mode name>, aperiodic"``); any other branch (an
    aerodynamic lag state) is ``"branch <column>"``.
    """
    reported = {int(j): i for i, j in enumerate(sweep.modes)}
    if branch in reported:
        return reported[branch], sweep.mode_names[reported[branch]]
    partners = {int(j): name for j, name in zip(sweep.aperiodic, sweep.aperiodic_names)}
    return -1, partners.get(branch, f"branch {branch}")


def _is_conjugate_partner(value: complex, row: np.ndarray, modes: np.ndarray, branch: int, tolerances: Tolerances,
                          changed=None) -> bool:
    """True if this branch mirrors (complex conjugate) another branch of the row that reports the crossing.

    With ``changed`` (which branches change stability in this step), the mirror must change too:
    otherwise its crossing is reported by no branch (a real root crossing zero and pairing up
    with another real root within one step). Of a reported and an unreported member the reported
    one reports; of two members alike (both reported, or both unreported after real roots born
    from different modes pair up again) the upper one does.
    """
    scale = float(eigenvalue_scale(row)[0])
    if abs(value.imag) <= tolerances.real_root * scale:
        return False
    mirror = np.abs(row - np.conj(value))
    mirror[branch] = np.inf
    j = int(np.argmin(mirror))
    if not (mirror[j] <= tolerances.real_root * scale and (changed is None or changed[j])):
        return False
    reported = set(int(m) for m in modes)
    if (branch in reported) != (j in reported):
        return branch not in reported
    return value.imag < 0.0


def _dedupe(crossings: list[Crossing], tolerances: Tolerances) -> list[Crossing]:
    """Merge the divergence crossings of the two real branches born from one pair (the reported one stays)."""
    out: list[Crossing] = []
    for c in crossings:
        prev = out[-1] if out else None
        if (prev is not None and c.kind == prev.kind == "divergence"
                and abs(c.speed - prev.speed) <= tolerances.cross_check * max(abs(c.speed), abs(prev.speed))):
            if prev.mode < 0 <= c.mode:
                out[-1] = c
            continue
        out.append(c)
    return out


def on_boundary(system: PolynomialSystem, sweep: Sweep, crossings, points, kinds, tolerances: Tolerances = DEFAULT_TOLERANCES
                ) -> tuple[list[Crossing], list[str]]:
    """The crossings at the exact boundary points, matched to the branches of the sweep, and notes.

    Parameters
    ----------
    system, sweep
        The system and its tracked sweep.
    crossings : sequence of Crossing
        The refined sweep crossings (:func:`find_crossings`).
    points : sequence of BoundaryPoint
        Every exact boundary point of ``system`` (touching ones included).
    kinds : set of str
        The kinds (``"flutter"``, ``"divergence"``) for which ``points`` is complete.
    tolerances : Tolerances

    Returns
    -------
    crossings : list of Crossing
        Each sweep crossing of a kind in ``kinds`` takes the speed (and flutter frequency) of the
        exact point of its kind nearest to it inside its grid step, keeping its own speed as
        ``sweep_speed``; an onset at U = 0 from a branch neutral there (an undamped structure in
        still air) is exactly U = 0. An exact point with no sweep crossing and a nonzero
        direction (a flutter region narrower than one grid step, or one whose growth never passes
        the instability threshold on the grid) is a crossing of the branch nearest its neutral
        root.
    notes : list of str
        A note for every sweep crossing that has no exact point (such a crossing is dropped: the
        exact boundary is complete for its kind) or lies farther than ``tolerances.cross_check``
        (relative) from it, and one for the flutter regions that the grid stepped over.
    """
    speeds = sweep.speeds
    out, notes, used = [], [], set()
    for c in crossings:
        if c.kind not in kinds:
            out.append(c)
            continue
        k = _step_of(speeds, c.sweep_speed)
        if _onset_from_still_air(system, sweep, c, k, tolerances):
            out.append(replace(c, speed=0.0, frequency=abs(float(sweep.eigenvalues[0, _branch_of(sweep, c)].imag))))
            continue
        slack = tolerances.cross_check * speeds[k + 1]
        near = [i for i, p in enumerate(points) if p.kind == c.kind and speeds[k] - slack <= p.speed <= speeds[k + 1] + slack]
        if not near:
            # The exact boundary is complete for this kind: it decides, the sweep only names branches.
            notes.append(f"the sweep's {c.kind} crossing of {c.mode_name} at U = {c.speed:.9g} m/s has no exact boundary "
                         "point in its grid step; the exact boundary stands and the crossing is not reported")
            continue
        i = min(near, key=lambda i: abs(points[i].speed - c.sweep_speed))
        used.add(i)
        p = points[i]
        if abs(p.speed - c.sweep_speed) > tolerances.cross_check * p.speed:
            notes.append(f"the sweep's {c.kind} crossing of {c.mode_name} at U = {c.sweep_speed:.9g} m/s differs from the exact "
                         f"boundary point {p.speed:.9g} m/s by more than {tolerances.cross_check:.1e} (relative)")
        out.append(replace(c, speed=p.speed, frequency=p.frequency if c.kind == "flutter" else 0.0))
    missed = [p for i, p in enumerate(points) if i not in used and p.kind in kinds and p.direction != 0
              and speeds[0] < p.speed < speeds[-1]]
    out += [_unresolved_crossing(system, sweep, p, tolerances) for p in missed]
    if any(p.kind == "flutter" for p in missed):
        regions = ", ".join(f"{p.speed:.6g}" for p in missed if p.kind == "flutter")
        notes.append(f"the grid (step {np.max(np.diff(speeds)):.6g} m/s) stepped over a flutter region narrower than one step, "
                     f"or one whose growth stays below the instability threshold at every grid speed; its exact boundary "
                     f"points (U = {regions} m/s) are reported as crossings")
    out.sort(key=lambda c: (c.speed, c.mode))
    return _dedupe(out, tolerances), notes


def _step_of(speeds: np.ndarray, u: float) -> int:
    """Index k of the grid step [speeds[k], speeds[k + 1]] that holds u [m/s] (the first or last one outside)."""
    return min(max(int(np.searchsorted(speeds, u, side="right")) - 1, 0), speeds.size - 2)


def _branch_of(sweep: Sweep, crossing: Crossing) -> int:
    """Column of the sweep of a crossing's branch."""
    if crossing.mode >= 0:
        return int(sweep.modes[crossing.mode])
    partners = dict(zip(sweep.aperiodic_names, sweep.aperiodic))
    if crossing.mode_name in partners:
        return int(partners[crossing.mode_name])
    return int(crossing.mode_name.removeprefix("branch "))


def _onset_from_still_air(system: PolynomialSystem, sweep: Sweep, crossing: Crossing, k: int, tolerances: Tolerances) -> bool:
    """True for a destabilising crossing in the first step from U = 0 of a branch that grows from rest.

    In still air an undamped structure has sigma = 0 exactly, so a branch whose damping grows
    from there (:func:`grows_from_rest`) is unstable from U -> 0+: its crossing is U = 0, whatever
    the round-off of sigma(0) or the growth law after it. A branch that first stabilises and then
    crosses inside the first step flutters at its crossing, however long the step.
    """
    if k != 0 or sweep.speeds[0] != 0.0 or crossing.direction < 0:
        return False
    return bool(grows_from_rest(system, sweep, tolerances)[_branch_of(sweep, crossing)])


def _unresolved_crossing(system: PolynomialSystem, sweep: Sweep, point: BoundaryPoint, tolerances: Tolerances) -> Crossing:
    """The crossing at an exact boundary point that no grid step resolves, named after its branch.

    The branch is the sweep branch whose value interpolated to the point is nearest the root of
    A(U) nearest i omega there (upper half plane first, so that a reported mode names it).
    """
    lam = np.linalg.eigvals(system.matrix(point.speed))
    root = lam[np.argmin(np.abs(lam - 1j * point.frequency))]
    speeds = sweep.speeds
    k = _step_of(speeds, point.speed)
    t = (point.speed - speeds[k]) / (speeds[k + 1] - speeds[k])
    row = sweep.eigenvalues[k] + t * (sweep.eigenvalues[k + 1] - sweep.eigenvalues[k])
    distance = np.abs(row - root) + np.where(row.imag < 0.0, np.inf if point.kind == "flutter" else 0.0, 0.0)
    mode, name = branch_name(sweep, int(np.argmin(distance)))
    return Crossing(point.speed, point.frequency, mode, name, point.direction, point.kind, None)


def growth_at_rest(system: PolynomialSystem, sweep: Sweep) -> np.ndarray:
    """d sigma / dU [1/m] at U = 0 of every branch (column) of a sweep that starts at U = 0.

    The first-order change of each root with speed,
    :func:`~wingflutter.numerics.eigen_sweep.eigenvalues_and_slopes` at U = 0, matched to the
    sweep's branches by value. For an undamped structure it is
    :math:`-\\phi^T C_a\\phi / (2\\phi^T M\\phi)`: positive where the aerodynamic damping of the
    mode (phi its still-air shape, C_a the aerodynamic damping per unit U) is negative.
    """
    return _slopes_at_rest(system, sweep).real


def _slopes_at_rest(system: PolynomialSystem, sweep: Sweep) -> np.ndarray:
    """d lambda / dU [1/m] at U = 0 of every branch of a sweep from U = 0."""
    values, slopes = eigenvalues_and_slopes(system, 0.0)
    nearest = np.argmin(np.abs(sweep.eigenvalues[0][:, None] - values[None, :]), axis=1)
    return slopes[nearest]


def grows_from_rest(system: PolynomialSystem, sweep: Sweep, tolerances: Tolerances = DEFAULT_TOLERANCES) -> np.ndarray:
    """Which branches of a sweep from U = 0 are unstable for every small U > 0 (bool per column).

    :func:`growing_at_rest` of the roots at U = 0, per branch; none for a sweep that starts above U = 0.
    """
    if sweep.speeds[0] != 0.0:
        return np.zeros(sweep.eigenvalues.shape[1], dtype=bool)
    return growing_at_rest(sweep.eigenvalues[0], _slopes_at_rest(system, sweep), tolerances)


def unstable_from_rest(system: PolynomialSystem, tolerances: Tolerances = DEFAULT_TOLERANCES) -> bool:
    """True if a root of ``system`` is unstable for every small U > 0 (:func:`growing_at_rest` at U = 0)."""
    values, slopes = eigenvalues_and_slopes(system, 0.0)
    return bool(growing_at_rest(values, slopes, tolerances).any())


def growing_at_rest(row: np.ndarray, slopes: np.ndarray, tolerances: Tolerances) -> np.ndarray:
    """Which roots at U = 0 (``row`` [1/s], their ``slopes`` d lambda / dU [1/m]) grow from rest.

    A root unstable at U = 0 itself, or an oscillatory root neutral there (an undamped structure
    in still air) whose growth rate Re(d lambda / dU) is positive: above ``tolerances.unstable``
    times the largest finite |d lambda / dU|, the relative threshold of
    :func:`~wingflutter.core.tolerances.is_unstable` applied to the first-order term, so that
    the round-off of a zero rate never counts. No grid speed plays a part: what a branch does at
    the first grid speed may already be a crossing at a positive speed. Stacked rows (..., n)
    are decided row by row.
    """
    finite = np.max(np.where(np.isfinite(slopes), np.abs(slopes), -np.inf), axis=-1, keepdims=True)
    threshold = tolerances.unstable * np.where(finite >= 0.0, finite, np.inf)
    neutral = np.abs(row.real) <= tolerances.unstable * eigenvalue_scale(row)
    rates = slopes.real
    growing = neutral & ~is_real_root(row, tolerances) & np.isfinite(rates) & (rates > threshold)
    return is_unstable(row, tolerances) | growing


LEVEL_KIND = "damping level"
"""``Crossing.kind`` of a damping-level crossing."""


def above_level(g: np.ndarray, level: float, tolerances: Tolerances = DEFAULT_TOLERANCES) -> np.ndarray:
    """Where the damping g [-] is above ``level`` [-]: by more than ``2 tolerances.unstable``.

    The margin is the instability test :func:`~wingflutter.core.tolerances.is_unstable`
    (sigma above ``unstable`` |lambda|_max) written in g = 2 sigma / omega for the mode of largest
    |lambda|: at ``level = 0`` an undamped mode in still air (g = 0 to round-off) is not above it.
    NaN (an aperiodic or missing root) is never above.
    """
    g = np.asarray(g, dtype=float)
    with np.errstate(invalid="ignore"):
        return np.isfinite(g) & (g - level > 2.0 * tolerances.unstable)


def level_steps(sweep: Sweep, level: float, tolerances: Tolerances = DEFAULT_TOLERANCES) -> list[tuple[int, int]]:
    """Grid steps (i, j) over which reported mode j rises above ``level``: at or below it at speed i, above at i + 1.

    Both ends must have a finite g (an oscillatory, converged root).
    """
    g = sweep.damping_g
    above = above_level(g, level, tolerances)
    below = np.isfinite(g) & ~above
    rows, modes = np.nonzero(below[:-1] & above[1:])
    return [(int(i), int(j)) for i, j in zip(rows, modes)]


def first_above_level(sweep: Sweep, level: float, crossings, tolerances: Tolerances = DEFAULT_TOLERANCES
                      ) -> tuple[Crossing | None, list[str]]:
    """The first speed at which a reported mode's damping rises above ``level`` [-], and notes.

    Parameters
    ----------
    sweep : Sweep
        The method's tracked sweep (its :attr:`~wingflutter.core.sweep.Sweep.damping_g`).
    level : float
        g_req [-].
    crossings : callable
        ``crossings()`` gives the method's refined crossings of the level (kind
        :data:`LEVEL_KIND`); called only when no mode is above the level from the start.
    tolerances : Tolerances

    Returns
    -------
    crossing : Crossing or None
        A mode already above the level at the lowest speed the sweep resolves (the first row
        with a finite g; the first grid speed for the p and p-k methods) gives that speed and a
        note, for its mode furthest above; otherwise the crossing of lowest speed; None if there
        is none.
    notes : list of str
    """
    g = sweep.damping_g
    rows = np.flatnonzero(np.any(np.isfinite(g), axis=1))
    if rows.size:
        row = int(rows[0])
        above = above_level(g[row], level, tolerances)
        if above.any():
            j = int(np.argmax(np.where(above, g[row], -np.inf)))
            speed = float(sweep.speeds[row])
            name = sweep.mode_names[j]
            note = (f"{name} has g = {g[row, j]:.4g}, above the required damping g = {level:g}, already at the lowest "
                    f"speed of the sweep, U = {speed:.6g} m/s")
            return Crossing(speed, float(abs(sweep.frequency[row, j])), j, name, 1, LEVEL_KIND), [note]
    upward = sorted((c for c in crossings() if c.direction > 0), key=lambda c: (c.speed, c.mode))
    return (upward[0] if upward else None), []


def refine_level(system: PolynomialSystem, sweep: Sweep, i: int, j: int, level: float,
                 tolerances: Tolerances = DEFAULT_TOLERANCES) -> Crossing:
    """The speed in grid step i at which reported mode j of a p-method sweep rises through ``level``.

    The mode's root is the eigenvalue of A(U) nearest its value interpolated in the step;
    :func:`~wingflutter.numerics.boundary.bracketed_root` solves g(U) = 2 sigma / |omega| = level
    (an end already at the level, to round-off, is the crossing).
    """
    u0, u1 = float(sweep.speeds[i]), float(sweep.speeds[i + 1])
    l0, l1 = sweep.mode_eigenvalues[i, j], sweep.mode_eigenvalues[i + 1, j]

    def root(u):
        lam = np.linalg.eigvals(system.matrix(u))
        return lam[np.argmin(np.abs(lam - (l0 + (u - u0) / (u1 - u0) * (l1 - l0))))]

    def excess(u):
        value = root(u)
        return 2.0 * value.real / abs(value.imag) - level

    e0, e1 = excess(u0), excess(u1)
    speed = u0 if e0 >= 0.0 else u1 if e1 <= 0.0 else bracketed_root(excess, u0, u1, tolerances)
    return Crossing(speed, float(abs(root(speed).imag)), j, sweep.mode_names[j], 1, LEVEL_KIND, speed)


@dataclass(frozen=True)
class Coalescence:
    """Closest approach of two branch frequencies.

    Attributes
    ----------
    speed : float
        U [m/s] of the closest approach.
    separation : float
        |omega_1 - omega_2| [rad/s] there.
    relative_separation : float
        separation / mean(omega_1, omega_2) [-].
    modes : tuple of int
        The two reported modes.
    """

    speed: float
    separation: float
    relative_separation: float
    modes: tuple[int, int]


def closest_approach(sweep: Sweep, mode: int | None = None, tolerances: Tolerances = DEFAULT_TOLERANCES) -> Coalescence | None:
    """Frequency coalescence of the reported modes (or of ``mode`` and its nearest neighbour).

    The grid minimum of the frequency separation is refined by a parabola through its
    neighbours. Returns None with fewer than two reported modes.
    """
    freq = np.abs(sweep.frequency)
    n_modes = freq.shape[1]
    if n_modes < 2:
        return None
    pairs = [(i, j) for i in range(n_modes) for j in range(i + 1, n_modes) if mode is None or mode in (i, j)]
    best = None
    scale = max(float(np.max(freq)), TINY)
    for i, j in pairs:
        mean = 0.5 * (freq[:, i] + freq[:, j])
        # Both oscillatory (a real root has no frequency to coalesce).
        both = (freq[:, i] > tolerances.real_root * scale) & (freq[:, j] > tolerances.real_root * scale)
        # Two tracked branches that are one conjugate pair are a single mode, not a coalescence.
        lam = sweep.mode_eigenvalues
        both &= np.abs(lam[:, i] - np.conj(lam[:, j])) > tolerances.real_root * scale
        if not np.any(both):
            continue
        rel = np.where(both, np.abs(freq[:, i] - freq[:, j]) / np.where(both, mean, 1.0), np.inf)
        k = int(np.argmin(rel))
        speed, value = _parabola_min(sweep.speeds, np.where(both, np.abs(freq[:, i] - freq[:, j]), np.inf), k)
        candidate = Coalescence(float(speed), float(value), float(value / mean[k]), (i, j))
        if best is None or candidate.relative_separation < best.relative_separation:
            best = candidate
    return best


def _parabola_min(x: np.ndarray, y: np.ndarray, k: int) -> tuple[float, float]:
    if k == 0 or k == x.size - 1:
        return float(x[k]), float(y[k])
    xs, ys = x[k - 1 : k + 2], y[k - 1 : k + 2]
    if not np.all(np.isfinite(ys)):
        return float(x[k]), float(y[k])
    coef = np.polyfit(xs - xs[1], ys, 2)
    if coef[0] <= 0:
        return float(x[k]), float(y[k])
    res = minimize_scalar(lambda t: np.polyval(coef, t), bounds=(xs[0] - xs[1], xs[2] - xs[1]), method="bounded")
    return float(xs[1] + res.x), float(max(res.fun, 0.0))
