"""Flutter of many strip-theory wings at once: the p-method's answer for a stack of designs.

The designs are a :class:`~wingflutter.structure.wing_stack.WingStack` (wings of one layout:
the mode counts and the spanwise panels shared, every number free), assembled by the per-design
path's own functions (:meth:`~wingflutter.aero.strip.StripModel.strip_matrices`,
``strip_terms`` and ``state_matrices`` of the model, with a leading axis of designs) and solved
by :func:`wingflutter.numerics.wing_batch.strip_boundaries`. The rules are those of the
p-method (:class:`~wingflutter.flutter.p_method.PMethod`), so that every design's result is that
of ``analyze_wing(wing, aero=model, method=PMethod(), flow=...)``:

* **unstable from U -> 0+** where a root of A(0) grows from rest
  (:func:`~wingflutter.flutter.detection.growing_at_rest`), whatever ``speed_min``: U_F = 0 at
  the still-air frequency of the fastest-growing oscillatory root;
* **unstable at speed_min** (speed_min > 0, an oscillatory root of A(speed_min) already
  unstable): U_F = speed_min at the frequency of the fastest-growing one;
* otherwise the lowest destabilising Hopf point in [speed_min, speed_max], the p-method's exact
  boundary (``exact_flutter_speed`` of its result, which is also its ``flutter_speed``);
* **divergence**: the lowest U > 0 with det A(U) = 0, at any speed;
* **status** by :func:`~wingflutter.campaign.status.status_codes`; a design the batch cannot
  decide (:data:`~wingflutter.numerics.wing_batch.UNDECIDED`) is ``not converged`` unless the
  rules above decide it without the scan.

The models are the strip models with a state-space form and aerodynamic damping:
:class:`~wingflutter.aero.strip.StripQuasiSteady`, :class:`~wingflutter.aero.strip.StripJones`
and :class:`~wingflutter.aero.strip.StripPeters` (steady strip theory is undamped: its flutter is a
coalescence, not a crossing). The hard / soft mechanism is not classified here (it needs the
tracked sweep).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wingflutter.aero.strip import StripJones, StripPeters, StripQuasiSteady, StripSteady
from wingflutter.campaign.status import status_codes
from wingflutter.core.tolerances import DEFAULT_TOLERANCES, Tolerances, is_real_root, is_unstable
from wingflutter.core.validate import InputError
from wingflutter.flutter.detection import growing_at_rest
from wingflutter.numerics.wing_batch import DECIDED, UNDECIDED, strip_boundaries
from wingflutter.structure.wing_stack import WingStack

MODELS = (StripQuasiSteady, StripJones, StripPeters)


@dataclass(frozen=True)
class WingBatchResult:
    """Per-design results, arrays of shape (D,).

    Attributes
    ----------
    flutter_speed : float array
        U_F [m/s] by the rules of the module docstring: 0 when unstable from U -> 0+, speed_min
        when unstable there, else the exact boundary's; NaN where there is none or the design is
        not decided.
    flutter_frequency : float array
        omega_F [rad/s] (NaN where U_F is).
    exact_flutter_speed : float array
        The lowest destabilising Hopf point in [speed_min, speed_max] [m/s], the p-method's
        ``exact_flutter_speed`` (NaN: none, or not decided).
    divergence_speed : float array
        Lowest U_D [m/s] at any speed, NaN where there is none.
    unstable_from_zero : bool array
    status : int8 array
        Index into :data:`wingflutter.campaign.status.STATUSES`.
    undecided : int8 array
        Index into :data:`wingflutter.numerics.wing_batch.UNDECIDED` (0: decided by the scan).
    """

    flutter_speed: np.ndarray
    flutter_frequency: np.ndarray
    exact_flutter_speed: np.ndarray
    divergence_speed: np.ndarray
    unstable_from_zero: np.ndarray
    status: np.ndarray
    undecided: np.ndarray

    def reason(self, i: int) -> str:
        """Why design ``i`` was not decided ("" if it was)."""
        return UNDECIDED[int(self.undecided[i])]


def solve_wing_batch(stack: WingStack, aero, *, density, speed_min, speed_max,
                     tolerances: Tolerances = DEFAULT_TOLERANCES) -> WingBatchResult:
    """Flutter and divergence of every wing of ``stack`` with the strip model ``aero`` (module docstring).

    Parameters
    ----------
    stack : WingStack
    aero : StripQuasiSteady, StripJones or StripPeters
    density : float or array_like (D,)
        rho [kg/m^3].
    speed_min, speed_max : float or array_like (D,)
        The envelope [m/s], 0 <= speed_min < speed_max.
    tolerances : Tolerances

    Returns
    -------
    WingBatchResult
    """
    if not isinstance(stack, WingStack):
        raise InputError(f"stack must be a WingStack, got {type(stack).__name__}")
    if not isinstance(aero, MODELS) or isinstance(aero, StripSteady):
        raise InputError(f"aero must be a quasi-steady, Jones or Peters strip model for the wing batch, got {aero!r}")
    count = stack.size
    lo, hi = (np.broadcast_to(np.asarray(x, dtype=float), (count,)) for x in (speed_min, speed_max))
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)) and np.all(lo >= 0.0) and np.all(hi > lo)):
        raise InputError(f"the envelope must have 0 <= speed_min < speed_max, got {speed_min!r} and {speed_max!r}")
    terms = aero.strip_terms(stack, density)
    boundary = strip_boundaries(terms, *aero.state_matrices(stack, density), speed_min=lo, speed_max=hi,
                                growing_at_rest=growing_at_rest, tolerances=tolerances)
    rest, slopes, start = boundary.rest_values, boundary.rest_slopes, boundary.start_values
    growing = growing_at_rest(rest, slopes, tolerances)
    from_zero = np.any(growing, axis=-1)
    rest_frequency = _fastest(rest, np.where(growing & ~is_real_root(rest, tolerances), slopes.real, -np.inf))
    unstable_start = is_unstable(start, tolerances) & ~is_real_root(start, tolerances)
    at_start = (lo > 0.0) & np.any(unstable_start, axis=-1)
    start_frequency = _fastest(start, np.where(unstable_start, start.real, -np.inf))
    speed = np.where(from_zero, 0.0, np.where(at_start, lo, boundary.flutter_speed))
    frequency = np.where(from_zero, rest_frequency, np.where(at_start, start_frequency, boundary.flutter_frequency))
    decided = (boundary.undecided == DECIDED) | from_zero | at_start
    status = status_codes(speed, boundary.divergence_speed, hi, from_zero, converged=decided)
    return WingBatchResult(flutter_speed=speed, flutter_frequency=frequency, exact_flutter_speed=boundary.flutter_speed,
                           divergence_speed=boundary.divergence_speed, unstable_from_zero=from_zero, status=status,
                           undecided=np.where(decided, DECIDED, boundary.undecided).astype(np.int8))


def _fastest(values: np.ndarray, growth: np.ndarray) -> np.ndarray:
    """|omega| [rad/s] of the root of largest ``growth`` per row (NaN where none grows)."""
    best = np.argmax(growth, axis=-1)
    rows = np.arange(values.shape[0])
    found = np.isfinite(growth[rows, best])
    return np.where(found, np.abs(values[rows, best].imag), np.nan)


__all__ = ["MODELS", "WingBatchResult", "solve_wing_batch"]
