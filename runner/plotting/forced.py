"""Figures of forced-dynamics kinds: forced response, frequency sweep, bifurcation diagram, basins."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..store import StoredStudy
from . import plots
from .common import MAX_LINES, axis_label, pyplot, save_figure, title_of

# --------------------------------------------------------------------------- forced_response

@plots("forced_response")
def plot_forced_response(stored: StoredStudy) -> list[Path]:
    title = title_of(stored)
    paths = []
    for row, frame, units in stored.ok_cases():
        label = stored.label(row)
        lam = row.get("lyapunov_exponent", float("nan"))
        head = f"{title}\n{label}: {row.get('response')}, lambda = {lam:.4g} 1/s ({row.get('lyapunov_method')})"
        path = stored.store.plot_path(f"forced_response_case-{int(row['case']):04d}.png")
        paths.append(forced_case_figure(frame, units, path, head))
    return paths



def forced_case_figure(frame, units: dict[str, str], path: Path, title: str) -> Path:
    """Time series, phase portrait and stroboscopic section of one stored case (transient in grey)."""
    plt = pyplot()

    steady = frame["steady"].to_numpy(bool)
    strobe = frame["strobe"].to_numpy(bool)
    t, th, om = frame["time"].to_numpy(), frame["theta"].to_numpy(), frame["omega"].to_numpy()
    fig, (ax_t, ax_p, ax_s) = plt.subplots(1, 3, figsize=(16, 4.4), constrained_layout=True)
    ax_t.plot(t[~steady], th[~steady], color="0.65", lw=0.7, label="transient")
    ax_t.plot(t[steady], th[steady], color="C0", lw=0.8, label="measured window")
    ax_p.plot(th[~steady], om[~steady], color="0.8", lw=0.4, label="transient")
    ax_p.plot(th[steady], om[steady], color="C0", lw=0.7, label="measured window")
    ax_p.plot(th[steady & strobe], om[steady & strobe], "o", color="C3", ms=4, label="stroboscopic points")
    ax_s.plot(th[~steady & strobe], om[~steady & strobe], ".", color="0.6", ms=3, label="transient")
    ax_s.plot(th[steady & strobe], om[steady & strobe], "o", color="C3", ms=4, label="measured window")
    for ax, (xl, yl, name) in zip((ax_t, ax_p, ax_s), ((("time", "s"), ("theta", "rad"), "time series"),
                                                       (("theta", "rad"), ("omega", "rad/s"), "phase portrait"),
                                                       (("theta", "rad"), ("omega", "rad/s"),
                                                        "stroboscopic section (t = 2 pi n / w)"))):
        ax.set_xlabel(axis_label(xl[0], units.get(xl[0], xl[1])))
        ax.set_ylabel(axis_label(yl[0], units.get(yl[0], yl[1])))
        ax.set_title(name)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(title)
    save_figure(fig, path)
    return path



# --------------------------------------------------------------------------- frequency_sweep

@plots("frequency_sweep")
def plot_frequency_sweep(stored: StoredStudy) -> list[Path]:
    title = title_of(stored)
    cases = list(stored.ok_cases())
    if not cases:
        return []
    return [response_figure(stored, cases, stored.store.plot_path("frequency_response.png"), title)]



def broken(x: np.ndarray, y: np.ndarray, rel: float = 0.08) -> tuple[np.ndarray, np.ndarray]:
    """x, y with NaN inserted where y jumps by more than ``rel`` of its range (no vertical joins)."""
    if x.size < 2:
        return x, y
    gap = np.abs(np.diff(y)) > rel * (np.nanmax(y) - np.nanmin(y) or 1.0)
    gap |= np.diff(x) > 3 * np.median(np.diff(x))
    cut = np.flatnonzero(gap) + 1
    return np.insert(x, cut, np.nan), np.insert(y, cut, np.nan)



def response_figure(stored, cases, path: Path, title: str) -> Path:
    """Amplitude and phase against frequency: sweeps as markers, harmonic balance as lines."""
    plt = pyplot()

    fig, (ax_a, ax_p) = plt.subplots(1, 2, figsize=(13, 4.8), constrained_layout=True)
    for n, (row, frame, _units) in enumerate(cases[:MAX_LINES]):
        color = f"C{n % 10}"
        label = stored.label(row)
        for curve, marker in (("sweep_up", "^"), ("sweep_down", "v")):
            f = frame[frame["curve"] == curve]
            for ax, col in ((ax_a, "amplitude"), (ax_p, "phase")):
                ax.plot(f["forcing_frequency"], f[col], marker, color=color, ms=3.5, mfc="none" if curve == "sweep_down" else color,
                        ls="none", label=f"{label}: RK4 {curve.split('_')[1]}" if ax is ax_a else None)
        for curve in sorted(set(frame["curve"]) - {"sweep_up", "sweep_down"}):
            f = frame[frame["curve"] == curve]
            for b in sorted(set(f["branch"])):
                fb = f[f["branch"] == b].sort_values("forcing_frequency")
                for stable, style in ((True, "-"), (False, ":")):
                    g = fb[fb["stable"] == stable]
                    name = "one-term HBM" if curve == "hbm_one_term" else f"HBM {curve[4:]}"
                    lab = f"{label}: {name} {'stable' if stable else 'unstable'}" if b == 0 or not stable else None
                    for ax, col in ((ax_a, "amplitude"), (ax_p, "phase")):
                        x, y = broken(g["forcing_frequency"].to_numpy(), g[col].to_numpy())
                        ax.plot(x, y, style, color=color, lw=1.0, alpha=0.8 if curve == "hbm_one_term" else 0.5,
                                label=lab if ax is ax_a and len(g) else None)
        jumps = [row.get("jump_frequency_up"), row.get("jump_frequency_down")]
        for j in jumps:
            if j is not None and np.isfinite(j):
                ax_a.axvline(j, color=color, lw=0.6, ls="--", alpha=0.6)
    ax_a.set_ylabel("amplitude [rad] (RK4: half peak-to-peak; HBM: A)")
    ax_p.set_ylabel("phase lag of the first harmonic [rad]")
    for ax in (ax_a, ax_p):
        ax.set_xlabel("forcing frequency w [rad/s]")
        ax.grid(True, alpha=0.3)
    ax_a.set_title("amplitude (dashed verticals: jumps of the RK4 sweeps)")
    ax_p.set_title("phase")
    handles, labels = ax_a.get_legend_handles_labels()
    uniq = dict(zip(labels, handles))
    ax_a.legend(uniq.values(), uniq.keys(), fontsize=7)
    fig.suptitle(title)
    save_figure(fig, path)
    return path



# --------------------------------------------------------------------------- amplitude_sweep

@plots("amplitude_sweep")
def plot_amplitude_sweep(stored: StoredStudy) -> list[Path]:
    plt = pyplot()

    title = title_of(stored)
    paths = []
    for row, frame, _units in stored.ok_cases():
        fig, axes = plt.subplots(1, 2, figsize=(13, 4.6), constrained_layout=True, sharey=True)
        for ax, name in zip(axes, ("up", "down")):
            f = frame[frame["direction"] == name]
            ax.plot(f["forcing_amplitude"], f["theta"], ".", color="k", ms=3, alpha=0.6)
            ax.set_title(f"swept {name}")
            ax.set_xlabel("forcing amplitude [N*m] (normalised studies: T0 [1/s^2])")
            ax.grid(True, alpha=0.3)
        axes[0].set_ylabel("stroboscopic theta [rad]")
        fig.suptitle(f"{title}\n{stored.label(row)}: bifurcation diagram at w = {row.get('frequency')} rad/s")
        path = stored.store.plot_path(f"bifurcation_case-{int(row['case']):04d}.png")
        save_figure(fig, path)
        paths.append(path)
    return paths



# --------------------------------------------------------------------------- basin_map

@plots("basin_map")
def plot_basin_map(stored: StoredStudy) -> list[Path]:
    from matplotlib.colors import ListedColormap


    plt = pyplot()

    title = title_of(stored)
    paths = []
    for row, frame, _units in stored.ok_cases():
        th, om = np.unique(frame["theta0"]), np.unique(frame["omega0"])
        labels = frame["label"].to_numpy().reshape(om.size, th.size)
        n = max(1, int(labels.max()) + 1)
        colors = ["black", "0.6"] + [f"C{k % 10}" for k in range(n)]
        fig, ax = plt.subplots(figsize=(6.5, 5.2), constrained_layout=True)
        ax.pcolormesh(th, om, labels + 2, cmap=ListedColormap(colors), vmin=-0.5, vmax=n + 1.5, shading="nearest")
        periods, shares = list(row["attractor_periods"]), list(row["attractor_shares"])
        for k in range(min(n, len(periods))):
            ax.plot([], [], "s", color=colors[k + 2],
                    label=f"attractor {k} (period {periods[k]}, {100 * shares[k]:.0f} % of the grid)")
        ax.plot([], [], "s", color="0.6", label="not periodic")
        ax.plot([], [], "s", color="black", label="escaped")
        ax.set_xlabel("initial theta [rad]")
        ax.set_ylabel("initial omega [rad/s]")
        ax.legend(fontsize=7, loc="upper right")
        ax.set_title(f"{title}\n{stored.label(row)}: basins of attraction")
        path = stored.store.plot_path(f"basins_case-{int(row['case']):04d}.png")
        save_figure(fig, path)
        paths.append(path)
    return paths

