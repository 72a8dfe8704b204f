"""Figure of a regime map: per initial state, the stroboscopic period and the largest Lyapunov exponent
over the grid, chaotic points crossed, the study's named points (the thesis's cases) marked."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from . import plots
from .common import axis_label, fixed_grid, noted, per_case_figures, save_figure, text_width, title_of

if TYPE_CHECKING:
    from ..store import StoredStudy

MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*", "<", ">")
MAX_COLOURED_PERIODS = 9  # periods 1..9 get their own colour; higher ones share one


def _listed(row: dict[str, Any], key: str) -> list[Any]:
    value = row.get(key)
    return [] if value is None or (isinstance(value, float) and np.isnan(value)) else list(value)


def _period_classes(period: np.ndarray, chaotic: np.ndarray, escaped: np.ndarray) -> tuple[np.ndarray, list[str]]:
    """Integer class per point and the class names: found periods, '>9', not periodic, chaotic, escaped."""
    found = sorted({int(p) for p in period[np.isfinite(period)] if p <= MAX_COLOURED_PERIODS})
    names = [f"period {p}" for p in found]
    cls = np.full(period.shape, -1)
    for k, p in enumerate(found):
        cls[period == p] = k
    extra = []
    if np.any(np.isfinite(period) & (period > MAX_COLOURED_PERIODS)):
        extra.append((f"period > {MAX_COLOURED_PERIODS}", np.isfinite(period) & (period > MAX_COLOURED_PERIODS)))
    extra += [("not periodic", ~np.isfinite(period) & ~chaotic & ~escaped), ("chaotic", chaotic & ~escaped),
              ("escaped", escaped)]
    for name, where in extra:
        if where.any():
            cls[where] = len(names)
            names.append(name)
    return cls, names


def _colours(names: list[str]) -> list[Any]:
    fixed = {"not periodic": "0.75", "chaotic": "black", "escaped": "white"}
    out, k = [], 0
    for n in names:
        if n in fixed:
            out.append(fixed[n])
        else:
            out.append(f"C{k % 10}")
            k += 1
    return out


def _exponent_scale(exponent: np.ndarray):
    """Diverging about 0 when some exponent is positive (chaos shows red); else sequential over the range."""
    from matplotlib.colors import Normalize, TwoSlopeNorm

    finite = exponent[np.isfinite(exponent)]
    lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (-1.0, 0.0)
    if hi > 0:
        return TwoSlopeNorm(vcenter=0.0, vmin=min(lo, -hi), vmax=hi), "RdBu_r"
    return Normalize(vmin=lo, vmax=hi if hi > lo else lo + 1e-9), "viridis"


def _point_handles(row: dict[str, Any], names: list[str], labels: list[str], chaotic: bool) -> list:
    """Legend entries of the study's named points (the thesis's cases, with the response found there) and of
    the chaotic cross when a point is chaotic."""
    from matplotlib.lines import Line2D

    handles = []
    for k, name in enumerate(names):
        text = labels[k] if k < len(labels) and labels[k] else name
        handles.append(Line2D([], [], ls="none", marker=MARKERS[k % len(MARKERS)], ms=9, mfc="none",
                              mec="magenta", mew=2.0, label=f"{text}: here {row.get(f'{name}_response', '?')}"))
    if chaotic:
        handles.append(Line2D([], [], ls="none", marker="x", color="gold", ms=7, mew=1.5,
                              label="chaotic (converged positive exponent)"))
    return handles


@plots("regime_map")
def plot_regime_map(stored: StoredStudy) -> list[Path]:
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch
    from matplotlib.ticker import ScalarFormatter

    title = title_of(stored)

    def draw(row, frame, units, path: Path, note: str) -> Path:
        px, py = row["grid.x.parameter"], row["grid.y.parameter"]
        xs, ys = np.unique(frame[px].to_numpy()), np.unique(frame[py].to_numpy())
        starts = sorted(set(int(i) for i in frame["initial"]))
        names, labels = _listed(row, "points.name"), _listed(row, "points.label")
        # one colour per class and one exponent scale over every panel, so panels compare
        all_cls, cls_names = _period_classes(frame["period"].to_numpy(dtype=float),
                                             frame["chaotic"].to_numpy(dtype=bool), frame["escaped"].to_numpy(dtype=bool))
        colours = _colours(cls_names)
        handles = _point_handles(row, names, labels, bool(frame["chaotic"].to_numpy(dtype=bool).any()))
        head = noted(f"{title}\n{stored.label(row)}", note)
        # fixed margins: the period legend beside its panel (in the gap), the colour bar inside the
        # right panel's cell with its labels in the right margin, the points' legend below
        fig, axes = fixed_grid(len(starts), 2, 12.5, 4.6 + 1.2 / len(starts), head,
                               gap_x=text_width(cls_names, 8) + 0.6 + 0.95, right=0.95,
                               bottom=0.6 + 0.32 * -(-len(handles) // 3))
        norm, cmap = _exponent_scale(frame["lyapunov_exponent"].to_numpy(dtype=float))
        shape = (ys.size, xs.size)
        for r, start in enumerate(starts):
            mine = (frame["initial"] == start).to_numpy()
            part = frame[mine]
            cls = all_cls[mine].reshape(shape)
            chaotic = part["chaotic"].to_numpy(dtype=bool).reshape(shape)
            ax_p, ax_l = axes[r]
            ax_p.pcolormesh(xs, ys, cls, cmap=ListedColormap(colours), vmin=-0.5, vmax=len(colours) - 0.5,
                            shading="nearest", edgecolors="0.9", linewidth=0.2)
            mesh = ax_l.pcolormesh(xs, ys, part["lyapunov_exponent"].to_numpy(dtype=float).reshape(shape),
                                   cmap=cmap, norm=norm, shading="nearest")
            cb = fig.colorbar(mesh, ax=ax_l, format=ScalarFormatter(useOffset=False))
            cb.set_label(axis_label("largest Lyapunov exponent", units.get("lyapunov_exponent", "1/s")))
            theta0, omega0 = float(part["theta0"].iloc[0]), float(part["omega0"].iloc[0])
            gx, gy = np.meshgrid(xs, ys)
            for ax in (ax_p, ax_l):
                if chaotic.any():
                    ax.plot(gx[chaotic], gy[chaotic], "x", color="gold", ms=6, mew=1.5)
                for k, name in enumerate(names):
                    if int(row.get(f"{name}_initial", 0)) != start:
                        continue
                    ax.plot(row[f"{name}_x"], row[f"{name}_y"], MARKERS[k % len(MARKERS)], ms=9, mfc="none",
                            mec="magenta", mew=2.0)
                ax.set_xlabel(axis_label(px, units.get(px)))
                ax.set_ylabel(axis_label(py, units.get(py)))
                ax.set_xlim(xs[0] - 0.5 * (xs[1] - xs[0]), xs[-1] + 0.5 * (xs[-1] - xs[-2]))
                ax.set_ylim(ys[0] - 0.5 * (ys[1] - ys[0]), ys[-1] + 0.5 * (ys[-1] - ys[-2]))
            ax_p.set_title(f"stroboscopic period, from theta0 = {theta0:g}, omega0 = {omega0:g}")
            ax_l.set_title(f"largest Lyapunov exponent, from theta0 = {theta0:g}, omega0 = {omega0:g}"
                           + ("\n(white: escaped, no exponent)" if part["escaped"].any() else ""))
            ax_p.legend(handles=[Patch(facecolor=c, edgecolor="0.5", label=n) for c, n in zip(colours, cls_names)],
                        fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
        if handles:
            fig.legend(handles=handles, loc="lower center", bbox_to_anchor=(0.5, 0.02), ncol=min(3, len(handles)),
                       fontsize=9, frameon=False)
        return save_figure(fig, path)

    return per_case_figures(stored, "regime_map_case-", draw, summary=("share_chaotic", "largest_exponent", "max_period"))
