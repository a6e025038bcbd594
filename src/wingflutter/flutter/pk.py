"""The p-k method (Hassig, J. Aircraft 8(11), 1971; MSC Nastran SOL 145 "PK").

For each airspeed U [m/s] and each tracked mode the aerodynamic matrix is frozen at that mode's
reduced frequency k [-] and split into its real and imaginary parts,
:math:`Q(k) = Q_R + i Q_I`. Replacing :math:`i` by :math:`p/k` (exact for harmonic motion
:math:`p = ik`) gives a real second-order system

.. math::

    M\\ddot q + \\left(D - \\tfrac12\\rho U^2\\frac{b_{ref}}{U k} Q_I\\right)\\dot q
        + \\left(K - \\tfrac12\\rho U^2 Q_R\\right) q = 0,

whose eigenvalue :math:`\\lambda = \\sigma + i\\omega` belonging to the mode gives a new
:math:`k = \\omega b_{ref}/U`. The iteration stops when
:math:`|k_{new} - k| \\le \\epsilon\\, k_{new}` (``tolerance``); the first step is a fixed-point
step, the following ones secant steps on :math:`k_{new}(k) - k = 0`. The damping is exact only
where :math:`\\sigma = 0`, which is where the flutter point lies: there the p-k equation is the
harmonic (k-method) equation.

Every mode of every speed is solved in one batched :func:`numpy.linalg.eig` call per iteration.
Each mode is warm-started from the previous speed (its frequency extrapolated linearly) and
picks, among the eigenvalues with :math:`\\omega > 0`, the one whose eigenvector correlates best
with the mode's eigenvector at the previous speed (the criterion of
:mod:`wingflutter.numerics.correlation`). A mode whose iteration does not converge within
``max_iterations`` (or whose residual fails to halve six iterations in a row: no fixed point),
whose frequency vanishes, or which lands on another mode's root is flagged at that speed, and the
notes say which mode failed over which speeds.

The flutter point is not read off the iteration: at :math:`\\sigma = 0` the p-k equation is the
harmonic flutter equation :math:`F(U, k)\\hat q = 0`,
:math:`F = -\\omega^2 M + i\\omega D + K - \\tfrac12\\rho U^2 Q(k)`, :math:`\\omega = kU/b_{ref}`,
two real equations in the two real unknowns (U, k), solved by Newton (:func:`flutter_point`)
from the crossing bracket of the sweep, where both ends of the crossing mode converged. Its
result depends on neither the grid nor any other mode, so a mode that fails elsewhere does not
void the crossing. Only if Newton fails is the crossing refined by Brent's method on the p-k
damping :math:`\\sigma(U)`.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
import scipy.linalg

from wingflutter.core.validate import InputError, positive, positive_int
from wingflutter.core.tolerances import EPS, Tolerances, is_unstable
from wingflutter.flutter.detection import Crossing, closest_approach
from wingflutter.flutter.result import FlutterResult, Reference, interpret, reference_of
from wingflutter.core.frequency_domain import FrequencyDomainSystem
from wingflutter.core.state_space import first_order_matrix
from wingflutter.core.sweep import Sweep
from wingflutter.numerics.boundary import bracketed_root
from wingflutter.numerics.correlation import EIGENVALUE_WEIGHT, correlation_vectors

# Reduced frequencies are kept above this floor so that Q_I / k stays finite as a mode's
# frequency tends to zero; such a mode is flagged as not converged instead.
K_FLOOR = 1e-8
# Iterations in a row without halving the residual after which a mode is declared unconverged.
STALL_LIMIT = 6
# U = 0 is replaced by this fraction of the top speed (the limit U -> 0+).
ZERO_SPEED = 1e-7
# Relative step of the central difference dQ/dk: its truncation error ~ h^2 and its round-off
# ~ eps / h balance at h ~ eps^(1/3) (about 6e-6) relative to k, the scale of Q's variation.
K_STEP = EPS ** (1.0 / 3.0)
# Newton iterations of the flutter equation; from the p-k bracket it converges quadratically in
# a handful, so reaching this limit means it is not converging to that crossing.
NEWTON_LIMIT = 30


@dataclass(frozen=True)
class PKSweep(Sweep):
    """A :class:`~wingflutter.numerics.eigen_sweep.Sweep` with the p-k iteration record per point.

    Attributes
    ----------
    reduced_frequency : ndarray (N, n_modes)
        Converged k = omega b_ref / U [-] (NaN at U = 0).
    converged : ndarray (N, n_modes) of bool
        False where the iteration hit ``max_iterations`` or the mode lost its frequency.
    iterations : ndarray (N, n_modes) of int
        Iterations used.
    last_iterate : ndarray (N, n_modes) complex
        The last root of every iteration, converged or not [1/s]; ``eigenvalues`` holds NaN
        where the iteration did not converge, so plots and CSV files leave those points blank.
    """

    reduced_frequency: np.ndarray = field(default=None, repr=False)
    converged: np.ndarray = field(default=None, repr=False)
    iterations: np.ndarray = field(default=None, repr=False)
    last_iterate: np.ndarray = field(default=None, repr=False)


def in_vacuo(fd: FrequencyDomainSystem):
    """Oscillatory in-vacuo roots of ``M qdd + D qd + K q = 0``, sorted by frequency.

    Returns
    -------
    values : ndarray (n,) complex
        lambda [1/s] with omega > 0.
    vectors : ndarray (2n, n) complex
        State eigenvectors [q, qdot].
    names : tuple of str
        ``"mode i (dominant coordinate)"``.
    """
    n = fd.n_dof
    minv = np.linalg.inv(fd.mass)
    a = first_order_matrix(-minv @ fd.stiffness, -minv @ fd.damping)
    values, vectors = np.linalg.eig(a)
    keep = np.flatnonzero(values.imag > 1e-9 * max(float(np.max(np.abs(values))), 1e-300))
    if keep.size < n:
        raise InputError(
            f"the p-k and k methods need {n} oscillatory in-vacuo modes, found {keep.size}: "
            "every structural stiffness must be positive"
        )
    keep = keep[np.argsort(values[keep].imag)][:n]
    values, vectors = values[keep], vectors[:, keep]
    names = []
    for rank, j in enumerate(range(n), start=1):
        dominant = fd.dof_names[int(np.argmax(np.abs(vectors[:n, j]) * fd.dof_scale))]
        names.append(f"mode {rank} ({dominant})")
    return values, vectors, tuple(names)


def divergence_from_static(fd: FrequencyDomainSystem) -> float | None:
    """Lowest U [m/s] with ``det(K - 0.5 rho U^2 Re Q(0)) = 0`` (static divergence), or None."""
    q0 = 0.5 * fd.density * np.real(np.asarray(fd.aero(np.zeros(())))).reshape(fd.n_dof, fd.n_dof)
    z = scipy.linalg.eigvals(fd.stiffness, q0)
    z = z[np.isfinite(z)]
    scale = max(float(np.max(np.abs(z))) if z.size else 0.0, 1e-300)
    z = z.real[(np.abs(z.imag) <= 1e-9 * scale) & (z.real > 0.0)]
    return float(np.sqrt(np.min(z))) if z.size else None


class _Solver:
    """Batched p-k iteration for one frequency-domain system."""

    def __init__(self, fd: FrequencyDomainSystem, tolerance: float, max_iterations: int):
        self.fd = fd
        self.minv = np.linalg.inv(fd.mass)
        self.b = float(fd.reference_length)
        self.tol = tolerance
        self.max_iterations = max_iterations

    def roots(self, speed: float, k: np.ndarray):
        """Eigenvalues and eigenvectors of the p-k system frozen at each k, (m, 2n), (m, 2n, 2n)."""
        fd = self.fd
        q = fd.aero(k)
        dyn = 0.5 * fd.density * speed * speed
        stiffness = fd.stiffness - dyn * q.real
        damping = fd.damping - (0.5 * fd.density * speed * self.b) * q.imag / k[:, None, None]
        return np.linalg.eig(first_order_matrix(-self.minv @ stiffness, -self.minv @ damping))

    def pick(self, values, vectors, ref_y, ref_lam):
        """Per mode, the root with omega > 0 whose eigenvector best matches the reference."""
        n = self.fd.n_dof
        y = correlation_vectors(values, vectors, n, self.fd.dof_scale)
        mac = np.abs(np.einsum("ma,mac->mc", ref_y.conj(), y)) ** 2
        scale = np.maximum(np.max(np.abs(values), axis=-1, keepdims=True), 1e-300)
        score = mac - EIGENVALUE_WEIGHT * np.abs(values - ref_lam[:, None]) / scale
        oscillatory = values.imag > 1e-9 * scale
        score = np.where(oscillatory, score, -np.inf)
        has = np.any(oscillatory, axis=-1)
        col = np.argmax(np.where(has[:, None], score, -np.abs(values - ref_lam[:, None])), axis=-1)
        rows = np.arange(values.shape[0])
        return values[rows, col], y[rows, :, col], vectors[rows, :, col], has

    def solve(self, speed: float, k0: np.ndarray, ref_y: np.ndarray, ref_lam: np.ndarray):
        """Converged roots of every mode at ``speed`` [m/s].

        Returns ``(lam (m,), y (m, 2n), vec (m, 2n), k (m,), converged (m,), iterations (m,))``.
        """
        m = k0.size
        k = np.maximum(np.asarray(k0, dtype=float), K_FLOOR)
        lam = np.full(m, np.nan + 0j)
        y = ref_y.copy()
        vec = np.zeros_like(ref_y)
        done = np.zeros(m, bool)
        lost = np.zeros(m, bool)
        iters = np.zeros(m, int)
        k_prev = f_prev = None
        stalled = np.zeros(m, int)
        active = np.arange(m)
        for it in range(1, self.max_iterations + 1):
            values, vectors = self.roots(speed, k[active])
            l_a, y_a, v_a, has = self.pick(values, vectors, ref_y[active], ref_lam[active])
            lam[active], y[active], vec[active] = l_a, y_a, v_a
            iters[active] = it
            k_out = np.maximum(l_a.imag * self.b / speed, K_FLOOR)
            f = k_out - k[active]
            ok = np.abs(f) <= self.tol * k_out
            lost[active] = ~has
            done[active] = ok & has
            step = k_out.copy()
            if k_prev is not None:
                # A residual that stops shrinking means there is no fixed point to find (e.g. a
                # heavily damped root whose k_new(k) stays below k): give up early, flagged.
                stalled[active] = np.where(np.abs(f) > 0.5 * np.abs(f_prev), stalled[active] + 1, 0)
                denom = f - f_prev
                with np.errstate(divide="ignore", invalid="ignore"):
                    secant = k[active] - f * (k[active] - k_prev) / denom
                usable = np.isfinite(secant) & (secant > 0.0) & (np.abs(denom) > 1e-14 * k_out)
                step = np.where(usable, secant, k_out)
            finished = ok | ~has | (stalled[active] >= STALL_LIMIT)
            keep = ~finished
            k_prev, f_prev = k[active][keep], f[keep]
            k[active] = np.where(finished, k_out, step)
            active = active[keep]
            if active.size == 0:
                break
        k_final = np.where(done, lam.imag * self.b / speed, k)
        return lam, y, vec, k_final, done & ~lost, iters


def coalescence_on(sweep: Sweep, mode: int | None, valid: np.ndarray | None = None):
    """:func:`~wingflutter.flutter.detection.closest_approach` over the speeds where every mode is valid.

    ``valid`` (N, n_modes) marks trustworthy points (default: finite eigenvalues); rows with any
    invalid point are left out, so that an unconverged or missing root is never taken for a
    coalescence.
    """
    ok = np.all(np.isfinite(sweep.eigenvalues), axis=1)
    if valid is not None:
        ok &= np.all(valid, axis=1)
    if ok.sum() < 2:
        return None
    rows = np.flatnonzero(ok)
    part = Sweep(
        speeds=sweep.speeds[rows], eigenvalues=sweep.eigenvalues[rows], shapes=sweep.shapes[rows],
        modes=sweep.modes, mode_names=sweep.mode_names, dof_names=sweep.dof_names,
    )
    return closest_approach(part, mode)


def _duplicates(lam: np.ndarray, y: np.ndarray, ref_y: np.ndarray) -> np.ndarray:
    """Modes that converged onto another mode's root: all but the best-correlated of each group."""
    m = lam.size
    mac = np.abs(np.sum(ref_y.conj() * y, axis=-1)) ** 2
    same = np.abs(lam[:, None] - lam[None, :]) <= 1e-6 * np.abs(lam)[:, None]
    out = np.zeros(m, bool)
    for i, j in zip(*np.nonzero(np.triu(same, 1))):
        out[i if mac[i] < mac[j] else j] = True
    return out


@dataclass(frozen=True, kw_only=True)
class PK:
    """The p-k method on a frequency-domain aerodynamic model.

    Parameters
    ----------
    tolerance : float
        Relative convergence tolerance on the reduced frequency, ``|dk| <= tolerance * k`` [-].
    max_iterations : int
        Iteration limit per mode and speed; reaching it is reported as non-convergence.
    tolerances : Tolerances
        The engine's tolerances: the instability test and the refinement of crossings.
    """

    tolerance: float = 1e-9
    max_iterations: int = 50
    tolerances: Tolerances = field(default_factory=Tolerances)
    name = "pk"

    def __post_init__(self) -> None:
        tol = positive("tolerance", self.tolerance)
        if tol >= 0.1:
            raise InputError(f"tolerance must be below 0.1, got {self.tolerance!r}")
        positive_int("max_iterations", self.max_iterations)

    def describe(self) -> dict:
        """Method options for output files."""
        return {"method": self.name, "tolerance": self.tolerance, "max_iterations": self.max_iterations}

    def analyze(self, structure, aero, flow, classifier) -> FlutterResult:
        """Flutter analysis of ``structure`` with the frequency-domain model ``aero`` in ``flow``.

        ``aero`` must provide ``frequency_domain(structure, density) -> FrequencyDomainSystem``.
        """
        if not hasattr(aero, "frequency_domain"):
            raise InputError(f"method \"pk\" needs an unsteady aerodynamic model, got {aero.describe().get('model')!r}")
        fd = aero.frequency_domain(structure, flow.density)
        result = self.analyze_system(fd, flow, classifier, reference_of(structure))
        return replace(result, model={**aero.describe(), **result.model})

    def sweep(self, fd: FrequencyDomainSystem, speeds) -> PKSweep:
        """Converged p-k roots of every mode at every speed [m/s] (increasing, >= 0)."""
        speeds = np.asarray(speeds, dtype=float)
        solver = _Solver(fd, self.tolerance, self.max_iterations)
        lam0, vec0, names = in_vacuo(fd)
        n, m, count = fd.n_dof, lam0.size, speeds.size
        lam = np.empty((count, m), complex)
        shapes = np.empty((count, n, m), complex)
        kk = np.full((count, m), np.nan)
        conv = np.ones((count, m), bool)
        iters = np.zeros((count, m), int)
        ref_y = correlation_vectors(lam0, vec0, n, fd.dof_scale).T.copy()
        ref_lam = lam0.copy()
        last, before = lam0.imag.copy(), lam0.imag.copy()
        for i, u in enumerate(speeds):
            # U = 0 is solved as the limit U -> 0+, which keeps the apparent mass.
            u_eff = u if u > 0.0 else ZERO_SPEED * max(float(speeds[-1]), 1.0)
            omega = np.maximum(2.0 * last - before, 0.5 * last)
            lam[i], y, vec, kk[i], conv[i], iters[i] = solver.solve(u_eff, omega * solver.b / u_eff, ref_y, ref_lam)
            conv[i] &= ~_duplicates(lam[i], y, ref_y)
            continue_from = conv[i]
            # An unconverged mode keeps its last good reference, so it can be found again.
            ref_y = np.where(continue_from[:, None], y, ref_y)
            ref_lam = np.where(continue_from, lam[i], ref_lam)
            before = np.where(continue_from, last, before)
            last = np.where(continue_from, lam[i].imag, last)
            q = vec[:, :n]
            norm = np.linalg.norm(q, axis=-1, keepdims=True)
            shapes[i] = (q / np.where(norm > 0, norm, 1.0)).T
        shown = np.where(conv, lam, complex(np.nan, np.nan))
        return PKSweep(
            speeds=speeds, eigenvalues=shown, shapes=shapes, modes=np.arange(m), mode_names=names,
            dof_names=fd.dof_names, reduced_frequency=np.where(conv, kk, np.nan), converged=conv, iterations=iters, last_iterate=lam,
        )

    def analyze_system(self, fd: FrequencyDomainSystem, flow, classifier, reference: Reference) -> FlutterResult:
        """p-k flutter analysis of any :class:`FrequencyDomainSystem` (section or spanwise wing).

        Parameters
        ----------
        fd : FrequencyDomainSystem
        flow : Flow
            Density (must match ``fd.density``) and speed grid [m/s].
        classifier : Classifier
        reference : Reference
            Scales of the reduced outputs.
        """
        sweep = self.sweep(fd, flow.grid.speeds())
        solver = _Solver(fd, self.tolerance, self.max_iterations)
        crossings, refine_failed = _crossings(solver, sweep, self.tolerances)
        lam = sweep.eigenvalues
        from_zero = bool(sweep.speeds[0] == 0.0 and sweep.speeds.size > 1 and np.any(is_unstable(lam[1], self.tolerances)))
        flutter = [c for c in crossings if c.direction > 0]
        first = flutter[0] if flutter else None
        notes = []
        speed = frequency = mode_name = None
        if from_zero:
            speed = float(sweep.speeds[0])
            j = int(np.flatnonzero(is_unstable(lam[1], self.tolerances))[0])
            frequency, mode_name = float(lam[1, j].imag), sweep.mode_names[j]
            notes.append("unstable from U -> 0+: a mode has positive damping at the lowest speeds of the sweep")
        elif first is not None:
            speed, frequency, mode_name = first.speed, first.frequency, first.mode_name
        bad = ~sweep.converged
        if bad.any() or refine_failed:
            note, withheld = self._convergence_note(sweep, None if from_zero else first, refine_failed)
            notes.append(note)
            if withheld:
                speed = frequency = mode_name = None
        coal = coalescence_on(sweep, None if first is None else first.mode, sweep.converged)
        return interpret(
            sweep=sweep, crossings=crossings, speed=speed, frequency=frequency, mode_name=mode_name, coalescence=coal,
            divergence_speed=divergence_from_static(fd), unstable_from_zero=from_zero, reference=reference,
            classifier=classifier, notes=notes,
            model={**self.describe(), "converged": bool(sweep.converged.all()) and not refine_failed,
                   "unconverged_points": int(bad.sum())},
        )

    def _convergence_note(self, sweep: PKSweep, first: Crossing | None, refine_failed: set) -> tuple[str, bool]:
        """The note on unconverged points (which mode, over which speeds), and whether no speed is reported.

        A crossing solved from the flutter equation stands whatever other modes do; the speed is
        withheld only when no crossing was found among unconverged points, or when the reported
        crossing could not be refined.
        """
        bad = ~sweep.converged
        rows = np.flatnonzero(bad.any(axis=1))
        where = f"at {rows.size} of {sweep.speeds.size} speeds" + (
            f" (first at U = {sweep.speeds[rows[0]]:.6g} m/s)" if rows.size else " (during the flutter-point refinement)"
        )
        modes = "; ".join(
            f"{sweep.mode_names[j]} at {int(bad[:, j].sum())} speeds in U = "
            f"{sweep.speeds[bad[:, j]].min():.6g}-{sweep.speeds[bad[:, j]].max():.6g} m/s"
            for j in np.flatnonzero(bad.any(axis=0))
        )
        which = f" ({modes})" if modes else ""
        if first is None or first in refine_failed:
            return (
                f"p-k iteration did not converge {where}{which} within {self.max_iterations} iterations "
                f"(tolerance {self.tolerance:g}): no flutter speed is reported; raise max_iterations or relax tolerance"
            ), True
        if rows.size == 0 or sweep.speeds[rows[0]] > first.speed:
            return f"p-k iteration did not converge {where}{which}, all above the flutter speed; those points are flagged in the sweep", False
        return (
            f"p-k iteration did not converge {where}{which}; the flutter point is solved from the flutter "
            "equation at a crossing where its mode converged, so it stands, but a crossing of an unconverged "
            "mode at a lower speed would not be seen; those points are flagged in the sweep"
        ), False


def _crossings(solver: _Solver, sweep: PKSweep, tolerances: Tolerances) -> tuple[list[Crossing], set]:
    """Refined damping sign changes of every mode, and the crossings whose refinement failed.

    Only a sign change between two converged points of the same mode is a crossing; its point is
    solved from the flutter equation (:func:`flutter_point`), else by Brent on the p-k damping.
    """
    lam = sweep.eigenvalues
    unstable = is_unstable(lam, tolerances)
    out: list[Crossing] = []
    failed: set = set()
    n = lam.shape[1]
    ref_y = correlation_vectors(lam, _state_shapes(sweep), sweep.shapes.shape[1], solver.fd.dof_scale)
    for j in range(n):
        for i in np.flatnonzero(unstable[1:, j] != unstable[:-1, j]):
            if not (sweep.converged[i, j] and sweep.converged[i + 1, j]) or sweep.speeds[i] <= 0.0:
                continue
            point = _harmonic_point(solver.fd, sweep, i, j)
            if point is not None:
                speed, frequency, ok = point[0], point[1], True
            else:
                speed, value, ok = _refine(solver, sweep, ref_y, i, j, tolerances)
                frequency = abs(value.imag)
            direction = 1 if unstable[i + 1, j] else -1
            crossing = Crossing(speed, frequency, j, sweep.mode_names[j], direction, "flutter")
            if not ok:
                failed.add(crossing)
            out.append(crossing)
    out.sort(key=lambda c: (c.speed, c.mode))
    return out, failed


def _harmonic_point(fd: FrequencyDomainSystem, sweep: PKSweep, i: int, j: int):
    """:func:`flutter_point` of mode j between grid speeds i and i + 1, if it lies in that interval.

    Started from the linear interpolation of the bracket to sigma = 0. The flutter equation has a
    root for every branch of the k method; one outside the grid interval (widened by one grid step,
    since the sign test has a threshold) or at a reduced frequency outside the bracket's range
    (widened by half of it) is another branch's, and is refused. Returns ``(U, omega)`` or None.
    """
    u0, u1 = float(sweep.speeds[i]), float(sweep.speeds[i + 1])
    l0, l1 = sweep.eigenvalues[i, j], sweep.eigenvalues[i + 1, j]
    k0, k1 = float(sweep.reduced_frequency[i, j]), float(sweep.reduced_frequency[i + 1, j])
    t = float(np.clip(l0.real / (l0.real - l1.real), 0.0, 1.0)) if l0.real != l1.real else 0.5
    point = flutter_point(fd, u0 + t * (u1 - u0), k0 + t * (k1 - k0))
    if point is None:
        return None
    u, k = point
    du = u1 - u0
    k_lo, k_hi = min(k0, k1), max(k0, k1)
    if not (u0 - du <= u <= u1 + du and 0.5 * k_lo <= k <= 1.5 * k_hi):
        return None
    return u, k * u / float(fd.reference_length)


def flutter_matrix(fd: FrequencyDomainSystem, speed: float, k: float, q=None) -> np.ndarray:
    """Harmonic flutter matrix ``F = -omega^2 M + i omega D + K - rho U^2 Q(k) / 2``, omega = k U / b_ref.

    Parameters
    ----------
    fd : FrequencyDomainSystem
    speed : float
        U [m/s].
    k : float
        Reduced frequency [-].
    q : ndarray (n, n), optional
        Q(k), if already evaluated.

    Returns
    -------
    ndarray (n, n) complex
        The p-k matrix at ``s = i omega``, which is singular at a flutter point.
    """
    omega = k * speed / float(fd.reference_length)
    q = np.asarray(fd.aero(np.array([k])))[0] if q is None else q
    return -omega * omega * fd.mass + 1j * omega * fd.damping + fd.stiffness - 0.5 * fd.density * speed * speed * q


def _residual_and_jacobian(fd: FrequencyDomainSystem, speed: float, k: float, left, right):
    """Bordered residual ``r = 1 / (left^H F^-1 right)`` at (U, k) and its derivatives (dr/dU, dr/dk).

    r vanishes exactly where F is singular (for ``left``, ``right`` not orthogonal to its null
    vectors) and is smooth there, unlike det F, whose size depends on every other mode.
    ``dr = r^2 left^H F^-1 dF F^-1 right``; dF/dU is analytic, dF/dk needs dQ/dk by a central
    difference of relative step ``K_STEP``.
    """
    b = float(fd.reference_length)
    h = K_STEP * k
    q = np.asarray(fd.aero(np.array([k - h, k, k + h])))
    f = flutter_matrix(fd, speed, k, q[1])
    omega = k * speed / b
    inertia = -2.0 * omega * fd.mass + 1j * fd.damping
    df_du = (k / b) * inertia - fd.density * speed * q[1]
    df_dk = (speed / b) * inertia - 0.5 * fd.density * speed * speed * (q[2] - q[0]) / (2.0 * h)
    x = np.linalg.solve(f, right)
    w = np.linalg.solve(f.conj().T, left)
    r = 1.0 / np.vdot(left, x)
    return r, r * r * np.vdot(w, df_du @ x), r * r * np.vdot(w, df_dk @ x)


def flutter_point(fd: FrequencyDomainSystem, speed: float, k: float):
    """The flutter point (U, k) nearest ``(speed, k)``: F(U, k) singular, by Newton in two real unknowns.

    The bordering vectors are the singular vectors of the smallest singular value of F at the
    start, which approximate the flutter mode's left and right null vectors. Newton stops when
    both relative steps are below ``8 eps^(1/2)``; the error after that step is of order the
    square of it, i.e. round-off.

    Parameters
    ----------
    fd : FrequencyDomainSystem
    speed : float
        Starting U [m/s].
    k : float
        Starting reduced frequency [-] (positive).

    Returns
    -------
    tuple (U [m/s], k [-]) or None
        None if Newton does not converge within ``NEWTON_LIMIT`` steps or leaves U, k > 0.
    """
    u_svd, _, vh = np.linalg.svd(flutter_matrix(fd, speed, k))
    left, right = u_svd[:, -1], vh[-1].conj()
    stop = 8.0 * np.sqrt(EPS)
    for _ in range(NEWTON_LIMIT):
        if not (speed > 0.0 and k > 0.0 and np.isfinite(speed) and np.isfinite(k)):
            return None
        try:
            r, r_u, r_k = _residual_and_jacobian(fd, speed, k, left, right)
            jac = np.array([[r_u.real, r_k.real], [r_u.imag, r_k.imag]])
            du, dk = np.linalg.solve(jac, [-r.real, -r.imag])
        except np.linalg.LinAlgError:
            return None
        speed, k = speed + du, k + dk
        if abs(du) <= stop * abs(speed) and abs(dk) <= stop * abs(k):
            return (float(speed), float(k)) if speed > 0.0 and k > 0.0 else None
    return None


def _state_shapes(sweep: PKSweep) -> np.ndarray:
    """[q, lambda q] state vectors of the sweep's modes, (N, 2n, m), for the correlation."""
    lam = sweep.eigenvalues[:, None, :]
    return np.concatenate([sweep.shapes, lam * sweep.shapes], axis=1)


def _refine(solver: _Solver, sweep: PKSweep, ref_y: np.ndarray, i: int, j: int, tolerances: Tolerances):
    u0, u1 = float(sweep.speeds[i]), float(sweep.speeds[i + 1])
    l0, l1 = sweep.eigenvalues[i, j], sweep.eigenvalues[i + 1, j]
    y0 = ref_y[i, :, j][None]
    state = {"ok": True}

    def root(u):
        t = (u - u0) / (u1 - u0)
        guess = l0 + t * (l1 - l0)
        lam, _, _, _, conv, _ = solver.solve(u, np.array([guess.imag * solver.b / u]), y0, np.array([guess]))
        state["ok"] &= bool(conv[0])
        return lam[0]

    def sigma(u):
        if u == u0:
            return l0.real
        if u == u1:
            return l1.real
        return root(u).real

    if np.sign(l0.real) == np.sign(l1.real):
        return u1, l1, True
    u = bracketed_root(sigma, u0, u1, tolerances)
    return float(u), root(u), state["ok"]
