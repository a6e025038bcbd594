"""Comparison of stated planform quantities with the values a planform implies.

Published wing data often list redundant quantities (span, chords, area, aspect ratio, mean
aerodynamic chord) that do not agree with each other. The helpers here compare each stated
value with the one computed from the planform and explain any difference beyond a relative
tolerance, so that the disagreement can be reported rather than silently absorbed.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass

from wingflutter.core.validate import InputError, finite

#: Relative tolerance below which a stated value is taken to agree with the computed one.
#: 0.5 % covers rounding of published data to three significant figures.
DEFAULT_RTOL = 0.005

#: Unit of each planform quantity, as written in messages.
UNITS = {
    "semi_span": "m",
    "span": "m",
    "chord": "m",
    "root_chord": "m",
    "tip_chord": "m",
    "area": "m^2",
    "aspect_ratio": "",
    "mean_aerodynamic_chord": "m",
    "taper_ratio": "",
    "spanwise_mac_position": "m",
}


@dataclass(frozen=True, kw_only=True)
class Inconsistency:
    """A stated planform quantity that disagrees with the value the planform implies.

    Attributes
    ----------
    quantity : str
        Name of the quantity, e.g. ``"area"``.
    stated : float
        Value given by the source, in SI units (see ``unit``).
    computed : float
        Value computed from the planform's defining parameters, same unit.
    relative_difference : float
        Signed ``(computed - stated) / |stated|`` [-].
    unit : str
        Unit of ``stated`` and ``computed`` (empty for dimensionless quantities).
    explanation : str
        One-line human-readable account naming both values and the formula used.
    """

    quantity: str
    stated: float
    computed: float
    relative_difference: float
    unit: str
    explanation: str


def format_quantity(name: str, value: float) -> str:
    """Return ``value`` with four significant digits and the unit of quantity ``name``."""
    unit = UNITS.get(name, "")
    text = f"{value:.4g}"
    return f"{text} {unit}" if unit else text


def relative_difference(stated: float, computed: float) -> float:
    """Return ``(computed - stated) / |stated|`` [-]; infinite if only ``stated`` is zero."""
    if stated == 0.0:
        return 0.0 if computed == 0.0 else math.copysign(math.inf, computed)
    return (computed - stated) / abs(stated)


def mismatch_message(
    quantity: str,
    stated: float,
    computed: float,
    *,
    basis: str,
    rtol: float,
    verb: str = "given",
    formula: str | None = None,
) -> str:
    """Describe a disagreement between a stated and a computed quantity.

    Parameters
    ----------
    quantity : str
        Quantity name.
    stated, computed : float
        The two values, in the SI unit of ``quantity``.
    basis : str
        What the computed value derives from, ending in a verb, e.g.
        ``"semi_span=7.95 m, root_chord=2.833 m, tip_chord=0.895 m give"``.
    rtol : float
        Tolerance that was exceeded [-].
    verb : str
        ``"given"`` for inputs, ``"stated"`` for published values.
    formula : str, optional
        Formula used for ``computed``, appended as "by <formula>".

    Returns
    -------
    str
        e.g. ``"area: given 25 m^2 but semi_span=7.95 m, ... give 29.64 m^2
        (mismatch 18.6 % > 0.5 %)"``.
    """
    rel = abs(relative_difference(stated, computed))
    how = f" by {formula}" if formula else ""
    return (
        f"{quantity}: {verb} {format_quantity(quantity, stated)} but {basis} "
        f"{format_quantity(quantity, computed)}{how} "
        f"(mismatch {100.0 * rel:.3g} % > {100.0 * rtol:g} %)"
    )


def unknown_name_error(name: str, valid, what: str) -> InputError:
    """Build an InputError for an unknown keyword, suggesting the closest valid one."""
    valid = sorted(valid)
    close = difflib.get_close_matches(name, valid, n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    return InputError(f"unknown {what} {name!r}{hint} (valid: {', '.join(valid)})")


def check_consistency(planform, *, rtol: float = DEFAULT_RTOL, **stated) -> list[Inconsistency]:
    """List the stated quantities that disagree with ``planform`` by more than ``rtol``.

    Parameters
    ----------
    planform : Planform
        Any planform of :mod:`wingflutter.geometry`.
    rtol : float, optional
        Relative tolerance [-], default 0.005 (0.5 %). A stated value ``s`` is inconsistent when
        ``|c - s| / |s| > rtol`` with ``c`` the computed value.
    **stated : float or None
        Published values keyed by quantity: ``area`` [m^2], ``aspect_ratio`` [-],
        ``mean_aerodynamic_chord`` [m], ``root_chord`` [m], and also ``semi_span``, ``span``,
        ``tip_chord`` [m], ``taper_ratio`` [-], ``spanwise_mac_position`` [m]; ``chord`` [m] for a
        rectangular planform. ``None`` entries are skipped (quantity not stated).

    Returns
    -------
    list of Inconsistency
        One record per disagreeing quantity, in the order given; empty when all agree.
        Disagreement never raises: this function exists to report it.

    Raises
    ------
    InputError
        Only for caller errors: an unknown quantity name (with the closest valid name) or a
        stated value that is not a finite number.
    """
    rtol = finite("rtol", rtol)
    valid = planform.checkable_quantities()
    records = []
    for name, value in stated.items():
        if value is None:
            continue
        if name not in valid:
            raise unknown_name_error(name, valid, "planform quantity")
        value = finite(name, value)
        computed = planform.quantity(name)
        rel = relative_difference(value, computed)
        if abs(rel) <= rtol:
            continue
        explanation = mismatch_message(
            name,
            value,
            computed,
            basis=planform.basis_phrase(),
            rtol=rtol,
            verb="stated",
            formula=planform.formula(name),
        )
        records.append(
            Inconsistency(
                quantity=name,
                stated=value,
                computed=computed,
                relative_difference=rel,
                unit=UNITS.get(name, ""),
                explanation=explanation,
            )
        )
    return records
