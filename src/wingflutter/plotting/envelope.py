"""The V-h figure of a flutter clearance: equivalent airspeed against altitude.

Drawn: the flight envelope (V_D / M_D line), the enlarged envelope (the margin line), shaded as
cleared where every altitude passes, the matched-point flutter boundary, the divergence boundary
and, with a required damping, the g_req boundary; failing altitudes are marked, and the
smallest margin is annotated. The legend sits below the axes, clear of the data; a second y axis
gives the altitude in feet.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

FOOT = 0.3048
"""[m] per foot (the right-hand altitude axis)."""
FIGURE_SIZE = (7.2, 6.4)
"""[in]: readable on a page at 120 dpi."""
X_HEADROOM = 1.12
"""The x axis ends this factor beyond the largest drawn speed, so markers are not clipped."""
BOUNDARIES = {
    "flutter": dict(color="tab:red", marker="o", ls="-", lw=1.8, ms=5, label="flutter boundary $V_F$ (matched point)"),
    "damping": dict(color="tab:purple", marker="^", ls="--", lw=1.4, ms=5, label="damping boundary, g = {level:g}"),
    "divergence": dict(color="tab:blue", marker="s", ls="-.", lw=1.4, ms=4, label="divergence boundary $V_{{div}}$"),
}


def plot_envelope(clearance, *, ax=None, title: str | None = None):
    """The V-h figure of ``clearance`` (a :class:`~wingflutter.flutter.envelope.Clearance`).

    Parameters
    ----------
    clearance : Clearance
    ax : matplotlib Axes, optional
        Drawn into; default a new figure of :data:`FIGURE_SIZE`.
    title : str, optional
        Default: the verdict's first words and the smallest margin.

    Returns
    -------
    matplotlib.figure.Figure
    """
    if ax is None:
        fig, ax = plt.subplots(figsize=FIGURE_SIZE)
    else:
        fig = ax.figure
    heights, dive, required = clearance.dive_line()
    rows = clearance.rows()
    altitudes = np.array([row["altitude_m"] for row in rows])
    ax.fill_betweenx(heights, 0.0, dive, color="0.88", lw=0, gid="envelope:flight envelope",
                     label="flight envelope (V_D / M_D)")
    shade = dict(color="tab:green", alpha=0.18, label="enlarged envelope, cleared") if clearance.cleared else \
        dict(color="tab:red", alpha=0.12, label="enlarged envelope, not cleared")
    ax.fill_betweenx(heights, dive, required, lw=0, gid="envelope:enlarged envelope", **shade)
    ax.plot(dive, heights, color="black", lw=2.0, gid="envelope:dive", label="$V_D$ / $M_D$ (EAS)")
    ax.plot(required, heights, color="black", lw=1.4, ls=(0, (6, 3)), gid="envelope:margin",
            label=f"{clearance.envelope.margin:g} $V_D$ ({clearance.envelope.rule or 'given margin'})")
    top = max(float(required.max()), rows[0]["searched_to_eas_m_s"])
    shown = [float(required.max())]
    level = clearance.envelope.required_damping
    for kind, column in (("flutter", "flutter_speed_eas_m_s"), ("damping", "required_damping_speed_eas_m_s"),
                         ("divergence", "divergence_speed_eas_m_s")):
        speeds = np.array([np.nan if row[column] is None else row[column] for row in rows])
        if np.isnan(speeds).all():
            continue
        style = dict(BOUNDARIES[kind])
        style["label"] = style["label"].format(level=level)
        ax.plot(speeds, altitudes, gid=f"envelope:{kind}", zorder=4, **style)
        shown.extend(speeds[np.isfinite(speeds)].tolist())
    _mark_failures(ax, clearance, rows)
    right = X_HEADROOM * min(max(shown), X_HEADROOM * top) if shown else top
    ax.set_xlim(0.0, right)
    _note_off_scale(ax, rows, right)
    _annotate_smallest(ax, clearance)
    low, high = float(heights[0]), float(heights[-1])
    pad = 0.04 * (high - low) if high > low else 500.0
    ax.set_ylim(low - pad, high + pad)
    ax.set_xlabel("equivalent airspeed $V_{EAS}$ [m/s]")
    ax.set_ylabel("altitude H [m] (geopotential, standard atmosphere)")
    feet = ax.secondary_yaxis("right", functions=(lambda h: h / FOOT, lambda ft: ft * FOOT))
    feet.set_ylabel("altitude [ft]")
    ax.grid(True, color="0.85", lw=0.6)
    ax.set_title(title if title is not None else _title(clearance), fontsize="medium")
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize="small", frameon=False)
    fig.subplots_adjust(left=0.13, right=0.86, top=0.92, bottom=0.22)
    return fig


def _mark_failures(ax, clearance, rows) -> None:
    """A cross at the critical speed of every failing altitude (at the range's top where none was found)."""
    failed = [(row, point) for row, point in zip(rows, clearance.points) if not point.passed]
    if not failed:
        return
    speeds = [row["critical_speed_eas_m_s"] if row["critical_speed_eas_m_s"] is not None else row["searched_to_eas_m_s"]
              for row, _ in failed]
    ax.plot(speeds, [row["altitude_m"] for row, _ in failed], "X", color="black", mfc="tab:red", ms=9, ls="none",
            zorder=5, gid="envelope:fails", label="altitude fails the margin")


def _note_off_scale(ax, rows, right: float) -> None:
    """Name the divergence speeds beyond the x axis instead of stretching it."""
    beyond = [row["divergence_speed_eas_m_s"] for row in rows
              if row["divergence_speed_eas_m_s"] is not None and row["divergence_speed_eas_m_s"] > right]
    if beyond:
        ax.text(0.99, 0.01, f"divergence beyond the axis: {min(beyond):.0f} to {max(beyond):.0f} m/s EAS",
                transform=ax.transAxes, ha="right", va="bottom", fontsize="small", color="tab:blue")


def _annotate_smallest(ax, clearance) -> None:
    point = clearance.smallest
    speed = point.critical_speed_eas if point.critical_speed_eas is not None else point.searched_to_eas
    bound = "at least " if point.margin_is_lower_bound else ""
    low, high = clearance.envelope.altitudes[0], clearance.envelope.altitudes[-1]
    # Towards the middle of the axes, so the label stays inside them and off the boundary's end points.
    upward = high == low or point.altitude <= 0.5 * (low + high)
    ax.annotate(f"smallest margin {bound}{100.0 * point.margin:+.1f} %\nat {point.altitude:,.0f} m",
                xy=(speed, point.altitude), xytext=(22, 24 if upward else -24), textcoords="offset points", ha="left",
                va="bottom" if upward else "top", fontsize="small",
                bbox=dict(boxstyle="round,pad=0.3", fc="white", ec="0.6", alpha=0.9), arrowprops=dict(arrowstyle="->", color="0.3", lw=0.8), zorder=6)


def _title(clearance) -> str:
    word = "CLEARED" if clearance.cleared else "NOT CLEARED"
    return f"{word}: flutter clearance to {clearance.envelope.margin_label}"


__all__ = ["plot_envelope"]
