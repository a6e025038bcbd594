"""Exact flutter and divergence boundaries of many typical sections at once.

For the steady and quasi-steady models the characteristic polynomial of a plunge-pitch section,
:math:`\\det(M s^2 + U C s + K_0 + U^2 K_2) = a_4 s^4 + a_3 s^3 + a_2 s^2 + a_1 s + a_0`
(:mod:`wingflutter.numerics.boundary`), has coefficients polynomial in U with :math:`W = U^2`
[m^2/s^2]:

.. math::

    a_4 = |M|,\\; a_3 = U d_3,\\; a_2 = e_0 + W e_2,\\; a_1 = U(f_1 + W f_3),\\;
    a_0 = g_0 + W g_2 + W^2 g_4,

with :math:`d_3 = D(M, C)`, :math:`e_0 = D(M, K_0)`, :math:`e_2 = D(M, K_2) + |C|`,
:math:`f_1 = D(C, K_0)`, :math:`f_3 = D(C, K_2)`, :math:`g_0 = |K_0|`, :math:`g_2 = D(K_0, K_2)`,
:math:`g_4 = |K_2|` and the mixed determinant D of :mod:`wingflutter.numerics.boundary`.

**Flutter, damped models.** The Hurwitz determinant
:math:`\\Delta_3 = a_3 a_2 a_1 - a_4 a_1^2 - a_3^2 a_0 = U^2 Q(W)`, where Q is a *quadratic* in W
(a3 is odd and of degree one in U). A pair :math:`\\pm i\\omega` sits on the imaginary axis at each
positive root with :math:`\\omega^2 = a_1/a_3 > 0` (substitute :math:`s = i\\omega` in the quartic).
Its direction is the sign of :math:`\\mathrm{Re}\\,d\\lambda/dU = -\\mathrm{Re}[(\\partial p/\\partial U)
/(\\partial p/\\partial s)]` at :math:`s = i\\omega` (implicit differentiation), so each crossing is
classified per branch as the p-method does, including crossings beyond divergence (a0 < 0).

**Flutter, undamped (steady) model.** :math:`p = a_4 z^2 + a_2 z + a_0`, :math:`z = s^2`; the two
frequencies coalesce where the discriminant :math:`a_2^2 - 4 a_4 a_0` (quadratic in W) vanishes,
at :math:`\\omega^2 = a_2/(2 a_4)`; flutter starts where it turns negative with :math:`a_2 > 0`.

**Divergence.** :math:`a_0(W) = 0`, linear in W for these models (:math:`g_4 = 0`); solved as a
quadratic in general. The lowest positive :math:`U_D = \\sqrt{W}` [m/s] at any speed.

**Instability from** :math:`U \\to 0^+` (damped models, ``speed_min == 0``): the Routh-Hurwitz
conditions on the leading terms, :math:`d_3 > 0`, :math:`f_1 > 0`, :math:`Q(0) > 0`,
:math:`a_0(0^+) > 0`. The p-method then reports :math:`U_F = 0` at the frequency of the branch that
grows; here that is the structural mode with the largest first-order growth rate
:math:`\\sigma'(0) = -\\phi^T C \\phi / (2\\phi^T M \\phi)` [1/m].

**Envelope starting inside an unstable region** (``speed_min > 0``): like the p-method, the
flutter speed is reported as ``speed_min`` at the largest branch frequency there
(:func:`unstable_at`, :func:`largest_frequency`).

**Mechanism.** The p-method classifies with the closest approach of the two branch frequencies
from the start of the envelope up to the flutter speed (:mod:`wingflutter.flutter.classify`), and
so does this solver, on [speed_min, U_F]. Undamped: exact coalescence at a flutter crossing
(hard). Otherwise, for the designs that flutter only, the separation ratio
:math:`(\\omega_1-\\omega_2)^2/(\\omega_1+\\omega_2)^2` is read exactly from the roots of Ferrari's
resolvent cubic (:func:`separation_ratio`, no eigenvalue solver); an exact frequency crossing is
found in closed form (:func:`frequency_crossing`), and the smooth minimum on a coarse then a fine
grid refined by a parabola (:func:`closest_relative_separation`).

All quadratics are solved in closed form with the cancellation-free formula
:math:`t = -(q_1 + \\mathrm{sign}(q_1)\\sqrt{q_1^2 - 4q_2q_0})/2`, roots :math:`t/q_2, q_0/t`.
Every array broadcasts over one leading axis of designs; the only Python loops run over blocks
of :data:`BLOCK` designs (sized so that the temporaries stay in cache), never over designs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

STATUSES = ("flutter", "no flutter in envelope", "divergence first", "invalid input")
FLUTTER, NO_FLUTTER, DIVERGENCE_FIRST, INVALID = range(4)
MECHANISMS = ("none", "soft", "hard", "")
MODELS = ("steady", "quasi-steady")
BLOCK = 4096
MECHANISM_BLOCK = 1024
COARSE_POINTS = 17
FINE_POINTS = 9
FREQUENCY_FLOOR = 1e-6


@dataclass(frozen=True)
class Coefficients:
    """W-polynomial coefficients of the characteristic quartic (arrays over designs).

    Built from the 2x2 matrices M (entries in kg/m, kg m/m, kg m^2/m), C (per unit U), K0 and K2
    (per unit U^2) of :func:`section_matrices`, whose entries (11, 12, 21, 22) are kept in
    ``mass``, ``damping`` and ``stiffness``. Only signs and ratios of the coefficients matter.
    """

    a4: np.ndarray
    d3: np.ndarray
    e0: np.ndarray
    e2: np.ndarray
    f1: np.ndarray
    f3: np.ndarray
    g0: np.ndarray
    g2: np.ndarray
    g4: np.ndarray
    mass: tuple
    damping: tuple
    stiffness: tuple


@dataclass(frozen=True)
class BatchResult:
    """Per-design boundary results (all arrays of shape (n,)).

    Attributes
    ----------
    flutter_speed : float array
        U_F [m/s], NaN where there is none (0.0 when unstable from U -> 0+).
    flutter_frequency : float array
        omega_F [rad/s], NaN where there is no flutter.
    divergence_speed : float array
        Lowest U_D [m/s] at any speed, NaN where there is none.
    mechanism : int8 array
        Index into :data:`MECHANISMS` (``none``, ``soft``, ``hard``); the runner writes an
        empty string for invalid designs.
    status : int8 array
        Index into :data:`STATUSES`.
    unstable_from_zero : bool array
    """

    flutter_speed: np.ndarray
    flutter_frequency: np.ndarray
    divergence_speed: np.ndarray
    mechanism: np.ndarray
    status: np.ndarray
    unstable_from_zero: np.ndarray


def _det(x):
    return x[0] * x[3] - x[1] * x[2]


def _mixed(x, y):
    return x[0] * y[3] + x[3] * y[0] - x[1] * y[2] - x[2] * y[1]


def _numeric(value) -> np.ndarray:
    """A float array of at least one dimension; complex stays complex (complex-step derivatives)."""
    arr = np.atleast_1d(np.asarray(value))
    return arr if np.iscomplexobj(arr) else arr.astype(float)


def section_matrices(*, semichord, mass_per_span, pitch_inertia, elastic_axis, cg_offset, plunge_stiffness,
                     pitch_stiffness, density, lift_slope, model, apparent_mass=False):
    """Entries (11, 12, 21, 22) of M, C, K0, K2 for arrays of designs.

    Same matrices as :mod:`wingflutter.aero.quasi_steady` plus :class:`TypicalSection`:
    M = structure (+ apparent mass), C = circulatory (+ non-circulatory) damping per unit U [kg/m^2],
    K0 = diag(k_h, k_alpha) [N/m^2], K2 = circulatory stiffness per unit U^2 [kg/m^3]; arrays of
    at least one dimension (a scalar design becomes a batch of one).
    """
    b, m, i_a, a, x_a, kh, ka, rho, cla = np.broadcast_arrays(*(_numeric(v) for v in (
        semichord, mass_per_span, pitch_inertia, elastic_axis, cg_offset, plunge_stiffness, pitch_stiffness, density,
        lift_slope)))
    zero = np.zeros_like(b)
    s_a = m * b * x_a
    q = cla * rho * b
    arm = b * (a + 0.5)
    lever = b * (0.5 - a)
    mass = [m, s_a, s_a, i_a]
    stiff = (kh, zero, zero, ka)
    aero_stiff = (zero, q, zero, -q * arm)
    if model == "steady":
        damping = (zero, zero, zero, zero)
    else:
        damping = [q, q * lever, -q * arm, -q * arm * lever]
        if apparent_mass:
            qa = math.pi * rho * b * b
            mass = [mass[0] + qa, mass[1] - qa * b * a, mass[2] - qa * b * a, mass[3] + qa * b * b * (0.125 + a * a)]
            damping = [damping[0], damping[1] + qa, damping[2], damping[3] + qa * lever]
    return tuple(mass), tuple(damping), stiff, aero_stiff


def coefficients(mass, damping, stiffness, aero_stiffness) -> Coefficients:
    """The W-polynomial coefficients of the module docstring from 2x2 entry tuples."""
    return Coefficients(
        a4=_det(mass), d3=_mixed(mass, damping), e0=_mixed(mass, stiffness),
        e2=_mixed(mass, aero_stiffness) + _det(damping), f1=_mixed(damping, stiffness),
        f3=_mixed(damping, aero_stiffness), g0=_det(stiffness), g2=_mixed(stiffness, aero_stiffness),
        g4=_det(aero_stiffness), mass=mass, damping=damping, stiffness=stiffness,
    )


def quadratic_roots(q2, q1, q0):
    """Real roots (r1, r2) of q2 x^2 + q1 x + q0, NaN where complex or absent (stable formula)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = q1 * q1 - 4.0 * q2 * q0
        sq = np.sqrt(np.where(disc >= 0.0, disc, np.nan))
        t = -0.5 * (q1 + np.copysign(sq, q1))
        r1 = t / q2
        r2 = q0 / t
    r1 = np.where(np.isfinite(r1), r1, np.nan)
    r2 = np.where(np.isfinite(r2), r2, np.nan)
    return r1, r2


def hurwitz_quadratic(c: Coefficients, undamped: bool):
    """(q2, q1, q0) of Q(W) = Delta_3 / U^2 (damped) or of the discriminant (undamped)."""
    if undamped:
        return c.e2 * c.e2 - 4.0 * c.a4 * c.g4, 2.0 * c.e0 * c.e2 - 4.0 * c.a4 * c.g2, c.e0 * c.e0 - 4.0 * c.a4 * c.g0
    q2 = c.d3 * c.e2 * c.f3 - c.a4 * c.f3 * c.f3 - c.d3 * c.d3 * c.g4
    q1 = c.d3 * (c.e0 * c.f3 + c.e2 * c.f1) - 2.0 * c.a4 * c.f1 * c.f3 - c.d3 * c.d3 * c.g2
    q0 = c.d3 * c.e0 * c.f1 - c.a4 * c.f1 * c.f1 - c.d3 * c.d3 * c.g0
    return q2, q1, q0


def _candidate(c: Coefficients, w, undamped: bool, q2, q1):
    """(speed, omega, destabilising) of a root W of the boundary quadratic."""
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.sqrt(w)
        if undamped:
            a2 = c.e0 + w * c.e2
            w2 = a2 / (2.0 * c.a4)
            destab = (2.0 * q2 * w + q1 < 0.0) & (a2 > 0.0)
        else:
            a3 = u * c.d3
            a1 = u * (c.f1 + w * c.f3)
            a2 = c.e0 + w * c.e2
            w2 = a1 / a3
            om = np.sqrt(np.where(w2 > 0.0, w2, np.nan))
            ps_re = a1 - 3.0 * a3 * w2
            ps_im = 2.0 * a2 * om - 4.0 * c.a4 * om * w2
            pu_re = 2.0 * u * c.g2 + 4.0 * u * w * c.g4 - 2.0 * u * c.e2 * w2
            pu_im = (c.f1 + 3.0 * w * c.f3) * om - c.d3 * om * w2
            destab = -(pu_re * ps_re + pu_im * ps_im) > 0.0
        ok = (w > 0.0) & (w2 > 0.0) & destab
        omega = np.sqrt(np.where(ok, w2, np.nan))
    return np.where(ok, u, np.nan), omega


def _from_zero(c: Coefficients, q0):
    a0_sign = np.where(c.g0 != 0.0, c.g0, c.g2)
    return ~((c.d3 > 0.0) & (c.f1 > 0.0) & (q0 > 0.0) & (a0_sign > 0.0))


def unstable_at(c: Coefficients, u, undamped: bool) -> np.ndarray:
    """True where a root of the characteristic quartic has a positive real part at speed u [m/s].

    Damped: the Routh-Hurwitz conditions :math:`a_3, a_2, a_1, a_0 > 0` and :math:`\\Delta_3 > 0`
    (with :math:`a_4 > 0`). Undamped: a root :math:`z = s^2` of :math:`a_4 z^2 + a_2 z + a_0` that is
    complex (discriminant < 0) or positive (:math:`a_0 < 0` or :math:`a_2 < 0`).
    """
    w = u * u
    a2 = c.e0 + w * c.e2
    a0 = c.g0 + w * (c.g2 + w * c.g4)
    if undamped:
        return (a2 * a2 - 4.0 * c.a4 * a0 < 0.0) | (a0 < 0.0) | (a2 < 0.0)
    q2, q1, q0 = hurwitz_quadratic(c, False)
    stable = (u * c.d3 > 0.0) & (a2 > 0.0) & (u * (c.f1 + w * c.f3) > 0.0) & (a0 > 0.0) & (q0 + w * (q1 + w * q2) > 0.0)
    return ~stable


def largest_frequency(c: Coefficients, u) -> np.ndarray:
    """max |Im lambda| [rad/s] of the characteristic roots at speed u (batched companion eigvals)."""
    w = u * u
    monic = [u * c.d3 / c.a4, (c.e0 + w * c.e2) / c.a4, u * (c.f1 + w * c.f3) / c.a4,
             (c.g0 + w * (c.g2 + w * c.g4)) / c.a4]
    comp = np.zeros(u.shape + (4, 4))
    for j, coef in enumerate(monic):
        comp[..., 0, j] = -coef
    comp[..., 1, 0] = comp[..., 2, 1] = comp[..., 3, 2] = 1.0
    return np.max(np.abs(np.linalg.eigvals(comp).imag), axis=-1)


def _growing_mode_frequency(c: Coefficients):
    """omega [rad/s] at U = 0 of the branch the p-method reports as unstable from U -> 0+.

    The p-method's first crossing is where sigma reaches its instability threshold
    (1e-9 |lambda|_max), at U ~ 1e-9 |lambda|_max / sigma'(0): the structural mode with the
    largest first-order growth rate sigma'(0) gets there first.
    """
    m, cd = c.mass, c.damping
    with np.errstate(invalid="ignore", divide="ignore"):
        z1, z2 = quadratic_roots(c.a4, c.e0, c.g0)
        omegas, rates = [], []
        for z in (z1, z2):
            w2 = -z
            # (K0 - w^2 M) phi = 0 with K0 diagonal: phi = [w^2 M12, k_h - w^2 M11].
            p1 = w2 * m[1]
            p2 = c.stiffness[0] - w2 * m[0]
            num = p1 * (cd[0] * p1 + cd[1] * p2) + p2 * (cd[2] * p1 + cd[3] * p2)
            den = p1 * (m[0] * p1 + m[1] * p2) + p2 * (m[2] * p1 + m[3] * p2)
            omegas.append(np.sqrt(np.where(w2 > 0.0, w2, np.nan)))
            rates.append(np.where(np.isfinite(num / den) & (w2 > 0.0), -num / (2.0 * den), -np.inf))
        om = np.stack(omegas)
        rate = np.stack(rates)
        fastest = np.take_along_axis(om, np.argmax(rate, axis=0)[None], axis=0)[0]
    return fastest


def solve_batch(*, semichord, mass_per_span, pitch_inertia, elastic_axis, cg_offset, plunge_stiffness, pitch_stiffness,
                density, lift_slope=2.0 * math.pi, speed_min=0.0, speed_max=250.0, model="quasi-steady",
                apparent_mass=False, coalescence_tolerance=0.1, mechanism=True) -> BatchResult:
    """Exact flutter / divergence boundary of every design, vectorised.

    Parameters
    ----------
    semichord, mass_per_span, pitch_inertia, elastic_axis, cg_offset, plunge_stiffness, pitch_stiffness : array_like
        The :class:`~wingflutter.structure.section.TypicalSection` fields per design
        (b [m], m [kg/m], I_alpha [kg m^2/m], a [-], x_alpha [-], k_h [N/m/m], k_alpha [N m/rad/m]).
    density : array_like
        rho [kg/m^3].
    lift_slope : array_like
        C_L_alpha [1/rad].
    speed_min, speed_max : array_like
        The envelope [m/s] (the p-method's grid limits).
    model : {"steady", "quasi-steady"}
    apparent_mass : bool
        Quasi-steady only.
    coalescence_tolerance : array_like
        epsilon_c of :class:`~wingflutter.flutter.classify.Classifier`.
    mechanism : bool
        Classify hard / soft (False leaves the mechanism at ``none``, for benchmarks of the boundary).

    Returns
    -------
    BatchResult

    Notes
    -----
    Designs are assumed valid (validate them first, see :mod:`wingflutter.campaign.sweep_def`).
    """
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    inputs = np.broadcast_arrays(*(np.atleast_1d(np.asarray(v, dtype=float)) for v in (
        semichord, mass_per_span, pitch_inertia, elastic_axis, cg_offset, plunge_stiffness, pitch_stiffness, density,
        lift_slope, speed_min, speed_max, coalescence_tolerance)))
    n = inputs[0].shape[0]
    out = {name: np.empty(n, dtype=dt) for name, dt in RESULT_DTYPES.items()}
    # Blocks small enough for the temporaries to stay in cache: memory traffic, not arithmetic,
    # bounds the speed of these element-wise operations.
    for start in range(0, n, BLOCK):
        block = _solve_block(*(x[start:start + BLOCK] for x in inputs), model=model, apparent_mass=apparent_mass,
                             mechanism=mechanism)
        for name, value in block.items():
            out[name][start:start + BLOCK] = value
    return BatchResult(**out)


RESULT_DTYPES = {"flutter_speed": float, "flutter_frequency": float, "divergence_speed": float,
                 "mechanism": np.int8, "status": np.int8, "unstable_from_zero": bool}


def _solve_block(b, m, i_a, a, x_a, kh, ka, rho, cla, lo, hi, tol, *, model, apparent_mass, mechanism) -> dict:
    mass, damping, stiff, aero_stiff = section_matrices(
        semichord=b, mass_per_span=m, pitch_inertia=i_a, elastic_axis=a, cg_offset=x_a, plunge_stiffness=kh,
        pitch_stiffness=ka, density=rho, lift_slope=cla, model=model, apparent_mass=apparent_mass)
    c = coefficients(mass, damping, stiff, aero_stiff)
    undamped = model == "steady"
    n = c.a4.shape
    q2, q1, q0 = hurwitz_quadratic(c, undamped)
    r1, r2 = quadratic_roots(q2, q1, q0)
    speed = np.full(n, np.nan)
    omega = np.full(n, np.nan)
    for w in (r1, r2):
        u, om = _candidate(c, w, undamped, q2, q1)
        with np.errstate(invalid="ignore"):
            take = (u >= lo) & (u <= hi) & ~(u >= speed)
        speed = np.where(take, u, speed)
        omega = np.where(take, om, omega)
    from_zero = np.zeros(n, dtype=bool) if undamped else _from_zero(c, q0) & (lo == 0.0)
    if np.any(from_zero):
        idx = np.flatnonzero(from_zero)
        speed[idx] = 0.0
        omega[idx] = _growing_mode_frequency(_take(c, idx))
    crossed = ~np.isnan(speed)
    at_start = (lo > 0.0) & unstable_at(c, lo, undamped)
    if np.any(at_start):
        idx = np.flatnonzero(at_start)
        speed[idx] = lo[idx]
        omega[idx] = largest_frequency(_take(c, idx), lo[idx])
    divergence = _divergence(c)
    has_flutter = ~np.isnan(speed)
    mech = np.zeros(n, dtype=np.int8)
    if mechanism and np.any(has_flutter):
        if undamped:
            # The frequencies coalesce exactly at an undamped flutter crossing.
            mech[crossed] = 2
            has_flutter = has_flutter & ~crossed
        if np.any(has_flutter):
            flutter = np.flatnonzero(has_flutter)
            for start in range(0, flutter.size, MECHANISM_BLOCK):
                idx = flutter[start:start + MECHANISM_BLOCK]
                # The rule of wingflutter.flutter.classify: the closest approach up to U_F.
                rel = closest_relative_separation(_take(c, idx), lo[idx], speed[idx])
                mech[idx] = np.where(rel <= tol[idx], 2, 1)
    return {"flutter_speed": speed, "flutter_frequency": omega, "divergence_speed": divergence, "mechanism": mech,
            "status": status_codes(speed, divergence, hi), "unstable_from_zero": from_zero}


def status_codes(flutter_speed, divergence_speed, speed_max) -> np.ndarray:
    """Status index per design: divergence first if U_D <= speed_max and U_D < U_F (or no U_F).

    Flutter if U_F exists, otherwise no flutter in the envelope.
    """
    with np.errstate(invalid="ignore"):
        div_first = (divergence_speed <= speed_max) & ~(divergence_speed >= flutter_speed)
    return np.where(div_first, DIVERGENCE_FIRST, np.where(np.isnan(flutter_speed), NO_FLUTTER, FLUTTER)).astype(np.int8)


def _divergence(c: Coefficients):
    r1, r2 = quadratic_roots(c.g4, c.g2, c.g0)
    with np.errstate(invalid="ignore"):
        u1 = np.sqrt(np.where(r1 > 0.0, r1, np.nan))
        u2 = np.sqrt(np.where(r2 > 0.0, r2, np.nan))
    return np.fmin(u1, u2)


def _take(c: Coefficients, idx) -> Coefficients:
    def pick(x):
        return np.broadcast_to(x, c.a4.shape)[idx]

    out = Coefficients(**{k: pick(getattr(c, k)) for k in ("a4", "d3", "e0", "e2", "f1", "f3", "g0", "g2", "g4")},
                       mass=tuple(pick(x) for x in c.mass), damping=tuple(pick(x) for x in c.damping),
                       stiffness=tuple(pick(x) for x in c.stiffness))
    return out


def separation_ratio(c: Coefficients, u):
    """g = (omega_1 - omega_2)^2 / (omega_1 + omega_2)^2 at speeds u [m/s] (shape (n, k)).

    For the monic quartic shifted to :math:`y^4 + P y^2 + Q y + R` (:math:`s = y - A/4`), the
    resolvent cubic :math:`m^3 + 2P m^2 + (P^2 - 4R) m - Q^2 = 0` of Ferrari's factorisation
    :math:`(y^2 + \\alpha y + \\beta)(y^2 - \\alpha y + \\gamma)`, :math:`m = \\alpha^2`, has one root per
    pairing of the four roots into two quadratic factors. With two oscillatory branches
    :math:`\\sigma_j \\pm i\\omega_j` the roots are :math:`(\\sigma_1 - \\sigma_2)^2 \\ge 0`,
    :math:`-(\\omega_1 - \\omega_2)^2` and :math:`-(\\omega_1 + \\omega_2)^2`, all real; so g is the ratio
    of the middle root to the smallest (trigonometric solution of the cubic). ``inf`` where the
    quartic does not have two complex pairs (a real branch has zero frequency, which the p-method
    excludes from the coalescence).
    """
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        # Degenerate magnitudes (mu ~ 1e-112) overflow; such speeds count as not two pairs (inf).
        return _separation_ratio(c, u)


def _separation_ratio(c: Coefficients, u):
    w = u * u
    a4 = c.a4[:, None]
    big_a = u * c.d3[:, None] / a4
    big_b = (c.e0[:, None] + w * c.e2[:, None]) / a4
    big_c = u * (c.f1[:, None] + w * c.f3[:, None]) / a4
    big_d = (c.g0[:, None] + w * (c.g2[:, None] + w * c.g4[:, None])) / a4
    a2 = big_a * big_a
    p_ = big_b - 0.375 * a2
    q_ = big_c - 0.5 * big_a * big_b + 0.125 * a2 * big_a
    r_ = big_d - 0.25 * big_a * big_c + 0.0625 * a2 * big_b - 0.01171875 * a2 * a2
    pp = p_ * p_
    # Powers written as products: numpy's float power of negative bases is ~50x slower.
    p = -pp / 3.0 - 4.0 * r_
    q = (16.0 / 27.0) * pp * p_ - (2.0 / 3.0) * p_ * (pp - 4.0 * r_) - q_ * q_
    real3 = (p < 0.0) & (4.0 * p * p * p + 27.0 * q * q <= 0.0)
    neg_p3 = np.where(real3, -p / 3.0, np.nan)
    root = np.sqrt(neg_p3)
    theta = np.arccos(np.clip(-0.5 * q / (neg_p3 * root), -1.0, 1.0)) / 3.0
    amp = 2.0 * root
    shift = (2.0 / 3.0) * p_
    middle = amp * np.cos(theta - 2.0 * math.pi / 3.0) - shift
    small = amp * np.cos(theta - 4.0 * math.pi / 3.0) - shift
    g = middle / small
    ok = real3 & (small < 0.0) & (middle <= 0.0) & (g < 1.0 - FREQUENCY_FLOOR)
    return np.where(ok, np.maximum(g, 0.0), np.inf)


def frequency_crossing(c: Coefficients, lo, hi):
    """Speed [m/s] in [lo, hi] where the two branch frequencies are exactly equal, else NaN.

    The product of the resolvent roots is :math:`Q^2`, so :math:`\\omega_1 = \\omega_2` needs
    :math:`Q = 0`; here :math:`Q = U(k_0 + k_2 W)` is linear in W. At its root the shifted quartic is
    biquadratic, :math:`y^4 + P y^2 + R`, and the frequencies (rather than the dampings) coincide
    when its roots :math:`y^2` are complex: :math:`P^2 - 4R < 0`.
    """
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        al = c.d3 / c.a4
        b0, b2 = c.e0 / c.a4, c.e2 / c.a4
        g1, g3 = c.f1 / c.a4, c.f3 / c.a4
        w = -(g1 - 0.5 * al * b0) / (g3 - 0.5 * al * b2 + 0.125 * al * al * al)
        p_ = b0 + b2 * w - 0.375 * al * al * w
        d = (c.g0 + w * (c.g2 + w * c.g4)) / c.a4
        r_ = (d - 0.25 * al * w * (g1 + g3 * w) + 0.0625 * al * al * w * (b0 + b2 * w)
              - 0.01171875 * al * al * al * al * w * w)
        u = np.sqrt(np.where(w >= 0.0, w, np.nan))
        found = (p_ * p_ - 4.0 * r_ < 0.0) & (u >= lo) & (u <= hi)
    return np.where(found, u, np.nan), u


def _refined_minimum(c: Coefficients, a, b):
    """Minimum of g on FINE_POINTS speeds in [a, b], refined by a parabola at an interior minimum."""
    rows = np.arange(a.size)
    uf = a[:, None] + (b - a)[:, None] * np.linspace(0.0, 1.0, FINE_POINTS)
    gf = separation_ratio(c, uf)
    kmin = np.argmin(gf, axis=1)
    kf = np.clip(kmin, 1, FINE_POINTS - 2)
    y0, y1, y2 = gf[rows, kf - 1], gf[rows, kf], gf[rows, kf + 1]
    with np.errstate(invalid="ignore", divide="ignore"):
        curv = y0 - 2.0 * y1 + y2
        vertex = y1 - 0.125 * (y2 - y0) ** 2 / curv
        inside = np.abs(y0 - y2) <= 2.0 * curv
    best = np.min(gf, axis=1)
    # Only an interior minimum is refined: at an end of the bracket the minimum is the end value.
    refine = (kmin == kf) & inside & np.isfinite(vertex) & (curv > 0.0) & np.isfinite(y0) & np.isfinite(y2)
    return np.where(refine, np.fmin(best, np.maximum(vertex, 0.0)), best)


def closest_relative_separation(c: Coefficients, lo, hi) -> np.ndarray:
    """min over [lo, hi] of |omega_1 - omega_2| / mean(omega_1, omega_2) per design [-].

    Exactly 0 where the frequencies cross (:func:`frequency_crossing`). Otherwise the smooth
    ratio g of :func:`separation_ratio` is minimised on a coarse grid of :data:`COARSE_POINTS`
    speeds, then on :data:`FINE_POINTS` speeds around the grid minimum and around the root of Q
    (where near-crossings dip), each refined by a parabola (the p-method minimises on its
    0.1 m/s grid and refines by a parabola too); the relative separation is :math:`2\\sqrt{g}`.
    ``inf`` where the two branches are never both oscillatory.
    """
    rows = np.arange(lo.size)
    u = lo[:, None] + (hi - lo)[:, None] * np.linspace(0.0, 1.0, COARSE_POINTS)
    g = separation_ratio(c, u)
    k = np.argmin(g, axis=1)
    step = (hi - lo) / (COARSE_POINTS - 1)
    best = np.fmin(np.min(g, axis=1),
                   _refined_minimum(c, np.maximum(lo, u[rows, k] - step), np.minimum(hi, u[rows, k] + step)))
    crossing, q_root = frequency_crossing(c, lo, hi)
    near = np.where(np.isfinite(q_root), np.clip(q_root, lo, hi), lo)
    best = np.fmin(best, _refined_minimum(c, np.maximum(lo, near - step), np.minimum(hi, near + step)))
    best = np.where(np.isfinite(crossing), 0.0, best)
    return 2.0 * np.sqrt(best)
