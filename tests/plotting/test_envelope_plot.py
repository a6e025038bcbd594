"""The V-h figure of a flutter clearance (issue 15, item 7): what is drawn, and that it is readable.

The drawn lines are read back and compared with the clearance's own rows (the plot must show the
numbers of envelope.csv), the legend must lie outside the axes, and the written PNG must not be
blank.
"""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

from figure_checks import artists_by_gid, assert_legends_clear_of_axes, assert_png_readable, lines_by_gid
from wingflutter import PMethod, SpeedGrid, Steady, TypicalSection
from wingflutter.atmosphere.envelope import FlightEnvelope
from wingflutter.atmosphere.flow import Flow
from wingflutter.flutter.envelope import clear_envelope
from wingflutter.plotting.vg import save_figure

SECTION = TypicalSection.from_frequencies(semichord=1.0, mass_per_span=20.0 * math.pi * 1.225, elastic_axis=-0.2,
                                          cg_offset=0.1, plunge_frequency=40.0, pitch_frequency=100.0,
                                          radius_of_gyration_squared=0.24)
FLOW = Flow.at(altitude=0.0, speeds=SpeedGrid(speed_min=0.0, speed_max=400.0, speed_step=1.0))


def _clearance(dive: float):
    envelope = FlightEnvelope(altitudes=[0.0, 4000.0, 8000.0, 12000.0], dive_speed_eas=dive, dive_mach=0.5)
    return clear_envelope(SECTION, aero=Steady(), method=PMethod(), flow=FLOW, envelope=envelope)


@pytest.mark.parametrize("dive", [120.0, 165.0])
def test_v_h_figure_draws_the_rows_with_the_legend_outside(tmp_path, dive):
    clearance = _clearance(dive)
    fig = clearance.plot()
    lines = lines_by_gid(fig)
    rows = clearance.rows()
    heights = [row["altitude_m"] for row in rows]
    flutter = lines["envelope:flutter"]
    assert np.allclose(flutter.get_ydata(), heights)
    assert np.allclose(flutter.get_xdata(), [row["flutter_speed_eas_m_s"] for row in rows], rtol=1e-12)
    dive_line, margin_line = lines["envelope:dive"], lines["envelope:margin"]
    for h, v in zip(dive_line.get_ydata()[::40], dive_line.get_xdata()[::40]):
        assert v == pytest.approx(clearance.envelope.dive_speed(float(h))[0], rel=1e-12)
    assert np.allclose(margin_line.get_xdata(), 1.15 * dive_line.get_xdata(), rtol=1e-12)
    failing = [row for row in rows if row["result"] == "fail"]
    assert ("envelope:fails" in lines) is bool(failing)
    if failing:
        assert np.allclose(lines["envelope:fails"].get_ydata(), [row["altitude_m"] for row in failing])
    assert "envelope:enlarged envelope" in artists_by_gid(fig)
    assert fig.axes[0].get_title().startswith("CLEARED" if clearance.cleared else "NOT CLEARED")
    assert "[m/s]" in fig.axes[0].get_xlabel() and "[m]" in fig.axes[0].get_ylabel()
    assert_legends_clear_of_axes(fig)
    save_figure(fig, tmp_path / "envelope.png")
    assert_png_readable(tmp_path / "envelope.png", min_width=700, min_height=600)
