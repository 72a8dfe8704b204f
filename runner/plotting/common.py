"""What every figure shares: matplotlib on Agg, the saving resolution, axis labels, the title of a study,
and the time series beside a phase portrait that several kinds draw."""

from __future__ import annotations

from pathlib import Path
from typing import Iterable

MAX_LINES = 12  # more overlaid cases than this are unreadable: the first ones are drawn


def pyplot():
    """matplotlib.pyplot on the Agg backend (no screen needed), imported on first use: it costs
    ~0.5 s, which commands that draw nothing (validate, schema, diff) should not pay."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig, path: Path) -> Path:
    """Write a figure at the resolution every report uses and free it (figures pile up in sweeps).

    Atomic (a temporary name, then a rename): a stopped run or a full disk leaves no half-drawn PNG."""
    from ..files import save_figure_atomically

    save_figure_atomically(fig, path, dpi=110)
    pyplot().close(fig)
    return path


def title_of(stored) -> str:
    """The study's title, or its name when the file gives none."""
    return stored.meta.get("title") or stored.meta.get("study", "")


def axis_label(name: str, unit: str | None) -> str:
    return f"{name} [{unit}]" if unit else name


def time_and_phase(stored, path: Path, title: str, x: str = "theta", v: str = "omega",
                   extra: Iterable[tuple[str, str]] = (), difference: bool = False) -> Path:
    """theta(t) beside the phase portrait (theta, theta'), one line per stored case.

    With ``difference`` and several cases on one time grid, a third panel shows each
    case minus the first: overlaid curves hide what a comparison is about.
    """
    cases = list(stored.ok_cases())[:MAX_LINES]
    same_grid = len(cases) > 1 and all(len(f) == len(cases[0][1]) for _, f, _ in cases)
    panels = 3 if difference and same_grid else 2
    fig, axes = pyplot().subplots(1, panels, figsize=(5.5 * panels, 4.2), constrained_layout=True)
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
    fig.suptitle(title)
    return save_figure(fig, path)
