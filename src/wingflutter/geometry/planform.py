r"""Wing planforms: chord law, area, aspect ratio and mean aerodynamic chord.

All planforms are symmetric wings described by one half, from the root ``y = 0`` to the tip
``y = b``. Following the seed paper (Section 3.1), ``b`` is the *semi-span* (root-to-tip length)
and the area ``S`` is that of the whole wing (both halves). The reference quantities are

.. math::

    S = 2 \int_0^b c(y)\,dy, \qquad
    AR = \frac{(2b)^2}{S}, \qquad
    \bar c = \frac{2}{S} \int_0^b c(y)^2\,dy, \qquad
    \bar y = \frac{2}{S} \int_0^b c(y)\,y\,dy,

with ``c(y)`` [m] the local chord, ``AR`` [-] the aspect ratio (seed paper eq. 14),
``\bar c`` [m] the mean aerodynamic chord (MAC) and ``\bar y`` [m] its spanwise position,
the centroid of the half-wing area. For a rectangle ``\bar c = c``; for any planform
``\bar c`` is the chord-weighted mean chord (e.g. Raymer, *Aircraft Design: A Conceptual
Approach*, ch. 7, wing geometry).

Seed paper: "On the Influence of Planform Geometry and Aspect Ratio on Aeroelastic Flutter
Boundaries in Rigid and Flexible Aircraft Wings", Section 3 (eqs. 9-19).
"""

from __future__ import annotations

import abc
import inspect
import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import scipy

from wingflutter.core.validate import InputError, finite_array, in_range, positive
from ._inputs import Rule, resolve
from .consistency import (
    DEFAULT_RTOL,
    Inconsistency,
    check_consistency,
    format_quantity,
    mismatch_message,
    relative_difference,
    unknown_name_error,
)

__all__ = [
    "Planform",
    "RectangularPlanform",
    "TrapezoidalPlanform",
    "EllipticalPlanform",
    "TabulatedPlanform",
    "PlanformIntegrals",
    "Inconsistency",
    "integrate_planform",
    "check_consistency",
    "planform_from_dict",
    "PLANFORM_KINDS",
]

# Stations produced by floating-point arithmetic may overshoot the tip by a few ulps.
_Y_SLACK = 1e-12

_CHECKABLE = frozenset(
    {
        "semi_span",
        "span",
        "root_chord",
        "tip_chord",
        "area",
        "aspect_ratio",
        "mean_aerodynamic_chord",
        "taper_ratio",
        "spanwise_mac_position",
    }
)


# AR = (2 b)^2 / S holds for every planform, so b = sqrt(S AR) / 2 whatever the chord law.
_SEMI_SPAN_FROM_AREA_AND_AR = Rule(
    "semi_span", ("area", "aspect_ratio"), lambda s, ar: 0.5 * math.sqrt(s * ar)
)


def _validate_input(name: str, value) -> float:
    if name == "taper_ratio":
        return positive(name, in_range(name, value, 0.0, 1.0, inclusive=True))
    return positive(name, value)


class Planform(abc.ABC):
    """Common interface of the half-wing planforms (semi-span ``b`` [m], chord law ``c(y)`` [m]).

    Subclasses provide ``semi_span``, ``root_chord``, ``tip_chord``, ``area``,
    ``mean_aerodynamic_chord``, ``spanwise_mac_position()`` and the chord law.
    """

    kind: ClassVar[str]
    _FORMULAS: ClassVar[dict[str, str]] = {}
    # Used by ``from_inputs``: user-facing input names, defining parameters, derivation rules.
    _INPUTS: ClassVar[tuple[str, ...]] = ()
    _REQUIRED: ClassVar[tuple[str, ...]] = ()
    _RULES: ClassVar[tuple[Rule, ...]] = ()

    @abc.abstractmethod
    def _chord_law(self, y: np.ndarray) -> np.ndarray:
        """Chord [m] at validated stations ``0 <= y <= b`` [m]."""

    @abc.abstractmethod
    def _defining_text(self) -> str:
        """The defining parameters with units, e.g. ``"semi_span=4.57 m, chord=1.6 m"``."""

    @abc.abstractmethod
    def to_dict(self) -> dict:
        """Return ``{"kind": ..., <inputs>}`` such that ``planform_from_dict(**d) == self``."""

    @property
    @abc.abstractmethod
    def area(self) -> float:
        """Whole-wing planform area ``S = 2 * int_0^b c(y) dy`` [m^2]."""

    @property
    @abc.abstractmethod
    def mean_aerodynamic_chord(self) -> float:
        """Mean aerodynamic chord ``(2/S) * int_0^b c(y)^2 dy`` [m]."""

    @abc.abstractmethod
    def spanwise_mac_position(self) -> float:
        """Spanwise station of the MAC, ``(2/S) * int_0^b c(y) y dy`` [m] from the root."""

    def chord(self, y):
        """Local chord ``c(y)`` [m].

        Parameters
        ----------
        y : float or array_like
            Spanwise station(s) [m] from the root, each within ``[0, semi_span]``.

        Returns
        -------
        float or numpy.ndarray
            Chord [m], a float for scalar ``y``, else an array of the shape of ``y``.

        Raises
        ------
        InputError
            If a station is not finite or lies outside ``[0, semi_span]``.
        """
        out = self._chord_law(self._span_coordinate(y))
        return float(out) if out.ndim == 0 else out

    def _span_coordinate(self, y) -> np.ndarray:
        arr = finite_array("y", y)
        b = self.semi_span
        slack = _Y_SLACK * b
        outside = (arr < -slack) | (arr > b + slack)
        if np.any(outside):
            bad = np.atleast_1d(arr[outside])
            shown = repr(float(bad[0]))
            if bad.size > 1:
                shown = f"{bad.size} values outside, e.g. {shown}"
            raise InputError(f"y must lie in [0, {b!r}] m (root to tip), got {shown}")
        return np.clip(arr, 0.0, b)

    @property
    def span(self) -> float:
        """Tip-to-tip span ``2 b`` [m]."""
        return 2.0 * self.semi_span

    @property
    def aspect_ratio(self) -> float:
        """Aspect ratio ``AR = (2 b)^2 / S`` [-] (seed paper eq. 14)."""
        return self.span**2 / self.area

    @property
    def taper_ratio(self) -> float:
        """Taper ratio ``tip_chord / root_chord`` [-]."""
        return self.tip_chord / self.root_chord

    def breakpoints(self) -> tuple[float, ...]:
        """Interior stations [m] where the chord law has a kink (none for smooth laws)."""
        return ()

    def checkable_quantities(self) -> frozenset[str]:
        """Names accepted by :meth:`quantity` and :func:`check_consistency`."""
        return _CHECKABLE

    def quantity(self, name: str) -> float:
        """Value of a reference quantity by name, e.g. ``"area"`` [m^2]."""
        if name not in self.checkable_quantities():
            raise unknown_name_error(name, self.checkable_quantities(), "planform quantity")
        if name == "spanwise_mac_position":
            return self.spanwise_mac_position()
        return float(getattr(self, name))

    def formula(self, name: str) -> str | None:
        """The closed form used for quantity ``name``, if any, as plain text."""
        return self._FORMULAS.get(name)

    def basis_phrase(self) -> str:
        """Subject-and-verb phrase for messages, e.g. ``"semi_span=4.57 m, chord=1.6 m give"``."""
        return f"{self._defining_text()} give"

    @classmethod
    def _build(cls, values: dict[str, float]) -> Planform:
        return cls(**{name: values[name] for name in cls._REQUIRED})

    @classmethod
    def _from_redundant(cls, given: dict, rtol: float) -> Planform:
        """Resolve, build and cross-check a planform from redundant inputs (see ``from_inputs``)."""
        rtol = positive("rtol", rtol)
        given = {k: _validate_input(k, v) for k, v in given.items() if v is not None}
        values, origin = resolve(
            given, cls._RULES, cls._REQUIRED, inputs=cls._INPUTS, kind=cls.kind
        )
        derived = [name for name in cls._REQUIRED if origin[name] != {name}]
        sources = sorted(set().union(*(origin[name] for name in cls._REQUIRED)))
        try:
            planform = cls._build(values)
        except InputError as exc:
            if not derived:
                raise
            raise InputError(
                f"{exc} ({', '.join(derived)} derived from the given {', '.join(sources)})"
            ) from None
        basis = planform._defining_text()
        if derived:
            basis += f" (determined by {', '.join(sources)})"
        _check_stated(planform, given, basis=f"{basis} give", rtol=rtol)
        return planform


def _check_stated(planform: Planform, stated: dict[str, float], *, basis: str, rtol: float) -> None:
    """Raise one :class:`InputError` naming every stated quantity that ``planform`` misses.

    A value disagrees when its relative difference from ``planform.quantity(name)`` exceeds
    ``rtol`` [-]; ``basis`` is the subject-and-verb phrase of the messages.
    """
    messages = []
    for name, value in stated.items():
        computed = planform.quantity(name)
        if abs(relative_difference(value, computed)) > rtol:
            messages.append(mismatch_message(name, value, computed, basis=basis, rtol=rtol))
    if messages:
        raise InputError("; ".join(messages))


def _mac_other_chord(mac: float, known: float) -> float:
    """Chord ``x`` [m] that, with chord ``known`` [m], gives a trapezoid MAC ``mac`` [m].

    From ``MAC = (2/3) (x^2 + x z + z^2) / (x + z)`` with ``z = known``:
    ``2 x^2 + (2 z - 3 MAC) x + (2 z^2 - 3 MAC z) = 0``; the larger root is the only candidate.
    """
    lin = 2.0 * known - 3.0 * mac
    const = 2.0 * known**2 - 3.0 * mac * known
    disc = lin**2 - 8.0 * const
    root = (-lin + math.sqrt(disc)) / 4.0 if disc >= 0.0 else -1.0
    if root <= 0.0:
        raise InputError(
            f"mean_aerodynamic_chord={mac!r} m cannot be reached by a trapezoid with a chord of "
            f"{known!r} m (it must exceed 2/3 of the larger chord)"
        )
    return root


def _mac_root_from_sum(chord_sum: float, mac: float) -> float:
    """Root chord [m] from ``Cr + Ct`` [m] and the MAC [m].

    ``MAC = (2/3) (Sigma^2 - Cr Ct) / Sigma`` gives the product ``Cr Ct``; ``Cr`` is the larger
    root of ``x^2 - Sigma x + Cr Ct = 0``, real only for ``Sigma/2 <= MAC < 2 Sigma/3``.
    """
    product = chord_sum**2 - 1.5 * mac * chord_sum
    disc = chord_sum**2 - 4.0 * product
    if product <= 0.0 or disc < 0.0:
        raise InputError(
            f"mean_aerodynamic_chord={mac!r} m is incompatible with root_chord + tip_chord = "
            f"{chord_sum!r} m (a trapezoid needs (Cr + Ct)/2 <= MAC < 2 (Cr + Ct)/3)"
        )
    return 0.5 * (chord_sum + math.sqrt(disc))


@dataclass(frozen=True, kw_only=True, init=False)
class RectangularPlanform(Planform):
    """Constant-chord wing, ``c(y) = c`` (seed paper Section 3.1).

    Closed forms: ``S = 2 b c`` (eq. 9), ``AR = 2 b / c`` (eq. 15), ``MAC = c``,
    ``y_MAC = b / 2``.

    Parameters
    ----------
    semi_span : float
        Root-to-tip length ``b`` [m], > 0.
    chord : float
        Constant chord ``c`` [m], > 0. Stored as the field ``root_chord`` because ``chord`` is
        the chord-law method; ``root_chord=`` is accepted as an alias.
    """

    semi_span: float
    root_chord: float

    kind = "rectangular"
    _FORMULAS = {
        "area": "S = 2 b c",
        "aspect_ratio": "AR = 2 b / c",
        "mean_aerodynamic_chord": "MAC = c",
        "spanwise_mac_position": "y_MAC = b / 2",
        "taper_ratio": "l = 1",
        "span": "2 b",
    }
    _INPUTS = ("semi_span", "chord", "area", "aspect_ratio", "mean_aerodynamic_chord")
    _REQUIRED = ("semi_span", "chord")
    _RULES = (
        Rule("chord", ("mean_aerodynamic_chord",), lambda mac: mac),
        Rule("chord", ("semi_span", "area"), lambda b, s: s / (2.0 * b)),
        Rule("chord", ("semi_span", "aspect_ratio"), lambda b, ar: 2.0 * b / ar),
        Rule("semi_span", ("chord", "area"), lambda c, s: s / (2.0 * c)),
        Rule("semi_span", ("chord", "aspect_ratio"), lambda c, ar: 0.5 * ar * c),
        _SEMI_SPAN_FROM_AREA_AND_AR,
    )

    def __init__(
        self,
        *,
        semi_span: float,
        chord: float | None = None,
        root_chord: float | None = None,
    ):
        if (chord is None) == (root_chord is None):
            raise InputError(
                "give the constant chord once, as chord (or its alias root_chord); "
                f"got chord={chord!r}, root_chord={root_chord!r}"
            )
        name, value = ("chord", chord) if chord is not None else ("root_chord", root_chord)
        object.__setattr__(self, "semi_span", positive("semi_span", semi_span))
        object.__setattr__(self, "root_chord", positive(name, value))

    @classmethod
    def from_inputs(
        cls,
        *,
        semi_span: float | None = None,
        chord: float | None = None,
        area: float | None = None,
        aspect_ratio: float | None = None,
        mean_aerodynamic_chord: float | None = None,
        rtol: float = DEFAULT_RTOL,
    ) -> RectangularPlanform:
        """Build from any two of ``semi_span``, ``chord`` [m], ``area`` [m^2], ``aspect_ratio`` [-].

        ``mean_aerodynamic_chord`` [m] stands for ``chord``. Directly given lengths take priority;
        every other given value must agree with the result within ``rtol`` (relative).

        Raises
        ------
        InputError
            If the inputs are insufficient (naming what is missing), invalid, or disagree by
            more than ``rtol`` (showing the given and the computed value).
        """
        given = dict(
            semi_span=semi_span,
            chord=chord,
            area=area,
            aspect_ratio=aspect_ratio,
            mean_aerodynamic_chord=mean_aerodynamic_chord,
        )
        return cls._from_redundant(given, rtol)

    @property
    def tip_chord(self) -> float:
        """Tip chord [m], equal to the constant chord."""
        return self.root_chord

    @property
    def area(self) -> float:
        """Whole-wing area ``S = 2 b c`` [m^2] (seed paper eq. 9)."""
        return 2.0 * self.semi_span * self.root_chord

    @property
    def aspect_ratio(self) -> float:
        """Aspect ratio ``AR = 2 b / c`` [-] (seed paper eq. 15)."""
        return 2.0 * self.semi_span / self.root_chord

    @property
    def mean_aerodynamic_chord(self) -> float:
        """Mean aerodynamic chord, equal to the constant chord [m]."""
        return self.root_chord

    @property
    def taper_ratio(self) -> float:
        """Taper ratio [-], 1 by definition."""
        return 1.0

    def spanwise_mac_position(self) -> float:
        """Spanwise station of the MAC ``b / 2`` [m] (centroid of the half wing)."""
        return 0.5 * self.semi_span

    def _chord_law(self, y: np.ndarray) -> np.ndarray:
        return np.full_like(y, self.root_chord)

    def _defining_text(self) -> str:
        return (
            f"semi_span={format_quantity('semi_span', self.semi_span)}, "
            f"chord={format_quantity('chord', self.root_chord)}"
        )

    def checkable_quantities(self) -> frozenset[str]:
        return _CHECKABLE | {"chord"}

    def quantity(self, name: str) -> float:
        return self.root_chord if name == "chord" else super().quantity(name)

    @classmethod
    def _build(cls, values: dict[str, float]) -> RectangularPlanform:
        return cls(semi_span=values["semi_span"], chord=values["chord"])

    def to_dict(self) -> dict:
        return {"kind": self.kind, "semi_span": self.semi_span, "chord": self.root_chord}


@dataclass(frozen=True, kw_only=True)
class TrapezoidalPlanform(Planform):
    """Straight-tapered wing, ``c(y) = Cr - (Cr - Ct) y / b`` (seed paper eq. 10).

    Closed forms, with ``l = Ct / Cr``: ``S = b (Cr + Ct)`` (eq. 11),
    ``AR = 4 b / (Cr + Ct)`` (eq. 16), ``MAC = (2/3) Cr (1 + l + l^2) / (1 + l)`` (eq. 18),
    ``y_MAC = (b/3) (1 + 2 l) / (1 + l)``; the chord at ``y_MAC`` equals the MAC.

    Parameters
    ----------
    semi_span : float
        Root-to-tip length ``b`` [m], > 0.
    root_chord : float
        ``Cr`` [m], > 0.
    tip_chord : float
        ``Ct`` [m], ``0 < Ct <= Cr`` (a pointed or reverse-tapered wing can be described by
        :class:`TabulatedPlanform`).
    """

    semi_span: float
    root_chord: float
    tip_chord: float

    kind = "trapezoidal"
    _FORMULAS = {
        "area": "S = b (Cr + Ct)",
        "aspect_ratio": "AR = 4 b / (Cr + Ct)",
        "mean_aerodynamic_chord": "MAC = (2/3) Cr (1 + l + l^2) / (1 + l), l = Ct/Cr",
        "spanwise_mac_position": "y_MAC = (b/3) (1 + 2 l) / (1 + l), l = Ct/Cr",
        "taper_ratio": "l = Ct / Cr",
        "span": "2 b",
    }
    _INPUTS = (
        "semi_span",
        "root_chord",
        "tip_chord",
        "area",
        "aspect_ratio",
        "taper_ratio",
        "mean_aerodynamic_chord",
    )
    _REQUIRED = ("semi_span", "root_chord", "tip_chord")
    # Geometric and area/aspect-ratio relations come before the MAC inversions, which are
    # quadratic and more sensitive to rounding of published data.
    _RULES = (
        Rule("chord_sum", ("root_chord", "tip_chord"), lambda cr, ct: cr + ct),
        Rule("tip_chord", ("root_chord", "taper_ratio"), lambda cr, lam: lam * cr),
        Rule("root_chord", ("tip_chord", "taper_ratio"), lambda ct, lam: ct / lam),
        Rule("tip_chord", ("root_chord", "chord_sum"), lambda cr, sig: sig - cr),
        Rule("root_chord", ("tip_chord", "chord_sum"), lambda ct, sig: sig - ct),
        Rule("root_chord", ("chord_sum", "taper_ratio"), lambda sig, lam: sig / (1.0 + lam)),
        Rule("chord_sum", ("semi_span", "area"), lambda b, s: s / b),
        Rule("chord_sum", ("semi_span", "aspect_ratio"), lambda b, ar: 4.0 * b / ar),
        Rule(
            "tip_chord",
            ("root_chord", "mean_aerodynamic_chord"),
            lambda cr, m: _mac_other_chord(m, cr),
        ),
        Rule(
            "root_chord",
            ("tip_chord", "mean_aerodynamic_chord"),
            lambda ct, m: _mac_other_chord(m, ct),
        ),
        Rule(
            "root_chord",
            ("mean_aerodynamic_chord", "taper_ratio"),
            lambda m, lam: 1.5 * m * (1.0 + lam) / (1.0 + lam + lam**2),
        ),
        Rule("root_chord", ("chord_sum", "mean_aerodynamic_chord"), _mac_root_from_sum),
        Rule("semi_span", ("area", "chord_sum"), lambda s, sig: s / sig),
        Rule("semi_span", ("aspect_ratio", "chord_sum"), lambda ar, sig: 0.25 * ar * sig),
        _SEMI_SPAN_FROM_AREA_AND_AR,
    )

    def __post_init__(self):
        object.__setattr__(self, "semi_span", positive("semi_span", self.semi_span))
        root = positive("root_chord", self.root_chord)
        tip = positive("tip_chord", self.tip_chord)
        if tip > root:
            raise InputError(
                f"tip_chord must not exceed root_chord={root!r} m, got {self.tip_chord!r}"
            )
        object.__setattr__(self, "root_chord", root)
        object.__setattr__(self, "tip_chord", tip)

    @classmethod
    def from_inputs(
        cls,
        *,
        semi_span: float | None = None,
        root_chord: float | None = None,
        tip_chord: float | None = None,
        area: float | None = None,
        aspect_ratio: float | None = None,
        taper_ratio: float | None = None,
        mean_aerodynamic_chord: float | None = None,
        rtol: float = DEFAULT_RTOL,
    ) -> TrapezoidalPlanform:
        """Build from any sufficient three of ``semi_span``, ``root_chord``, ``tip_chord`` [m],
        ``area`` [m^2], ``aspect_ratio`` [-], ``taper_ratio`` [-], ``mean_aerodynamic_chord`` [m].

        Uses ``S = b (Cr + Ct)``, ``AR = 4 b^2 / S``, ``l = Ct / Cr`` and eq. 18 of the seed paper.
        Directly given lengths take priority; every other given value must agree with the
        result within ``rtol`` (relative).

        Raises
        ------
        InputError
            If the inputs are insufficient (naming what is missing), invalid (e.g. ``tip_chord``
            larger than ``root_chord``), or disagree by more than ``rtol``, e.g.
            ``"area: given 25 m^2 but semi_span=7.95 m, root_chord=2.833 m, tip_chord=0.895 m
            give 29.64 m^2 (mismatch 18.6 % > 0.5 %)"``.
        """
        given = dict(
            semi_span=semi_span,
            root_chord=root_chord,
            tip_chord=tip_chord,
            area=area,
            aspect_ratio=aspect_ratio,
            taper_ratio=taper_ratio,
            mean_aerodynamic_chord=mean_aerodynamic_chord,
        )
        return cls._from_redundant(given, rtol)

    @property
    def area(self) -> float:
        """Whole-wing area ``S = b (Cr + Ct)`` [m^2] (seed paper eq. 11)."""
        return self.semi_span * (self.root_chord + self.tip_chord)

    @property
    def aspect_ratio(self) -> float:
        """Aspect ratio ``AR = 4 b / (Cr + Ct)`` [-] (seed paper eq. 16)."""
        return 4.0 * self.semi_span / (self.root_chord + self.tip_chord)

    @property
    def mean_aerodynamic_chord(self) -> float:
        """MAC ``(2/3) Cr (1 + l + l^2) / (1 + l)`` [m] (seed paper eq. 18)."""
        lam = self.taper_ratio
        return 2.0 / 3.0 * self.root_chord * (1.0 + lam + lam**2) / (1.0 + lam)

    def spanwise_mac_position(self) -> float:
        """Spanwise station of the MAC ``(b/3) (1 + 2 l) / (1 + l)`` [m]."""
        lam = self.taper_ratio
        return self.semi_span / 3.0 * (1.0 + 2.0 * lam) / (1.0 + lam)

    def _chord_law(self, y: np.ndarray) -> np.ndarray:
        return self.root_chord - (self.root_chord - self.tip_chord) * (y / self.semi_span)

    def _defining_text(self) -> str:
        return (
            f"semi_span={format_quantity('semi_span', self.semi_span)}, "
            f"root_chord={format_quantity('root_chord', self.root_chord)}, "
            f"tip_chord={format_quantity('tip_chord', self.tip_chord)}"
        )

    def to_dict(self) -> dict:
        return {
            "kind": self.kind,
            "semi_span": self.semi_span,
            "root_chord": self.root_chord,
            "tip_chord": self.tip_chord,
        }


@dataclass(frozen=True, kw_only=True)
class EllipticalPlanform(Planform):
    """Elliptical wing, ``c(y) = c0 sqrt(1 - (y/b)^2)`` (seed paper eq. 12).

    Closed forms: ``S = (pi/2) b c0`` (eq. 13), ``AR = 8 b / (pi c0)`` (eq. 17),
    ``MAC = 8 c0 / (3 pi)`` and ``y_MAC = 4 b / (3 pi)``.

    The MAC follows from ``int_0^b c^2 dy = (2/3) b c0^2``, so
    ``MAC = (2/S) (2/3) b c0^2 = 8 c0 / (3 pi) ~ 0.849 c0``. The seed paper's eq. 19 prints
    ``4 c0 / (3 pi)``, half that value; it is a misprint (it would put the MAC below the chord at
    ``y = 0.92 b``) and is not used here. Its Table 3 also lists MAC = c0 = 1.55 m, matching
    neither.

    Parameters
    ----------
    semi_span : float
        Root-to-tip length ``b`` [m], > 0.
    root_chord : float
        Root chord ``c0`` [m], > 0. The tip chord is zero.
    """

    semi_span: float
    root_chord: float

    kind = "elliptical"
    _FORMULAS = {
        "area": "S = (pi/2) b c0",
        "aspect_ratio": "AR = 8 b / (pi c0)",
        "mean_aerodynamic_chord": "MAC = 8 c0 / (3 pi)",
        "spanwise_mac_position": "y_MAC = 4 b / (3 pi)",
        "taper_ratio": "l = 0",
        "tip_chord": "c(b) = 0",
        "span": "2 b",
    }
    _INPUTS = ("semi_span", "root_chord", "area", "aspect_ratio", "mean_aerodynamic_chord")
    _REQUIRED = ("semi_span", "root_chord")
    _RULES = (
        Rule("root_chord", ("mean_aerodynamic_chord",), lambda m: 3.0 * math.pi * m / 8.0),
        Rule("root_chord", ("semi_span", "area"), lambda b, s: 2.0 * s / (math.pi * b)),
        Rule("root_chord", ("semi_span", "aspect_ratio"), lambda b, ar: 8.0 * b / (math.pi * ar)),
        Rule("semi_span", ("root_chord", "area"), lambda c0, s: 2.0 * s / (math.pi * c0)),
        Rule("semi_span", ("root_chord", "aspect_ratio"), lambda c0, ar: math.pi * ar * c0 / 8.0),
        _SEMI_SPAN_FROM_AREA_AND_AR,
    )

    def __post_init__(self):
        object.__setattr__(self, "semi_span", positive("semi_span", self.semi_span))
        object.__setattr__(self, "root_chord", positive("root_chord", self.root_chord))

    @classmethod
    def from_inputs(
        cls,
        *,
        semi_span: float | None = None,
        root_chord: float | None = None,
        area: float | None = None,
        aspect_ratio: float | None = None,
        mean_aerodynamic_chord: float | None = None,
        rtol: float = DEFAULT_RTOL,
    ) -> EllipticalPlanform:
        """Build from any sufficient two of ``semi_span`` [m], ``root_chord`` [m], ``area`` [m^2],
        ``aspect_ratio`` [-], ``mean_aerodynamic_chord`` [m] (the MAC alone fixes ``c0``).

        Directly given lengths take priority; every other given value must agree with the
        result within ``rtol`` (relative).

        Raises
        ------
        InputError
            If the inputs are insufficient (naming what is missing), invalid, or disagree by
            more than ``rtol`` (showing the given and the computed value).
        """
        given = dict(
            semi_span=semi_span,
            root_chord=root_chord,
            area=area,
            aspect_ratio=aspect_ratio,
            mean_aerodynamic_chord=mean_aerodynamic_chord,
        )
        return cls._from_redundant(given, rtol)

    @property
    def tip_chord(self) -> float:
        """Tip chord [m], zero for an ellipse."""
        return 0.0

    @property
    def area(self) -> float:
        """Whole-wing area ``S = (pi/2) b c0`` [m^2] (seed paper eq. 13)."""
        return 0.5 * math.pi * self.semi_span * self.root_chord

    @property
    def aspect_ratio(self) -> float:
        """Aspect ratio ``AR = 8 b / (pi c0)`` [-] (seed paper eq. 17)."""
        return 8.0 * self.semi_span / (math.pi * self.root_chord)

    @property
    def mean_aerodynamic_chord(self) -> float:
        """MAC ``8 c0 / (3 pi)`` [m] (the seed paper's eq. 19 misprints ``4 c0 / (3 pi)``)."""
        return 8.0 * self.root_chord / (3.0 * math.pi)

    def spanwise_mac_position(self) -> float:
        """Spanwise station of the MAC ``4 b / (3 pi)`` [m] (centroid of the half ellipse)."""
        return 4.0 * self.semi_span / (3.0 * math.pi)

    def _chord_law(self, y: np.ndarray) -> np.ndarray:
        eta = y / self.semi_span
        return self.root_chord * np.sqrt(np.clip(1.0 - eta**2, 0.0, None))

    def _defining_text(self) -> str:
        return (
            f"semi_span={format_quantity('semi_span', self.semi_span)}, "
            f"root_chord={format_quantity('root_chord', self.root_chord)}"
        )

    def to_dict(self) -> dict:
        return {"kind": self.kind, "semi_span": self.semi_span, "root_chord": self.root_chord}


@dataclass(frozen=True, kw_only=True)
class TabulatedPlanform(Planform):
    """Chord given at spanwise stations, linearly interpolated in between.

    On each segment ``[y_i, y_(i+1)]`` of length ``h`` with end chords ``c_i``, ``c_(i+1)`` the
    integrals are exact:

    * ``int c dy = h (c_i + c_(i+1)) / 2``
    * ``int c^2 dy = h (c_i^2 + c_i c_(i+1) + c_(i+1)^2) / 3``
    * ``int c y dy = h (c_i (2 y_i + y_(i+1)) + c_(i+1) (y_i + 2 y_(i+1))) / 6``

    Parameters
    ----------
    stations : array_like of float
        Spanwise stations ``y`` [m] from the root, at least two, starting at 0 and strictly
        increasing; the last one is the semi-span. Stored as a tuple.
    chords : array_like of float
        Chord [m] at each station, >= 0, with a positive root chord. Stored as a tuple.
    """

    stations: tuple[float, ...]
    chords: tuple[float, ...]

    kind = "tabulated"
    _FORMULAS = {
        "area": "S = 2 int_0^b c dy (piecewise linear c)",
        "aspect_ratio": "AR = (2 b)^2 / S",
        "mean_aerodynamic_chord": "MAC = (2/S) int_0^b c^2 dy (piecewise linear c)",
        "spanwise_mac_position": "y_MAC = (2/S) int_0^b c y dy",
        "taper_ratio": "l = c(b) / c(0)",
        "span": "2 b",
    }

    def __post_init__(self):
        y = finite_array("stations", self.stations, ndim=1)
        c = finite_array("chords", self.chords, ndim=1)
        if y.size < 2:
            raise InputError(
                f"stations must hold at least 2 values (root and tip), got {self.stations!r}"
            )
        if c.size != y.size:
            raise InputError(
                f"chords must have one value per station: got {c.size} chords for {y.size} stations"
            )
        if y[0] != 0.0:
            raise InputError(f"stations must start at 0 (the wing root), got stations[0]={y[0]!r}")
        steps = np.diff(y)
        if np.any(steps <= 0.0):
            i = int(np.argmax(steps <= 0.0)) + 1
            raise InputError(
                f"stations must be strictly increasing, got stations[{i}]={y[i]!r} after "
                f"stations[{i - 1}]={y[i - 1]!r}"
            )
        if np.any(c < 0.0):
            i = int(np.argmax(c < 0.0))
            raise InputError(f"chords must be non-negative, got chords[{i}]={c[i]!r}")
        if c[0] <= 0.0:
            raise InputError(f"chords[0] (the root chord) must be positive, got {c[0]!r}")
        object.__setattr__(self, "stations", tuple(float(v) for v in y))
        object.__setattr__(self, "chords", tuple(float(v) for v in c))

    @classmethod
    def from_inputs(
        cls,
        *,
        stations,
        chords,
        area: float | None = None,
        aspect_ratio: float | None = None,
        mean_aerodynamic_chord: float | None = None,
        rtol: float = DEFAULT_RTOL,
    ) -> TabulatedPlanform:
        """Build from the chord table and check optional stated ``area`` [m^2],
        ``aspect_ratio`` [-] and ``mean_aerodynamic_chord`` [m] against it within ``rtol``.

        Raises
        ------
        InputError
            If the table is invalid or a stated value disagrees by more than ``rtol``.
        """
        rtol = positive("rtol", rtol)
        planform = cls(stations=stations, chords=chords)
        stated = dict(
            area=area, aspect_ratio=aspect_ratio, mean_aerodynamic_chord=mean_aerodynamic_chord
        )
        stated = {k: _validate_input(k, v) for k, v in stated.items() if v is not None}
        _check_stated(planform, stated, basis=planform.basis_phrase(), rtol=rtol)
        return planform

    @property
    def semi_span(self) -> float:
        """Semi-span ``b`` [m], the last station."""
        return self.stations[-1]

    @property
    def root_chord(self) -> float:
        """Chord at the root [m]."""
        return self.chords[0]

    @property
    def tip_chord(self) -> float:
        """Chord at the tip [m]."""
        return self.chords[-1]

    def _segment_integrals(self) -> tuple[float, float, float]:
        y = np.asarray(self.stations)
        c = np.asarray(self.chords)
        h = np.diff(y)
        c0, c1, y0, y1 = c[:-1], c[1:], y[:-1], y[1:]
        first = float(np.sum(h * (c0 + c1)) / 2.0)
        second = float(np.sum(h * (c0**2 + c0 * c1 + c1**2)) / 3.0)
        moment = float(np.sum(h * (c0 * (2.0 * y0 + y1) + c1 * (y0 + 2.0 * y1))) / 6.0)
        return first, second, moment

    @property
    def area(self) -> float:
        """Whole-wing area ``S = 2 int_0^b c dy`` [m^2], exact for the piecewise-linear law."""
        return 2.0 * self._segment_integrals()[0]

    @property
    def mean_aerodynamic_chord(self) -> float:
        """MAC ``(2/S) int_0^b c^2 dy`` [m], exact for the piecewise-linear law."""
        first, second, _ = self._segment_integrals()
        return second / first

    def spanwise_mac_position(self) -> float:
        """Spanwise station of the MAC ``(2/S) int_0^b c y dy`` [m]."""
        first, _, moment = self._segment_integrals()
        return moment / first

    def breakpoints(self) -> tuple[float, ...]:
        """The interior stations [m], where the interpolated chord law has kinks."""
        return self.stations[1:-1]

    def _chord_law(self, y: np.ndarray) -> np.ndarray:
        return np.interp(y, self.stations, self.chords)

    def _defining_text(self) -> str:
        return (
            f"the chord table of {len(self.stations)} stations over "
            f"semi_span={format_quantity('semi_span', self.semi_span)}"
        )

    def basis_phrase(self) -> str:
        return f"{self._defining_text()} gives"

    def to_dict(self) -> dict:
        return {"kind": self.kind, "stations": list(self.stations), "chords": list(self.chords)}


@dataclass(frozen=True, kw_only=True)
class PlanformIntegrals:
    """Reference quantities of a planform obtained by numerical quadrature.

    Attributes
    ----------
    area : float
        ``S = 2 int_0^b c dy`` [m^2].
    aspect_ratio : float
        ``(2 b)^2 / S`` [-].
    mean_aerodynamic_chord : float
        ``(2/S) int_0^b c^2 dy`` [m].
    spanwise_mac_position : float
        ``(2/S) int_0^b c y dy`` [m].
    """

    area: float
    aspect_ratio: float
    mean_aerodynamic_chord: float
    spanwise_mac_position: float


def integrate_planform(planform: Planform, *, rtol: float = 1e-12) -> PlanformIntegrals:
    """Compute S, AR, MAC and its station by adaptive quadrature of the chord law.

    Independent of the closed forms (it only calls ``planform.chord``), hence a cross-check of
    them. Integrals of ``c``, ``c^2`` and ``c y`` over ``[0, b]`` use
    :func:`scipy.integrate.quad` (QUADPACK QAGS/QAGP) split at ``planform.breakpoints()``.

    Parameters
    ----------
    planform : Planform
        Any planform.
    rtol : float, optional
        Relative accuracy requested from ``quad`` [-].

    Returns
    -------
    PlanformIntegrals
    """
    b = planform.semi_span
    points = planform.breakpoints() or None
    limit = 100 + 4 * len(points or ())

    def integral(integrand) -> float:
        value, _ = scipy.integrate.quad(integrand, 0.0, b, points=points, epsabs=0.0, epsrel=rtol, limit=limit)
        return value

    first = integral(planform.chord)
    second = integral(lambda y: planform.chord(y) ** 2)
    moment = integral(lambda y: planform.chord(y) * y)
    area = 2.0 * first
    return PlanformIntegrals(
        area=area,
        aspect_ratio=(2.0 * b) ** 2 / area,
        mean_aerodynamic_chord=second / first,
        spanwise_mac_position=moment / first,
    )


#: Planform classes by the ``kind`` name used in input files.
PLANFORM_KINDS: dict[str, type[Planform]] = {
    cls.kind: cls
    for cls in (RectangularPlanform, TrapezoidalPlanform, EllipticalPlanform, TabulatedPlanform)
}


def planform_from_dict(kind: str, **kwargs) -> Planform:
    """Build a planform from its kind name and inputs, as read from an input file.

    Parameters
    ----------
    kind : str
        ``"rectangular"``, ``"trapezoidal"``, ``"elliptical"`` or ``"tabulated"``
        (case and surrounding blanks ignored).
    **kwargs
        Keyword arguments of the class's ``from_inputs`` (redundant values are cross-checked),
        e.g. ``semi_span=4.57, chord=1.6`` for a rectangle.

    Returns
    -------
    Planform

    Raises
    ------
    InputError
        For an unknown kind or keyword (suggesting the nearest valid one) and for any error of
        ``from_inputs``.
    """
    if not isinstance(kind, str):
        raise InputError(f"kind must be a string naming the planform, got {kind!r}")
    key = kind.strip().lower()
    if key not in PLANFORM_KINDS:
        raise unknown_name_error(kind, PLANFORM_KINDS, "planform kind")
    cls = PLANFORM_KINDS[key]
    parameters = inspect.signature(cls.from_inputs).parameters
    accepted = set(parameters)
    for name in kwargs:
        if name not in accepted:
            raise unknown_name_error(name, accepted, f"{key} planform input")
    # Inputs without a default (the chord table of a tabulated planform) cannot be derived.
    needed = [name for name, p in parameters.items() if p.default is inspect.Parameter.empty]
    missing = [name for name in needed if name not in kwargs]
    if missing:
        raise InputError(
            f"missing {key} planform input {', '.join(repr(m) for m in missing)}: "
            f"a {key} planform needs {' and '.join(needed)}"
        )
    planform = cls.from_inputs(**kwargs)
    _check_float_range(planform)
    return planform


def _check_float_range(planform: Planform) -> None:
    """Refuse a planform whose reference quantities leave the normal floating-point range.

    Every input may be finite and positive while ``S = 2 b c`` [m^2] underflows (``c = 1e-320`` m)
    or ``AR = (2 b)^2 / S`` [-] overflows; the analyses divide by them.
    """
    values = {}
    for name in ("area", "aspect_ratio", "mean_aerodynamic_chord"):
        try:
            with np.errstate(all="ignore"):
                values[name] = float(getattr(planform, name))
        except (ZeroDivisionError, OverflowError):
            values[name] = math.nan
    bad = {k: v for k, v in values.items() if not (math.isfinite(v) and v >= np.finfo(float).tiny)}
    if bad:
        shown = ", ".join(f"{k} = {format_quantity(k, float(v))}" for k, v in bad.items())
        raise InputError(f"{planform.basis_phrase()} {shown}: outside the floating-point range of the analysis")
