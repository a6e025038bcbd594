"""Flutter mode shape of a cantilever wing: bending and twist along the span.

Amplitudes |w(y)| / b_ref [-] and |theta(y)| [rad] (one scale: the mode is normalised on the
larger of the two) in the upper panel, their phases [deg] in the lower one, drawn only where the
amplitude exceeds 1e-6 of its peak (the phase of the clamped root is undefined) (see :class:`~wingflutter.flutter.wing_analysis.FlutterModeShape` for the normalisation).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np


def plot_mode_shape(shape, *, ax=None, title: str | None = None):
    """Plot the flutter mode shape against the span fraction y/L.

    Parameters
    ----------
    shape : FlutterModeShape
    ax : pair of matplotlib Axes, optional
        (amplitude, phase) axes; created when omitted.
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    if ax is None:
        fig, axes = plt.subplots(2, 1, sharex=True, figsize=(7.0, 5.2), constrained_layout=True)
    else:
        axes = list(ax)
        fig = axes[0].figure
    eta = shape.y / shape.semi_span
    amp, phase = axes
    amp.plot(eta, np.abs(shape.bending) / shape.reference_semichord, label="bending |w| / b_ref")
    amp.plot(eta, np.abs(shape.twist), label="twist |theta| [rad]")
    amp.set_ylabel("amplitude")
    amp.legend(loc="upper left")
    amp.grid(True, alpha=0.3)
    for values, label in ((shape.bending, "bending"), (shape.twist, "twist")):
        mag = np.abs(values)
        shown = np.where(mag > 1e-6 * mag.max(), np.degrees(np.angle(values)), np.nan)
        phase.plot(eta, shown, label=label)
    phase.set_xlabel("span fraction y / L [-]")
    phase.set_ylabel("phase [deg]")
    phase.legend(loc="best")
    phase.grid(True, alpha=0.3)
    amp.set_title(
        title
        or f"flutter mode at U_F = {shape.speed:.4g} m/s, omega_F = {shape.frequency:.4g} rad/s"
    )
    return fig


__all__ = ["plot_mode_shape"]
