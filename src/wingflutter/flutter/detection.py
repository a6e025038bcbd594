"""Damping crossings, frequency coalescence and divergence on a tracked sweep.

A *crossing* is a speed at which the real part :math:`\\sigma` of a tracked branch changes sign.
Each crossing found between two grid speeds is refined by Brent's method to a relative
tolerance of 1e-10, so the reported speed does not depend on the grid. For damped systems the
root function is :math:`\\sigma(U)` of the branch; for undamped systems (steady aerodynamics)
:math:`\\sigma` is identically zero up to flutter and grows like :math:`\\sqrt{U - U_F}` after it,
so the root function is instead the discriminant :math:`(z_1 - z_2)^2` of the two coalescing
roots :math:`z = s^2` of :math:`\\det(K(U) + zM) = 0`, which is smooth through the coalescence.

A branch counts as unstable where :math:`\\sigma > \\epsilon |\\lambda|_{max}` with
:math:`\\epsilon = 10^{-9}`, far above round-off and far below any physical damping.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from scipy.optimize import brentq, minimize_scalar

from wingflutter.numerics.boundary import divergence_speeds
from wingflutter.core.state_space import PolynomialSystem
from wingflutter.core.sweep import Sweep

UNSTABLE_TOL = 1e-9
REFINE_RTOL = 1e-10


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
    """

    speed: float
    frequency: float
    mode: int
    mode_name: str
    direction: int
    kind: str


def _unstable_mask(sweep: Sweep) -> np.ndarray:
    lam = sweep.eigenvalues
    scale = np.max(np.abs(lam), axis=1, keepdims=True)
    return lam.real > UNSTABLE_TOL * np.where(scale > 0, scale, 1.0)


def _nearest_eigenvalue(system: PolynomialSystem, speed: float, guess: complex) -> complex:
    lam = np.linalg.eigvals(system.matrix(speed))
    return complex(lam[np.argmin(np.abs(lam - guess))])


def _refine_damped(system: PolynomialSystem, sweep: Sweep, branch: int, k: int) -> tuple[float, complex]:
    u0, u1 = sweep.speeds[k], sweep.speeds[k + 1]
    l0, l1 = sweep.eigenvalues[k, branch], sweep.eigenvalues[k + 1, branch]

    def guess(u):
        t = (u - u0) / (u1 - u0)
        return l0 + t * (l1 - l0)

    def sigma(u):
        if u == u0:
            return l0.real
        if u == u1:
            return l1.real
        return _nearest_eigenvalue(system, u, guess(u)).real

    if u0 == 0.0 and l1.real > 0.0 and abs(l0.real) <= UNSTABLE_TOL * max(float(np.max(np.abs(sweep.eigenvalues[k]))), 1e-300):
        # In still air the structure is undamped, so sigma(0) is round-off of either sign: a
        # branch unstable at the next speed is unstable from U -> 0+, and its crossing is U = 0
        # whatever that round-off says (else brentq would land on it, at ~1e-5 b omega_alpha).
        return 0.0, l0
    if sigma(u0) == 0.0 or np.sign(sigma(u0)) == np.sign(sigma(u1)):
        # sigma is exactly zero before an undamped system's divergence, so u0 is no root then.
        return _refine_threshold(system, u0, u1, l0, l1, guess)
    root = brentq(sigma, u0, u1, xtol=REFINE_RTOL * max(u1, 1e-12), rtol=4 * np.finfo(float).eps)
    return float(root), _nearest_eigenvalue(system, root, guess(root))


def _refine_threshold(system, u0, u1, l0, l1, guess) -> tuple[float, complex]:
    """Crossing of the instability threshold itself, sigma = UNSTABLE_TOL |lambda|_max.

    Used where the stability mask changes inside a step but the sign of sigma does not: a
    crossing exactly on a grid speed (sigma at round-off level there), or a double root that
    splits like sqrt(U - U_c) (a divergence of an even characteristic polynomial), whose
    round-off real part at U_c already exceeds the threshold. The threshold is 1e-9 relative, so
    the root found is within about 1e-9 of the true crossing.
    """

    def excess(u):
        lam = np.linalg.eigvals(system.matrix(u))
        near = lam[np.argmin(np.abs(lam - guess(u)))]
        return near.real - UNSTABLE_TOL * np.max(np.abs(lam))

    e0, e1 = excess(u0), excess(u1)
    if e0 == 0.0 or np.sign(e0) == np.sign(e1):
        return (float(u0), l0) if e0 == 0.0 else (float(u1), l1)
    root = brentq(excess, u0, u1, xtol=REFINE_RTOL * max(u1, 1e-12), rtol=4 * np.finfo(float).eps)
    # One secant step from the threshold root towards sigma = 0, with the unstable end of the
    # step: exact for a crossing linear in U (one that merely sits on a grid speed, offset
    # UNSTABLE_TOL |lambda| / slope from the threshold root), negligible for a sqrt-type split.
    s_root = _nearest_eigenvalue(system, root, guess(root)).real
    far, s_far = (u1, l1.real) if e1 > 0 else (u0, l0.real)
    if s_far != s_root:
        root = float(np.clip(root - s_root * (far - root) / (s_far - s_root), u0, u1))
    return float(root), _nearest_eigenvalue(system, root, guess(root))


def _refine_undamped(system: PolynomialSystem, sweep: Sweep, branch: int, k: int) -> tuple[float, complex]:
    form = system.second_order
    u0, u1 = sweep.speeds[k], sweep.speeds[k + 1]
    target = -(sweep.eigenvalues[k + 1, branch].imag ** 2)

    def disc(u):
        z = scipy.linalg.eigvals(-(form.stiffness + u * u * form.aero_stiffness), form.mass)
        z = z[np.argsort(np.abs(z - target))[:2]]
        return float(((z[0] - z[1]) ** 2).real)

    d0, d1 = disc(u0), disc(u1)
    if d0 == 0.0 or np.sign(d0) == np.sign(d1):
        # No sign change inside the step: the coalescence sits on the grid speed nearer to it.
        root = float(u0 if abs(d0) <= abs(d1) else u1)
    else:
        root = brentq(disc, u0, u1, xtol=REFINE_RTOL * max(u1, 1e-12), rtol=4 * np.finfo(float).eps)
    z = scipy.linalg.eigvals(-(form.stiffness + root * root * form.aero_stiffness), form.mass)
    # At the coalescence the two nearest roots split like sqrt(U - U_F); their mean is smooth.
    z = z[np.argsort(np.abs(z - target))[:2]].mean()
    return float(root), complex(0.0, np.sqrt(max(-z.real, 0.0)))


def find_crossings(system: PolynomialSystem, sweep: Sweep) -> list[Crossing]:
    """Every refined damping sign change of every branch in the sweep, ascending in speed.

    Conjugate partners of reported modes are skipped (they cross at the same speed); real
    branches crossing zero are reported with ``kind="divergence"``.
    """
    unstable = _unstable_mask(sweep)
    reported = {int(j): i for i, j in enumerate(sweep.modes)}
    lam = sweep.eigenvalues
    divergence = None
    out: list[Crossing] = []
    for branch in range(lam.shape[1]):
        changes = np.flatnonzero(unstable[1:, branch] != unstable[:-1, branch])
        for k in changes:
            changed = unstable[k + 1] != unstable[k]
            if _is_conjugate_partner(lam[k + 1, branch], lam[k + 1], sweep.modes, branch, changed):
                continue
            direction = 1 if unstable[k + 1, branch] else -1
            oscillatory = abs(lam[k + 1, branch].imag) > UNSTABLE_TOL * np.max(np.abs(lam[k + 1]))
            exact = np.empty(0)
            if not oscillatory:
                # A real root crosses zero exactly where det A(U) = 0, known in closed form.
                divergence = divergence_speeds(system) if divergence is None else divergence
                exact = divergence[(divergence >= sweep.speeds[k]) & (divergence <= sweep.speeds[k + 1])]
            if exact.size:
                speed, value = float(exact[0]), 0j
            elif system.undamped and oscillatory and system.second_order is not None:
                speed, value = _refine_undamped(system, sweep, branch, k)
            else:
                speed, value = _refine_damped(system, sweep, branch, k)
            # The kind is read at the refined root, not at the next grid speed: a real root that
            # crosses zero and pairs up with another within the same step is still a divergence.
            # A frequency below 1e-3 of the largest |lambda| there is the round-off of a root
            # through zero (it scales like sqrt(eps)), not an oscillation.
            kind = "flutter" if abs(value.imag) > 1e-3 * np.max(np.abs(lam[k + 1])) else "divergence"
            mode = reported.get(branch, -1)
            name = sweep.mode_names[mode] if mode >= 0 else f"branch {branch}"
            out.append(Crossing(speed, abs(value.imag) if kind == "flutter" else 0.0, mode, name, direction, kind))
    out.sort(key=lambda c: (c.speed, c.mode))
    return _dedupe(out)


def _is_conjugate_partner(value: complex, row: np.ndarray, modes: np.ndarray, branch: int, changed=None) -> bool:
    """True if this branch mirrors (complex conjugate) another branch of the row that reports the crossing.

    With ``changed`` (which branches change stability in this step), the mirror must change too:
    otherwise its crossing is reported by no branch (a real root crossing zero and pairing up
    with another real root within one step). Of a reported and an unreported member the reported
    one reports; of two members alike (both reported, or both unreported after real roots born
    from different modes pair up again) the upper one does.
    """
    scale = max(abs(value), 1e-300)
    if abs(value.imag) <= UNSTABLE_TOL * scale:
        return False
    mirror = np.abs(row - np.conj(value))
    mirror[branch] = np.inf
    j = int(np.argmin(mirror))
    if not (mirror[j] <= 1e-6 * scale and (changed is None or changed[j])):
        return False
    reported = set(int(m) for m in modes)
    if (branch in reported) != (j in reported):
        return branch not in reported
    return value.imag < 0.0


def _dedupe(crossings: list[Crossing]) -> list[Crossing]:
    """Merge the divergence crossings of the two real branches born from one pair."""
    out: list[Crossing] = []
    for c in crossings:
        prev = out[-1] if out else None
        if prev is not None and c.kind == prev.kind == "divergence" and abs(c.speed - prev.speed) <= 1e-6 * max(c.speed, 1.0):
            if prev.mode < 0 <= c.mode:
                out[-1] = c
            continue
        out.append(c)
    return out


def unstable_at_start(sweep: Sweep) -> bool:
    """True if a branch is already unstable at the second grid speed (instability from U -> 0+)."""
    return bool(sweep.speeds[0] == 0.0 and sweep.speeds.size > 1 and np.any(_unstable_mask(sweep)[1]))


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


def closest_approach(sweep: Sweep, mode: int | None = None) -> Coalescence | None:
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
    scale = max(float(np.max(freq)), 1e-300)
    for i, j in pairs:
        mean = 0.5 * (freq[:, i] + freq[:, j])
        both = (freq[:, i] > 1e-6 * scale) & (freq[:, j] > 1e-6 * scale)
        # Two tracked branches that are one conjugate pair are a single mode, not a coalescence.
        lam = sweep.mode_eigenvalues
        both &= np.abs(lam[:, i] - np.conj(lam[:, j])) > 1e-9 * scale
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
