"""The display reduction (``plotting.reduce``) keeps what a figure's pixels show: every pixel column's lowest and
highest sample, the entry and exit of each column, the gaps of a broken line, markers and dashes untouched."""

from __future__ import annotations

import numpy as np
import pytest

from runner.plotting import reduce
from runner.plotting.common import fixed_grid, pyplot, save_figure


def _column_extremes(px: np.ndarray, y: np.ndarray) -> dict[int, tuple[float, float]]:
    cols = np.floor(px).astype(int)
    return {int(c): (float(y[cols == c].min()), float(y[cols == c].max())) for c in np.unique(cols)}


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_every_pixel_column_keeps_its_lowest_and_highest_sample(seed):
    rng = np.random.default_rng(seed)
    n = 200_000
    px = np.sort(rng.uniform(0, 640.0, n))  # a time series: x increasing, many samples per column
    y = np.sin(px / 7.0) + rng.normal(0, 0.3, n)
    keep = reduce.column_envelope(px, y)
    assert keep.size <= 4 * 640 and np.all(np.diff(keep) > 0)
    assert _column_extremes(px[keep], y[keep]) == _column_extremes(px, y)
    assert keep[0] == 0 and keep[-1] == n - 1


def test_a_curve_that_turns_back_keeps_each_run_in_a_column():
    """A phase portrait: x goes back and forth; each run of samples within one column keeps its ends and
    extremes, so the line enters and leaves every column where it did."""
    t = np.linspace(0, 40 * np.pi, 100_000)
    px, y = 300 + 250 * np.cos(t) * np.exp(-t / 200), 250 * np.sin(t)
    keep = reduce.column_envelope(px, y)
    cols = np.floor(px)
    starts = np.flatnonzero(np.r_[True, cols[1:] != cols[:-1]])
    ends = np.r_[starts[1:], px.size] - 1
    assert set(starts) | set(ends) <= set(keep)
    assert keep.size < px.size / 3  # 20 turns over 100,000 samples: most fall in a column already entered
    for a, b in zip(starts[::97], ends[::97]):  # a spread of runs: each keeps its lowest and highest sample
        mine = keep[(keep >= a) & (keep <= b)]
        assert y[mine].min() == y[a:b + 1].min() and y[mine].max() == y[a:b + 1].max()


def test_gaps_of_a_broken_line_stay():
    px = np.linspace(0, 10, 10_000)
    y = np.sin(px)
    y[3000] = y[7000:7005] = np.nan
    keep = reduce.column_envelope(px, y)
    assert {3000, 7000, 7001, 7002, 7003, 7004} <= set(keep)
    assert {2999, 3001, 6999, 7005} <= set(keep)  # the ends beside each gap


@pytest.mark.parametrize("layout", ["constrained", "fixed margins"])
def test_a_figure_of_a_million_samples_draws_a_bounded_number(tmp_path, layout):
    """Also in fixed margins, where no layout engine looks at the axes' limits before the cut: the limits
    must be autoscaled first, or the cut works on the default limits' pixels and keeps every sample."""
    plt = pyplot()
    t = np.linspace(0, 1000, 1_000_000)
    if layout == "constrained":
        fig, (ax, ax_m) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    else:
        fig, ((ax, ax_m),) = fixed_grid(1, 2, 10, 4, "a title")
    line, = ax.plot(t, np.sin(t) * np.exp(-t / 500), lw=0.8, label="theta")
    dashed, = ax.plot(t, np.cos(t), "--", lw=0.8)
    markers, = ax_m.plot(t[:5000], np.cos(t[:5000]), ".", ms=1)
    ax.legend()
    seen = {}
    import runner.files as files

    original = files.save_figure_atomically

    def capture(fig, path, **kwargs):
        seen.update(solid=len(line.get_xdata()), dashed=len(dashed.get_xdata()), markers=len(markers.get_xdata()))
        return original(fig, path, **kwargs)

    files.save_figure_atomically = capture
    try:
        save_figure(fig, tmp_path / "million.png")
    finally:
        files.save_figure_atomically = original
    columns = 10 * 110  # the figure's width in pixels at the saving resolution bounds the axes' columns
    assert seen["solid"] <= 4 * columns
    assert seen["dashed"] == 1_000_000 and seen["markers"] == 5000  # left whole
    assert (tmp_path / "million.png").stat().st_size > 0


def test_short_lines_are_left_whole():
    plt = pyplot()
    fig, ax = plt.subplots()
    line, = ax.plot(np.arange(reduce.MIN_POINTS - 1), np.zeros(reduce.MIN_POINTS - 1))
    assert reduce.reduce_lines(fig) == 0 and len(line.get_xdata()) == reduce.MIN_POINTS - 1
    plt.close(fig)
