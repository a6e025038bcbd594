"""The flight envelope a wing must be cleared in: the design dive speed against altitude and the margin.

The design dive speed of an altitude H is the lower of the dive speed V_D [m/s EAS] (a constant,
or a table against altitude) and the speed of the dive Mach number M_D there,

.. math::

    V_{D,EAS}(H) = \\min\\left(V_D(H),\\; M_D\\, a(H) \\sqrt{\\rho(H)/\\rho_0}\\right),

the V_D / M_D boundary of CS 25.335 drawn in equivalent airspeed (a(H) and rho(H) of the
standard atmosphere). The clearance rules enlarge it by a factor on EAS:

* ``"cs25"``: CS 25.629(b)(1) / 14 CFR 25.629(b)(1), aeroelastic stability inside the V_D / M_D
  envelope enlarged by 15 % in equivalent airspeed at constant Mach number and at constant
  altitude: the factor 1.15;
* ``"far23"``: 14 CFR 23.629 (the pre-2017 amendment's rational-analysis rule, and the usual
  practice for light aircraft), free from flutter up to 1.2 V_D: the factor 1.2;
* or any factor >= 1.

At constant altitude the enlarged speed is ``factor`` V_D,EAS(H). At constant Mach the enlargement
reaches the points of the M_D line below the crossover altitude, whose EAS is never above the
constant-altitude enlargement of the same altitude, so the requirement at an altitude is
``factor`` V_D,EAS(H) in both readings (docs/theory.md, "Flight envelope and clearance").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from wingflutter.atmosphere.standard import SEA_LEVEL_DENSITY, check_altitude, standard_atmosphere
from wingflutter.core.validate import InputError, in_range, positive

MARGIN_RULES = {"cs25": 1.15, "far23": 1.2}
"""The clearance factors on the design dive speed V_D (EAS) of the named rules (module docstring)."""
RULE_NAMES = {"cs25": "CS 25.629 / 14 CFR 25.629", "far23": "14 CFR 23.629"}
MAX_MARGIN_FACTOR = 3.0
"""Largest margin factor accepted [-]: the rules ask 1.15 to 1.2; a factor of 15 is a percentage
given where a factor belongs, refused rather than read as a 1,400 % margin."""
DAMPING_RANGE = (-1.0, 1.0)
"""The required damping g_req [-] accepted (a damping g of magnitude one is already a full cycle's decay)."""


@dataclass(frozen=True, kw_only=True)
class DiveSpeedTable:
    """V_D [m/s EAS] at altitudes H [m], interpolated linearly between them.

    Parameters
    ----------
    altitudes : sequence of float
        H [m], at least two, strictly increasing, inside the standard atmosphere.
    speeds : sequence of float
        V_D [m/s EAS] at each altitude, positive.
    """

    altitudes: tuple[float, ...]
    speeds: tuple[float, ...]

    def __post_init__(self) -> None:
        heights = tuple(check_altitude(h, "dive_speed_table.altitudes") for h in _numbers(self.altitudes, "dive_speed_table.altitudes"))
        speeds = tuple(positive("dive_speed_table.speeds", v) for v in _numbers(self.speeds, "dive_speed_table.speeds"))
        if len(heights) < 2 or len(heights) != len(speeds):
            raise InputError(f"dive_speed_table needs two or more altitudes and as many speeds, got {len(heights)} "
                             f"altitudes and {len(speeds)} speeds")
        if any(b <= a for a, b in zip(heights, heights[1:])):
            raise InputError(f"dive_speed_table.altitudes must increase strictly, got {list(self.altitudes)!r}")
        object.__setattr__(self, "altitudes", heights)
        object.__setattr__(self, "speeds", speeds)

    def at(self, altitude: float) -> float:
        """V_D [m/s EAS] at ``altitude`` [m], inside the table's altitudes."""
        lo, hi = self.altitudes[0], self.altitudes[-1]
        if not lo <= altitude <= hi:
            raise InputError(f"altitude {altitude:g} m lies outside dive_speed_table.altitudes ({lo:g} to {hi:g} m)")
        return float(np.interp(altitude, self.altitudes, self.speeds))


@dataclass(frozen=True, kw_only=True)
class FlightEnvelope:
    """The altitudes, design dive speeds and clearance margin of a flutter clearance.

    Parameters
    ----------
    altitudes : sequence of float
        H [m] (geopotential) at which the wing is cleared; stored in increasing order, each once.
    dive_speed_eas : float, optional
        V_D [m/s EAS], the same at every altitude.
    dive_mach : float, optional
        M_D [-], 0 < M_D < 1.
    dive_speed_table : DiveSpeedTable, optional
        V_D [m/s EAS] against altitude, instead of ``dive_speed_eas``.
    margin : str or float
        The factor on V_D (EAS) flutter and divergence must stay above: a rule of
        :data:`MARGIN_RULES` (default ``"cs25"``, 1.15) or a number in [1, :data:`MAX_MARGIN_FACTOR`].
        Stored as the number; :attr:`rule` keeps the rule's name (None for a number).
    required_damping : float
        g_req [-]: a mode whose damping g rises above it fails the clearance as flutter does
        (0: the flutter speed itself; -0.03 a usual flight-test criterion).
    """

    altitudes: tuple[float, ...]
    dive_speed_eas: float | None = None
    dive_mach: float | None = None
    dive_speed_table: DiveSpeedTable | None = None
    margin: float | str = "cs25"
    required_damping: float = 0.0
    rule: str | None = field(init=False, default=None)

    def __post_init__(self) -> None:
        heights = sorted({check_altitude(h, "altitudes") for h in _numbers(self.altitudes, "altitudes")})
        if not heights:
            raise InputError("altitudes must hold at least one altitude [m]")
        object.__setattr__(self, "altitudes", tuple(heights))
        if self.dive_speed_eas is None and self.dive_mach is None and self.dive_speed_table is None:
            raise InputError("the envelope needs a dive speed: give dive_speed_eas, dive_mach or dive_speed_table")
        if self.dive_speed_eas is not None and self.dive_speed_table is not None:
            raise InputError("dive_speed_eas and dive_speed_table both given: give one of them")
        if self.dive_speed_eas is not None:
            object.__setattr__(self, "dive_speed_eas", positive("dive_speed_eas", self.dive_speed_eas))
        if self.dive_mach is not None:
            object.__setattr__(self, "dive_mach", in_range("dive_mach", self.dive_mach, 0.0, 1.0))
        if self.dive_speed_table is not None:
            if not isinstance(self.dive_speed_table, DiveSpeedTable):
                raise InputError(f"dive_speed_table must be a DiveSpeedTable, got {self.dive_speed_table!r}")
            for h in (heights[0], heights[-1]):
                self.dive_speed_table.at(h)
        if isinstance(self.margin, str):
            if self.margin not in MARGIN_RULES:
                raise InputError(f"margin must be {' or '.join(repr(k) for k in MARGIN_RULES)} or a factor from 1 to "
                                 f"{MAX_MARGIN_FACTOR:g}, got {self.margin!r}")
            object.__setattr__(self, "rule", self.margin)
            object.__setattr__(self, "margin", MARGIN_RULES[self.margin])
        factor = in_range("margin", self.margin, 1.0, MAX_MARGIN_FACTOR, inclusive=True)
        object.__setattr__(self, "margin", factor)
        object.__setattr__(self, "required_damping",
                           in_range("required_damping", self.required_damping, *DAMPING_RANGE, inclusive=True))

    @property
    def margin_label(self) -> str:
        """The margin as text: ``1.15 V_D (CS 25.629 / 14 CFR 25.629)`` or ``1.25 V_D``."""
        rule = "" if self.rule is None else f" ({RULE_NAMES[self.rule]})"
        return f"{self.margin:g} V_D{rule}"

    def dive_speed(self, altitude: float) -> tuple[float, str]:
        """V_D,EAS(H) [m/s] at ``altitude`` [m] and what sets it there: ``"V_D"`` or ``"M_D"``."""
        limits = []
        if self.dive_speed_table is not None:
            limits.append((self.dive_speed_table.at(altitude), "V_D"))
        if self.dive_speed_eas is not None:
            limits.append((self.dive_speed_eas, "V_D"))
        if self.dive_mach is not None:
            air = standard_atmosphere(altitude)
            limits.append((self.dive_mach * air.speed_of_sound * math.sqrt(air.density / SEA_LEVEL_DENSITY), "M_D"))
        return min(limits, key=lambda limit: limit[0])

    def required_speed(self, altitude: float) -> float:
        """``margin`` V_D,EAS(H) [m/s EAS]: the speed below which no flutter nor divergence may lie."""
        return self.margin * self.dive_speed(altitude)[0]


def _numbers(values, name: str) -> tuple:
    if not isinstance(values, (list, tuple, np.ndarray)):
        raise InputError(f"{name} must be a list of numbers, got {values!r}")
    return tuple(values)


__all__ = ["DAMPING_RANGE", "DiveSpeedTable", "FlightEnvelope", "MARGIN_RULES", "MAX_MARGIN_FACTOR", "RULE_NAMES"]
