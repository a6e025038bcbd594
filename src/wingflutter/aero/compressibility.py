"""Subsonic compressibility of the circulatory lift: the Prandtl-Glauert rule.

Linearised subsonic flow past a thin aerofoil is incompressible flow past the same aerofoil
stretched by :math:`1/\\beta` along the stream, :math:`\\beta = \\sqrt{1 - M^2}` (Glauert, Proc. R.
Soc. A 118, 1928; Anderson, *Modern Compressible Flow*, sec. 9.6), so that every steady pressure
coefficient, and with it the lift slope, grows by :math:`1/\\beta`:

.. math::

    C_{L\\alpha}(M) = \\frac{C_{L\\alpha}(0)}{\\sqrt{1 - M^2}} .

wingflutter applies it to the lift slope of the **circulatory** loads only (the terms that carry
:math:`C_{L\\alpha}` in :mod:`wingflutter.aero.quasi_steady`); the apparent-mass terms, and the
shape of C(k), stay those of incompressible theory. The Mach number is a fixed reference value of
the model (``mach``), not the Mach number of each swept speed: the models are evaluated at one
Mach number, and a flutter point is consistent when that number is its own flutter Mach number
(a matched point, :func:`wingflutter.flutter.analysis.flutter_at`). The rule has no transonic dip:
results above M ~ 0.7 carry a note (:data:`TRANSONIC_MACH`).
"""

from __future__ import annotations

import math
from dataclasses import replace

from wingflutter.core.validate import InputError, finite

COMPRESSIBILITY_LAWS = ("none", "prandtl-glauert")
"""``"none"``: incompressible (the default); ``"prandtl-glauert"``: C_L_alpha / sqrt(1 - M^2)."""
TRANSONIC_MACH = 0.7
"""Flutter Mach number [-] above which a result notes that no transonic effect is modelled: past
it, shock waves form on the usual aerofoils and the flutter boundary of a wing dips towards
M = 1 (the transonic dip, e.g. of the AGARD 445.6 wing, Yates, NASA TM-100492, 1987), which
linear subsonic aerodynamics, corrected or not, cannot show."""


def check_compressibility(law, mach) -> float:
    """The reference Mach number ``mach`` as a float, the ``law`` checked (one-line :class:`InputError`)."""
    if not isinstance(law, str) or law not in COMPRESSIBILITY_LAWS:
        raise InputError(f"compressibility must be one of {', '.join(repr(x) for x in COMPRESSIBILITY_LAWS)}, got {law!r}")
    value = finite("mach", mach)
    if value < 0.0:
        raise InputError(f"mach must be non-negative, got {mach!r}")
    if value >= 1.0:
        raise InputError(f"mach must be below 1 (the aerodynamic models are subsonic), got {mach!r}")
    return value


def lift_slope_factor(law: str, mach: float) -> float:
    """C_L_alpha(M) / C_L_alpha(0) [-]: 1 for ``"none"``, 1 / sqrt(1 - M^2) for ``"prandtl-glauert"``."""
    value = check_compressibility(law, mach)
    return 1.0 if law == "none" else 1.0 / math.sqrt(1.0 - value * value)


class Compressible:
    """What the section and strip models share of the compressibility law.

    The models declare the fields ``lift_slope`` [1/rad], ``compressibility`` (one of
    :data:`COMPRESSIBILITY_LAWS`) and ``mach`` (the reference Mach number, 0 <= M < 1).
    """

    @property
    def circulatory_lift_slope(self) -> float:
        """C_L_alpha [1/rad] of the circulatory loads at the reference Mach number."""
        return float(self.lift_slope) * lift_slope_factor(self.compressibility, self.mach)

    @property
    def mach_dependent(self) -> bool:
        """True if the loads change with the reference Mach number (a compressibility law other than ``"none"``)."""
        return self.compressibility != "none"

    def compressibility_options(self) -> dict:
        """``compressibility`` and ``mach`` for output files; empty for an incompressible model."""
        if self.compressibility == "none":
            return {}
        return {"compressibility": self.compressibility, "mach": self.mach}

    def at_mach(self, mach):
        """The same model at the reference Mach number ``mach`` [-] (no change with ``compressibility = "none"``)."""
        return replace(self, mach=mach)


__all__ = ["COMPRESSIBILITY_LAWS", "Compressible", "TRANSONIC_MACH", "check_compressibility", "lift_slope_factor"]
