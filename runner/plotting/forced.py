"""Figures of forced-dynamics kinds: forced response, frequency sweep, bifurcation diagram, basins."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..store import StoredStudy
from . import plots
from .common import (as_number as _number, axis_label, fixed_grid, noted, per_case_figures, sample_cases, save_figure,
                     title_of, with_note)

# --------------------------------------------------------------------------- forced_response

@plots("forced_response")
def plot_forced_response(stored: StoredStudy) -> list[Path]:
    title = title_of(stored)

    def draw(row, frame, units, path: Path, note: str) -> Path:
        lam = row.get("lyapunov_exponent", float("nan"))
        head = (f"{title}\n{stored.label(row)}: {row.get('response')}, "
                f"lambda = {lam:.4g} 1/s ({row.get('lyapunov_method')})")
        return forced_case_figure(frame, units, path, noted(head, note))

    return per_case_figures(stored, "forced_response_case-", draw, summary=("amplitude", "lyapunov_exponent"))



def forced_case_figure(frame, units: dict[str, str], path: Path, title: str) -> Path:
    """Time series, phase portrait and stroboscopic section of one stored case (transient in grey)."""
    steady = frame["steady"].to_numpy(bool)
    strobe = frame["strobe"].to_numpy(bool)
    t, th, om = frame["time"].to_numpy(), frame["theta"].to_numpy(), frame["omega"].to_numpy()
    fig, ((ax_t, ax_p, ax_s),) = fixed_grid(1, 3, 16, 4.4, title)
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
    save_figure(fig, path)
    return path



# --------------------------------------------------------------------------- frequency_sweep

@plots("frequency_sweep")
def plot_frequency_sweep(stored: StoredStudy) -> list[Path]:
    sample = sample_cases(stored)
    cases = sample.read(stored)
    if not cases:
        return []
    return [response_figure(stored, cases, stored.store.plot_path("frequency_response.png"),
                            with_note(title_of(stored), sample))]



def broken(x: np.ndarray, y: np.ndarray, rel: float = 0.08) -> tuple[np.ndarray, np.ndarray]:
    """x, y with NaN inserted where y jumps by more than ``rel`` of its range (no vertical joins)."""
    if x.size < 2:
        return x, y
    gap = np.abs(np.diff(y)) > rel * (np.nanmax(y) - np.nanmin(y) or 1.0)
    gap |= np.diff(x) > 3 * np.median(np.diff(x))
    cut = np.flatnonzero(gap) + 1
    return np.insert(x, cut, np.nan), np.insert(y, cut, np.nan)



def response_figure(stored, cases, path: Path, title: str) -> Path:
    """Amplitude and phase against frequency (sweeps as markers, harmonic balance as lines), each refined jump
    as an arrow with the multi-harmonic fold beside it, and a third panel of the jumps against those folds."""
    refined = any(np.isfinite(_number(row.get(f"jump_{d}_minus_fold"))) for row, _, _ in cases for d in ("up", "down"))
    fig, (axes,) = fixed_grid(1, 3 if refined else 2, 18 if refined else 13, 5.6, title,
                              gap_x=1.5 if refined else 0.95,  # the jump panel's tick labels name the jumps
                              gridspec_kw={"width_ratios": [3, 3, 2] if refined else [1, 1]})
    ax_a, ax_p = axes[0], axes[1]
    for n, (row, frame, _units) in enumerate(cases):
        color = f"C{n % 10}"
        x = _frequency(frame)
        for curve, marker in (("sweep_up", "^"), ("sweep_down", "v")):
            f = frame[frame["curve"] == curve]
            for ax, col in ((ax_a, "amplitude"), (ax_p, "phase")):
                ax.plot(x[f.index], f[col], marker, color=color, ms=3.5, mfc="none" if curve == "sweep_down" else color,
                        ls="none")
        for curve in sorted(set(frame["curve"]) - {"sweep_up", "sweep_down"}):
            f = frame[frame["curve"] == curve]
            for b in sorted(set(f["branch"])):
                fb = f[f["branch"] == b]
                fb = fb.iloc[np.argsort(x[fb.index].to_numpy(), kind="stable")]
                for stable, style in ((True, "-"), (False, ":")):
                    g = fb[fb["stable"] == stable]
                    for ax, col in ((ax_a, "amplitude"), (ax_p, "phase")):
                        xs, ys = broken(x[g.index].to_numpy(), g[col].to_numpy())
                        ax.plot(xs, ys, style, color=color, lw=1.0, alpha=0.8 if curve == "hbm_one_term" else 0.5)
        draw_jumps(ax_a, row, frame, color)
    ax_a.set_ylabel("amplitude [rad] (RK4: half peak-to-peak; HBM: A)")
    ax_p.set_ylabel("phase lag of the first harmonic [rad]")
    for ax in (ax_a, ax_p):
        ax.set_xlabel("forcing frequency w [rad/s]")
        ax.grid(True, alpha=0.3)
    folds = any(np.isfinite(_number(row.get(f"jump_{d}_fold_mhbm"))) for row, _, _ in cases for d in ("up", "down"))
    ax_a.set_title("amplitude (arrows: refined jumps" + ("; diamonds: multi-harmonic folds)" if folds else ")"))
    ax_p.set_title("phase")
    if refined:
        jump_fold_panel(axes[2], stored, cases)
    response_legend(fig, ax_a, stored, cases, any(len(set(f["curve"])) > 2 for _, f, _ in cases))
    save_figure(fig, path)
    return path


def _frequency(frame):
    """The forcing-frequency column of a frequency-sweep case file, under its old or its new name."""
    return frame["forcing_frequency"] if "forcing_frequency" in frame else frame["omega"]


def jump_span(row, frame, direction: str, at: float) -> tuple[float, float] | None:
    """The amplitudes a sweep jumps between at frequency ``at``.

    From: the branch's amplitude where the refinement last found it (``jump_<d>_amplitude_on``),
    else the sweep's nearest point before the jump. To: the other sweep's amplitude at ``at``
    (it is on the branch landed on, away from that branch's own fold), interpolated."""
    def curve(name):
        f = frame[frame["curve"] == f"sweep_{name}"]
        x, amp = _frequency(frame)[f.index].to_numpy(), f["amplitude"].to_numpy()
        ok = np.isfinite(amp)
        order = np.argsort(x[ok])
        return x[ok][order], amp[ok][order]

    x, amp = curve(direction)
    other_x, other = curve("down" if direction == "up" else "up")
    before = x < at if direction == "up" else x > at
    if not before.any() or other_x.size < 2 or not other_x[0] <= at <= other_x[-1]:
        return None
    start = _number(row.get(f"jump_{direction}_amplitude_on"))
    if not np.isfinite(start):
        start = amp[before][np.argmin(np.abs(x[before] - at))]
    return float(start), float(np.interp(at, other_x, other))


def draw_jumps(ax, row, frame, color: str) -> None:
    """Each sweep's jump as a vertical arrow at its refined frequency (the bracket's middle), from the branch it
    leaves to the one it lands on, and the nearest multi-harmonic fold as a diamond where the branch ends."""
    for d in ("up", "down"):
        at = _number(row.get(f"jump_frequency_{d}"))
        if not np.isfinite(at):
            continue
        span = jump_span(row, frame, d, at)
        if span is None:
            ax.axvline(at, color=color, lw=0.6, ls="--", alpha=0.6)
            continue
        start, end = span
        ax.annotate("", xy=(at, end), xytext=(at, start),
                    arrowprops={"arrowstyle": "-|>", "color": color, "lw": 1.0, "ls": "--", "shrinkA": 0, "shrinkB": 2})
        fold = _number(row.get(f"jump_{d}_fold_mhbm"))
        if np.isfinite(fold):
            ax.plot([fold], [start], "D", color=color, ms=5, mfc="white", mew=1.2)


def jump_fold_panel(ax, stored, cases) -> None:
    """The refined jumps minus their multi-harmonic folds [rad/s], with each bracket's half-width as an error bar.

    On the amplitude panel a jump and its fold are a few thousandths apart on an axis of several rad/s:
    here the difference is read. The band is +- the jump resolution asked for."""
    resolution = max((_number(row.get("jump_resolution")) for row, _, _ in cases), default=float("nan"))
    names = []
    for n, (row, _frame, _units) in enumerate(cases):
        for k, (d, marker) in enumerate((("up", "^"), ("down", "v"))):
            diff = _number(row.get(f"jump_{d}_minus_fold"))
            if not np.isfinite(diff):
                continue
            half = 0.5 * (_number(row.get(f"jump_{d}_bracket_high")) - _number(row.get(f"jump_{d}_bracket_low")))
            y = len(names)
            ax.errorbar([diff], [y], xerr=[[half], [half]] if np.isfinite(half) else None, fmt=marker,
                        color=f"C{n % 10}", ms=7, mfc="none" if d == "down" else f"C{n % 10}", capsize=3)
            ax.annotate(f"{diff:+.4f}", (diff, y), textcoords="offset points", xytext=(8, 4), fontsize=8)
            names.append(f"{stored.label(row)}\njump {d} at {_number(row.get(f'jump_frequency_{d}')):.4f}")
    ax.axvline(0.0, color="k", lw=0.8)
    if np.isfinite(resolution):
        ax.axvspan(-resolution, resolution, color="0.85", zorder=0, label=f"+- jump resolution ({resolution:g} rad/s)")
        ax.legend(fontsize=7, loc="lower right")
    ax.set_yticks(range(len(names)), names, fontsize=7)
    ax.set_ylim(-0.7, len(names) - 0.3)
    ax.invert_yaxis()
    ax.locator_params(axis="x", nbins=4)  # a narrow panel: more tick labels ran into each other
    ax.set_xlabel("refined jump minus fold [rad/s] (bar: bracket)")
    ax.set_title("jumps against the folds")
    ax.grid(True, axis="x", alpha=0.3)
    lo, hi = ax.get_xlim()
    span = max(abs(lo), abs(hi), 2 * (resolution if np.isfinite(resolution) else 0.0))
    ax.set_xlim(-1.25 * span, 1.25 * span)


def response_legend(fig, ax, stored, cases, harmonic_balance: bool) -> None:
    """One entry per case (its colour) and one per drawing style, below the amplitude panel: the legend of every
    case times every curve covered the data."""
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=f"C{n % 10}", lw=3, label=stored.label(row)) for n, (row, _, _) in enumerate(cases)]
    styles = [Line2D([], [], marker="^", ls="none", color="k", label="RK4 sweep up"),
              Line2D([], [], marker="v", ls="none", color="k", mfc="none", label="RK4 sweep down")]
    if harmonic_balance:
        styles += [Line2D([], [], ls="-", color="k", label="harmonic balance, stable"),
                   Line2D([], [], ls=":", color="k", label="harmonic balance, unstable")]
    def drawn(name):
        return any(np.isfinite(_number(row.get(name.format(d)))) for row, _, _ in cases for d in ("up", "down"))

    if drawn("jump_frequency_{}"):
        styles.append(Line2D([], [], ls="--", color="k", marker=r"$\uparrow$", label="jump (refined)"))
    if drawn("jump_{}_fold_mhbm"):
        styles.append(Line2D([], [], marker="D", ls="none", color="k", mfc="white", label="multi-harmonic fold"))
    ax.legend(handles=handles + styles, fontsize=7, loc="upper left", ncol=2 if len(handles) + len(styles) > 8 else 1)



# --------------------------------------------------------------------------- amplitude_sweep

@plots("amplitude_sweep")
def plot_amplitude_sweep(stored: StoredStudy) -> list[Path]:
    title = title_of(stored)

    def draw(row, frame, _units, path: Path, note: str) -> Path:
        head = noted(f"{title}\n{stored.label(row)}: bifurcation diagram at w = {row.get('frequency')} rad/s", note)
        fig, (axes,) = fixed_grid(1, 2, 13, 4.6, head, gap_x=0.35, sharey=True)  # one y axis: no labels between
        for ax, name in zip(axes, ("up", "down")):
            f = frame[frame["direction"] == name]
            ax.plot(f["forcing_amplitude"], f["theta"], ".", color="k", ms=3, alpha=0.6)
            ax.set_title(f"swept {name}")
            ax.set_xlabel("forcing amplitude [N*m] (normalised studies: T0 [1/s^2])")
            ax.grid(True, alpha=0.3)
        axes[0].set_ylabel("stroboscopic theta [rad]")
        return save_figure(fig, path)

    return per_case_figures(stored, "bifurcation_case-", draw,
                            summary=("first_amplitude_not_period1_up", "max_period_found_up", "max_period_found_down"))



# --------------------------------------------------------------------------- basin_map

@plots("basin_map")
def plot_basin_map(stored: StoredStudy) -> list[Path]:
    from matplotlib.colors import ListedColormap


    title = title_of(stored)

    def draw(row, frame, _units, path: Path, note: str) -> Path:
        th, om = np.unique(frame["theta0"]), np.unique(frame["omega0"])
        labels = frame["label"].to_numpy().reshape(om.size, th.size)
        n = max(1, int(labels.max()) + 1)
        colors = ["black", "0.6"] + [f"C{k % 10}" for k in range(n)]
        head = noted(f"{title}\n{stored.label(row)}: basins of attraction", note)
        fig, ((ax,),) = fixed_grid(1, 1, 6.5, 5.2, head, top=0.12 + 0.22 * (head.count("\n") + 1))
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
        return save_figure(fig, path)

    return per_case_figures(stored, "basins_case-", draw,
                            summary=("attractors", "largest_basin_share", "escaped_share"))

