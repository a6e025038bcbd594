"""Flutter analysis of a strip-theory cantilever wing, and its flutter mode shape.

The wing (:class:`~wingflutter.structure.wing_model.Wing`) is solved by the same methods as the
typical section: the p-method for the state-space strip models
(:class:`~wingflutter.aero.strip.StripSteady`, :class:`~wingflutter.aero.strip.StripQuasiSteady`)
and the p-k or k method for Theodorsen strip theory
(:class:`~wingflutter.aero.strip.StripTheodorsen`). Every method returns the same
:class:`~wingflutter.flutter.result.FlutterResult`, whose
:class:`~wingflutter.flutter.result.Reference` for a wing is

* ``semichord`` = b_ref [m], half the mean aerodynamic chord (also the reduced-frequency
  reference :math:`k = \\omega b_{ref}/U`; for a rectangular wing, the semichord);
* ``pitch_frequency`` = :math:`\\omega_\\alpha` [rad/s], the first uncoupled torsion frequency;
* ``chord`` = the mean aerodynamic chord [m].

Flutter mode shape
------------------
At the flutter point :math:`(U_F, \\omega_F)` the harmonic flutter matrix

.. math::

    F(\\omega) = -\\omega^2 M + i\\omega D + K - \\tfrac12\\rho U_F^2\\, Q(\\omega b_{ref}/U_F)

is singular; its right singular vector of smallest singular value is the flutter eigenvector
:math:`\\hat q`, and :math:`[w(y), \\theta(y)] = \\Psi(y)\\hat q` the complex bending [m] and twist
[rad] along the span. It is normalised so that the larger of :math:`\\max|w|/b_{ref}` and
:math:`\\max|\\theta|` is 1 with zero phase at its peak.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from wingflutter.core.validate import InputError, positive_int
from wingflutter.flutter.classify import Classifier
from wingflutter.flutter.result import FlutterResult
from wingflutter.structure.wing import InVacuoModes
from wingflutter.structure.wing_model import Wing


def _default_method(aero):
    from wingflutter.aero.strip import StripJones, StripPeters

    # Finite-state strip theory has a rational Q(k): p-k finds the p-method's flutter points
    # exactly, without the lag-state sweep and bialternate boundary whose cost grows fast with
    # the state count (n + n N per semichord group for Peters).
    if hasattr(aero, "system") and not isinstance(aero, (StripJones, StripPeters)):
        from wingflutter.flutter.p_method import PMethod

        return PMethod()
    from wingflutter.flutter.pk import PK

    return PK()


@dataclass(frozen=True, kw_only=True)
class WingMethod:
    """A solution method applied to a :class:`Wing`, with the wing's data added to the result.

    Parameters
    ----------
    method : object, optional
        ``PMethod``, ``PK`` or ``KMethod`` (anything with ``analyze(structure, aero, flow,
        classifier)``); default: p for the quasi-steady and steady strip models, p-k for
        Theodorsen, Jones and Peters.
    """

    method: object = None
    name = "wing"

    def describe(self) -> dict:
        """Method options for output files."""
        inner = self.method
        return inner.describe() if inner is not None and hasattr(inner, "describe") else {"method": "default"}

    def analyze(self, structure, aero, flow, classifier) -> FlutterResult:
        """Flutter analysis of the wing ``structure`` with the strip model ``aero`` in ``flow``.

        Returns
        -------
        FlutterResult
            The method's result; ``model`` also holds the wing summary, the coupled in-vacuo
            frequencies [Hz] and the reference choices.
        """
        if not isinstance(structure, Wing):
            raise InputError(f"structure must be a Wing, got {type(structure).__name__}")
        method = _default_method(aero) if self.method is None else self.method
        result = method.analyze(structure, aero, flow, classifier)
        modes = structure.in_vacuo_modes()
        extra = {
            "wing": structure.describe(),
            "in_vacuo_frequencies_hz": [float(f) for f in modes.frequency_hz],
            "reference_semichord": "half the mean aerodynamic chord",
            "reference_pitch_frequency": "first uncoupled torsion frequency",
        }
        return replace(result, model={**result.model, **extra})


@dataclass(frozen=True, kw_only=True, eq=False)
class FlutterModeShape:
    """Bending and twist of the wing at the flutter point (complex amplitudes).

    Attributes
    ----------
    y : ndarray (n,)
        Span stations [m], root to tip.
    bending : ndarray (n,) complex
        w(y) [m] (positive down) for the normalised eigenvector.
    twist : ndarray (n,) complex
        theta(y) [rad] (positive nose-up).
    speed : float
        U_F [m/s].
    frequency : float
        omega_F [rad/s].
    reference_semichord : float
        b_ref [m] used to compare bending with twist.
    vector : ndarray (n_dof,) complex
        The generalised eigenvector q.
    residual : float
        Smallest over largest singular value of the flutter matrix [-] (small at a true flutter point).
    """

    y: np.ndarray
    bending: np.ndarray
    twist: np.ndarray
    speed: float
    frequency: float
    reference_semichord: float
    vector: np.ndarray
    residual: float

    @property
    def semi_span(self) -> float:
        """L [m]."""
        return float(self.y[-1])

    @property
    def twist_deg(self) -> np.ndarray:
        """|theta(y)| [deg]."""
        return np.degrees(np.abs(self.twist))

    @property
    def phase_lag_deg(self) -> np.ndarray:
        """Phase of twist relative to bending, arg(theta / w) [deg] (NaN where w = 0)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.degrees(np.angle(self.twist / self.bending))

    def to_dict(self) -> dict:
        """JSON-ready arrays: y [m], |w|/b_ref, phase of w [deg], |theta| [deg], phase of theta [deg]."""
        return {
            "y_m": self.y.tolist(),
            "bending_over_b_ref": (np.abs(self.bending) / self.reference_semichord).tolist(),
            "bending_phase_deg": np.degrees(np.angle(self.bending)).tolist(),
            "twist_deg": self.twist_deg.tolist(),
            "twist_phase_deg": np.degrees(np.angle(self.twist)).tolist(),
            "flutter_speed": self.speed,
            "flutter_frequency_rad_s": self.frequency,
        }

    def plot(self, **kwargs):
        """Figure of the mode shape; see :func:`wingflutter.plotting.mode_shape.plot_mode_shape`."""
        from wingflutter.plotting.mode_shape import plot_mode_shape

        return plot_mode_shape(self, **kwargs)


def flutter_mode_shape(wing: Wing, aero, result: FlutterResult, density: float, *, points: int = 101) -> FlutterModeShape | None:
    """Flutter eigenvector of ``wing`` at ``result``'s flutter point (module notes).

    Parameters
    ----------
    wing : Wing
    aero : strip model with ``frequency_domain(wing, density)``
    result : FlutterResult
        Supplies U_F [m/s] and omega_F [rad/s].
    density : float
        rho [kg/m^3].
    points : int
        Number of span stations of the shape (>= 2).

    Returns
    -------
    FlutterModeShape or None
        None when there is no flutter point with U_F > 0 and omega_F > 0.
    """
    points = positive_int("points", points)
    if points < 2:
        raise InputError(f"points must be at least 2, got {points!r}")
    u, omega = result.flutter_speed, result.flutter_frequency
    if u is None or omega is None or u <= 0.0 or omega <= 0.0:
        return None
    fd = aero.frequency_domain(wing, density)
    k = omega * fd.reference_length / u
    q_aero = np.asarray(fd.aero(np.asarray(k)))
    matrix = -(omega**2) * fd.mass + 1j * omega * fd.damping + fd.stiffness - 0.5 * density * u * u * q_aero
    _, s, vh = np.linalg.svd(matrix)
    vector = vh[-1].conj()
    modal = wing.modal()
    y = np.linspace(0.0, wing.semi_span, points)
    motion = modal.modal_matrix(y) @ vector
    w, theta = motion[:, 0], motion[:, 1]
    b_ref = fd.reference_length
    w_peak, t_peak = np.max(np.abs(w)) / b_ref, np.max(np.abs(theta))
    pivot = w[np.argmax(np.abs(w))] / b_ref if w_peak >= t_peak else theta[np.argmax(np.abs(theta))]
    scale = 1.0 / pivot
    return FlutterModeShape(
        y=y,
        bending=w * scale,
        twist=theta * scale,
        speed=float(u),
        frequency=float(omega),
        reference_semichord=float(b_ref),
        vector=vector * scale,
        residual=float(s[-1] / s[0]),
    )


@dataclass(frozen=True, kw_only=True, eq=False)
class WingAnalysis:
    """A wing flutter analysis: the result, the flutter mode shape and the in-vacuo modes.

    Attributes
    ----------
    result : FlutterResult
    mode_shape : FlutterModeShape or None
    in_vacuo : InVacuoModes
    """

    result: FlutterResult
    mode_shape: FlutterModeShape | None
    in_vacuo: InVacuoModes = field(repr=False)


def analyze_wing(wing: Wing, *, aero=None, method=None, flow=None, classifier=None) -> WingAnalysis:
    """Flutter and divergence of a cantilever wing with strip theory.

    Parameters
    ----------
    wing : Wing
    aero : strip model, optional
        Default :class:`~wingflutter.aero.strip.StripTheodorsen` (classical strip theory).
    method : optional
        Default p-method for state-space models, p-k for Theodorsen.
    flow : Flow, optional
        Default sea level (1.225 kg/m^3), 0-250 m/s at 0.1 m/s.
    classifier : Classifier, optional

    Returns
    -------
    WingAnalysis
    """
    from wingflutter.aero.strip import StripTheodorsen
    from wingflutter.flutter.analysis import Flow

    aero = StripTheodorsen() if aero is None else aero
    flow = Flow() if flow is None else flow
    classifier = Classifier() if classifier is None else classifier
    result = WingMethod(method=method).analyze(wing, aero, flow, classifier)
    shape = flutter_mode_shape(wing, aero, result, flow.density) if hasattr(aero, "frequency_domain") else None
    return WingAnalysis(result=result, mode_shape=shape, in_vacuo=wing.in_vacuo_modes())


__all__ = ["FlutterModeShape", "WingAnalysis", "WingMethod", "analyze_wing", "flutter_mode_shape"]
