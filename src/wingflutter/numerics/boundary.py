"""Exact stability boundaries of polynomial aeroelastic systems, without a speed grid.

Three closed routes, all exact to round-off:

**Divergence.** A real eigenvalue crosses zero where :math:`\\det A(U) = 0`, the quadratic
eigenvalue problem :math:`(A_0 + U A_1 + U^2 A_2)v = 0` in :math:`U`, solved by companion
linearisation as one generalised eigenvalue problem.

**Flutter, two-degree-of-freedom second-order systems (Routh-Hurwitz).** The closed form of
:mod:`wingflutter.numerics.hurwitz`, the one kernel shared with the batch solver: the Hurwitz
determinant of the characteristic quartic is :math:`U^2 P(U^2)` with P quadratic.

**Flutter, any damped polynomial system (bialternate sum).** :math:`A(U)` has a pair
:math:`\\pm i\\omega` exactly where the Kronecker sum :math:`A\\oplus A = A\\otimes I + I\\otimes A`,
whose eigenvalues are all sums :math:`\\lambda_i + \\lambda_j`, is singular. It is again
quadratic in U, so the candidate speeds are the real eigenvalues of one linearised problem
(Guckenheimer, Myers & Sturmfels, SIAM J. Numer. Anal. 34, 1997). Each candidate is checked for
a pair on the imaginary axis with :math:`\\omega > 0`.

**Reduced time makes it linear and low-rank.** In the reduced time :math:`\\tau = U t` [m] and
with the rates scaled to :math:`q' = \\dot q / U` (lag states of the finite-state models keep
their units), every aerodynamic term is speed-independent and the structural stiffness carries
:math:`\\theta = 1/U^2` [s^2/m^2]:

.. math::

    x' = B(\\theta) x, \\qquad B(\\theta) = \\frac{1}{U} T^{-1} A(U) T = B_0 + \\theta B_2,

with :math:`T = \\mathrm{diag}(U^{e_i})` (:func:`reduced_time_form` finds the exponents from the
sparsity of :math:`A_0, A_1, A_2`). The eigenvalues are :math:`p = \\lambda / U`, with the sign of
the real part kept, so the Hopf points are the real positive roots of the *linear* pencil
:math:`2B_0 \\odot I + \\theta\\, 2B_2 \\odot I`, of size n(n-1)/2 rather than the companion
n(n-1). :math:`B_2 = -M^{-1}K` lives in the n_dof rate rows only, so its bialternate sum has
nonzero rows only for the index pairs touching them (123 of 276 for 24 states). With a shift
:math:`\\theta_s` and :math:`C_s = C_0 + \\theta_s C_2`, the roots are
:math:`\\theta = \\theta_s - 1/\\mu` for the eigenvalues :math:`\\mu` of the small matrix
:math:`D C_s^{-1} E` (D the nonzero rows of :math:`C_2`, E the matching unit columns), because
every null vector of the pencil satisfies :math:`w = -(\\theta - \\theta_s) D C_s^{-1} E w`
with :math:`w = D v`.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import scipy.linalg
from scipy.optimize import brentq

from wingflutter.core.state_space import PolynomialSystem, SecondOrderForm
from wingflutter.numerics.hurwitz import (  # noqa: F401 (the 2-DOF boundary is re-exported here)
    first_flutter_speed_2dof, flutter_crossings_2dof, hurwitz_quadratic, quadratic_roots,
)

ROOT_IMAG_TOL = 1e-7
# Below this reciprocal condition number the reduced-time pencil's roots are noise (Peters strip
# theory with 10 inflow states reaches 3e-17); systems up to MAX_COMPANION_STATES then use the
# quadratic route, larger ones have no exact boundary.
MIN_RCOND = 1e-15
MAX_COMPANION_STATES = 30


@dataclass(frozen=True)
class BoundaryPoint:
    """A speed at which a stability boundary is crossed.

    Attributes
    ----------
    speed : float
        U [m/s].
    frequency : float
        omega [rad/s] of the neutral pair (0 for divergence).
    kind : str
        ``"flutter"`` or ``"divergence"``.
    direction : int
        +1 if the system loses stability with increasing speed there, -1 if it regains it,
        0 if the crossing leaves the stability unchanged (touching).
    """

    speed: float
    frequency: float
    kind: str
    direction: int


def polynomial_eigenvalues(p0, p1, p2) -> np.ndarray:
    """Finite eigenvalues U of ``(p0 + U p1 + U^2 p2) v = 0`` (companion linearisation)."""
    n = p0.shape[0]
    eye, zero = np.eye(n), np.zeros((n, n))
    lhs = np.block([[zero, eye], [-p0, -p1]])
    rhs = np.block([[eye, zero], [zero, p2]])
    values = scipy.linalg.eigvals(lhs, rhs)
    return values[np.isfinite(values)]


def _positive_real(values, scale: float = 1.0, zero: float | None = None) -> np.ndarray:
    values = np.asarray(values)
    keep = (np.abs(values.imag) <= ROOT_IMAG_TOL * np.maximum(np.abs(values), scale)) & (values.real > 0.0)
    real = np.sort(values.real[keep])
    if real.size == 0:
        return real
    top = real[-1] if zero is None else zero
    real = real[real > 1e-9 * top]
    if real.size == 0:
        return real
    distinct = np.concatenate([[True], np.diff(real) > 1e-9 * np.maximum(real[1:], 1e-300)])
    return real[distinct]


def divergence_speeds(system: PolynomialSystem) -> np.ndarray:
    """All positive speeds U [m/s] at which det A(U) = 0 (static divergence), ascending."""
    form = system.second_order
    if form is not None:
        return _positive_real(polynomial_eigenvalues(form.stiffness, np.zeros_like(form.stiffness), form.aero_stiffness))
    return _positive_real(polynomial_eigenvalues(system.a0, system.a1, system.a2))


def hurwitz_flutter_speeds(form: SecondOrderForm) -> list[tuple[float, float]]:
    """Speeds U [m/s] and frequencies omega [rad/s] where a 2-DOF system has a neutral pair, ascending.

    The crossings of :func:`~wingflutter.numerics.hurwitz.flutter_crossings_2dof`, touching points
    included.
    """
    return [(u, w) for u, w, _ in flutter_crossings_2dof(form)]


def kronecker_flutter_speeds(system: PolynomialSystem, *, tol: float = 1e-6, reduced: bool = True) -> list[tuple[float, float]]:
    """Speeds U [m/s] and frequencies omega [rad/s] where A(U) has a pair +-i omega, omega > 0.

    Uses the bialternate sum (the Kronecker sum restricted to pairs i < j, so every pair appears
    once and each boundary is a simple root), exact for damped systems. For undamped systems every speed below
    flutter has imaginary pairs and the route does not apply (use :func:`hurwitz_flutter_speeds`).
    ``reduced=False`` forces the quadratic problem in U instead of the reduced-time pencil (for
    comparison; both are exact).
    """
    out = []
    candidates, window = _hopf_candidates(system, reduced=reduced)
    for u in candidates:
        found = _polished_hopf(system, float(u), tol, window)
        if found is not None:
            out.append(found)
    return out


def _polished_hopf(system: PolynomialSystem, u: float, tol: float, window: float = 1e-3) -> tuple[float, float] | None:
    """A candidate speed u [m/s] refined to its Hopf point (U [m/s], omega [rad/s]), or None.

    The real part of the eigenvalue nearest the candidate's most neutral pair is driven to zero
    by secant steps, or else bracketed within a relative 1e-8 up to ``window`` of u and its sign
    change solved by Brent's method, to round-off: an ill-conditioned pencil leaves its roots off
    (1e-5 for Peters' inflow model with 10 states, 3e-3 for a Peters strip wing with 8). A
    candidate whose pair does not cross within the window is kept only if it is
    neutral to ``tol`` against the aerodynamic rates of the structural rows at u (a touching
    boundary); that scale, not |lambda|, rejects the round-off roots near U = 0, where every
    branch is close to its undamped still-air value.
    """
    lam = np.linalg.eigvals(system.matrix(u))
    target = _zero_sum_pair(lam, tol)
    if target is None:
        return None
    scale = max(float(np.max(np.abs(lam))), 1e-300)
    n = system.n_dof
    rates = (u * system.a1 + u * u * system.a2)[n:2 * n, :2 * n]
    aero = max(float(np.linalg.norm(rates)), 1e-300)

    def nearest(x):
        values = np.linalg.eigvals(system.matrix(x))
        return complex(values[np.argmin(np.abs(values - target))])

    if abs(target.real) <= 1e-12 * aero:
        return u, target.imag
    # Secant steps first (two or three eigenvalue solves for a simple crossing), Brent's
    # bracketing only if they do not settle.
    x0, s0, x1 = u, target.real, u * (1.0 + 1e-7)
    for _ in range(6):
        value = nearest(x1)
        if abs(x1 - u) > window * u:
            break
        if abs(value.real) <= 1e-14 * scale or abs(x1 - x0) <= 1e-13 * u:
            return float(x1), value.imag
        if value.real == s0:
            break
        x0, s0, x1 = x1, value.real, x1 - value.real * (x1 - x0) / (value.real - s0)
    for delta in [d for d in (1e-8, 1e-6, 1e-4, 1e-3, 1e-2, 3e-2, 1e-1) if d <= window]:
        lo, hi = u * (1.0 - delta), u * (1.0 + delta)
        s_lo, s_hi = nearest(lo).real, nearest(hi).real
        if s_lo * s_hi <= 0.0:
            root = brentq(lambda x: nearest(x).real, lo, hi, xtol=4 * np.finfo(float).eps * u, rtol=4 * np.finfo(float).eps)
            return float(root), nearest(root).imag
    return (u, target.imag) if abs(target.real) <= tol * aero else None


def _zero_sum_pair(lam: np.ndarray, tol: float) -> complex | None:
    """The upper member of the pair of ``lam`` [1/s] closest to summing to zero, if it is a
    complex-conjugate pair (a Hopf point), else None.

    Pairs a + ib, -a - ib or r, -r also make the bialternate sum singular; they occur only where
    one eigenvalue is already unstable and mark no boundary.
    """
    scale = max(float(np.max(np.abs(lam))), 1e-300)
    sums = np.abs(lam[:, None] + lam[None, :])
    np.fill_diagonal(sums, np.inf)
    i, j = np.unravel_index(np.argmin(sums), sums.shape)
    if abs(lam[i].imag) <= tol * scale:
        return None
    mirror = np.abs(lam - np.conj(lam[i]))
    mirror[i] = np.inf
    if int(np.argmin(mirror)) != j:
        return None
    return complex(lam[i] if lam[i].imag > 0.0 else lam[j])


def _hopf_candidates(system: PolynomialSystem, *, reduced: bool = True) -> tuple[np.ndarray, float]:
    """Positive speeds U [m/s] at which two eigenvalues of A(U) sum to zero, ascending, and the
    relative window around them in which to polish them.

    The reduced-time pencil of the module docstring where the system has that form and the
    shifted matrix is regular; otherwise the quadratic bialternate problem in U. The window is
    1e-3, or 0.1 where the shifted pencil's reciprocal condition number is below 1e-10.

    Raises
    ------
    ValueError
        If the pencil is numerically singular (reciprocal condition below ``MIN_RCOND``) and the
        system is too large for the quadratic route.
    """
    # Round-off zeros are judged against the speed sqrt(|A0|/|A2|) at which the terms balance, not
    # against the largest root: a singular A2 gives near-infinite roots that would hide real ones.
    balance = np.sqrt(np.linalg.norm(system.a0) / max(np.linalg.norm(system.a2), 1e-300))
    form = reduced_time_form(system) if reduced else None
    if form is not None:
        b0, b2 = form
        shift = balance**-2
        # Diagonal balancing (a similarity, so the pair sums are kept) conditions the pencil:
        # 1e9 -> 3e2 for the Jones strip wing.
        _, (d, _) = scipy.linalg.matrix_balance(b0 + shift * b2, permute=False, separate=True)
        similarity = d[None, :] / d[:, None]
        found = _reduced_hopf_roots(b0 * similarity, b2 * similarity, shift=shift)
        if found is not None and found[1] < MIN_RCOND and system.n_states > MAX_COMPANION_STATES:
            raise ValueError(
                f"exact flutter boundary not available: the bialternate pencil of this {system.n_states}-state system is "
                f"numerically singular (reciprocal condition {found[1]:.1e}); use the sweep"
            )
        if found is not None and found[1] >= MIN_RCOND:
            theta, rcond = found
            keep = (np.abs(theta.imag) <= ROOT_IMAG_TOL * np.abs(theta)) & (theta.real > 0.0)
            return _positive_real(1.0 / np.sqrt(theta.real[keep]), zero=balance), 1e-3 if rcond >= 1e-10 else 0.1
    ksum = bialternate_sum
    return _positive_real(polynomial_eigenvalues(ksum(system.a0), ksum(system.a1), ksum(system.a2)), zero=balance), 1e-3


def reduced_time_form(system: PolynomialSystem) -> tuple[np.ndarray, np.ndarray] | None:
    """(B0, B2) with :math:`T^{-1}A(U)T/U = B_0 + B_2/U^2`, or None if A(U) has no such form.

    The state scaling is :math:`T = \\mathrm{diag}(U^{e_i})` with e = 0 for the coordinates, 1 for
    their rates and one common exponent (0 or 1) for the lag states; entry (i, j) of
    :math:`A_k` then carries :math:`U^{k - 1 + e_j - e_i}`, which must be :math:`U^0` or
    :math:`U^{-2}`. Every model of wingflutter without structural damping has this form: the
    aerodynamic terms scale with the dynamic pressure and the lag poles with U/b.

    Returns
    -------
    b0 : ndarray (n, n)
        Reduced-time matrix at infinite speed [1/m].
    b2 : ndarray (n, n)
        Its structural-stiffness part, per :math:`1/U^2` [m/s^2].
    """
    n, n_dof = system.n_states, system.n_dof
    for lag_exponent in (0, 1):
        e = np.full(n, lag_exponent)
        e[:n_dof], e[n_dof:2 * n_dof] = 0, 1
        b0, b2 = np.zeros((n, n)), np.zeros((n, n))
        for k, a in enumerate((system.a0, system.a1, system.a2)):
            power = 1 + e[:, None] - e[None, :] - k
            nonzero = a != 0.0
            if np.any(nonzero & (power != 0) & (power != 2)):
                break
            b0 += np.where(nonzero & (power == 0), a, 0.0)
            b2 += np.where(nonzero & (power == 2), a, 0.0)
        else:
            return b0, b2
    return None


def _reduced_hopf_roots(b0: np.ndarray, b2: np.ndarray, *, shift: float) -> tuple[np.ndarray, float] | None:
    """All finite roots theta [s^2/m^2] of det(2B0 (.) I + theta 2B2 (.) I) = 0 (module docstring),
    and the reciprocal condition number (1-norm) of the shifted matrix C_s.

    Two shifts are tried (a root sitting exactly on the first makes C_s singular); None if the
    pencil is singular at both, as for a free plunge whose zero pair sums to zero at every speed.
    """
    c0, c2 = bialternate_sum(b0), bialternate_sum(b2)
    rows = np.flatnonzero(np.any(c2 != 0.0, axis=1))
    if rows.size == 0:
        return np.empty(0, dtype=complex)
    unit = np.zeros((c0.shape[0], rows.size))
    unit[rows, np.arange(rows.size)] = 1.0
    for theta_s in (shift, -0.5 * shift):
        shifted = c0 + theta_s * c2
        with warnings.catch_warnings():
            # A singular factor is detected from the pivots below; its warning is no news.
            warnings.simplefilter("ignore", scipy.linalg.LinAlgWarning)
            lu, piv = scipy.linalg.lu_factor(shifted, check_finite=False)
        pivots = np.abs(np.diag(lu))
        if pivots.min() <= 1e-12 * pivots.max():
            continue
        mu = np.linalg.eigvals(c2[rows] @ scipy.linalg.lu_solve((lu, piv), unit, check_finite=False))
        # mu = 0 are the roots at theta = infinity (U = 0): the rank of C_2 is below its row count.
        mu = mu[np.abs(mu) > 1e-13 * max(float(np.max(np.abs(mu))), 1e-300)]
        rcond, _ = scipy.linalg.lapack.dgecon(lu, np.linalg.norm(shifted, 1), norm="1")
        return theta_s - 1.0 / mu, float(rcond)
    return None


def bialternate_sum(a: np.ndarray) -> np.ndarray:
    """The bialternate sum :math:`2A \\odot I` of an (n, n) matrix, of size n(n-1)/2.

    Its eigenvalues are the pairwise sums :math:`\\lambda_i + \\lambda_j`, i < j (Stephanos 1900;
    Govaerts, *Numerical Methods for Bifurcations of Dynamical Equilibria*, SIAM 2000, sec. 4.4).
    Rows and columns are the index pairs (p, q) with p > q; the entry of row (p, q) and column (r, s) is
    :math:`a_{pp} + a_{qq}` if (r, s) = (p, q), :math:`a_{pr}` if s = q and r != p,
    :math:`a_{qs}` if r = p and s != q, :math:`-a_{ps}` if r = q, :math:`-a_{qr}` if s = p, else 0.
    It is linear in A, so a polynomial system keeps its polynomial form.
    """
    a = np.asarray(a)
    n = a.shape[0]
    p, q = np.tril_indices(n, -1)
    m = p.size
    index = -np.ones((n, n), dtype=np.intp)
    index[p, q] = np.arange(m)
    out = np.zeros((m, m), dtype=a.dtype)
    rows = np.arange(m)
    out[rows, rows] = a[p, p] + a[q, q]
    for k in range(n):
        # column (k, q) for the row (p, q): s = q, r = k != p, needs k > q
        valid = (k > q) & (k != p)
        out[rows[valid], index[k, q[valid]]] += a[p[valid], k]
        # column (p, k): r = p, s = k != q, needs k < p
        valid = (k < p) & (k != q)
        out[rows[valid], index[p[valid], k]] += a[q[valid], k]
        # column (q, k): r = q, needs k < q
        valid = k < q
        out[rows[valid], index[q[valid], k]] -= a[p[valid], k]
        # column (k, p): s = p, needs k > p
        valid = k > p
        out[rows[valid], index[k, p[valid]]] -= a[q[valid], k]
    return out


def exact_boundary(system: PolynomialSystem) -> list[BoundaryPoint]:
    """Every flutter and divergence crossing of ``system`` at U > 0, ascending, with direction.

    The direction of each crossing is read from the sign of the largest real part just below and
    just above it (relative offset 1e-6).
    """
    form = system.second_order
    if form is not None and form.mass.shape == (2, 2):
        flutter = hurwitz_flutter_speeds(form)
    elif system.undamped:
        raise ValueError("exact flutter boundary of undamped systems with more than 2 DOF is not available; use the sweep")
    else:
        flutter = kronecker_flutter_speeds(system)
    points = [(u, w, "flutter") for u, w in flutter] + [(u, 0.0, "divergence") for u in divergence_speeds(system)]
    points.sort()
    return [BoundaryPoint(speed=u, frequency=w, kind=kind, direction=_direction(system, u, kind)) for u, w, kind in points]


def _growth(system: PolynomialSystem, u: float, kind: str) -> float:
    lam = np.linalg.eigvals(system.matrix(u))
    scale = max(float(np.max(np.abs(lam))), 1e-300)
    pick = np.abs(lam.imag) > 1e-9 * scale if kind == "flutter" else np.abs(lam.imag) <= 1e-9 * scale
    sel = lam.real[pick]
    return float(np.max(sel)) / scale if sel.size else -np.inf


def _direction(system: PolynomialSystem, u: float, kind: str) -> int:
    eps = 1e-6 * u
    tol = 1e-10
    below = _growth(system, u - eps, kind) > tol
    above = _growth(system, u + eps, kind) > tol
    return int(above) - int(below)


def _quadratic_roots(p0: float, p1: float, p2: float) -> list[float]:
    """Real non-negative roots of p0 + p1 x + p2 x^2, ascending (:func:`~wingflutter.numerics.hurwitz.quadratic_roots`)."""
    roots, _ = quadratic_roots(p0, p1, p2)
    return sorted(float(x) for x in roots if x >= 0.0)
