"""Display reduction: long lines cut to what the saved figure's pixels can show.

A case's time series has 10^4–10^5 samples; an axes of a saved figure is a few hundred pixel columns
wide. Every sample costs in the drawing (transforms, the legend's search for an empty corner, Agg's
path) though most fall in a column already covered. ``column_envelope`` keeps, of each run of
consecutive samples that fall in one pixel column, the first, the last, the lowest and the highest
(the "M4" aggregation of Jugel et al., VLDB 2014): the polyline through them covers the same span of
every column, enters and leaves it at the same points, so the rasterised line is the same at the
figure's resolution. It is exact for any curve, not only one monotone in x: a phase portrait's runs are
short, and it keeps them. Lines with markers are left whole (every marker is a thing drawn), and so are
dashed and dotted ones (their pattern runs along the path's length, which a cut shortens).

``reduce_lines`` applies it to every line of a laid-out figure, with the axes' final transforms, just
before the figure is drawn (``common.save_figure``).
"""

from __future__ import annotations

import numpy as np

MIN_POINTS = 2000  # lines shorter than this are drawn as they are (reduction would save nothing)


def column_envelope(px: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Indices (increasing) of the samples to keep: of each run of consecutive samples in one pixel column
    (``floor(px)``), its first, last, lowest and highest ``y``. Non-finite samples are kept and end a run
    (they are the gaps of a broken line)."""
    px = np.asarray(px, dtype=float)
    y = np.asarray(y, dtype=float)
    n = px.size
    if n < 3:
        return np.arange(n)
    finite = np.isfinite(px) & np.isfinite(y)
    col = np.where(finite, np.floor(np.where(finite, px, 0.0)), np.nan)
    # a new run where the column changes or a sample is not finite (each non-finite sample is a run of its own)
    new = np.ones(n, dtype=bool)
    new[1:] = ~(finite[1:] & finite[:-1] & (col[1:] == col[:-1]))
    run = np.cumsum(new) - 1
    starts = np.flatnonzero(new)
    ends = np.append(starts[1:], n) - 1
    order = np.lexsort((np.where(finite, y, 0.0), run))  # by run, then by y: each run's lowest first
    first_in_order = np.searchsorted(run[order], np.arange(run[-1] + 1), side="left")
    last_in_order = np.searchsorted(run[order], np.arange(run[-1] + 1), side="right") - 1
    keep = np.concatenate([starts, ends, order[first_in_order], order[last_in_order]])
    return np.unique(keep)


def reduce_line(line) -> bool:
    """Replace ``line``'s data by its ``column_envelope`` in display pixels; False when it is left whole
    (short, with markers, not solid, or nothing to cut)."""
    if line.get_marker() not in (None, "", "None", " ", "none") or line.get_linestyle() != "-":
        return False  # every marker is drawn; a dash pattern runs along the whole path, whose length a cut changes
    x, y = (np.asarray(v, dtype=float) for v in line.get_data(orig=False))
    if x.size < MIN_POINTS or x.shape != y.shape:
        return False
    xy = line.get_transform().transform(np.column_stack([x, y]))
    keep = column_envelope(xy[:, 0], xy[:, 1])
    if keep.size >= x.size:
        return False
    line.set_data(x[keep], y[keep])
    return True


def pin_best_legends(fig) -> None:
    """Fix each legend placed at "best" where the whole lines put it.

    "best" is the corner that covers the fewest line vertices; a cut line has fewer, spread otherwise, and
    could move the legend. Searched once here (the drawing searched it again at every measurement)."""
    renderer = fig.canvas.get_renderer()
    for ax in fig.axes:
        legend = ax.get_legend()
        if legend is None or getattr(legend, "_loc", None) != 0:  # 0: matplotlib's code for "best"
            continue
        box, anchor = legend.get_window_extent(renderer), legend.get_bbox_to_anchor()
        legend.set_loc(((box.x0 - anchor.x0) / anchor.width, (box.y0 - anchor.y0) / anchor.height))


def reduce_lines(fig) -> int:
    """``reduce_line`` on every line of every axes of ``fig`` (laid out already, its "best" legends pinned
    first); returns how many lines were cut.

    The axes' limits are brought up to date first: matplotlib autoscales them lazily, at the first look, and a
    figure in fixed margins (no layout engine to look) would otherwise be cut and its legends pinned with the
    default limits' transforms (nothing cut, legends misplaced)."""
    for ax in fig.axes:
        ax.get_xlim()  # reading the view limits autoscales both of an axes' (and its shared axes') now
    long = [line for ax in fig.axes for line in ax.get_lines() if len(line.get_xdata(orig=False)) >= MIN_POINTS]
    if not long:
        return 0
    pin_best_legends(fig)
    return sum(reduce_line(line) for line in long)
