"""Flutter speed against aspect ratio for the planform study (strip-theory wing vs typical section)."""

from __future__ import annotations

import matplotlib.pyplot as plt

_COLOURS = {"rectangular": "C0", "trapezoidal": "C1", "elliptical": "C2"}


def plot_flutter_speed_vs_aspect_ratio(records, *, title: str | None = None):
    """U_F [m/s] against AR [-]: wing (solid), typical section p-k (dashed), paper QS (dotted).

    Parameters
    ----------
    records : sequence of dict
        Rows with keys ``planform``, ``aspect_ratio``, ``stiffness``, ``wing_flutter_speed``,
        ``section_pk_flutter_speed``, ``section_qs_flutter_speed`` (None = no flutter, not drawn).

    Returns
    -------
    matplotlib.figure.Figure
        One panel per stiffness set.
    """
    sets = sorted({r["stiffness"] for r in records})
    fig, axes = plt.subplots(1, len(sets), figsize=(6.0 * len(sets), 4.4), squeeze=False, constrained_layout=True)
    styles = (("wing_flutter_speed", "-", "o", "wing, strip theory p-k"),
              ("section_pk_flutter_speed", "--", "s", "typical section p-k"),
              ("section_qs_flutter_speed", ":", "^", "typical section QS (paper)"))
    for ax, stiffness in zip(axes[0], sets):
        for kind, colour in _COLOURS.items():
            rows = sorted((r for r in records if r["stiffness"] == stiffness and r["planform"] == kind), key=lambda r: r["aspect_ratio"])
            if not rows:
                continue
            for key, line, marker, label in styles:
                pts = [(r["aspect_ratio"], r[key]) for r in rows if r[key] is not None]
                if pts:
                    ax.plot(*zip(*pts), linestyle=line, marker=marker, color=colour, label=f"{kind}: {label}")
        ax.set_xlabel("aspect ratio AR [-]")
        ax.set_ylabel("flutter speed U_F [m/s]")
        ax.set_title(title or f"{stiffness} EI, GJ (matched area)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    return fig


__all__ = ["plot_flutter_speed_vs_aspect_ratio"]
