"""The exact flutter boundary of two-degree-of-freedom second-order systems, for arrays of designs.

One kernel serves the per-design analysis (:func:`first_flutter_speed_2dof`) and the batch solver
(:mod:`wingflutter.campaign.batch`); every function broadcasts over leading axes of designs, so
one design is an array of shape ``()``. One design's values are kept numpy scalars (operators,
attributes and the small helpers :func:`_where`, :func:`_sign`, :func:`_sqrt`, :func:`_fmin` ...
rather than numpy functions that return 0-d arrays), whose arithmetic costs a fraction of 0-d
array arithmetic; arrays of designs run the same lines. Each helper's scalar path gives numpy's
value to the bit (``tests/numerics/test_hurwitz.py``), and numpy's floating-point flags are set
to "ignore" once per call where a division may meet a zero.

**The quartic.** :math:`\\det(M s^2 + U C s + K + U^2 K_a) = a_4 s^4 + U a_3 s^3 + (b_0 + b_2 W)s^2
+ U(c_1 + c_3 W)s + d_0 + d_2 W + d_4 W^2` with :math:`W = U^2` [m^2/s^2] (:class:`Quartic`):

.. math::

    a_4 = |M|,\\; a_3 = D(M, C),\\; b_0 = D(M, K),\\; b_2 = D(M, K_a) + |C|,\\;
    c_1 = D(C, K),\\; c_3 = D(C, K_a),\\; d_0 = |K|,\\; d_2 = D(K, K_a),\\; d_4 = |K_a|,

with the mixed determinant :math:`D(X, Y) = x_{11}y_{22} + x_{22}y_{11} - x_{12}y_{21} - x_{21}y_{12}`.

**The boundary.** A pair :math:`\\pm i\\omega` lies on the imaginary axis where the Hurwitz
determinant :math:`\\Delta_3 = a_3a_2a_1 - a_4a_1^2 - a_3^2a_0` vanishes, and
:math:`\\Delta_3 = U^2 P(W)` with P a *quadratic* in W (:func:`boundary_quadratic`), so every
boundary speed is a closed-form square root, at :math:`\\omega^2 = (c_1 + c_3 W)/a_3`. An even
quartic (:math:`a_3 = c_1 = c_3 = 0`: no damping, or damping that cancels identically) has
:math:`\\Delta_3 \\equiv 0`; its boundary is where the two roots :math:`s^2` of the biquadratic
coalesce, the zero of the discriminant :math:`P(W) = a_2^2 - 4a_4a_0`, at
:math:`\\omega^2 = a_2/(2a_4)`.

**Direction, per branch.** Orlando's formula :math:`\\Delta_3 = a_4^3\\prod_{i<j}(\\lambda_i+\\lambda_j)`
factors, at a crossing pair :math:`\\lambda_{1,2} = \\sigma \\pm i\\omega`, into
:math:`2\\sigma\\,(\\lambda_3+\\lambda_4)` times a positive number, and
:math:`\\lambda_3 + \\lambda_4 = -U a_3/a_4` there. So the crossing branch destabilises
(:math:`d\\sigma/dU > 0`) exactly where :math:`P'(W)\\,a_3 < 0`, whatever the other pair does (it
may be stable, unstable or real past divergence). At a root of the quadratic
:math:`P'(W) = \\pm\\sqrt{p_1^2 - 4p_2p_0}`, with the sign fixed by which root it is
(:func:`quadratic_roots`), so no round-off decides the direction; a double root (the discriminant
cancels) only touches the boundary. For the even quartic the flutter onset is where the
discriminant turns negative (:math:`P'(W) < 0`).

**Instability from** :math:`U \\to 0^+`: the Routh-Hurwitz conditions on the leading terms,
:math:`a_3 > 0`, :math:`c_1 > 0` and :math:`P(0^+) > 0` (the first nonzero coefficient of P),
fail (:func:`unstable_from_zero`). The growing branch is the in-vacuo mode with the largest
first-order growth rate :math:`\\sigma'(0) = -\\phi^T C\\phi/(2\\phi^T M\\phi)` [1/m]; its frequency is
its still-air value (:func:`growing_mode_at_rest`).

**Numerical care.** Every coefficient is a short sum of products that cancels exactly in exact
arithmetic at a repeated in-vacuo frequency or a symmetric layout (e.g. :math:`a_3` for
:math:`r^2 = 1/4`, :math:`a = 0`); :func:`cancelled` returns exactly zero where the sum is below
the round-off of its terms, so that no round-off sign decides "unstable from U -> 0+" or a
flutter root at :math:`U \\sim 10^{-8} b\\omega_\\alpha`. Before any product is formed,
:func:`normalised` scales coordinates, time and speed by powers of two, which is exact in binary
floating point: the scaled problem has the same roots to the last bit, and its products neither
overflow nor underflow for any representable section. Quadratics are solved with the
cancellation-free formula :math:`t = -(p_1 + \\mathrm{sign}(p_1)\\sqrt{p_1^2-4p_2p_0})/2`, roots
:math:`t/p_2` and :math:`p_0/t`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wingflutter.core.state_space import SecondOrderForm, second_order_matrices
from wingflutter.core.validate import InputError

# Each coefficient is a sum of at most six products of up to six rounded factors, whose entries
# carry a few ulps from their assembly: the sum of a cancellation is at most a few hundred eps of
# the sum of the magnitudes. 4096 eps (9e-13) is an order of magnitude above that and many orders
# below a physical cancellation (the nearest physical one, a coefficient of a section a relative
# 1e-9 away from a symmetric layout, is 1e-9 of its terms).
CANCELLATION = 4096 * np.finfo(float).eps

# The kernel's constants as numpy scalars, so that a value :func:`_where` picks for one design keeps
# numpy's floating-point semantics (a division by zero gives inf, not an exception).
_ZERO, _ONE, _MINUS_ONE, _NAN = np.float64(0.0), np.float64(1.0), np.float64(-1.0), np.float64(np.nan)
_SMALLEST_NORMAL = float(np.finfo(float).smallest_normal)


def _where(condition, a, b):
    """``np.where(condition, a, b)``; a plain choice where all three are numpy scalars (one design).

    One design's entries are numpy scalars, on which the kernel's operators run at scalar speed
    (tens of nanoseconds), while ``np.where`` converts them to arrays and back (microseconds, and
    the kernel makes dozens of choices). Both evaluate both alternatives and pick the same value.
    """
    if type(condition) is np.bool_ and isinstance(a, np.generic) and isinstance(b, np.generic):
        return a if condition else b
    return np.where(condition, a, b)


def _maximum(a, b):
    """``np.maximum(a, b)`` (NaN propagates), a plain comparison where both are numpy scalars (see :func:`_where`)."""
    if isinstance(a, np.generic) and isinstance(b, np.generic):
        return a if (a >= b or a != a) else b
    return np.maximum(a, b)


def _sign(x):
    """``np.sign(x)`` (0 for +-0, NaN for NaN); by comparisons for a numpy float64 scalar (see :func:`_where`)."""
    if type(x) is np.float64:
        return _ONE if x > 0.0 else _MINUS_ONE if x < 0.0 else _ZERO if x == 0.0 else _NAN
    return np.sign(x)


def _copysign(x, y):
    """``np.copysign(x, y)``; by :func:`math.copysign` (the same bit operation) for numpy float64 scalars."""
    if type(x) is np.float64 and type(y) is np.float64:
        return np.float64(math.copysign(x, y))
    return np.copysign(x, y)


def _sqrt(x):
    """``np.sqrt(x)`` of real x (NaN below 0, -0.0 at -0.0); by the correctly rounded :func:`math.sqrt` for a scalar.

    The scalar path raises no floating-point flag for x < 0; it is only called where numpy's
    invalid flag is ignored, so both give NaN silently.
    """
    if type(x) is np.float64:
        return np.float64(math.sqrt(x)) if x >= 0.0 else _NAN
    return np.sqrt(x)


def _fmin(a, b):
    """``np.fmin(a, b)`` (NaN ignored, the first of equal values); by comparison for numpy scalars."""
    if type(a) is np.float64 and type(b) is np.float64:
        return a if (a <= b or b != b) else b
    return np.fmin(a, b)


def _count(x) -> int:
    """``np.count_nonzero`` of bools; ``int`` of one design's numpy bool (a microsecond cheaper)."""
    if type(x) is np.bool_:
        return int(x)
    return np.count_nonzero(x)


def _floats(x):
    """x as float64: a numpy float64 scalar stays a scalar (``np.asarray`` would make it 0-d)."""
    return x if isinstance(x, np.float64) else np.asarray(x, dtype=float)


def _finite(x):
    """``np.isfinite`` of float x by an operator (NaN and +-inf fail ``|x| < inf``), scalar-cheap."""
    return abs(x) < math.inf


def cancelled(plus, minus):
    """sum(plus) - sum(minus) (numpy arrays or scalars), exactly 0 where it is only the round-off of a cancellation.

    Complex terms (complex-step derivatives) have only their real part snapped: the imaginary
    part is the derivative, which a cancellation of the value does not make zero. Operators and
    attributes rather than numpy functions, so that one design (numpy scalars) stays scalar.
    """
    # |t| is |Re t| for real terms, the common case; complex terms are re-measured below.
    total, size = plus[0], abs(plus[0])
    for t in plus[1:]:
        total = total + t
        size = size + abs(t)
    for t in minus:
        total = total - t
        size = size + abs(t)
    if type(total) is np.float64:
        # One real design (a complex term would have made the sum complex).
        return _ZERO if abs(total) <= CANCELLATION * size else total
    if total.dtype.kind == "c":
        size = _ZERO
        for t in plus + minus:
            size = size + abs(t.real)
        return total - (abs(total.real) <= CANCELLATION * size) * total.real
    return np.where(abs(total) <= CANCELLATION * size, _ZERO, total)


def _entries(x):
    """The four entries (11, 12, 21, 22) of matrices (..., 2, 2); numpy scalars for one matrix.

    ``[()]`` turns the 0-d views an Ellipsis index gives for one matrix into scalars (and is a
    plain view for arrays of designs): scalar arithmetic costs a fraction of 0-d array arithmetic.
    """
    if x.ndim == 2:
        # One matrix: integer indices give the same scalars at a fraction of the cost.
        return x[0, 0], x[0, 1], x[1, 0], x[1, 1]
    return x[..., 0, 0][()], x[..., 0, 1][()], x[..., 1, 0][()], x[..., 1, 1][()]


@dataclass(frozen=True)
class Quartic:
    """Coefficients of the characteristic quartic in s and W = U^2 (module docstring), arrays over designs.

    Units follow the matrices: with M [kg/m-like], C per unit U, K, K_a per unit U^2, ``a4`` has
    the units of |M|; only signs and ratios enter the boundary.
    """

    a4: np.ndarray
    a3: np.ndarray
    b0: np.ndarray
    b2: np.ndarray
    c1: np.ndarray
    c3: np.ndarray
    d0: np.ndarray
    d2: np.ndarray
    d4: np.ndarray

    @property
    def even(self) -> np.ndarray:
        """True where the quartic is even in s (no odd terms at any speed): the biquadratic boundary."""
        return (self.a3.real == 0.0) & (self.c1.real == 0.0) & (self.c3.real == 0.0)

    def at(self, speed):
        """(a4, a3 U, a2, a1, a0): the coefficients of s^4 .. s^0 at speed U [m/s]."""
        w = speed * speed
        return (self.a4, speed * self.a3, self.b0 + w * self.b2, speed * (self.c1 + w * self.c3),
                self.d0 + w * (self.d2 + w * self.d4))

    def take(self, index) -> "Quartic":
        """The designs ``index`` (any numpy index of the broadcast leading shape)."""
        shape = np.broadcast_shapes(*(np.shape(v) for v in vars(self).values()))
        return Quartic(**{k: np.broadcast_to(v, shape)[index] for k, v in vars(self).items()})


def quartic(mass, damping, stiffness, aero_stiffness) -> Quartic:
    """:class:`Quartic` of ``M qdd + U C qd + (K + U^2 K_a) q = 0``, matrices of shape (..., 2, 2)."""
    return _quartic(*(_entries(np.asarray(x)) for x in (mass, damping, stiffness, aero_stiffness)))


def _quartic(m, c, k, q) -> Quartic:
    """:func:`quartic` of the four entries (11, 12, 21, 22) of each matrix.

    Each coefficient is the :func:`cancelled` (plus, minus) terms of a determinant
    |X| = x11 x22 - x12 x21 or a mixed determinant D(X, Y) (module docstring), written out: one
    design pays for every Python-level operation.
    """
    m11, m12, m21, m22 = m
    c11, c12, c21, c22 = c
    k11, k12, k21, k22 = k
    q11, q12, q21, q22 = q
    return Quartic(
        a4=cancelled((m11 * m22,), (m12 * m21,)),
        a3=cancelled((m11 * c22, m22 * c11), (m12 * c21, m21 * c12)),
        b0=cancelled((m11 * k22, m22 * k11), (m12 * k21, m21 * k12)),
        b2=cancelled((m11 * q22, m22 * q11, c11 * c22), (m12 * q21, m21 * q12, c12 * c21)),
        c1=cancelled((c11 * k22, c22 * k11), (c12 * k21, c21 * k12)),
        c3=cancelled((c11 * q22, c22 * q11), (c12 * q21, c21 * q12)),
        d0=cancelled((k11 * k22,), (k12 * k21,)),
        d2=cancelled((k11 * q22, k22 * q11), (k12 * q21, k21 * q12)),
        d4=cancelled((q11 * q22,), (q12 * q21,)),
    )


def boundary_quadratic(q: Quartic):
    """(p0, p1, p2) of the boundary polynomial P(W) = p0 + p1 W + p2 W^2 (module docstring).

    :math:`\\Delta_3/U^2` where the quartic has odd terms, the discriminant of the biquadratic where
    it is even (:attr:`Quartic.even`).
    """
    a4, a3, b0, b2, c1, c3, d0, d2, d4 = (q.a4, q.a3, q.b0, q.b2, q.c1, q.c3, q.d0, q.d2, q.d4)
    even = q.even
    # Each form only where some design needs it (a whole batch of one model needs one).
    n_even = _count(even)
    odd = None if n_even == even.size else _odd_boundary(a4, a3, b0, b2, c1, c3, d0, d2, d4)
    four = 4.0 * a4
    discriminant = None if n_even == 0 else (
        cancelled((b0 * b0,), (four * d0,)), cancelled((2.0 * b0 * b2,), (four * d2,)), cancelled((b2 * b2,), (four * d4,)))
    if odd is None or discriminant is None:
        return odd or discriminant
    return tuple(_where(even, e, o) for e, o in zip(discriminant, odd))


def _odd_boundary(a4, a3, b0, b2, c1, c3, d0, d2, d4):
    """(p0, p1, p2) of Delta_3 / U^2."""
    a33, a3b0, a3b2, a4c1, a4c3 = a3 * a3, a3 * b0, a3 * b2, a4 * c1, a4 * c3
    return (cancelled((a3b0 * c1,), (a4c1 * c1, a33 * d0)),
            cancelled((a3b0 * c3, a3b2 * c1), (2.0 * a4c1 * c3, a33 * d2)),
            cancelled((a3b2 * c3,), (a4c3 * c3, a33 * d4)))


def quadratic_roots(p0, p1, p2):
    """Real roots x of p0 + p1 x + p2 x^2 and the sign of the slope p1 + 2 p2 x at each.

    Returns
    -------
    roots, slopes : tuple of two ndarrays, each of the broadcast shape
        NaN where a root is absent (complex, or no quadratic); a double root appears once, with
        slope 0. The slope signs are exact: :math:`\\pm\\sqrt{p_1^2 - 4p_2p_0}` by construction.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        return _quadratic_roots(p0, p1, p2)


def _quadratic_roots(p0, p1, p2):
    """:func:`quadratic_roots`, where numpy's divide and invalid flags are already ignored."""
    p0, p1, p2 = _floats(p0), _floats(p1), _floats(p2)
    # A power-of-two scale (exact) keeps p1 * p1 finite for extreme but finite coefficients.
    scale = 1.0 / _power_of_two(_maximum(_maximum(abs(p0), abs(p1)), abs(p2)))
    p0, p1, p2 = p0 * scale, p1 * scale, p2 * scale
    disc = cancelled((p1 * p1,), (4.0 * p2 * p0,))
    signed = _copysign(_sqrt(_where(disc >= 0.0, disc, _NAN)), p1)
    t = -0.5 * (p1 + signed)
    quadratic = p2 != 0.0
    first = _where(quadratic, t / p2, -p0 / p1)
    second = _where(quadratic & (disc > 0.0), p0 / t, _NAN)
    slopes = (_where(quadratic, -_sign(signed), _sign(p1)), _sign(signed))
    return (_where(_finite(first), first, _NAN), _where(_finite(second), second, _NAN)), slopes


@dataclass(frozen=True)
class Crossings:
    """The two candidate boundary crossings of every design, each a pair of arrays over designs.

    Attributes
    ----------
    w : tuple of two ndarrays
        W = U^2 of a crossing at U > 0 with a positive neutral frequency, NaN where none.
    omega2 : tuple of two ndarrays
        omega^2 of the neutral pair there.
    direction : tuple of two ndarrays
        +1 where the crossing branch destabilises with increasing speed, -1 where it
        re-stabilises, 0 where it only touches.
    """

    w: tuple
    omega2: tuple
    direction: tuple


def crossings(q: Quartic, p=None) -> Crossings:
    """Every flutter crossing of the boundary of :class:`Quartic` ``q`` (module docstring).

    ``p`` is its :func:`boundary_quadratic`, if already at hand.
    """
    p = boundary_quadratic(q) if p is None else p
    with np.errstate(divide="ignore", invalid="ignore"):
        return _crossings(q, p)


def _crossings(q: Quartic, p) -> Crossings:
    """:func:`crossings`, where numpy's divide and invalid flags are already ignored."""
    roots, slopes = _quadratic_roots(*p)
    even = q.even
    sign = _where(even, _ONE, _sign(q.a3))
    b0, b2, c1, c3, twice_a4, a3 = q.b0, q.b2, q.c1, q.c3, 2.0 * q.a4, q.a3
    ws, omegas, directions = [], [], []
    for w, slope in zip(roots, slopes):
        omega2 = _where(even, (b0 + b2 * w) / twice_a4, (c1 + c3 * w) / a3)
        valid = (w > 0.0) & (omega2 > 0.0) & _finite(omega2)
        ws.append(_where(valid, w, _NAN))
        omegas.append(_where(valid, omega2, _NAN))
        directions.append(-slope * sign)
    return Crossings(w=tuple(ws), omega2=tuple(omegas), direction=tuple(directions))


def unstable_from_zero(q: Quartic, p=None) -> np.ndarray:
    """True where a branch with odd terms is unstable for every small U > 0 (module docstring).

    ``p`` is the :func:`boundary_quadratic` of ``q``, if already at hand.
    """
    p0, p1, p2 = boundary_quadratic(q) if p is None else p
    leading = _where(p0 != 0.0, p0, _where(p1 != 0.0, p1, p2))
    # np.logical_not rather than ~: the same on bools, a fraction of the cost on a numpy bool scalar.
    return np.logical_not(q.even) & ((q.a3 <= 0.0) | (q.c1 <= 0.0) | (leading < 0.0))


def unstable_at(q: Quartic, speed) -> np.ndarray:
    """True where a root of the quartic has a positive real part at ``speed`` [m/s].

    Odd quartic: the Routh-Hurwitz conditions :math:`a_3, a_2, a_1, a_0 > 0` and :math:`\\Delta_3 > 0`
    (with :math:`a_4 > 0`) fail. Even quartic: a root :math:`z = s^2` of :math:`a_4 z^2 + a_2 z + a_0`
    is complex (discriminant < 0) or positive (:math:`a_0 < 0` or :math:`a_2 < 0`).
    """
    _, a3, a2, a1, a0 = q.at(speed)
    p0, p1, p2 = boundary_quadratic(q)
    w = speed * speed
    p = p0 + w * (p1 + w * p2)
    stable = np.where(q.even, (p >= 0.0) & (a0 >= 0.0) & (a2 >= 0.0), (a3 > 0.0) & (a2 > 0.0) & (a1 > 0.0) & (a0 > 0.0) & (p > 0.0))
    return ~stable


@dataclass(frozen=True)
class Normalised:
    """A 2-DOF second-order system scaled by powers of two (:func:`normalised`).

    Attributes
    ----------
    entries : tuple
        The four entries (11, 12, 21, 22) of each scaled matrix M, C, K, K_a, entries O(1).
    frequency_unit : ndarray (...)
        [rad/s]: a scaled frequency times this is the physical omega.
    speed_unit : ndarray (...)
        [m/s]: a scaled speed times this is the physical U.
    quartic : Quartic
        Of the scaled matrices.
    """

    entries: tuple
    frequency_unit: np.ndarray
    speed_unit: np.ndarray
    quartic: Quartic

    def matrices(self, index=Ellipsis):
        """The scaled (M, C, K, K_a) of the designs ``index``, each (..., 2, 2)."""
        return tuple(_matrix([np.broadcast_to(x, np.shape(self.speed_unit))[index] for x in e]) for e in self.entries)


def _power_of_two(x, root: int = 1):
    """2^e with 2^(root e) within a factor 2^root of x >= 0, root 1 or 2 (1 where x is 0 or subnormal).

    Read from the exponent bits of the IEEE 754 double (an order of magnitude faster than
    ``frexp``/``ldexp``); exact to build and to apply.
    """
    if type(x) is np.float64 and _SMALLEST_NORMAL <= x < math.inf:
        # One design: the same exponent by frexp (x = m 2^e, 1/2 <= m < 1, exact), which costs a
        # tenth of numpy's per-call price for the bit views on a scalar.
        return np.float64(math.ldexp(1.0, (math.frexp(x)[1] - 1) >> (root - 1)))
    biased = _floats(x).view(np.int64) >> 52
    exponent = (biased - 1023) >> (root - 1)
    return _where(biased > 0, ((exponent + 1023) << 52).view(np.float64), _ONE)


def _largest(entries):
    """max |Re x_ij| over a matrix's four entries."""
    x11, x12, x21, x22 = entries
    if type(x11) is np.float64 and type(x12) is np.float64 and type(x21) is np.float64 and type(x22) is np.float64:
        # One real matrix: Re x is x.
        return _maximum(_maximum(abs(x11), abs(x12)), _maximum(abs(x21), abs(x22)))
    return _maximum(_maximum(abs(x11.real), abs(x12.real)), _maximum(abs(x21.real), abs(x22.real)))


def _scaled(entries, factors):
    """The four entries times their four factors."""
    x11, x12, x21, x22 = entries
    f11, f12, f21, f22 = factors
    return x11 * f11, x12 * f12, x21 * f21, x22 * f22


def _matrix(entries):
    """(..., 2, 2) view of the four entries stored entry by entry (each contiguous)."""
    return np.moveaxis(np.array([entries[:2], entries[2:]]), (0, 1), (-2, -1))


def normalised(mass, damping, stiffness, aero_stiffness) -> Normalised:
    """Scale coordinates to a mass diagonal within a factor 2 of 1, time so that the largest
    stiffness entry is O(1), and speed so that the damping and aerodynamic stiffness entries are
    at most O(1); all factors are powers of two, so the scaled roots are the exact roots.
    """
    m, c, k, q = _entries(np.asarray(mass)), _entries(np.asarray(damping)), _entries(np.asarray(stiffness)), _entries(
        np.asarray(aero_stiffness))
    d1, d2 = 1.0 / _power_of_two(m[0].real, 2), 1.0 / _power_of_two(m[3].real, 2)
    d12 = d1 * d2
    coordinates = (d1 * d1, d12, d12, d2 * d2)
    m, k = _scaled(m, coordinates), _scaled(k, coordinates)
    # Time in units of 1/omega: M q'' + U (C/omega) q' + (K + U^2 K_a)/omega^2 q = 0.
    omega = _power_of_two(_largest(k), 2)
    inverse = 1.0 / omega
    k = _scaled(k, (inverse * inverse,) * 4)
    c = _scaled(c, [f * inverse for f in coordinates])
    q = _scaled(q, [f * (inverse * inverse) for f in coordinates])
    # Speed in units of 1/speed: u = U speed makes u c_n = U C/omega and u^2 q_n = U^2 K_a/omega^2.
    speed = _maximum(_power_of_two(_largest(c)), _power_of_two(_largest(q), 2))
    slow = 1.0 / speed
    c, q = _scaled(c, (slow,) * 4), _scaled(q, (slow * slow,) * 4)
    return Normalised(entries=(m, c, k, q), frequency_unit=omega, speed_unit=slow, quartic=_quartic(m, c, k, q))


def growing_mode_at_rest(q: Quartic) -> np.ndarray:
    """omega [rad/s] at U = 0 of the in-vacuo mode whose damping grows fastest with U.

    The in-vacuo roots are :math:`s^2 = z = -\\omega^2` of :math:`a_4z^2 + b_0z + d_0 = 0`; implicit
    differentiation of the quartic at U = 0 gives each its first-order growth rate
    :math:`\\sigma'(0) = -(a_3z + c_1)/(2(b_0 + 2a_4z))` [1/m] (the perturbation
    :math:`-\\phi^TC\\phi/(2\\phi^TM\\phi)` of the mode shape phi, without the shape). NaN where no
    mode oscillates.
    """
    (z1, z2), _ = quadratic_roots(q.d0, q.b0, q.a4)
    rates = []
    for z in (z1, z2):
        with np.errstate(invalid="ignore", divide="ignore"):
            rate = -(q.a3 * z + q.c1) / (2.0 * (q.b0 + 2.0 * q.a4 * z))
        rates.append(np.where((z < 0.0) & ~np.isnan(rate), rate, -np.inf))
    omega2 = np.where(rates[0] >= rates[1], -z1, -z2)
    return np.sqrt(np.where(omega2 > 0.0, omega2, np.nan))


def growing_mode_frequency(mass, damping, stiffness, aero_stiffness, speed) -> np.ndarray:
    """|Im lambda| [rad/s] of the root with the largest real part at ``speed`` [m/s], per design.

    The eigenvalues of A(U) of :func:`~wingflutter.core.state_space.second_order_matrices`; 0 for a
    real (aperiodic) root.
    """
    a0, a1, a2 = second_order_matrices(mass, damping, stiffness, aero_stiffness)
    u = np.asarray(speed)[..., None, None]
    lam = np.linalg.eigvals(a0 + u * a1 + u * u * a2)
    fastest = np.argmax(lam.real, axis=-1)
    return np.abs(np.take_along_axis(lam, fastest[..., None], axis=-1)[..., 0].imag)


def first_flutter(form: Normalised, speed_min, speed_max, p=None):
    """First destabilising flutter crossing in [speed_min, speed_max] (scaled speeds), per design.

    ``p`` is the :func:`boundary_quadratic` of ``form.quartic``, if already at hand.

    Returns
    -------
    speed, omega : ndarray
        Scaled U and omega of the first destabilising crossing, NaN where there is none; 0 and
        the growing mode's still-air frequency where the system is unstable from U -> 0+ and the
        envelope starts at 0.
    from_zero : ndarray of bool
    """
    q = form.quartic
    p = boundary_quadratic(q) if p is None else p
    lo, hi = speed_min * speed_min, speed_max * speed_max
    with np.errstate(divide="ignore", invalid="ignore"):
        found = _crossings(q, p)
        w = [_where((d > 0.0) & (x >= lo) & (x <= hi), x, _NAN) for x, d in zip(found.w, found.direction)]
        first = _fmin(w[0], w[1])
        w, omega2 = first, _where(w[0] == first, found.omega2[0], found.omega2[1])
        speed, omega = _sqrt(w), _sqrt(_where(w != w, _NAN, omega2))
    from_zero = unstable_from_zero(q, p) & (_floats(speed_min) == 0.0)
    if _count(from_zero):
        speed, omega = _where(from_zero, _ZERO, speed), _where(from_zero, growing_mode_at_rest(q), omega)
    return speed, omega, from_zero


def _form_matrices(form: SecondOrderForm):
    if form.mass.shape != (2, 2):
        raise ValueError("the Routh-Hurwitz boundary is implemented for 2-DOF systems")
    return form.mass, form.damping, form.stiffness, form.aero_stiffness


def _checked(form: SecondOrderForm):
    """The :func:`normalised` form and its :func:`boundary_quadratic`, which must be finite."""
    scaled = normalised(*_form_matrices(form))
    p = boundary_quadratic(scaled.quartic)
    if not all(_finite(x) for x in p):
        raise InputError("the flutter boundary polynomial overflows: the section's numbers are out of floating-point range")
    return scaled, p


def first_flutter_speed_2dof(form: SecondOrderForm, speed_min: float = 0.0, speed_max: float = math.inf):
    """Exact first destabilising flutter speed U [m/s] and frequency [rad/s] of a 2-DOF system.

    :func:`first_flutter` for one design: the smallest crossing in [speed_min, speed_max] at
    which a branch destabilises, with a positive neutral frequency. Returns ``(0.0, omega)`` when
    the system is unstable from U -> 0+ and ``speed_min == 0`` (omega the growing mode's still-air
    frequency), and ``None`` if there is no flutter in the range.
    """
    scaled, p = _checked(form)
    speed, omega, _ = first_flutter(scaled, speed_min / scaled.speed_unit, speed_max / scaled.speed_unit, p)
    if speed != speed:
        return None
    return float(speed * scaled.speed_unit), float(omega * scaled.frequency_unit)


def flutter_crossings_2dof(form: SecondOrderForm) -> list[tuple[float, float, int]]:
    """Every flutter crossing (U [m/s], omega [rad/s], direction) of a 2-DOF system, ascending in U.

    Direction as in :class:`Crossings`; touching points (direction 0) are included.
    """
    scaled, p = _checked(form)
    found = crossings(scaled.quartic, p)
    out = [(math.sqrt(w) * float(scaled.speed_unit), math.sqrt(o) * float(scaled.frequency_unit), int(d))
           for w, o, d in zip(found.w, found.omega2, found.direction) if np.isfinite(w)]
    return sorted(out)


def hurwitz_quadratic(form: SecondOrderForm) -> tuple[tuple[float, float, float], bool]:
    """Coefficients (p0, p1, p2) of P(W) in physical units (W [m^2/s^2]), and whether the quartic is even."""
    q = quartic(*_form_matrices(form))
    return tuple(float(p) for p in boundary_quadratic(q)), bool(q.even)
