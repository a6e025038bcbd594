"""flutter_map.png (plotting/maps.py): labelled axes, log scales, round levels, labelled statuses (issue 13, items 17, 19).

The table is a hand-made 5 x 4 x 3 results table (two map keys and a third swept key), so the
value drawn in every cell is known: U_F = 10 x_index + y_index + 100 z_index [m/s] where the
status is ``flutter``; a few cells are ``divergence first``, one ``invalid input: ...`` and one
has U_F = 0 (unstable from U -> 0+).
"""

import numpy as np
import pandas as pd
import pytest

from wingflutter.plotting import maps
from wingflutter.plotting.maps import flutter_levels, middle_values, plot_flutter_map
from wingflutter.plotting.vg import save_figure

from figure_checks import artists_by_gid, assert_legends_clear_of_axes, assert_png_readable

X = np.geomspace(1.0e5, 1.0e6, 5)       # GJ [N m^2/rad], swept on a log scale
Y = np.linspace(4.0, 10.0, 4)           # AR [-]
Z = np.array([-0.4, -0.2, 0.0])         # a [semichords]
LABELS = {"p.gj": "torsional stiffness GJ [N m^2/rad]", "p.ar": "aspect ratio [-]", "p.a": "elastic axis a [semichords]"}


def _table():
    rows = []
    for k, z in enumerate(Z):
        for i, x in enumerate(X):
            for j, y in enumerate(Y):
                status, speed = "flutter", 10.0 * i + j + 100.0 * k
                if i == 0 and j < 2:
                    status, speed = "divergence first", np.nan
                if (i, j) == (4, 3):
                    status, speed = "invalid input: section.mass_ratio must be positive", np.nan
                if (i, j) == (2, 0):
                    speed = 0.0
                rows.append({"p.a": z, "p.gj": x, "p.ar": y, "flutter_speed": speed, "flutter_frequency_hz": 1.0,
                             "mechanism": "soft", "divergence_speed": 50.0, "status": status})
    return pd.DataFrame(rows).astype({"status": "string", "mechanism": "string"})


@pytest.fixture
def figure():
    return plot_flutter_map(_table(), "p.gj", "p.ar", labels=LABELS, scales={"p.gj": "log"},
                            title="flutter speed, quasi-steady aerodynamics; fixed: b = 1 m")


def test_cells_hold_the_flutter_speed_of_each_design_at_the_middle_third_key(figure):
    """Three keys: the map is drawn at the middle value of the third (a = -0.2, k = 1)."""
    (cells,) = artists_by_gid(figure)["flutter speed cells"]
    drawn = np.ma.filled(cells.get_array(), np.nan).reshape(Y.size, X.size)
    expected = 10.0 * np.arange(X.size)[None, :] + np.arange(Y.size)[:, None] + 100.0
    expected[:2, 0] = np.nan        # divergence first
    expected[3, 4] = np.nan         # invalid input
    expected[0, 2] = np.nan         # U_F = 0: unstable from U -> 0+, a status, not a speed
    np.testing.assert_array_equal(drawn, expected)
    title = " ".join(figure._suptitle.get_text().replace("\u00a0", " ").split())
    assert "other swept keys held at the middle of their swept values: elastic axis a [semichords] = -0.2" in title


def test_log_sweep_drawn_on_a_log_axis_with_cells_centred_on_the_designs(figure):
    ax = figure.axes[0]
    assert ax.get_xscale() == "log" and ax.get_yscale() == "linear"
    (cells,) = artists_by_gid(figure)["flutter speed cells"]
    edges = cells.get_coordinates()[0, :, 0]
    np.testing.assert_allclose(np.sqrt(edges[1:] * edges[:-1]), X, rtol=1e-12)


def test_axis_labels_carry_names_and_units(figure):
    ax = figure.axes[0]
    assert ax.get_ylabel() == "aspect ratio [-]"
    # GJ reaches 10^6: shown in units of 10^6 named in the label, no detached "1e6" offset.
    assert ax.get_xlabel() == "torsional stiffness GJ [10^6 N m^2/rad]"
    assert ax.xaxis.get_offset_text().get_text() == ""
    assert "flutter speed U_F [m/s]" in [a.get_ylabel() for a in figure.axes]


def test_colour_bar_ticks_are_round_numbers(figure):
    bar = next(a for a in figure.axes if a.get_ylabel() == "flutter speed U_F [m/s]")
    ticks = bar.get_yticks()
    step = float(np.diff(ticks).min())
    np.testing.assert_allclose(np.diff(ticks), step)
    power = 10.0 ** np.floor(np.log10(step))
    assert any(np.isclose(step / power, m) for m in (1.0, 2.0, 2.5, 5.0)), step
    np.testing.assert_allclose(ticks / step, np.round(ticks / step), atol=1e-9)
    # the 10.81, 21.63, ... of issue 13 become 10, 20, ...
    np.testing.assert_array_equal(flutter_levels(np.array([10.81, 97.32])), np.arange(10.0, 110.0, 10.0))


def test_every_status_is_a_labelled_region(figure):
    legend = figure.legends[0]
    assert [t.get_text() for t in legend.get_texts()] == ["divergence first", "unstable from zero", "invalid input"]
    (cells,) = artists_by_gid(figure)["status cells"]
    codes = np.ma.filled(cells.get_array(), -1).reshape(Y.size, X.size)
    assert codes[0, 0] == codes[1, 0] == 0 and codes[0, 2] == 1 and codes[3, 4] == 2
    assert (codes >= 0).sum() == 4
    assert_legends_clear_of_axes(figure)


def test_title_names_the_model_and_fixed_parameters(figure):
    assert figure._suptitle.get_text().startswith("flutter speed, quasi-steady aerodynamics; fixed: b = 1 m")


def test_scattered_designs_are_drawn_as_points(tmp_path):
    rng = np.random.default_rng(3)
    n = 60
    table = pd.DataFrame({"s.mu": rng.uniform(5, 80, n), "s.sigma": rng.uniform(0.1, 1.4, n)})
    table["flutter_speed"] = np.where(table["s.sigma"] < 1.0, 50.0 + table["s.mu"], np.nan)
    table["status"] = np.where(table["s.sigma"] < 1.0, "flutter", "no flutter in envelope")
    fig = plot_flutter_map(table, "s.mu", "s.sigma")
    artists = artists_by_gid(fig)
    (points,) = artists["flutter speed points"]
    flutter = table["status"] == "flutter"
    np.testing.assert_array_equal(points.get_offsets(), table.loc[flutter, ["s.mu", "s.sigma"]].to_numpy())
    np.testing.assert_array_equal(points.get_array(), table.loc[flutter, "flutter_speed"].to_numpy())
    (others,) = artists["status points:no flutter in envelope"]
    assert len(others.get_offsets()) == (~flutter).sum()
    save_figure(fig, tmp_path / "map.png")
    assert_png_readable(tmp_path / "map.png", min_width=700, min_height=450)


def test_middle_value_of_an_even_count_is_the_lower_one():
    table = pd.DataFrame({"k": [3.0, 1.0, 2.0, 4.0, 1.0], "one": [5.0] * 5})
    assert middle_values(table, ["k", "one"]) == {"k": 2.0}


def test_written_png_is_a_readable_figure(figure, tmp_path):
    figure.savefig(tmp_path / "flutter_map.png", dpi=120)
    assert_png_readable(tmp_path / "flutter_map.png", min_width=700, min_height=500)


# --- more designs than pixels (issue 16, item 3) -------------------------------------------------

def _random_results(rng, xs, ys):
    n = xs.size
    status = rng.choice(np.array(["flutter", "divergence first", "no flutter in envelope"], dtype=object), n,
                        p=[0.6, 0.25, 0.15])
    speed = np.where(status == "flutter", rng.uniform(20.0, 200.0, n), np.nan)
    speed[rng.random(n) < 0.05] = 0.0  # unstable from zero where the status says flutter
    return pd.DataFrame({"s.x": xs, "s.y": ys, "flutter_speed": speed,
                         "status": pd.array(status.astype(str), dtype="string")})


def _expected_cells(table, cx, cy, shape, legend):
    """Independent aggregation (pandas groupby): the smallest flutter speed > 0 of a cell's flutter designs;
    else the status most of its designs share, a tie to the first in the legend."""
    status = table["status"].astype(str).where(~((table["status"] == "flutter") & (table["flutter_speed"] == 0.0)),
                                               "unstable from zero")
    frame = pd.DataFrame({"cx": cx, "cy": cy, "status": status,
                          "value": table["flutter_speed"].where(status == "flutter")})
    values = np.full(shape, np.nan)
    lowest = frame.dropna(subset=["value"]).groupby(["cy", "cx"])["value"].min()
    values[lowest.index.get_level_values(0), lowest.index.get_level_values(1)] = lowest.to_numpy()
    codes = np.full(shape, np.nan)
    others = frame[frame["status"] != "flutter"]
    for (row, column), group in others.groupby(["cy", "cx"]):
        if np.isnan(values[row, column]):
            counts = group["status"].value_counts()
            codes[row, column] = legend.index(max(legend, key=lambda s: (counts.get(s, 0), -legend.index(s))))
    return values, codes


def test_a_grid_finer_than_the_pixels_is_drawn_in_cells_of_consecutive_values(monkeypatch):
    monkeypatch.setattr(maps, "MAX_CELLS", 8)  # a small figure's worth of pixels, so that the table stays small
    rng = np.random.default_rng(5)
    x, y = np.linspace(1.0, 2.0, 6), np.geomspace(1.0, 100.0, 30)    # 6 <= 8 columns; 30 rows in cells of 4
    X_, Y_ = np.meshgrid(x, y, indexing="ij")
    table = _random_results(rng, X_.ravel(), Y_.ravel())
    fig = plot_flutter_map(table, "s.x", "s.y", scales={"s.y": "log"})
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    ix, iy = np.searchsorted(x, table["s.x"]), np.searchsorted(y, table["s.y"])
    shape = (8, 6)                                                   # ceil(30 / 4) rows
    values, codes = _expected_cells(table, ix, iy // 4, shape, legend)
    (cells,) = artists_by_gid(fig)["flutter speed cells"]
    np.testing.assert_array_equal(np.ma.filled(cells.get_array(), np.nan).reshape(shape), values)
    (regions,) = artists_by_gid(fig)["status cells"]
    np.testing.assert_array_equal(np.ma.filled(regions.get_array(), np.nan).reshape(shape), codes)
    # A cell is the union of its designs' cells: the geometric midpoints of every fourth row.
    edges = cells.get_coordinates()[:, 0, 1]
    np.testing.assert_allclose(edges[1:-1], np.sqrt(y[3:-1:4] * y[4::4]), rtol=1e-12)
    # The colour levels span every design's flutter speed, not only the cells' smallest.
    bar = next(a for a in fig.axes if a.get_ylabel() == "flutter speed U_F [m/s]")
    flutter = table["flutter_speed"][table["flutter_speed"] > 0]
    assert bar.get_yticks()[-1] >= flutter.max() and bar.get_yticks()[0] <= flutter.min()


def test_scattered_designs_more_than_pixels_fill_a_grid_of_pixel_cells(monkeypatch):
    monkeypatch.setattr(maps, "MAX_CELLS", 8)  # so 65 designs or more are more than the 64 cells
    rng = np.random.default_rng(8)
    table = _random_results(rng, rng.uniform(0.0, 4.0, 400), rng.uniform(1.0, 1000.0, 400))
    fig = plot_flutter_map(table, "s.x", "s.y", scales={"s.y": "log"})
    assert "flutter speed points" not in artists_by_gid(fig)
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    # Eight equal cells over each range (in log10 on the log axis), the top edge in the last cell.
    lx, ly = table["s.x"].to_numpy(), np.log10(table["s.y"].to_numpy())
    cx = np.minimum(((lx - lx.min()) / (lx.max() - lx.min()) * 8).astype(int), 7)
    cy = np.minimum(((ly - ly.min()) / (ly.max() - ly.min()) * 8).astype(int), 7)
    values, codes = _expected_cells(table, cx, cy, (8, 8), legend)
    (cells,) = artists_by_gid(fig)["flutter speed cells"]
    np.testing.assert_array_equal(np.ma.filled(cells.get_array(), np.nan).reshape(8, 8), values)
    (regions,) = artists_by_gid(fig)["status cells"]
    np.testing.assert_array_equal(np.ma.filled(regions.get_array(), np.nan).reshape(8, 8), codes)
