"""What every figure shares: matplotlib on Agg, the saving resolution, axis labels, the title of a study,
and the time series beside a phase portrait that several kinds draw."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any, Callable, Iterable

import numpy as np

MAX_PLOTTED_CASES = 12  # overlaid cases per figure: more are unreadable, and each one is a case file read
MAX_CASE_FIGURES = 16  # figures of a family drawn one per case: a 130-case study spent ~500 s drawing them all


EXTREME_COLUMNS = ("amplitude",)  # manifest scalars whose largest and smallest case every capped sample draws


@dataclass
class Sample:
    """The cases a figure draws: ``rows`` (manifest rows) out of ``total`` successful cases.

    Chosen from the manifest alone, so a figure reads the case files of its sample and no others.
    ``extremes``: the manifest scalars whose largest and smallest case were forced into the sample."""

    rows: list[dict[str, Any]]
    total: int
    extremes: tuple[str, ...] = ()

    @property
    def partial(self) -> bool:
        return len(self.rows) < self.total

    def note(self, what: str = "cases") -> str:
        """'12 of 10,000 cases (evenly spread, first and last included)' when a sample, else ''."""
        if not self.partial:
            return ""
        also = f"; largest and smallest {', '.join(self.extremes)}" if self.extremes else ""
        return f"{len(self.rows):,} of {self.total:,} {what} (evenly spread, first and last included{also})"

    def read(self, stored) -> list[tuple[dict[str, Any], Any, dict[str, str]]]:
        """(row, frame, units) of the sample: its case files and no others."""
        return list(stored.read_cases(self.rows))


def spread(n: int, limit: int, include: Iterable[int] = ()) -> list[int]:
    """Up to ``limit`` positions of ``range(n)``, evenly spread with the first and last among them, plus
    ``include`` (positions that must be drawn, e.g. named cases; the first ``limit`` of them when there are
    more), in order."""
    if n <= limit:
        return list(range(n))
    must = list(dict.fromkeys(int(i) for i in include if 0 <= int(i) < n))[:limit]
    picked = set(must)
    if limit > len(must):
        picked.update(int(i) for i in np.round(np.linspace(0, n - 1, limit - len(must))))
    return sorted(picked)


def extreme_positions(rows, columns: Iterable[str]) -> tuple[list[int], tuple[str, ...]]:
    """Positions in ``rows`` (manifest rows, or a manifest frame) of the largest and smallest finite value of
    each column (the columns that have one), and those columns: the cases a reader of a capped figure looks
    for first."""
    positions: list[int] = []
    used: list[str] = []
    for name in dict.fromkeys(columns):
        if hasattr(rows, "columns"):  # a frame: its column at once (a 10,000-case manifest as dicts cost ~1 s)
            import pandas as pd

            values = pd.to_numeric(rows[name], errors="coerce").to_numpy(dtype=float) if name in rows else np.array([])
        else:
            values = np.array([as_number(r.get(name)) for r in rows])
        if not np.isfinite(values).any():
            continue
        positions += [int(np.nanargmax(values)), int(np.nanargmin(values))]
        used.append(name)
    return positions, tuple(used)


def sample_cases(stored, limit: int | None = None, include: Iterable[int] = (),
                 extremes: Iterable[str] = EXTREME_COLUMNS) -> Sample:
    """At most ``limit`` (default ``MAX_PLOTTED_CASES``) of the study's successful cases (``spread``) as
    manifest rows, no case file read.

    ``include``: case numbers that are always drawn (when the study has them); when the study has more cases
    than ``limit``, so are the cases of the largest and smallest value of each of ``extremes`` (manifest
    scalars; those it lacks are ignored). Chosen on the manifest frame; only the sample becomes rows."""
    manifest = stored.manifest
    ok = manifest[manifest["status"] == "ok"]
    limit = MAX_PLOTTED_CASES if limit is None else limit
    at = {int(c): k for k, c in enumerate(ok["case"])}
    must = [at[c] for c in include if c in at]
    used: tuple[str, ...] = ()
    if len(ok) > limit:
        forced, used = extreme_positions(ok, [c for c in extremes if c in manifest])
        must += forced
    keep = spread(len(ok), limit, must)
    return Sample(ok.iloc[keep].to_dict("records"), len(ok), used)


def noted(title: str, note: str) -> str:
    """A figure's title with a line of ``note`` below it (none when the note is empty)."""
    return f"{title}\n{note}" if note else title


def with_note(title: str, sample: Sample, what: str = "cases") -> str:
    """A figure's title with the sample it shows, when it shows one."""
    return noted(title, sample.note(what))


def per_case_figures(stored, prefix: str, draw: Callable[[dict[str, Any], Any, dict[str, str], Path, str], Path | None],
                     limit: int | None = None, frames: bool = True, summary: tuple[str, ...] = ()) -> list[Path]:
    """One figure per case, for at most ``limit`` cases (``sample_cases``): ``draw(row, frame, units, path, note)``
    writes ``plots/<prefix><case>.png``, ``note`` saying how many cases have a figure ('' when all do).

    Without ``frames`` the figures are drawn from the manifest rows alone (``frame`` None, no case file read).
    Figures of this family left from an earlier run and not drawn now are removed, so the report shows this run's.
    ``draw`` may return None (nothing to draw for that case). When cases are left out and ``summary`` names
    manifest scalars, ``plots/<prefix>summary.png`` shows them for every case (``scalar_summary``), and the
    cases of their largest and smallest values are among those drawn."""
    sample = sample_cases(stored, MAX_CASE_FIGURES if limit is None else limit,
                          extremes=(*EXTREME_COLUMNS, *summary))
    note = sample.note("cases have a figure of this kind")
    cases = stored.read_cases(sample.rows) if frames else ((row, None, {}) for row in sample.rows)
    paths = [p for row, frame, units in cases
             if (p := draw(row, frame, units, stored.store.plot_path(f"{prefix}{int(row['case']):04d}.png"), note))]
    overview = stored.store.plot_path(f"{prefix}summary.png")
    if sample.partial and any(c in stored.manifest for c in summary):
        paths.append(scalar_summary(stored, overview, summary, sample))
    drawn = {p.name for p in paths}
    for old in [*stored.store.plots_dir.glob(f"{prefix}[0-9]*.png"), overview]:
        if old.name not in drawn:
            old.unlink(missing_ok=True)
    return paths


def scalar_summary(stored, path: Path, columns: Iterable[str], sample: Sample) -> Path:
    """Manifest scalars of every successful case against the first swept parameter (or the case number),
    the cases drawn in ``sample`` circled: an overview of a study too large for one figure per case,
    drawn from the manifest alone."""
    rows = stored.ok_rows()
    swept = list(stored.meta.get("swept", []))
    xname = next((s for s in swept if s in stored.manifest), "case")
    names = [c for c in columns if c in stored.manifest]
    units = stored.store.manifest_units()
    drawn = {int(r["case"]) for r in sample.rows}
    fig, axes = fixed_grid(1, len(names), 6.0 * len(names), 4.4, f"{title_of(stored)}\nevery case, from the manifest")
    x = np.array([as_number(r.get(xname)) for r in rows])
    for ax, name in zip(axes[0], names):
        y = np.array([as_number(r.get(name)) for r in rows])
        ax.plot(x, y, ".", color="C0", ms=4, label=f"every case ({len(rows):,})")
        mine = np.array([int(r["case"]) in drawn for r in rows])
        ax.plot(x[mine], y[mine], "o", mfc="none", color="C3", ms=8, label=f"cases with a figure ({mine.sum()})")
        ax.set_xlabel(axis_label(xname, units.get(xname)))
        ax.set_ylabel(axis_label(name, units.get(name)))
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    return save_figure(fig, path)


def as_number(value: Any) -> float:
    """``value`` as a float, NaN when it is none (a missing scalar, a label)."""
    try:
        return float(value)
    except (TypeError, ValueError):
        return float("nan")


def pyplot():
    """matplotlib.pyplot on the Agg backend (no screen needed), imported on first use: it costs
    ~0.5 s, which commands that draw nothing (validate, schema, diff) should not pay."""
    import matplotlib

    matplotlib.use("Agg")
    # Axes titles at a fixed height above the axes: no figure here puts ticks on top, and matplotlib's
    # automatic height measures the tick labels of every axes at every drawing to find that out (~1/3 of one).
    matplotlib.rcParams["axes.titley"] = 1.0
    import matplotlib.pyplot as plt

    return plt


@dataclass
class Margins:
    """Where ``fixed_grid`` put a figure's axes (inches): the figure's size and the room around and between."""

    width: float
    height: float
    left: float
    right: float
    bottom: float
    top: float
    gap_x: float
    gap_y: float
    rows: int
    cols: int

    def apply(self, fig) -> None:
        axes_w = (self.width - self.left - self.right - self.gap_x * (self.cols - 1)) / self.cols
        axes_h = (self.height - self.top - self.bottom - self.gap_y * (self.rows - 1)) / self.rows
        fig.subplots_adjust(left=self.left / self.width, right=1 - self.right / self.width,
                            bottom=self.bottom / self.height, top=1 - self.top / self.height,
                            wspace=self.gap_x / axes_w, hspace=self.gap_y / axes_h)


def fixed_grid(rows: int, cols: int, width: float, row_height: float, title: str,
               left: float = 0.85, right: float = 0.2, bottom: float = 0.55, gap_x: float = 0.95,
               gap_y: float = 0.8, top: float | None = None, title_size: float | None = None, **subplot_kw):
    """A figure of ``rows`` x ``cols`` axes in fixed margins (inches), for grids whose labels are known short.

    Constrained layout measures every tick label of every axes twice to place them: it was a fifth of all the
    drawing of the main job, half of a 24-axes figure. Here the room is given: ``left`` for the y tick labels
    and label, ``bottom`` for the x tick labels and label, ``gap_x``/``gap_y`` between axes for those and an axes
    title, and ``top`` (default: one line per line of the figure's ``title`` plus an axes title) above. The
    figure is ``width`` x ``row_height`` per row (inches), the size constrained layout had. ``subplot_kw`` goes
    to ``subplots`` (``sharex``, ``gridspec_kw``, ...); an empty ``title`` draws none. ``save_figure`` widens
    ``left`` and ``gap_x`` where the y tick labels the data brought need more (``widen_for_y_labels``)."""
    if top is None:
        top = 0.32 + 0.22 * (title.count("\n") + 1)  # the figure's title and the top row's axes titles
    height = row_height * rows  # the size the figure had under constrained layout
    fig, axes = pyplot().subplots(rows, cols, figsize=(width, height), squeeze=False, **subplot_kw)
    fig.cjoint_margins = Margins(width, height, left, right, bottom, top, gap_x, gap_y, rows, cols)
    fig.cjoint_margins.apply(fig)
    if title:
        fig.suptitle(title, y=1 - 0.06 / height, va="top", **({"fontsize": title_size} if title_size else {}))
    return fig, axes


def y_label_room(ax) -> float:
    """The room (inches) left of ``ax`` its y tick labels, ticks and y label take, from the strings its locator
    and formatter give for its current limits (measured as text, no layout engine)."""
    import matplotlib
    from matplotlib.font_manager import FontProperties

    axis = ax.yaxis
    params = axis.get_tick_params()
    room = (params.get("pad", matplotlib.rcParams["ytick.major.pad"])
            + params.get("size", matplotlib.rcParams["ytick.major.size"])) / 72
    if params.get("labelleft", True):
        low, high = sorted(ax.get_ylim())
        locs = [v for v in axis.get_major_locator()() if low <= v <= high]
        texts = [t.replace("$", "").replace("\\mathdefault", "").replace("{", "").replace("}", "").replace("^", "")
                 for t in axis.get_major_formatter().format_ticks(locs)]  # mathtext 10^{-1}: about its plain width
        size = FontProperties(size=params.get("labelsize", matplotlib.rcParams["ytick.labelsize"])).get_size_in_points()
        room += text_width(texts, size, ax.figure.dpi)
    if ax.get_ylabel():
        room += (axis.label.get_fontsize() * 1.2 + axis.labelpad) / 72
    return room


def widen_for_y_labels(fig, margins: Margins, edge: float = 0.08) -> None:
    """Widen a ``fixed_grid`` figure's left margin and gaps between columns where its axes' y labels need more
    room than was given (never narrower): tick labels grow with the data (-0.00050 against 0.5)."""
    need = [0.0] * margins.cols
    for ax in fig.axes:
        spec = ax.get_subplotspec() if hasattr(ax, "get_subplotspec") else None
        if spec is None or not ax.get_visible():
            continue
        need[spec.colspan.start] = max(need[spec.colspan.start], y_label_room(ax))
    left = max(margins.left, need[0] + edge)
    gap_x = max([margins.gap_x, *(n + edge for n in need[1:])])
    if (left, gap_x) != (margins.left, margins.gap_x):
        margins.left, margins.gap_x = left, gap_x
        margins.apply(fig)


def text_width(texts: Iterable[str], fontsize: float, dpi: float | None = None) -> float:
    """The width in inches of the widest line of ``texts`` at ``fontsize`` points (0 when there are none): the
    margin a column of labels of unknown length needs, measured once instead of by a layout engine at every
    drawing. Measured at the ``dpi`` the figure is saved at (default ``SAVE_DPI``): glyphs are hinted to whole
    pixels, so a small font's width in inches depends on it."""
    from matplotlib.backends.backend_agg import RendererAgg
    from matplotlib.font_manager import FontProperties

    pyplot()  # the rc settings every figure is drawn with
    dpi = SAVE_DPI if dpi is None else dpi
    renderer = RendererAgg(1, 1, dpi)
    font = FontProperties(size=fontsize)
    lines = dict.fromkeys(line for t in texts for line in t.split("\n"))
    widths = [renderer.get_text_width_height_descent(line, font, ismath=False)[0] for line in lines]
    return max(widths, default=0.0) / dpi


@lru_cache(maxsize=1)
def _in_view_locator_class():
    from matplotlib.ticker import AutoLocator

    class InViewLocator(AutoLocator):
        """matplotlib's default tick locator, returning only the ticks inside the view (with the axis's own
        tolerance at the ends): the same ticks drawn, with the same labels."""

        def __call__(self):
            low, high = sorted(self.axis.get_view_interval())
            close = (high - low) * 1e-10  # matplotlib's _interval_contains_close
            return [v for v in super().__call__() if low - close <= v <= high + close]

    return AutoLocator, InViewLocator


def ticks_in_view(fig) -> None:
    """Linear axes' default locators swapped for ``InViewLocator``.

    The default returns a tick beyond each end of the view, and the axis makes a Tick for every one (two tick
    lines, a grid line, two texts: creating ticks is about a third of a grid's drawing) before it drops those
    outside. Pixel-identical figures (checked on every figure of the main job), ~1/5 fewer ticks made."""
    auto, in_view = _in_view_locator_class()
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            locator = axis.get_major_locator()
            if type(locator) is auto:  # log, category, fixed and colour-bar locators stay
                swapped = in_view()
                vars(swapped).update(vars(locator))  # its settings too (a figure's locator_params(nbins=...))
                axis.set_major_locator(swapped)


SAVE_DPI = 110  # the resolution of every figure of a study


def save_figure(fig, path: Path, dpi: float = SAVE_DPI) -> Path:
    """Write a figure at the resolution every report uses and free it (figures pile up in sweeps).

    The figure is laid out once at that resolution, its long lines are then cut to what its pixels show
    (``reduce.reduce_lines``: the same line at this resolution, a fraction of the drawing), and it is drawn
    once. Atomic (a temporary name, then a rename): a stopped run or a full disk leaves no half-drawn PNG."""
    from ..files import save_figure_atomically
    from .reduce import reduce_lines

    fig.set_dpi(dpi)
    ticks_in_view(fig)
    if isinstance(margins := getattr(fig, "cjoint_margins", None), Margins):
        widen_for_y_labels(fig, margins)
    engine = fig.get_layout_engine()
    if engine is not None:
        engine.execute(fig)  # where the axes go; it does not depend on the lines, which stay inside them
        fig.set_layout_engine("none")  # laid out: the drawing must not move the axes again
    reduce_lines(fig)
    save_figure_atomically(fig, path, dpi=dpi)
    pyplot().close(fig)
    return path


def title_of(stored) -> str:
    """The study's title, or its name when the file gives none."""
    return stored.meta.get("title") or stored.meta.get("study", "")


def axis_label(name: str, unit: str | None) -> str:
    return f"{name} [{unit}]" if unit else name


def time_and_phase(stored, path: Path, title: str, x: str = "theta", v: str = "omega",
                   extra: Iterable[tuple[str, str]] = (), difference: bool = False,
                   sample: Sample | None = None, cases: list | None = None) -> Path:
    """theta(t) beside the phase portrait (theta, theta'), one line per stored case.

    With ``difference`` and several cases on one time grid, a third panel shows each
    case minus the first: overlaid curves hide what a comparison is about. A study of more than
    ``MAX_PLOTTED_CASES`` cases draws a sample of them (``sample_cases``), and the title says so;
    a caller that has read the sample already passes it (``sample`` and its ``cases``).
    """
    if sample is None or cases is None:
        sample = sample_cases(stored)
        cases = sample.read(stored)
    same_grid = len(cases) > 1 and all(len(f) == len(cases[0][1]) for _, f, _ in cases)
    panels = 3 if difference and same_grid else 2
    fig, (axes,) = fixed_grid(1, panels, 5.5 * panels, 4.2, with_note(title, sample), left=0.95, gap_x=1.05)
    ax_t, ax_p = axes[0], axes[1]
    units: dict[str, str] = {}
    for n, (row, frame, units) in enumerate(cases):
        label = stored.label(row)
        if panels == 3 and n > 0:
            base = cases[0][1]
            axes[2].plot(frame["time"], frame[x] - base[x], lw=1.0,
                         label=f"{label} minus {stored.label(cases[0][0])}")
        style = "--" if n % 2 else "-"
        ax_t.plot(frame["time"], frame[x], style, lw=1.0, label=label)
        ax_p.plot(frame[x], frame[v], style, lw=0.8, label=label)
        for col, col_style in extra:
            if col in frame:
                ax_t.plot(frame["time"], frame[col], col_style, lw=0.8, label=f"{col} ({label})")
    ax_t.set_xlabel(axis_label("time", units.get("time", "s")))
    ax_t.set_ylabel(axis_label(x, units.get(x)))
    ax_p.set_xlabel(axis_label(x, units.get(x)))
    ax_p.set_ylabel(axis_label(v, units.get(v)))
    ax_t.set_title("time series")
    ax_p.set_title("phase portrait")
    for ax in (ax_t, ax_p):
        ax.grid(True, alpha=0.3)
    if ax_t.get_legend_handles_labels()[0]:
        ax_t.legend(fontsize=8)
    if panels == 3:
        axes[2].set_xlabel(axis_label("time", units.get("time", "s")))
        axes[2].set_ylabel(axis_label(f"difference in {x}", units.get(x)))
        axes[2].set_title("difference to the first case")
        axes[2].grid(True, alpha=0.3)
        axes[2].legend(fontsize=8)
    return save_figure(fig, path)
