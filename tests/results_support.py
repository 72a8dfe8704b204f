"""A tiny real run for the tests of the results' readers (Python API, export, pandas/polars/duckdb)."""

from __future__ import annotations

from pathlib import Path

# A linear damped joint: theta'' + (c/I) theta' + (a/I) theta = 0 has a closed form (see closed_form).
TINY = """\
name: tiny
kind: free_vibration
title: "tiny linear joint"
source: tests
model:
  inertia: 1.0
  damping: 0.5
  torque: {law: polynomial, a: 1.0, y: 0.0}
initial: {theta: 0.1}
simulation: {t_end: 5, dt: 0.05}
sweep:
  mode: grid
  parameters:
    initial.theta: [0.1, 0.2]
"""


def run_tiny(folder: Path, argv: tuple[str, ...] = ()) -> Path:
    """Run the tiny study with `cjoint run` into ``folder/results``; returns the study folder."""
    from runner.cli import main

    study = folder / "tiny.yaml"
    study.write_text(TINY)
    out = folder / "results"
    assert main(["run", str(study), "--out", str(out), "-q", "--workers", "1", "--no-report", *argv]) == 0
    return out / "tiny"


def closed_form(t, theta0: float, inertia: float, damping: float, stiffness: float):
    """theta(t) of theta'' + (c/I) theta' + (a/I) theta = 0 from rest at theta0 (underdamped)."""
    import numpy as np

    beta = damping / (2 * inertia)
    wd = np.sqrt(stiffness / inertia - beta**2)
    return theta0 * np.exp(-beta * t) * (np.cos(wd * t) + beta / wd * np.sin(wd * t))


# Two wells (a = -1 < 0: a double-well joint), lightly forced: two period-1 attractors, one in each well.
BASINS = """\
name: basins
kind: basin_map
model: {inertia: 1.0, damping: 0.5, torque: {law: polynomial, a: -1.0, y: 1.0}}
forcing: {amplitude: 0.05, frequency: 1.0}
grid:
  theta: {start: -1.5, stop: 1.5, num: 6}
  omega: {start: -0.5, stop: 0.5, num: 5}
integration: {steps_per_period: 64, transient_periods: 40, window_periods: 17, max_period: 8}
"""


def run_basins(folder: Path) -> Path:
    """Run the small basin map with `cjoint run` into ``folder/results``; returns the study folder."""
    from runner.cli import main

    study = folder / "basins.yaml"
    study.write_text(BASINS)
    out = folder / "results"
    assert main(["run", str(study), "--out", str(out), "-q", "--workers", "1", "--no-report"]) == 0
    return out / "basins"
