"""Classification of a flutter point as hard, soft or none (the seed paper's section 4).

The paper flags *hard* flutter where the damping of a branch crosses zero while the two
oscillatory frequencies coalesce, *soft* flutter where the damping crosses zero without
coalescence. wingflutter makes "coalesce" quantitative: the two branch frequencies coalesce if
their closest approach within the analysed envelope brings them within
``coalescence_tolerance`` of each other, relative to their mean,

.. math::

    \\frac{|\\omega_1 - \\omega_2|}{(\\omega_1 + \\omega_2)/2} \\le \\epsilon_c
    \\quad (\\epsilon_c = 0.1 \\text{ by default}).

This matches the paper's usage: its Figure 10 is called hard with the damping crossing at
148 m/s and the coalescence approached near 200 m/s, inside the same 0-250 m/s envelope.
"""

from __future__ import annotations

from dataclasses import dataclass

from wingflutter.core.validate import in_range


@dataclass(frozen=True, kw_only=True)
class Classifier:
    """Hard / soft / none classification with a relative coalescence tolerance.

    Parameters
    ----------
    coalescence_tolerance : float
        epsilon_c [-], in (0, 1).
    """

    coalescence_tolerance: float = 0.1

    def __post_init__(self) -> None:
        in_range("coalescence_tolerance", self.coalescence_tolerance, 0.0, 1.0)

    def classify(self, flutter_found: bool, relative_separation: float | None) -> str:
        """``"hard"``, ``"soft"`` or ``"none"``."""
        if not flutter_found:
            return "none"
        if relative_separation is not None and relative_separation <= self.coalescence_tolerance:
            return "hard"
        return "soft"
