"""Figures of time-domain kinds: free vibration, base excitation, damping identification."""

from __future__ import annotations

from pathlib import Path

from ..store import StoredStudy
from . import plots
from .common import (axis_label, fixed_grid, noted, per_case_figures, sample_cases, save_figure, time_and_phase,
                     title_of, with_note)

# --------------------------------------------------------------------------- free_vibration

@plots("free_vibration")
def plot_free_vibration(stored: StoredStudy) -> list[Path]:
    title = title_of(stored)
    return [time_and_phase(stored, stored.store.plot_path("free_vibration.png"), title, difference=True)]



# --------------------------------------------------------------------------- base_excitation

@plots("base_excitation")
def plot_base_excitation(stored: StoredStudy) -> list[Path]:
    sample = sample_cases(stored)
    cases = sample.read(stored)
    fig, ((ax_a,), (ax_r,)) = fixed_grid(2, 1, 10, 3.5, with_note(title_of(stored), sample), left=0.95, gap_y=0.4,
                                         sharex=True)
    units: dict[str, str] = {}
    for n, (row, frame, units) in enumerate(cases):
        label, colour = stored.label(row), f"C{n % 10}"
        if n == 0:
            ax_a.plot(frame["time"], frame["theta_base"], "k-", lw=1.6, alpha=0.5, label="input plate theta_b")
        ax_a.plot(frame["time"], frame["theta"], "--", color=colour, lw=1.0, label=f"output theta ({label})")
        ax_r.plot(frame["time"], frame["theta_rel"], color=colour, lw=0.8, label=label)
    ax_a.set_ylabel(axis_label("angle", units.get("theta", "rad")))
    ax_a.set_title("input and output angle")
    ax_r.set_ylabel(axis_label("relative angle theta - theta_b", units.get("theta_rel", "rad")))
    ax_r.set_xlabel(axis_label("time", units.get("time", "s")))
    ax_r.set_title("relative angle (joint deflection)")
    for ax in (ax_a, ax_r):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    return [save_figure(fig, stored.store.plot_path("base_excitation.png"))]



# --------------------------------------------------------------------------- damping_identification

@plots("damping_identification")
def plot_damping_identification(stored: StoredStudy) -> list[Path]:
    def draw(row, frame, units, path: Path, note: str) -> Path:
        fig, ((ax_t,), (ax_r,)) = fixed_grid(2, 1, 10, 3.25, noted(title_of(stored), note), left=0.95, gap_y=0.3,
                                             sharex=True, gridspec_kw={"height_ratios": [3, 1]})
        ax_t.plot(frame["time"], frame["theta_measured"], ".", ms=2, color="0.4", label="record")
        ci = f"[{row['B_ci_low']:.4g}, {row['B_ci_high']:.4g}]"
        ax_t.plot(frame["time"], frame["theta_model"], "C3-", lw=1.2,
                  label=f"model: B = {row['B']:.5g} N*m*s/rad, 95 % CI {ci}, fit {row['fit_percent']:.2f} %")
        ax_r.plot(frame["time"], frame["residual"], "C0-", lw=0.8)
        ax_t.set_ylabel(axis_label("theta", units.get("theta_measured", "rad")))
        ax_r.set_ylabel(axis_label("record - model", units.get("residual", "rad")))
        ax_r.set_xlabel(axis_label("time", "s"))
        ax_t.set_title("free vibration: record and identified model")
        for ax in (ax_t, ax_r):
            ax.grid(True, alpha=0.3)
        ax_t.legend(fontsize=8)
        return save_figure(fig, path)

    return per_case_figures(stored, "damping_identification_", draw, summary=("B", "fit_percent"))

