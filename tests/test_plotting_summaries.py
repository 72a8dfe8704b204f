"""When a per-case family is capped, a summary figure of every case (from the manifest) stands beside the
drawn cases: amplitude_sweep, basin_map and regime_map as well as the other per-case families (issue 14).

Real two-case studies through the CLI (real Parquet, real matplotlib), drawn with the cap at one figure."""

from __future__ import annotations

import pytest

from runner.cli import main
from runner.plotting import common, plot_study
from runner.store import StoredStudy, StudyStore

SWEEP = "sweep:\n  parameters:\n    model.damping: {start: 0.3, stop: 0.35, num: 2}\n"
STUDIES = {
    "amplitude_sweep": ("bifurcation_case-",
                        "model: {inertia: 1.0, damping: 0.3, torque: {law: polynomial, a: -1.0, y: 1.0}}\n"
                        "frequency: 1.2\namplitudes: {start: 0.20, stop: 0.29, num: 3}\n"
                        "initial: {theta: 1.0, omega: 0.0}\n"
                        "integration: {steps_per_period: 32, initial_settle_periods: 20, settle_periods: 10, "
                        "record_periods: 9, max_period: 4}\n"),
    "basin_map": ("basins_case-",
                  "model: {inertia: 1.0, damping: 0.3, torque: {law: polynomial, a: 1.0, y: 0.5}}\n"
                  "forcing: {amplitude: 0.5, frequency: 1.0}\n"
                  "grid:\n  theta: {start: -0.5, stop: 0.5, num: 2}\n  omega: {start: -0.1, stop: 0.1, num: 2}\n"
                  "integration: {steps_per_period: 32, transient_periods: 10, window_periods: 9, max_period: 4}\n"),
    "regime_map": ("regime_map_case-",
                   "model: {inertia: 1.0, damping: 0.3, torque: {law: polynomial, a: 1.0, y: 0.5}}\n"
                   "forcing: {amplitude: 0.5, frequency: 1.2}\n"
                   "grid:\n  x: {parameter: forcing.amplitude, start: 0.3, stop: 0.6, num: 2}\n"
                   "  y: {parameter: forcing.frequency, start: 1.0, stop: 1.4, num: 2}\n"
                   "integration: {steps_per_period: 32, transient_periods: 10, window_periods: 9, max_period: 4, "
                   "lyapunov_periods: 5, samples_per_period: 8}\n"),
}


@pytest.mark.parametrize("kind", sorted(STUDIES))
def test_a_capped_family_draws_a_summary_of_every_case(kind, tmp_path, monkeypatch):
    prefix, body = STUDIES[kind]
    (tmp_path / "s.yaml").write_text(f"name: s\nkind: {kind}\n{body}{SWEEP}")
    assert main(["run", str(tmp_path / "s.yaml"), "--out", str(tmp_path / "out"), "-q", "--workers", "1",
                 "--no-report"]) == 0
    store = StudyStore(tmp_path / "out", "s")
    assert sorted(p.name for p in store.plots_dir.glob("*.png")) == [f"{prefix}0000.png", f"{prefix}0001.png"]
    monkeypatch.setattr(common, "MAX_CASE_FIGURES", 1)
    names = sorted(p.name for p in plot_study(kind, StoredStudy.open(store)))
    assert len(names) == 2 and f"{prefix}summary.png" in names  # one case's figure and the summary
    assert sorted(p.name for p in store.plots_dir.glob("*.png")) == names  # the other case's old figure gone
