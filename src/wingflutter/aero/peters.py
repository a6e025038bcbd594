"""Peters' finite-state induced-flow (inflow) model for a thin aerofoil.

Peters, Karunamoorthy & Cao, "Finite state induced flow models. Part I: two-dimensional thin
airfoil", J. Aircraft 32(2), 1995; Hodges & Pierce, *Introduction to Structural Dynamics and
Aeroelasticity*, 2nd ed., 2011, sec. 5.5.

The wake's induced flow ``lambda_0`` [m/s], uniform over the chord, is approximated from ``N``
inflow states ``lambda = (lambda_1 ... lambda_N)`` [m/s] that obey

    A dlambda/dt + (U/b) lambda = c dw/dt,        lambda_0 = (1/2) b_vec^T lambda,

driven by the three-quarter-chord downwash (plunge ``h`` [m] positive down, pitch ``alpha``
[rad] nose up, elastic axis ``a`` semichords aft of mid-chord, semichord ``b`` [m], airspeed
``U`` [m/s])

    w = dh/dt + U alpha + b (1/2 - a) dalpha/dt                      [m/s],

so that ``dw/dt = d2h/dt2 + U dalpha/dt + b (1/2 - a) d2alpha/dt2``.  The circulatory lift is
``L_c = 2 pi rho U b (w - lambda_0)`` [N/m] and replaces ``2 pi rho U b C(k) w`` of Theodorsen's
theory.  The constant matrices (all dimensionless) are, for ``n, m = 1..N``,

    b_n = (-1)^(n-1) (N+n-1)! / ((N-n-1)! (n!)^2)      for n < N,   b_N = (-1)^(N+1),
    c_n = 2 / n,
    d_n = 1/2 if n = 1 else 0,
    D_nm = 1/(2n) if n = m+1,  -1/(2n) if n = m-1,  0 otherwise,
    A = D + d b^T + c d^T + (1/2) c b^T.

Implied circulation function.  For ``w = w_hat exp(i omega t)`` and ``k = omega b / U`` the
inflow equation gives ``(i k A + I) lambda = i k c w``, hence

    C_N(k) = 1 - lambda_0 / w = 1 - (i k / 2) b^T (i k A + I)^(-1) c.

``C_N(0) = 1`` for every ``N`` (steady lift is exact).  The factor ``i k`` comes from the
inflow equation being driven by ``dw/dt`` rather than ``w``.

Measured accuracy (this implementation against :func:`theodorsen`, 2001-point logarithmic grid
on ``0.02 <= k <= 2``; the same maxima hold on ``1e-4 <= k <= 1e3``):

    N          1      2      3      4      5      6      7      8      9      10     12
    max|err|   0.196  0.144  0.073  0.035  0.037  0.016  0.020  0.0097 0.013  0.0085 0.032
    C_N(inf)   0.600  0.500  0.472  0.513  0.496  0.501  0.4998 0.5000 0.5000 0.5000 0.5000

Even and odd ``N`` each converge monotonically up to ``N = 10``; beyond it the error grows again
(0.032 at ``N = 12``, above 1 at ``N = 16``).  The growth is a property of the truncated
expansion itself, not round-off: a 60-digit evaluation gives the same numbers.  Use
``N <= 10``; ``N = 6`` to 8 is the usual choice.

Round-off: the alternating ``b_n`` reach 4e5 at ``N = 10``, so double-precision evaluation of
``C_N`` loses digits: about 1e-14 at ``N = 6``, 1e-12 at ``N = 8`` and 1e-9 at ``N = 10``
(checked against 50-digit arithmetic), far below the model error above.
"""

from __future__ import annotations

from fractions import Fraction
from math import factorial

import numpy as np

from wingflutter.core.validate import InputError, positive_int
from wingflutter.aero.theodorsen_function import _real_array

__all__ = ["MAX_PETERS_STATES", "check_states", "peters_circulation", "peters_matrices"]

MAX_PETERS_STATES = 10


def check_states(states) -> int:
    """``states`` as a validated inflow-state count N in [1, MAX_PETERS_STATES] (accuracy table above)."""
    n = positive_int("states", states)
    if n > MAX_PETERS_STATES:
        raise InputError(f"states must be at most {MAX_PETERS_STATES} (Peters' expansion diverges beyond), got {states!r}")
    return n


def _b_coefficient(n: int, count: int) -> float:
    """``b_n`` for ``count`` states, evaluated exactly before rounding to float."""
    if n == count:
        return float((-1) ** (count + 1))
    value = Fraction(factorial(count + n - 1), factorial(count - n - 1) * factorial(n) ** 2)
    return float((-1) ** (n - 1) * value)


def peters_matrices(n):
    """Constant matrices of Peters' ``n``-state inflow model.

    Parameters
    ----------
    n : int
        Number of inflow states ``N`` (>= 1).  Accuracy is best for ``N`` up to 10 and
        degrades beyond (see the module notes).

    Returns
    -------
    A : numpy.ndarray, shape (n, n)
        ``A = D + d b^T + c d^T + (1/2) c b^T`` [-].
    b : numpy.ndarray, shape (n,)
        ``b_n = (-1)^(n-1) (N+n-1)!/((N-n-1)! (n!)^2)`` for ``n < N``, ``b_N = (-1)^(N+1)`` [-];
        ``lambda_0 = (1/2) b^T lambda``.
    c : numpy.ndarray, shape (n,)
        ``c_n = 2/n`` [-], the input vector of ``A dlambda/dt + (U/b) lambda = c dw/dt``.
    d : numpy.ndarray, shape (n,)
        ``d_1 = 1/2``, other entries 0 [-].

    References
    ----------
    Peters, Karunamoorthy & Cao, J. Aircraft 32(2), 1995; Hodges & Pierce, 2nd ed., sec. 5.5.
    """
    count = positive_int("n", n)
    index = np.arange(1, count + 1)
    b = np.array([_b_coefficient(int(i), count) for i in index])
    c = 2.0 / index
    d = np.zeros(count)
    d[0] = 0.5
    D = np.diag(1.0 / (2.0 * index[1:]), -1) - np.diag(1.0 / (2.0 * index[:-1]), 1)
    A = D + np.outer(d, b) + np.outer(c, d) + 0.5 * np.outer(c, b)
    return A, b, c, d


def _solve_stack(matrices: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solve ``matrices[j] x_j = rhs`` for a stack of square matrices and one right-hand side."""
    columns = np.broadcast_to(rhs[:, None], (matrices.shape[0], rhs.size, 1))
    return np.linalg.solve(matrices, columns)[..., 0]


def peters_circulation(k, n):
    """Circulation function implied by Peters' ``n``-state model [-].

    ``C_N(k) = 1 - (i k / 2) b^T (i k A + I)^(-1) c`` with ``(A, b, c)`` from
    :func:`peters_matrices`; it tends to Theodorsen's ``C(k)`` as ``N`` grows up to about 10
    (error table in the module notes).

    Parameters
    ----------
    k : array_like of float
        Reduced frequency ``omega b / U`` [-]; ``+-inf`` allowed, NaN refused.
    n : int
        Number of inflow states ``N`` (>= 1).

    Returns
    -------
    numpy.ndarray of complex or complex
        ``C_N(k)``, same shape as ``k``.  ``C_N(0) = 1`` exactly,
        ``C_N(inf) = 1 - (1/2) b^T A^(-1) c`` and ``C_N(-k) = conj(C_N(k))``.
    """
    k = _real_array("k", k)
    A, b, c, _ = peters_matrices(n)
    identity = np.eye(A.shape[0])
    flat = k.ravel()
    out = np.ones(flat.shape, dtype=complex)
    # Two algebraically equal forms, each well conditioned on its side of |k| = 1:
    # ik (ikA + I)^-1 = (A + I/(ik))^-1, which also gives the k = inf limit.
    low = (flat != 0.0) & (np.abs(flat) <= 1.0)
    high = np.abs(flat) > 1.0
    if low.any():
        ik = 1j * flat[low]
        x = _solve_stack(ik[:, None, None] * A + identity, c.astype(complex))
        out[low] = 1.0 - 0.5 * ik * (x @ b)
    if high.any():
        inverse_ik = -1j * (1.0 / flat[high])
        x = _solve_stack(A + inverse_ik[:, None, None] * identity, c.astype(complex))
        out[high] = 1.0 - 0.5 * (x @ b)
    return out.reshape(k.shape)[()]
