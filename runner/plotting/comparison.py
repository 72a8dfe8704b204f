"""Figures of the backend comparison: the largest relative difference of each quantity from the reference backend."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..store import StoredStudy
from . import plots
from .common import fixed_grid, noted, per_case_figures, save_figure, title_of


@plots("backend_comparison")
def plot_backend_comparison(stored: StoredStudy) -> list[Path]:
    """One bar chart per case: rdiff_<quantity> on a log scale (zero, an exact match, drawn at the axis floor).

    Drawn from the manifest's scalars alone: no case file is read."""
    def draw(row, _frame, _units, path: Path, note: str) -> Path | None:
        names = sorted(k for k in row if k.startswith("rdiff_") and np.isfinite(row[k]))
        if not names:
            return None
        values = np.array([float(row[k]) for k in names])
        floor = 1e-17
        labels = [n[len("rdiff_"):] for n in names]
        head = noted(f"{title_of(stored)}\nworst: {row.get('worst_quantity')} = {row.get('max_rel_diff'):.3g}", note)
        # left: save_figure widens it to the quantities' names, of any length
        fig, ((ax,),) = fixed_grid(1, 1, 8, 0.22 * len(names) + 1.6, head, title_size=9, right=0.3, left=0.3,
                                   top=0.12 + 0.17 * (head.count("\n") + 1))
        ax.barh(labels, np.maximum(values, floor), left=floor, color="C0")
        ax.set_xscale("log")
        ax.set_xlim(floor, max(1.0, float(values.max()) * 2))
        ax.set_xlabel("largest relative difference from the reference backend [1]")
        ax.tick_params(axis="y", labelsize=7)
        ax.grid(True, axis="x", alpha=0.3)
        return save_figure(fig, path)

    return per_case_figures(stored, "backend_comparison_case-", draw, frames=False, summary=("max_rel_diff",))
