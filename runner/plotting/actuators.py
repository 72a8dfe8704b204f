"""Figures of actuator kinds: actuator power, series-elastic dynamics, torque fits."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..store import StoredStudy
from . import plots
from .common import Sample, axis_label, fixed_grid, sample_cases, save_figure, time_and_phase, title_of, with_note

# --------------------------------------------------------------------------- actuator_power

@plots("actuator_power")
def plot_actuator_power(stored: StoredStudy) -> list[Path]:
    sample = sample_cases(stored)
    cases = sample.read(stored)
    if not cases:
        return []
    return [_plot_sea_motion_actuator_power(stored, sample, cases), _plot_power_actuator_power(stored, sample, cases)]



def _plot_sea_motion_actuator_power(stored, sample: Sample, cases) -> Path:
    """Fig. 6.8: pendulum and SEA motor angle, and the motor-position error."""
    fig, ((ax_a,), (ax_e,)) = fixed_grid(2, 1, 10, 3.5, with_note(title_of(stored), sample), left=0.95, gap_y=0.4,
                                         sharex=True)
    for n, (row, frame, units) in enumerate(cases):
        colour, label = f"C{n % 10}", stored.label(row)
        if n == 0:
            ax_a.plot(frame["time"], frame["theta_p"], "k-", lw=1.8, alpha=0.5,
                      label="pendulum theta_p (prescribed)")
        ax_a.plot(frame["time"], frame["sea_theta_m"], "--", color=colour, lw=1.0,
                  label=f"SEA motor theta_m, {label}")
        ax_e.plot(frame["time"], frame["sea_error"], color=colour, lw=1.0, label=label)
    ax_a.set_ylabel(axis_label("angle", "rad"))
    ax_a.set_title("SEA: pendulum and motor position")
    ax_e.set_ylabel(axis_label("error theta_m - theta_p", "rad"))
    ax_e.set_xlabel(axis_label("time", "s"))
    ax_e.set_title("SEA: motor-position error")
    for ax in (ax_a, ax_e):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    return save_figure(fig, stored.store.plot_path("sea_motion.png"))



def _plot_power_actuator_power(stored, sample: Sample, cases) -> Path:
    """Figs. 6.9/6.10: power time series of both configurations and their peak |P| per case."""
    fig, ((ax_p, ax_s, ax_b),) = fixed_grid(1, 3, 17, 4.8, with_note(title_of(stored), sample), left=0.95,
                                            gap_x=1.05, bottom=0.75)  # room for the bars' slanted case names
    labels, peaks = [], []
    for n, (row, frame, units) in enumerate(cases):
        colour, label = f"C{n % 10}", stored.label(row)
        window = frame["time"] >= row["sea_window_start"]
        ax_p.plot(frame["time"][window], frame["pea_power"][window], color=colour, lw=1.0, label=label)
        ax_s.plot(frame["time"][window], frame["sea_power"][window], color=colour, lw=1.0, label=label)
        labels.append(label)
        peaks.append((row["pea_peak_power"], row["sea_peak_power"]))
    for ax, name in ((ax_p, "PEA"), (ax_s, "SEA")):
        ax.set_xlabel(axis_label("time", "s"))
        ax.set_ylabel(axis_label(f"{name} motor power P = T_m theta_m'", "W"))
        ax.set_title(f"{name} motor power (analysis window)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    x = np.arange(len(labels))
    pea_peaks, sea_peaks = np.array(peaks).T
    ax_b.bar(x - 0.2, pea_peaks, 0.4, label="PEA")
    ax_b.bar(x + 0.2, sea_peaks, 0.4, label="SEA")
    ax_b.set_yscale("log")
    ax_b.set_xticks(x, labels, rotation=20, fontsize=7)
    ax_b.set_ylabel(axis_label("peak |P|", "W"))
    ax_b.set_title("peak motor power per case (log scale)")
    ax_b.grid(True, axis="y", alpha=0.3)
    ax_b.legend(fontsize=8)
    return save_figure(fig, stored.store.plot_path("actuator_power.png"))



# --------------------------------------------------------------------------- sea_dynamics

@plots("sea_dynamics")
def plot_sea_dynamics(stored: StoredStudy) -> list[Path]:
    sample = sample_cases(stored)
    cases = sample.read(stored)
    if not cases:
        return []
    if "forcing_frequency" in cases[0][1]:
        return [_plot_response_sea_dynamics(stored, sample, cases)]
    form = stored.manifest["form"].iloc[0] if "form" in stored.manifest else ""
    title = f"{title_of(stored)} [{form}]"
    return [time_and_phase(stored, stored.store.plot_path("sea_error.png"), title, x="error", v="error_rate",
                           sample=sample, cases=cases)]



def _plot_response_sea_dynamics(stored, sample: Sample, cases) -> Path:
    fig, ((ax,),) = fixed_grid(1, 1, 8, 5, with_note(title_of(stored), sample), left=0.95)
    for n, (row, frame, units) in enumerate(cases):
        colour, label = f"C{n % 10}", stored.label(row)
        for i in range(1, 4):
            amp, stable = frame[f"amplitude_{i}"].to_numpy(), frame[f"stable_{i}"].to_numpy(dtype=bool)
            ax.plot(frame["forcing_frequency"], np.where(stable, amp, np.nan), "-", color=colour, lw=1.3,
                    label=f"one-term HBM, {label}" if i == 1 else None)
            ax.plot(frame["forcing_frequency"], np.where(~stable, amp, np.nan), ":", color=colour, lw=1.0)
        if "amplitude_sweep_up" in frame:
            ax.plot(frame["forcing_frequency"], frame["amplitude_sweep_up"], "^", color=colour, ms=4,
                    label=f"RK4 sweep up, {label}")
            ax.plot(frame["forcing_frequency"], frame["amplitude_sweep_down"], "v", color=colour, ms=4, mfc="none",
                    label=f"RK4 sweep down, {label}")
    ax.set_xlabel(axis_label("forcing frequency w", "rad/s"))
    ax.set_ylabel(axis_label("error amplitude |e|", "rad"))
    ax.set_title("SEA error equation (Eq. 6.6): frequency response (dotted: unstable branch)", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    return save_figure(fig, stored.store.plot_path("sea_frequency_response.png"))



# --------------------------------------------------------------------------- torque_fit

@plots("torque_fit")
def plot_torque_fit(stored: StoredStudy) -> list[Path]:
    sample = sample_cases(stored)
    cases = sample.read(stored)
    fig, ((ax_t, ax_r, ax_k),) = fixed_grid(1, 3, 16, 4.6, with_note(title_of(stored), sample), gap_x=1.0)
    for n, (row, frame, units) in enumerate(cases):
        colour, label = f"C{n % 10}", stored.label(row)
        ax_t.plot(frame["delta"], frame["torque"], "-", color=colour, lw=1.4, label=f"cable law, {label}")
        ax_t.plot(frame["delta"], frame["fit_torque"], "--", color=colour, lw=1.0,
                  label=f"fit a={row['fit_a']:.4g}, y={row['fit_y']:.4g}, R²={row['r2']:.5f}")
        if "published_torque" in frame:
            ax_t.plot(frame["delta"], frame["published_torque"], ":", color=colour, lw=1.6,
                      label=f"published a={row['published.a']:.4g}, y={row['published.y']:.4g}")
        ax_r.plot(frame["delta"], frame["residual"], color=colour, lw=1.0, label=label)
        ax_k.plot(frame["delta"], frame["stiffness"], "-", color=colour, lw=1.2, label=f"law, {label}")
        ax_k.plot(frame["delta"], frame["fit_stiffness"], "--", color=colour, lw=0.9)
    units = cases[0][2] if cases else {}
    for ax, quantity, title in ((ax_t, "torque", "torque: law (solid), fit (dashed), published (dotted)"),
                                (ax_r, "residual", "law minus fit"),
                                (ax_k, "stiffness", "stiffness d tau/d delta: law (solid), fit (dashed)")):
        ax.set_xlabel(axis_label("deflection delta", units.get("delta", "rad")))
        ax.set_ylabel(axis_label(quantity, units.get(quantity)))
        ax.set_title(title, fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=6)
    return [save_figure(fig, stored.store.plot_path("torque_fit.png"))]

