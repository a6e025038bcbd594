"""Overlaid V-g / V-f diagrams of several aerodynamic models of one case.

Frequency in Hz, damping as g = 2 sigma / omega [-] (positive = unstable), airspeed in m/s.
Each model has one colour; its modes share it and are told apart by line style.
"""

from __future__ import annotations

import matplotlib.pyplot as plt

STYLES = ("-", "--", ":", "-.")


def plot_compare(results, *, title: str | None = None, g_limits=(-0.6, 0.3)):
    """Frequency [Hz] and damping g [-] against airspeed [m/s] for every labelled result.

    Parameters
    ----------
    results : sequence of (str, FlutterResult)
        Label (e.g. ``"theodorsen / pk"``) and result of each model.
    title : str, optional
    g_limits : (float, float)
        Limits of the damping axis [-]; heavily damped branches would otherwise flatten the
        region near g = 0 that matters.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (ax_f, ax_g) = plt.subplots(2, 1, sharex=True, figsize=(8.0, 7.0), constrained_layout=True)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for index, (label, result) in enumerate(results):
        colour = colours[index % len(colours)]
        sweep = result.sweep
        for j in range(len(sweep.mode_names)):
            style = STYLES[j % len(STYLES)]
            ax_f.plot(sweep.speeds, sweep.frequency_hz[:, j], color=colour, ls=style, lw=1.2,
                      label=label if j == 0 else None)
            ax_g.plot(sweep.speeds, sweep.damping_g[:, j], color=colour, ls=style, lw=1.2)
        if result.flutter_speed is not None and result.flutter_frequency_hz is not None:
            ax_f.plot([result.flutter_speed], [result.flutter_frequency_hz], "o", color=colour, ms=5)
            ax_g.plot([result.flutter_speed], [0.0], "o", color=colour, ms=5)
    ax_g.axhline(0.0, color="0.4", lw=0.8)
    ax_g.set_ylim(*g_limits)
    ax_f.set_ylabel("frequency [Hz]")
    ax_g.set_ylabel("damping g = 2 sigma/omega [-]")
    ax_g.set_xlabel("airspeed U [m/s]")
    ax_f.legend(loc="best", fontsize="small", title="model / method (line style: mode)")
    ax_f.set_title(title or "V-f / V-g: aerodynamic models compared (dots: flutter points)")
    return fig
