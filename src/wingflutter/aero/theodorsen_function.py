"""Theodorsen's circulation function and rational (indicial) approximations of it.

For simple-harmonic motion ``exp(i omega t)`` of a thin aerofoil of semichord ``b`` [m] in an
incompressible stream of speed ``U`` [m/s], the circulatory lift per unit span is

    L_c = 2 pi rho U b C(k) w,        k = omega b / U  [-],

where ``rho`` [kg/m^3] is the air density, ``w`` [m/s] the downwash amplitude at the
three-quarter-chord point and ``C(k)`` [-] Theodorsen's circulation (lift-deficiency) function
(Theodorsen, NACA TR 496, 1935; Bisplinghoff, Ashley & Halfman, *Aeroelasticity*, 1955, ch. 5):

    C(k) = H1(k) / (H1(k) + i H0(k)),

with ``Hn = Hn^(2)`` the Hankel functions of the second kind.  ``C(0) = 1`` (steady flow) and
``C(inf) = 1/2``.

The same lift in the time domain follows from Wagner's indicial function ``phi(s)`` [-], the lift
after a unit step in downwash, with ``s = U t / b`` [-] the distance travelled in semichords:
``C(k) = i k Phi(i k)`` where ``Phi`` is the Laplace transform of ``phi`` in ``s``.  R. T. Jones
(NACA TR 681, 1940) fitted ``phi(s) ~ 1 - 0.165 exp(-0.0455 s) - 0.335 exp(-0.3 s)``, whose
frequency response is a rational function of ``k`` and therefore admits a finite state-space
(lag-state) realisation; see :class:`IndicialApproximation`.

Sign conventions: time dependence ``exp(i omega t)``, so for ``k > 0`` the imaginary part
``G = Im C`` is negative (lift lags the downwash).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import scipy

from wingflutter.core.validate import InputError, finite, positive

__all__ = [
    "JONES",
    "IndicialApproximation",
    "LagStateMatrices",
    "jones",
    "theodorsen",
    "theodorsen_derivative",
]

# Below this |k| the first-order small-k series is exact to double precision (its remainder is
# O(k^2 log^2 k) < 1e-36), and hankel2 returns NaN for subnormal arguments.
_SMALL_K = 1e-20
# Above this |k| the asymptotic series below has a truncation error < 4e-19 (first neglected
# term 689/2048 k^-6), far under double precision; hankel2 itself returns NaN beyond ~1e17.
_LARGE_K = 1e3
# Up to this k the real Bessel functions give C(k) to 1e-15 absolute (see `_hankel_ratio`).
_REAL_BESSEL_K = 30.0
# Coefficients of C(k) ~ sum_j c_j k^-j for k -> inf (derivation in `_large_k_series`).
_ASYMPTOTIC_COEFFICIENTS = (
    0.5,
    -1j / 8.0,
    1.0 / 16.0,
    7j / 128.0,
    -19.0 / 256.0,
    -143j / 1024.0,
)


def _real_array(name: str, value) -> np.ndarray:
    """Return ``value`` as a float array; infinities are allowed, NaN and complex are not."""
    arr = np.asarray(value)
    if np.iscomplexobj(arr):
        raise InputError(f"{name} must be real, got {value!r}")
    try:
        arr = arr.astype(float)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be an array of numbers, got {value!r}") from None
    if np.isnan(arr).any():
        raise InputError(f"{name} must not contain NaN, got {value!r}")
    return arr


def _small_k_series(k: np.ndarray) -> np.ndarray:
    """C(k) for 0 < k << 1.

    With ``H1 ~ k/2 + 2 i / (pi k)`` and ``H0 ~ 1 - (2 i / pi)(ln(k/2) + gamma)`` one gets
    ``i H0 / H1 ~ pi k / 2 - i k (ln(k/2) + gamma)``, hence
    ``C(k) = 1 / (1 + i H0/H1) ~ 1 - pi k / 2 + i k (ln(k/2) + gamma)``.
    """
    return 1.0 - 0.5 * np.pi * k + 1j * k * (np.log(k) - np.log(2.0) + np.euler_gamma)


def _hankel_ratio(k: np.ndarray) -> np.ndarray:
    """C(k) from its definition, for moderate k > 0.

    For real k, :math:`H_n^{(2)}(k) = J_n(k) - i Y_n(k)`. Up to ``_REAL_BESSEL_K`` the real
    Bessel functions of orders 0 and 1 (Cephes) give C to 1e-15 absolute at a seventh of the cost
    of the complex Hankel routine (AMOS), which is used above it, where Cephes' error grows to
    1e-14 at k = 1e3 while G = Im C falls as 1/(8k).
    """
    real = k <= _REAL_BESSEL_K
    out = np.empty(k.shape, complex)
    kr = k[real]
    h1 = scipy.special.j1(kr) - 1j * scipy.special.y1(kr)
    out[real] = h1 / (h1 + 1j * (scipy.special.j0(kr) - 1j * scipy.special.y0(kr)))
    kc = k[~real]
    h1 = scipy.special.hankel2(1, kc)
    out[~real] = h1 / (h1 + 1j * scipy.special.hankel2(0, kc))
    return out


def _large_k_series(k: np.ndarray) -> np.ndarray:
    """C(k) for k >> 1 (also exact at k = inf).

    Hankel's expansion (DLMF 10.17.6) gives
    ``Hn(k) ~ sqrt(2/(pi k)) exp(-i(k - n pi/2 - pi/4)) P_n(k)`` with
    ``P_n(k) = sum_m (-i)^m a_m(n) k^-m`` and
    ``a_m(n) = prod_{j=1..m} (4 n^2 - (2j-1)^2) / (m! 8^m)``.
    The phase factors give ``H1/H0 = i P_1/P_0``, so ``C = P_1 / (P_0 + P_1)``; expanding this
    ratio in ``1/k`` yields
    ``C ~ 1/2 - i/(8k) + 1/(16k^2) + 7i/(128k^3) - 19/(256k^4) - 143i/(1024k^5)``.
    """
    inverse = 1.0 / k
    out = np.zeros(k.shape, dtype=complex)
    for coefficient in reversed(_ASYMPTOTIC_COEFFICIENTS):
        out = out * inverse + coefficient
    return out


def theodorsen(k):
    """Theodorsen's circulation function C(k) [-].

    ``C(k) = F + i G = H1(k) / (H1(k) + i H0(k))``, ``Hn`` Hankel functions of the second kind
    (Theodorsen, NACA TR 496, 1935, eq. for ``C(k)``; Bisplinghoff, Ashley & Halfman, 1955, ch. 5).

    Parameters
    ----------
    k : array_like of float
        Reduced frequency ``k = omega b / U`` [-] (``omega`` [rad/s], ``b`` semichord [m],
        ``U`` airspeed [m/s]).  Any real value including ``+-inf``; NaN and complex values are
        refused.

    Returns
    -------
    numpy.ndarray of complex or complex
        ``C(k)`` [-], same shape as ``k``.

    Notes
    -----
    * ``k = 0`` gives exactly 1 and ``k = +-inf`` exactly 1/2.
    * ``0 < |k| < 1e-20`` uses ``C ~ 1 - pi k/2 + i k (ln(k/2) + gamma)`` (``gamma`` Euler's
      constant); ``|k| >= 1e3`` uses the asymptotic series
      ``C ~ 1/2 - i/(8k) + 1/(16k^2) + 7i/(128k^3) - 19/(256k^4) - 143i/(1024k^5)``, derived from
      Hankel's expansion; everything in between uses ``scipy.special.hankel2``.  Each branch is
      accurate to double precision where it is used, so ``C`` is continuous across the switches.
    * Negative ``k``: ``C(-k) = conj(C(k))``.  This is the frequency response of a real,
      causal system at negative frequency, which is what a Fourier analysis over both signs of
      ``omega`` needs.  (It is *not* the analytic continuation of the Hankel ratio across its
      branch cut on the negative real axis.)
    """
    k = _real_array("k", k)
    magnitude = np.abs(k)
    out = np.ones(k.shape, dtype=complex)
    small = (magnitude > 0.0) & (magnitude < _SMALL_K)
    large = magnitude >= _LARGE_K
    moderate = (magnitude >= _SMALL_K) & ~large
    out[small] = _small_k_series(magnitude[small])
    out[moderate] = _hankel_ratio(magnitude[moderate])
    out[large] = _large_k_series(magnitude[large])
    out = np.where(k < 0.0, np.conj(out), out)
    return out[()]


def theodorsen_derivative(k, c=None):
    """dC/dk [-] of Theodorsen's function, from C(k) itself.

    With :math:`\\rho = iH_0/H_1`, :math:`C = 1/(1 + \\rho)` and the recurrences
    :math:`H_0' = -H_1`, :math:`H_1' = H_0 - H_1/k` (DLMF 10.6.2), :math:`\\rho' = -i + i\\rho^2 + \\rho/k`,
    so that

    .. math::

        \\frac{dC}{dk} = -\\rho' C^2 = i(2C - 1) - \\frac{C(1 - C)}{k}.

    Parameters
    ----------
    k : array_like of float
        Reduced frequency [-], k > 0.
    c : array_like of complex, optional
        :func:`theodorsen` at ``k``, if already evaluated.

    Returns
    -------
    numpy.ndarray of complex or complex
        Same shape as ``k``. For k >> 1 the two terms cancel to :math:`i/(8k^2)`, with an absolute
        error of about eps / k.
    """
    k = _real_array("k", k)
    c = theodorsen(k) if c is None else np.asarray(c, dtype=complex)
    return (1j * (2.0 * c - 1.0) - c * (1.0 - c) / k)[()]


class LagStateMatrices(NamedTuple):
    """State-space realisation of an :class:`IndicialApproximation` in the time ``s = U t / b``.

    ``dz/ds = state @ z + input * w``, ``L_c / (2 pi rho U b) = output @ z + feedthrough * w``.

    Attributes
    ----------
    state : numpy.ndarray, shape (n, n)
        ``diag(-b_1, ..., -b_n)`` [-].
    input : numpy.ndarray, shape (n,)
        All ones [-].
    output : numpy.ndarray, shape (n,)
        ``A_i b_i`` [-].
    feedthrough : float
        ``phi(0) = a0 - sum A_i`` [-].
    """

    state: np.ndarray
    input: np.ndarray
    output: np.ndarray
    feedthrough: float


def _as_tuple(name: str, values) -> tuple[float, ...]:
    try:
        items = tuple(values)
    except TypeError:
        raise InputError(f"{name} must be a sequence of numbers, got {values!r}") from None
    return items


@dataclass(frozen=True, kw_only=True)
class IndicialApproximation:
    """Exponential approximation of Wagner's function and its rational C(k).

    ``phi(s) = a0 - sum_i A_i exp(-b_i s)`` for ``s >= 0`` (``phi = 0`` for ``s < 0``), with
    ``s = U t / b`` [-].  Its frequency response (``C(k) = i k Phi(i k)``, ``Phi`` the Laplace
    transform of ``phi``) is

        C(k) = a0 - sum_i A_i i k / (i k + b_i) = a0 - sum_i A_i / (1 - i b_i / k).

    The defaults are R. T. Jones's fit (NACA TR 681, 1940): ``a0 = 1``,
    ``A = (0.165, 0.335)``, ``b = (0.0455, 0.3)``.

    Parameters
    ----------
    a0 : float
        Steady value ``phi(inf) = C(0)`` [-].
    coefficients : tuple of float
        ``A_i`` [-].
    exponents : tuple of float
        ``b_i`` [-], each > 0 so that every lag term decays.
    """

    a0: float = 1.0
    coefficients: tuple[float, ...] = (0.165, 0.335)
    exponents: tuple[float, ...] = (0.0455, 0.3)

    def __post_init__(self) -> None:
        coefficients = _as_tuple("coefficients", self.coefficients)
        exponents = _as_tuple("exponents", self.exponents)
        if len(coefficients) != len(exponents):
            raise InputError(
                "coefficients and exponents must have the same length, got "
                f"coefficients={self.coefficients!r} and exponents={self.exponents!r}"
            )
        object.__setattr__(self, "a0", finite("a0", self.a0))
        object.__setattr__(
            self,
            "coefficients",
            tuple(finite(f"coefficients[{i}]", c) for i, c in enumerate(coefficients)),
        )
        object.__setattr__(
            self,
            "exponents",
            tuple(positive(f"exponents[{i}]", b) for i, b in enumerate(exponents)),
        )

    @property
    def initial_value(self) -> float:
        """``phi(0) = C(inf) = a0 - sum A_i`` [-]."""
        return self.a0 - sum(self.coefficients)

    def circulation(self, k):
        """Approximate circulation function ``C(k) = a0 - sum_i A_i / (1 - i b_i / k)`` [-].

        Parameters
        ----------
        k : array_like of float
            Reduced frequency ``omega b / U`` [-]; ``+-inf`` allowed, NaN refused.

        Returns
        -------
        numpy.ndarray of complex or complex
            ``C(k)``, same shape as ``k``; ``C(0) = a0`` exactly, ``C(+-inf) = phi(0)``, and
            ``C(-k) = conj(C(k))`` as for :func:`theodorsen`.
        """
        k = _real_array("k", k)
        zero = k == 0.0
        inverse = 1.0 / np.where(zero, 1.0, k)
        lag = np.zeros(k.shape, dtype=complex)
        for coefficient, exponent in zip(self.coefficients, self.exponents):
            lag += coefficient / (1.0 - 1j * exponent * inverse)
        out = np.where(zero, complex(self.a0), self.a0 - lag)
        return out[()]

    def wagner(self, s):
        """Indicial lift ``phi(s) = a0 - sum_i A_i exp(-b_i s)`` [-].

        Parameters
        ----------
        s : array_like of float
            Distance travelled since the step, in semichords, ``s = U t / b`` [-].  ``phi = 0``
            for ``s < 0`` (no lift before the step); ``s = inf`` gives ``a0``.

        Returns
        -------
        numpy.ndarray of float or float
            ``phi(s)``, same shape as ``s``.
        """
        s = _real_array("s", s)
        after = np.maximum(s, 0.0)
        lag = np.zeros(s.shape)
        for coefficient, exponent in zip(self.coefficients, self.exponents):
            lag += coefficient * np.exp(-exponent * after)
        out = np.where(s < 0.0, 0.0, self.a0 - lag)
        return out[()]

    def lag_state_matrices(self) -> LagStateMatrices:
        """Lag-state realisation of the circulatory lift.

        Writing ``C(k) = phi(0) + sum_i A_i b_i / (i k + b_i)`` (partial fractions of
        :meth:`circulation`) and introducing one state per pole, the circulatory lift per unit
        span due to the three-quarter-chord downwash ``w(t)`` [m/s] is, in ``s = U t / b`` [-],

            dz_i/ds = -b_i z_i + w,
            L_c = 2 pi rho U b [phi(0) w + sum_i A_i b_i z_i],

        with ``z_i`` [m/s].  In physical time ``t`` [s] with states ``y_i = (b/U) z_i`` [m]
        this reads ``dy_i/dt = -b_i (U/b) y_i + w`` and
        ``L_c = 2 pi rho U b [phi(0) w + (U/b) sum_i A_i b_i y_i]``.  For ``w = exp(i k s)`` the
        steady-state response is ``z_i = w / (i k + b_i)``, which reproduces
        ``L_c = 2 pi rho U b C(k) w`` exactly; for a unit step in ``w`` it reproduces
        ``phi(s)``.

        Returns
        -------
        LagStateMatrices
            ``(state, input, output, feedthrough)`` =
            ``(diag(-b_i), ones, A_i b_i, phi(0))``, all dimensionless.
        """
        exponents = np.array(self.exponents, dtype=float)
        coefficients = np.array(self.coefficients, dtype=float)
        return LagStateMatrices(
            state=np.diag(-exponents),
            input=np.ones_like(exponents),
            output=coefficients * exponents,
            feedthrough=self.initial_value,
        )


JONES = IndicialApproximation()
"""R. T. Jones's two-lag approximation (NACA TR 681, 1940)."""


def jones(k):
    """R. T. Jones's approximation ``C(k) ~ 1 - 0.165/(1 - 0.0455 i/k) - 0.335/(1 - 0.3 i/k)`` [-].

    Parameters
    ----------
    k : array_like of float
        Reduced frequency ``omega b / U`` [-]; ``+-inf`` allowed, NaN refused.

    Returns
    -------
    numpy.ndarray of complex or complex
        Same shape as ``k``; ``jones(0) = 1`` exactly and ``jones(inf) = 0.5``.

    Notes
    -----
    Against :func:`theodorsen` on a dense logarithmic grid ``1e-4 <= k <= 1e3`` the largest
    error ``|jones(k) - C(k)|`` is 0.0145, at ``k = 0.41``.
    """
    return JONES.circulation(k)
