"""V-g and V-f diagrams of a tracked sweep.

Damping is shown as sigma = Re(lambda) [1/s] and as g = 2 sigma / omega [-]; positive = unstable
(NASTRAN convention). Frequency is in Hz. Every root of :attr:`Sweep.roots` is drawn: each
reported mode as a solid line, the aperiodic roots its pair splits into (past a divergence) dashed
in the same colour, so that the divergent root is seen crossing zero in the sigma panel.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from wingflutter.core.sweep import damping_g


def plot_vg(result, *, ax=None, damping: str = "both", title: str | None = None):
    """Plot frequency [Hz] and damping against airspeed [m/s], flutter point marked.

    Parameters
    ----------
    result : FlutterResult
    ax : sequence of matplotlib Axes, optional
        Axes for (frequency, sigma, g) (three) or (frequency, damping) (two, with
        ``damping="sigma"`` or ``"g"``). Created when omitted.
    damping : {"both", "sigma", "g"}
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    panels = ["sigma", "g"] if damping == "both" else [damping]
    if ax is None:
        fig, axes = plt.subplots(1 + len(panels), 1, sharex=True, figsize=(9.0, 2.6 * (1 + len(panels))), constrained_layout=True)
    else:
        axes = list(ax)
        fig = axes[0].figure
    _plot_roots(result.sweep, axes, panels)
    axes[0].set_ylabel("frequency [Hz]")
    labels = {"sigma": "damping sigma [1/s]", "g": "damping g = 2 sigma/omega [-]"}
    for panel, axis in zip(panels, axes[1:]):
        axis.axhline(0.0, color="0.4", lw=0.8)
        axis.set_ylabel(labels[panel])
    if "g" in panels:
        _limit_g_axis(axes[1 + panels.index("g")], result.sweep)
    axes[-1].set_xlabel("airspeed U [m/s]")
    _mark_points(result, axes, panels)
    # Outside the axes, to their right: a legend never covers a curve or a marked point.
    axes[0].legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize="small")
    axes[0].set_title(title or _default_title(result))
    return fig


def _plot_roots(sweep, axes, panels) -> None:
    """Frequency and damping of every root: modes solid, their aperiodic roots dashed alike."""
    u = sweep.speeds
    roots = sweep.roots
    curves = {"sigma": roots.real, "g": damping_g(roots)}
    n_modes = len(sweep.mode_names)
    colours = []
    for j, name in enumerate(sweep.root_names):
        style = {} if j < n_modes else {"color": colours[int(sweep.aperiodic_of[j - n_modes])], "ls": "--"}
        line = axes[0].plot(u, roots.imag[:, j] / (2.0 * np.pi), label=name, **style)[0]
        colours.append(line.get_color())
        for panel, axis in zip(panels, axes[1:]):
            axis.plot(u, curves[panel][:, j], color=line.get_color(), ls=line.get_linestyle())


def _limit_g_axis(axis, sweep) -> None:
    """Keep the g panel readable: g = 2 sigma / omega grows without bound as omega -> 0."""
    g = np.abs(sweep.damping_g[np.isfinite(sweep.damping_g)])
    if g.size:
        top = min(float(np.percentile(g, 95)) * 1.5, 2.0)
        if top > 0:
            axis.set_ylim(-top, top)


def _mark_points(result, axes, panels) -> None:
    if result.flutter_speed is not None:
        for axis in axes:
            axis.axvline(result.flutter_speed, color="crimson", ls="--", lw=1.0)
        axes[0].plot([result.flutter_speed], [result.flutter_frequency_hz], "o", color="crimson",
                     label=f"flutter {result.flutter_speed:.2f} m/s ({result.mechanism})")
    if result.coalescence_speed is not None:
        axes[0].axvline(result.coalescence_speed, color="seagreen", ls=":", lw=1.0, label="closest frequency approach")
    div = result.divergence_speed
    if div is not None and result.sweep.speeds[0] <= div <= result.sweep.speeds[-1]:
        for axis in axes:
            axis.axvline(div, color="darkorange", ls="-.", lw=1.0)
        axes[0].plot([], [], color="darkorange", ls="-.", marker="D", label=f"divergence {div:.2f} m/s")
        if "sigma" in panels:
            # where the divergent (aperiodic) root crosses sigma = 0; g is undefined for a real root
            axes[1 + panels.index("sigma")].plot([div], [0.0], "D", color="darkorange", ms=6, zorder=5)


def _default_title(result) -> str:
    model = result.model.get("model", "")
    if result.flutter_speed is None:
        return f"V-g / V-f ({model}): no flutter in envelope"
    return f"V-g / V-f ({model}): flutter {result.flutter_speed:.2f} m/s, {result.flutter_frequency_hz:.3g} Hz"


def save_figure(fig, path) -> None:
    """Write ``fig`` to ``path`` and release it."""
    fig.savefig(path, dpi=120)
    plt.close(fig)
