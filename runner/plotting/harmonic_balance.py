"""Figures of harmonic-balance kinds: backbone curves and harmonic balance against time integration."""

from __future__ import annotations

from math import tau as TWO_PI  # not phase_integration's: importing it pulls in scipy.integrate
from pathlib import Path

import numpy as np

from ..store import StoredStudy
from . import plots
from .common import axis_label, fixed_grid, pyplot, sample_cases, save_figure, title_of, with_note

MAX_STACKED_CASES = 8  # one row of panels per case: taller figures than this are not read

# --------------------------------------------------------------------------- backbone

@plots("backbone")
def plot_backbone(stored: StoredStudy) -> list[Path]:
    sample = sample_cases(stored, MAX_STACKED_CASES)
    cases = sample.read(stored)
    if not cases:
        return []
    fig, axes = fixed_grid(len(cases), 2, 11, 4.0, with_note(title_of(stored), sample))
    for (row, frame, units), (ax_w, ax_e) in zip(cases, axes):
        label = stored.label(row)
        ax_w.plot(frame["peak"], frame["frequency_exact"], "k-", lw=2.2, alpha=0.35, label="exact (energy integral)")
        ax_w.plot(frame["peak"], frame["frequency_hbm"], "C0--", lw=1.2,
                  label=f"harmonic balance, H = {row.get('harmonics')}")
        if np.any(np.isfinite(frame["frequency_one_term"])):
            ax_w.plot(frame["peak"], frame["frequency_one_term"], "C3:", lw=1.5, label="one-term closed form")
        span = np.nanmax(frame["frequency_exact"]) - np.nanmin(frame["frequency_exact"])
        if span <= 1e-6 * np.nanmax(frame["frequency_exact"]):  # a linear joint: keep rounding noise off the axis
            ax_w.set_ylim(np.nanmean(frame["frequency_exact"]) * np.array([0.9, 1.1]))
        ax_w.set_xlabel(axis_label("peak amplitude", units.get("peak")))
        ax_w.set_ylabel(axis_label("free-oscillation frequency", units.get("frequency_exact")))
        ax_w.set_title(f"backbone: {label}")
        for col, style, name in (("rel_error_one_term", "C3:", "one-term"), ("rel_error_hbm", "C0--", "H-term")):
            err = np.abs(frame[col].to_numpy(dtype=float))
            if np.any(np.isfinite(err) & (err > 0)):
                ax_e.semilogy(frame["peak"], np.where(err > 0, err, np.nan), style, lw=1.3, label=name)
        ax_e.set_xlabel(axis_label("peak amplitude", units.get("peak")))
        ax_e.set_ylabel("|w / w_exact - 1| [1]")
        ax_e.set_title("error against the energy integral")
        for ax in (ax_w, ax_e):
            ax.grid(True, alpha=0.3)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=8)
    path = stored.store.plot_path("backbone.png")
    save_figure(fig, path)
    return [path]



# --------------------------------------------------------------------------- hbm_vs_time

@plots("hbm_vs_time")
def plot_hbm_vs_time(stored: StoredStudy) -> list[Path]:
    sample = sample_cases(stored, MAX_STACKED_CASES)
    cases = sample.read(stored)
    if not cases:
        return []
    fig, axes = fixed_grid(len(cases), 3, 16, 3.8, with_note(title_of(stored), sample))
    legends: list = []  # the entries of the last row that has legends: a row with the same ones has none
    for (row, frame, units), (ax_all, ax_zoom, ax_err) in zip(cases, axes):
        t = frame["time"].to_numpy()
        t_meas = float(row["measure_start_time"])
        steady = t >= t_meas - 1e-12
        label = stored.label(row)
        ax_all.plot(t, frame["theta"], "k-", lw=0.8, label="time integration")
        ax_all.axvline(float(row["transient_time"]), color="C2", ls=":", lw=1.0, label="transient ends")
        if "theta_thesis_style" in frame:  # the thesis's comparison: A cos(w t) over the first periods
            first = t <= float(row["thesis_window_periods"]) * TWO_PI / float(row["forcing_frequency"]) * (1 + 1e-12)
            ax_all.plot(t[first], frame["theta_thesis_style"][first], "C3--", lw=0.9,
                        label="A cos(w t), thesis Ch. 5.3 style")
        ax_all.set_title(f"whole run: {label}")
        ax_zoom.plot(t[steady], frame["theta"][steady], "k-", lw=2.4, alpha=0.35, label="time integration")
        ax_zoom.plot(t[steady], frame["theta_hbm"][steady], "C0--", lw=1.2,
                     label=f"harmonic balance, H = {row.get('harmonics')}")
        ax_err.plot(t[steady], frame["error_hbm"][steady], "C0-", lw=1.0, label="integration - H-term")
        if "theta_hbm1" in frame:
            ax_zoom.plot(t[steady], frame["theta_hbm1"][steady], "C3:", lw=1.4, label="one-term A cos(wt - phi)")
            ax_err.plot(t[steady], frame["error_hbm1"][steady], "C3-", lw=1.0, label="integration - one-term")
        ax_zoom.set_title(f"after the transient, w = {row['forcing_frequency']:.5g} rad/s")
        ax_err.set_title("difference after the transient")
        entries = [ax.get_legend_handles_labels()[1] for ax in (ax_all, ax_zoom, ax_err)]
        for ax in (ax_all, ax_zoom, ax_err):
            ax.set_xlabel(axis_label("time", "s"))
            ax.grid(True, alpha=0.3)
            if entries != legends:
                ax.legend(fontsize=8)
        legends = entries
        ax_all.set_ylabel(axis_label("theta", units.get("theta")))
        ax_zoom.set_ylabel(axis_label("theta", units.get("theta")))
        ax_err.set_ylabel(axis_label("difference in theta", units.get("theta")))
    path = stored.store.plot_path("hbm_vs_time.png")
    save_figure(fig, path)
    return [path]

