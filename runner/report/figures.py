"""Report figures: a series claim's reference, tolerance tube and computed curves overlaid.

The tube is drawn on each case's own grid (where it was checked), so what the plot
shows is exactly what the verdict judged; points outside are marked. A lower panel
shows result and tube minus the reference, where a tight tube becomes visible.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..reference.claim_results import ClaimResult
from ..plotting.common import MAX_PLOTTED_CASES, axis_label, fixed_grid, save_figure


def series_overlay(result: ClaimResult, path: Path) -> Path | None:
    """Reference, tube and result of a series claim (None when no case could be compared)."""
    traces = [t for t in result.traces if t.comparison.n_points][:MAX_PLOTTED_CASES]
    if not result.traces:  # nothing was read: no reference on a result grid to draw
        return None
    claim = result.claim
    fig, ((ax,), (ax_d,)) = fixed_grid(2, 1, 8, 3.25, "", top=0.35, gap_y=0.15, left=0.95, sharex=True,
                                       height_ratios=(2, 1))
    first = result.traces[0]
    ax.plot(first.x_ref, first.y_ref, "k-", lw=1.2, label=f"reference ({claim.file})")
    for n, trace in enumerate(traces):
        c = trace.comparison
        color = f"C{n % 10}"
        ref_at = np.interp(c.x, trace.x_ref, trace.y_ref)  # the lower panel is relative to the reference
        ax.fill_between(c.x, c.lower, c.upper, color=color, alpha=0.18, lw=0,
                        label="tolerance tube" if n == 0 else None)
        ax.plot(c.x, c.y, "-", color=color, lw=0.9, label=f"computed, {trace.label}")
        ax_d.fill_between(c.x, c.lower - ref_at, c.upper - ref_at, color=color, alpha=0.18, lw=0)
        ax_d.plot(c.x, c.y - ref_at, "-", color=color, lw=0.8)
        out = c.deviation > 0
        if out.any():
            ax.plot(c.x[out], c.y[out], "x", color="red", ms=4, label="outside the tube" if n == 0 else None)
            ax_d.plot(c.x[out], (c.y - ref_at)[out], "x", color="red", ms=3)
    y_name = claim.column or claim.y
    ax.set_ylabel(axis_label(y_name, first.y_unit))
    ax_d.set_ylabel(axis_label(f"{y_name} - reference", first.y_unit))
    ax_d.set_xlabel(axis_label(claim.x, first.x_unit))
    ax_d.axhline(0, color="k", lw=0.6)
    tol = f"xtol {claim.xtol:g}, atol {claim.atol:g}, rtol {claim.rtol:g}"
    ax.set_title(f"{claim.id}: {result.verdict} ({tol})", fontsize=10)
    for a in (ax, ax_d):
        a.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return save_figure(fig, path, dpi=100)


def scalar_overview(results: list[ClaimResult], path: Path) -> Path | None:
    """Computed against claimed value, one row per scalar claim and case, as the relative deviation.

    computed / claimed - 1 lets claims of different magnitudes share one axis; the grey
    band is the claim's tolerance (atol + rtol |claimed|, relative to |claimed|).
    """
    rows = []
    for r in results:
        if r.claim.type != "scalar":
            continue
        for case in r.cases:
            if np.isnan(case.actual) or np.isnan(case.expected) or case.expected == 0:
                continue
            label = f"{r.claim.id} ({case.label})" if len(r.cases) > 1 else r.claim.id
            rows.append((label, case.actual / case.expected - 1, case.allowed / abs(case.expected), str(case.verdict)))
    if not rows:
        return None
    # left: save_figure widens it to the claims' names, of any length
    fig, ((ax,),) = fixed_grid(1, 1, 8, 0.4 * len(rows) + 1.5, "", top=0.35, right=0.3, left=0.3)
    for i, (_, rel, allowed, verdict) in enumerate(rows):
        ax.barh(i, 2 * allowed, left=-allowed, color="0.85", height=0.6)
        ax.plot(rel, i, "o", color="tab:green" if verdict == "pass" else "tab:red")
    ax.set_yticks(np.arange(len(rows)), [r[0] for r in rows], fontsize=8)
    ax.invert_yaxis()
    ax.axvline(0, color="k", lw=0.8)
    ax.set_xlabel("computed / claimed - 1 [1]   (grey: the claim's tolerance)")
    ax.set_title("scalar claims: computed value against the source's", fontsize=10)
    ax.grid(True, axis="x", alpha=0.3)
    return save_figure(fig, path, dpi=100)
