"""Figures in fixed margins (``plotting.common.fixed_grid``): nothing drawn outside the figure, whatever the data's
tick labels; "best" legends where matplotlib's own search puts them; samples chosen on the manifest frame."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from runner.plotting import common
from runner.plotting.common import fixed_grid, pyplot, save_figure


def _texts_inside(fig) -> list[str]:
    """The visible texts of ``fig`` (drawn again at its resolution, on a canvas of its own: ``save_figure``
    closed it) that reach outside it."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    renderer = canvas.get_renderer()
    texts = list(fig.texts)
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            low, high = sorted(axis.get_view_interval())
            texts += [t.label1 for t in axis.get_major_ticks() if low <= t.get_loc() <= high]  # those drawn
            texts += [axis.label, axis.get_offset_text()]
        texts.append(ax.title)
    width, height = fig.bbox.width, fig.bbox.height
    out = []
    for text in texts:
        if not text.get_visible() or not text.get_text():
            continue
        box = text.get_window_extent(renderer)
        if box.x0 < -0.5 or box.x1 > width + 0.5 or box.y0 < -0.5 or box.y1 > height + 0.5:
            out.append(text.get_text())
    return out


@pytest.mark.parametrize("scale", [1e-4, 1.0, 1e4])
def test_y_tick_labels_of_any_width_stay_inside_the_figure(tmp_path, scale):
    """-0.00050 or 12500: the left margin and the gap between columns grow to the labels the data brings."""
    fig, ((a, b),) = fixed_grid(1, 2, 10, 4, "two panels")
    x = np.linspace(0, 1, 50)
    a.plot(x, -0.6 * scale + 1.6 * scale * x)
    a.set_ylabel("theta [rad]")
    b.plot(x, 1e3 * scale * x)
    b.set_ylabel("a quantity [N*m]")
    given = (fig.cjoint_margins.left, fig.cjoint_margins.gap_x)
    save_figure(fig, tmp_path / "f.png")
    assert _texts_inside(fig) == []
    assert fig.cjoint_margins.left >= given[0] and fig.cjoint_margins.gap_x >= given[1]  # never narrower


def test_names_of_a_bar_chart_set_its_left_margin(tmp_path):
    names = ["x", "a_rather_long_quantity_name_of_a_backend", "mid_length"]
    fig, ((ax,),) = fixed_grid(1, 1, 8, 3, "names", left=0.3)
    ax.barh(names, [1.0, 2.0, 3.0])
    ax.tick_params(axis="y", labelsize=7)
    save_figure(fig, tmp_path / "bars.png")
    assert _texts_inside(fig) == []
    assert fig.cjoint_margins.left > common.text_width([names[1]], 7)


def test_a_best_legend_in_fixed_margins_goes_where_matplotlib_puts_it(tmp_path):
    """The legend is pinned before the lines are cut: with the axes' real limits (autoscaled first), it is
    where matplotlib's own "best" search places it over the whole lines."""
    t = np.linspace(-1, 1, 5000)

    def figure():
        fig, ((ax,),) = fixed_grid(1, 1, 6, 4, "legend")
        for k in range(1, 5):
            ax.plot(t, k * t ** 3, label=f"curve {k}")  # odd curves: the upper left and lower right are empty
        ax.legend()
        return fig, ax

    reference, ref_ax = figure()
    reference.set_dpi(common.SAVE_DPI)
    reference.canvas.draw()
    expected = ref_ax.get_legend().get_window_extent().transformed(ref_ax.transAxes.inverted())
    fig, ax = figure()
    save_figure(fig, tmp_path / "legend.png")
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    got = ax.get_legend().get_window_extent(FigureCanvasAgg(fig).get_renderer()).transformed(ax.transAxes.inverted())
    assert np.allclose(got.bounds, expected.bounds, atol=0.01)  # in axes fractions (the dpi was put back)
    assert expected.x0 < 0.5 and expected.y0 > 0.5  # the empty upper left, not the default upper right
    pyplot().close(reference)


def test_extremes_on_the_manifest_frame_equal_those_on_its_rows():
    frame = pd.DataFrame({"case": range(6), "a": [1.0, np.nan, -2.0, 5.0, 5.0, 0.0],
                          "b": [None, "x", None, None, None, None], "c": [3, 1, 4, 1, 5, 9]})
    rows = frame.to_dict("records")
    for columns in (["a", "b", "c"], ["b"], ["c", "a", "missing"]):
        assert common.extreme_positions(frame, columns) == common.extreme_positions(rows, columns)
    assert common.extreme_positions(frame, ["a", "c"]) == ([3, 2, 5, 1], ("a", "c"))


def test_ticks_in_view_draw_the_labels_the_default_locator_draws(tmp_path):
    """Only the ticks inside the view are made; the labels drawn are those of matplotlib's own locator, and a
    figure's own locator settings (nbins) are kept."""

    def figure():
        fig, ((a, b),) = fixed_grid(1, 2, 10, 4, "ticks")
        a.plot([0.013, 12.7], [-3.3, 0.41])
        b.plot([1118.4, 1131.2], [-1e-5, 0.95e-5])
        b.locator_params(axis="x", nbins=4)
        fig.set_dpi(common.SAVE_DPI)
        return fig

    def drawn(fig):
        fig.canvas.draw()
        out = []
        for ax in fig.axes:
            for axis in (ax.xaxis, ax.yaxis):
                low, high = sorted(axis.get_view_interval())
                out.append([t.label1.get_text() for t in axis.get_major_ticks() if low <= t.get_loc() <= high])
        return out

    reference = figure()
    expected = drawn(reference)
    fig = figure()
    common.ticks_in_view(fig)
    assert drawn(fig) == expected
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            low, high = sorted(axis.get_view_interval())
            assert all(low <= v <= high for v in axis.get_major_locator()())
    assert len(fig.axes[1].xaxis.get_major_locator()()) <= 5  # nbins=4 kept
    assert sum(len(ax.xaxis.get_major_ticks()) for ax in fig.axes) < sum(
        len(ax.xaxis.get_major_ticks()) for ax in reference.axes)
    pyplot().close(fig)
    pyplot().close(reference)
