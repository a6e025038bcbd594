"""Campaign plots: a flutter quantity against aspect ratio, per planform and per source.

Used for the seed paper's Figure 17 equivalent (flutter speed U_F [m/s] against aspect ratio
AR [-]) and for the reduced-velocity plot (U* = U_F / (omega_alpha c_bar) [-], the paper's
eq. 20). Colour marks the planform, marker shape the source (the paper, wingflutter with the
paper preset, wingflutter with the cantilever mapping). A configuration without flutter in the
envelope is drawn as an upward arrow at the top of the axes.
"""

from __future__ import annotations

import matplotlib.pyplot as plt

_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple")
# Fixed colours keep a planform recognisable across plots that show different subsets.
_PLANFORM_COLOURS = {"rectangular": "tab:blue", "trapezoidal": "tab:orange", "elliptical": "tab:green"}


def _colour(planforms: list, name: str) -> str:
    return _PLANFORM_COLOURS.get(name, _COLOURS[planforms.index(name) % len(_COLOURS)])
_MARKERS = ("o", "s", "D", "v", "P")


def plot_against_aspect_ratio(points, *, ylabel: str, ceiling: float | None = None, title: str = "", ax=None):
    """Scatter ``value`` against ``aspect_ratio`` for every point.

    Parameters
    ----------
    points : sequence of dict
        Keys ``planform`` (str), ``source`` (str), ``aspect_ratio`` [-] (float or None: point
        skipped), ``value`` (float, or None for "no flutter in the envelope"), ``label`` (str,
        annotated next to the point, e.g. the figure number).
    ylabel : str
        Axis label with unit.
    ceiling : float, optional
        Where "no flutter" points are drawn (e.g. the top of the speed envelope [m/s]); default
        5 % above the largest value.
    title : str
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    if ax is None:
        fig, ax = plt.subplots(figsize=(7.5, 5.0), constrained_layout=True)
    else:
        fig = ax.figure
    planforms = list(dict.fromkeys(p["planform"] for p in points))
    sources = list(dict.fromkeys(p["source"] for p in points))
    values = [p["value"] for p in points if p["value"] is not None and p["aspect_ratio"] is not None]
    top = ceiling if ceiling is not None else 1.05 * max(values, default=1.0)
    for p in points:
        if p["aspect_ratio"] is None:
            continue
        colour = _colour(planforms, p["planform"])
        marker = _MARKERS[sources.index(p["source"]) % len(_MARKERS)]
        filled = sources.index(p["source"]) == 0
        face = colour if filled else "none"
        if p["value"] is None:
            ax.plot([p["aspect_ratio"]], [top], marker="^", markersize=9, color=colour, markerfacecolor=face, ls="none")
            y = top
        else:
            ax.plot([p["aspect_ratio"]], [p["value"]], marker=marker, markersize=8, color=colour, markerfacecolor=face, ls="none")
            y = p["value"]
        ax.annotate(str(p.get("label", "")), (p["aspect_ratio"], y), textcoords="offset points", xytext=(5, 3), fontsize=7, color=colour)
    for name in planforms:
        ax.plot([], [], "s", color=_colour(planforms, name), label=name)
    for j, name in enumerate(sources):
        ax.plot([], [], _MARKERS[j % len(_MARKERS)], color="0.3", markerfacecolor="0.3" if j == 0 else "none", label=name)
    ax.plot([], [], "^", color="0.3", markerfacecolor="none", label="no flutter in the envelope")
    ax.axhline(top, color="0.7", lw=0.8, ls=":")
    ax.set_xlabel("aspect ratio AR = (2b)^2 / S [-]")
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title)
    ax.legend(loc="best", fontsize="small")
    return fig
