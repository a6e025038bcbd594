"""The numerical tolerances of the engine, defined once, and the one test of instability.

Every tolerance is relative: to machine epsilon :math:`\\epsilon = 2^{-52}`, to the largest
eigenvalue modulus :math:`|\\lambda|_{max}` of the system at the speed in question, or to the
speed U itself, so no result depends on the units. The values are powers of two so that the
relations between them (``speed = unstable**2``, ``probe_growth = eps / probe``) hold exactly.

Two facts of floating-point eigenvalues fix most of them. A simple eigenvalue is computed to
about :math:`\\epsilon |\\lambda|_{max}` times its condition number; a double (defective)
eigenvalue, which every undamped flutter coalescence and every divergence of an undamped
system has, splits under the same round-off by about :math:`\\sqrt{\\epsilon} |\\lambda|_{max}`.
A threshold that must sit above round-off at every speed therefore sits above
:math:`\\sqrt{\\epsilon} = 2^{-26}`; ``64 sqrt(eps) = 2**-20`` (about 1e-6) leaves a factor 64 for
the norm of A(U) against :math:`|\\lambda|_{max}` and the eigenvector conditioning, and is still
far below any physical damping (g = 2e-6).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

EPS = float(np.finfo(float).eps)


@dataclass(frozen=True, kw_only=True)
class Tolerances:
    """Relative tolerances of detection, refinement and the exact boundary (see the module docstring).

    Attributes
    ----------
    unstable : float
        A root is unstable where :math:`\\sigma > ` ``unstable`` :math:`|\\lambda|_{max}` [-]:
        ``64 sqrt(eps)``, above the :math:`\\sqrt{\\epsilon}` split of a defective root by round-off.
    real_root : float
        A root with :math:`|\\omega| \\le` ``real_root`` :math:`|\\lambda|_{max}` is real (aperiodic;
        its crossing is a divergence), and two roots within it of each other's conjugate are one
        pair [-]: ``64 sqrt(eps)``, for the same reason (a double root at zero splits into
        :math:`\\pm\\sqrt{\\epsilon}|\\lambda|` i by round-off).
    zero_frequency : float
        A crossing whose root has :math:`|\\omega| \\le` ``zero_frequency`` :math:`|\\lambda|_{max}`
        there is a root through zero, a divergence [-]: ``2**-10`` (1e-3). At a divergence the
        root through zero can meet others at zero (a free plunge adds a rigid-body double root,
        making a zero of multiplicity four), which round-off splits by :math:`\\epsilon^{1/4}`
        (1.2e-4), not :math:`\\sqrt{\\epsilon}`; a factor 8 above that.
    speed : float
        Relative tolerance of the one root finder of every crossing refinement,
        :func:`~wingflutter.numerics.boundary.bracketed_root` (the p-method's
        :func:`~wingflutter.numerics.boundary.refine_crossing`, the p-k and k methods) [-]: ``unstable**2``. The crossing is found as the speed where :math:`\\sigma` reaches the
        ``unstable`` threshold and then one Newton step to :math:`\\sigma = 0`, whose error is of
        order ``unstable**2`` (curvature of a simple crossing, or the :math:`\\sqrt{U - U_c}` split
        of a defective one); the root finder need not be finer than that.
    cross_check : float
        Largest relative difference between a refined sweep crossing and the exact boundary point
        it is matched to before the result carries a note [-]: ``64 sqrt(eps)``. Both routes are
        accurate to about ``unstable**2``; a difference as large as ``unstable`` is not
        round-off but two different crossings.
    probe : float
        Relative offset [-] of the two speeds either side of a boundary point at which its
        direction (stabilising or not) is read, and the first half-width of the bracket about a
        bialternate candidate: ``64 sqrt(eps)``, so that a simple crossing has moved
        :math:`\\sigma` by about ``probe`` :math:`|\\lambda|`, far above round-off.
    probe_growth : float
        Growth [-] (:math:`\\sigma / |\\lambda|_{max}`) that separates a growing branch from
        round-off in the refinement of a crossing and in the bracketing of a bialternate candidate:
        ``eps / probe``, about 2e-10. The round-off real part at a relative distance ``probe`` from a
        defective coalescence is ``eps / sqrt(probe)``, 1,000 times less; a simple crossing exceeds
        it within a relative distance ``probe_growth / (sigma' U / |lambda|)`` of itself.
    round_off_margin : float
        A root grows at a probe speed where its real part exceeds this many times its own
        round-off :math:`\\epsilon \\|A\\|_2 \\kappa` (:math:`\\kappa` its condition number) [-]:
        ``2**4``. The round-off is a bound, pessimistic by orders of magnitude, so sixteen times
        it is never round-off; a slow simple crossing probed at ``probe`` still exceeds it (84
        times for a Peters section crossing at U = 0.1 b omega_alpha with sigma' U = 6e-5 |lambda|).
    real_speed : float
        A computed root U of a speed polynomial or pencil is real where
        :math:`|\\mathrm{Im}\\,U| \\le` ``real_speed`` :math:`|U|` [-]: ``8 sqrt(eps)``, above the
        :math:`\\sqrt{\\epsilon}` split of a double (tangent) real root.
    root_speed : float
        Relative to the largest root (or the balance speed) of a speed problem, roots below it are
        the round-off of roots at U = 0, and two roots closer than it (relative to their size) are
        one [-]: ``2**-30`` (1e-9), ``sqrt(eps) / 16``, which leaves a condition number up to
        :math:`2^{22}` for a simple root.
    singular : float
        Reciprocal condition number (and pivot ratio) below which the shifted bialternate matrix
        is singular to working precision [-]: ``4 eps``.
    ill_conditioned : float
        Reciprocal condition number below which the roots of the reduced-time pencil may be off
        by more than ``hopf_window`` (their relative error is about eps / rcond) [-]: ``2**-33``
        (1.2e-10, so eps / rcond stays below 2e-6 above it).
    hopf_window : float
        Relative half-width [-] about a bialternate candidate speed in which its crossing is
        bracketed: ``2**-10`` (1e-3), hundreds of times the candidate's error on a well
        conditioned pencil.
    hopf_window_wide : float
        The same for an ill-conditioned pencil [-]: ``1/8``; a Peters strip wing with 8 states
        leaves its candidates 3e-3 off.
    """

    unstable: float = 2.0**-20
    real_root: float = 2.0**-20
    zero_frequency: float = 2.0**-10
    speed: float = 2.0**-40
    cross_check: float = 2.0**-20
    probe: float = 2.0**-20
    probe_growth: float = 2.0**-32
    round_off_margin: float = 2.0**4
    real_speed: float = 2.0**-23
    root_speed: float = 2.0**-30
    singular: float = 4.0 * EPS
    ill_conditioned: float = 2.0**-33
    hopf_window: float = 2.0**-10
    hopf_window_wide: float = 2.0**-3


DEFAULT_TOLERANCES = Tolerances()


def eigenvalue_scale(eigenvalues) -> np.ndarray:
    """:math:`|\\lambda|_{max}` [1/s] of each row (last axis) of ``eigenvalues``, kept as an axis.

    A row of zeros has scale 1 (any positive value), so that only a strictly positive real part
    counts as unstable there.
    """
    lam = np.asarray(eigenvalues)
    scale = np.max(np.abs(lam), axis=-1, keepdims=True)
    return np.where(scale > 0.0, scale, 1.0)


def is_unstable(eigenvalues, tolerances: Tolerances = DEFAULT_TOLERANCES) -> np.ndarray:
    """True for every root with :math:`\\sigma > ` ``tolerances.unstable`` :math:`|\\lambda|_{max}`.

    Parameters
    ----------
    eigenvalues : array_like, (..., n) complex
        Roots [1/s]; the last axis is the set of roots of one system at one speed, whose largest
        modulus is the scale.
    tolerances : Tolerances

    Returns
    -------
    ndarray of bool, shape of ``eigenvalues``
    """
    lam = np.asarray(eigenvalues)
    return lam.real > tolerances.unstable * eigenvalue_scale(lam)


def is_real_root(eigenvalues, tolerances: Tolerances = DEFAULT_TOLERANCES) -> np.ndarray:
    """True for every root with :math:`|\\omega| \\le` ``tolerances.real_root`` :math:`|\\lambda|_{max}` (aperiodic)."""
    lam = np.asarray(eigenvalues)
    return np.abs(lam.imag) <= tolerances.real_root * eigenvalue_scale(lam)
