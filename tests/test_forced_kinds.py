"""The forced-dynamics kinds end to end through `cjoint run`: Parquet case files, manifest columns, plots,
and their numbers against independent references (analytic Floquet exponent, one-term HBM folds,
the double-well Duffing's period doubling, the two wells of a weakly forced double well)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from fmu_src.model import Harmonic, PendulumJoint, PolynomialTorque
from runner.analysis import hbm
from runner.cli import main
from results_support import BASINS

FORCED = """
name: forced
kind: forced_response
model: {inertia: 1.0, damping: 1.0, torque: {law: polynomial, a: 1.0, y: 0.5}}
forcing: {amplitude: 0.1, frequency: 2.5}
integration: {steps_per_period: 64, transient_periods: 30, window_periods: 33, lyapunov_periods: 50}
sweep:
  parameters:
    forcing.amplitude: [0.1, 0.3]
"""

SWEEP_STEP = 0.05
SWEEP = """
name: fsweep
kind: frequency_sweep
model: {inertia: 1.0, damping: 0.04, torque: {law: polynomial, a: 1.0, y: 0.5}}
forcing: {amplitude: 0.15}
frequencies: {start: 0.9, stop: 1.8, num: 19}
integration: {steps_per_period: 64, settle_periods: 100, initial_settle_periods: 200, settle_tol: 0.01,
              measure_periods: 4}
probes: [1.4]
"""

AMPLITUDE = """
name: asweep
kind: amplitude_sweep
model: {inertia: 1.0, damping: 0.3, torque: {law: polynomial, a: -1.0, y: 1.0}}
frequency: 1.2
amplitudes: {start: 0.20, stop: 0.29, num: 10}
initial: {theta: 1.0, omega: 0.0}
integration: {steps_per_period: 64, initial_settle_periods: 150, settle_periods: 60, record_periods: 17, max_period: 8}
"""


def _run(write_study, tmp_path, text, name):
    path = write_study(text, f"{name}.yaml")
    assert main(["run", str(path), "--out", str(tmp_path / "out"), "-q", "--workers", "1"]) == 0
    folder = tmp_path / "out" / name
    manifest = pd.read_parquet(folder / "cases.parquet")
    assert (manifest["status"] == "ok").all(), manifest["error"].tolist()
    for case in manifest["case"]:
        assert (folder / "cases" / f"case-{case:04d}.parquet").exists()
    assert list((folder / "plots").glob("*.png")), "no plot written"
    return folder, manifest


def test_forced_response_writes_series_and_classified_scalars(write_study, tmp_path):
    folder, m = _run(write_study, tmp_path, FORCED, "forced")
    for col in ("amplitude", "first_harmonic", "phase", "period", "response", "lyapunov_exponent",
                "lyapunov_converged", "chaotic", "transient_periods", "settled_at_period", "lyapunov_method"):
        assert col in m.columns, col
    assert (m["response"] == "period-1").all() and not m["chaotic"].any()
    # both Floquet multipliers of a period-1 orbit have |mu| = exp(-B T / 2) when complex (det = exp(-B T)):
    # exponent -B/2 exactly; RK4 at 64 steps per period leaves ~1e-6
    assert (m["lyapunov_method"] == "floquet").all()
    np.testing.assert_allclose(m["lyapunov_exponent"], -0.5, atol=1e-5)
    assert (m["settled_at_period"] < 30).all() and m["transient_sufficient"].all()
    series = pd.read_parquet(folder / "cases" / "case-0000.parquet")
    assert {"time", "theta", "omega", "strobe", "steady"} <= set(series.columns)
    assert np.all(np.diff(series["time"]) > 0)
    assert series["strobe"].sum() == 30 + 33 + 1 and series["steady"].sum() == 33 * 64 + 1
    # small forcing: the measured amplitude is close to the linear one, 0.1 / |1 - w^2 + i w|
    assert m.loc[0, "amplitude"] == pytest.approx(0.1 / abs(1 - 2.5**2 + 2.5j), rel=2e-3)


def test_frequency_sweep_jumps_within_one_step_of_the_one_term_folds(write_study, tmp_path):
    # lightly damped hardening Duffing, zeta = 0.02: one-term folds at 1.175 (jump up) and 1.688 (jump down)
    folder, m = _run(write_study, tmp_path, SWEEP, "fsweep")
    joint = PendulumJoint(1.0, 0.04, PolynomialTorque(1.0, 0.5), forcing=Harmonic(0.15, 1.0))
    low, high = (f.omega for f in hbm.fold_points(hbm.duffing_coefficients(joint)))
    row = m.iloc[0]
    assert row["jump"]
    assert abs(row["jump_frequency_up"] - high) <= SWEEP_STEP
    assert abs(row["jump_frequency_down"] - low) <= SWEEP_STEP
    assert row["hbm_fold_low"] == pytest.approx(low, rel=1e-12)
    assert row["hbm_fold_high"] == pytest.approx(high, rel=1e-12)
    assert row["bend"] == "hardening" and row["probe0_branches"] == 2
    table = pd.read_parquet(folder / "cases" / "case-0000.parquet")
    assert set(table["curve"]) == {"sweep_up", "sweep_down", "hbm_one_term"}
    assert not table["forcing_frequency"].isna().any()
    # away from the folds the time-domain amplitude agrees with the one-term curve (one solution there)
    up = table[table["curve"] == "sweep_up"].set_index("forcing_frequency")["first_harmonic"]
    co = hbm.duffing_coefficients(joint)
    for w in (0.9, 1.8):
        assert up.loc[w] == pytest.approx(hbm.amplitudes(co, w)[-1], rel=0.02)


def test_amplitude_sweep_finds_the_period_doubling(write_study, tmp_path):
    folder, m = _run(write_study, tmp_path, AMPLITUDE, "asweep")
    table = pd.read_parquet(folder / "cases" / "case-0000.parquet")
    up = table[table["direction"] == "up"].groupby("forcing_amplitude")["period"].first()
    assert up.iloc[0] == 1  # gamma = 0.20: period 1 (Guckenheimer & Holmes' sequence)
    assert up.loc[np.isclose(up.index, 0.28)].item() == 2
    assert m.loc[0, "max_period_found_up"] >= 2 and m.loc[0, "first_amplitude_not_period1_up"] > 0.2


def test_basin_map_separates_the_two_wells(write_study, tmp_path):
    folder, m = _run(write_study, tmp_path, BASINS, "basins")
    row = m.iloc[0]
    assert row["attractors"] == 2 and list(row["attractor_periods"]) == [1, 1]
    table = pd.read_parquet(folder / "cases" / "case-0000.parquet")
    shares = [float(np.mean(table["label"] == k)) for k in (0, 1)]  # counted from the labelled grid
    assert list(row["attractor_shares"]) == pytest.approx(shares, rel=1e-15) and sum(shares) == pytest.approx(1.0)
    assert row["largest_basin_share"] == max(shares)
    assert row["not_periodic_share"] == 0 and row["escaped_share"] == 0
    assert np.sign(row["attractor0_theta"]) != np.sign(row["attractor1_theta"])
    assert all(abs(abs(row[f"attractor{k}_theta"]) - 1.0) < 0.3 for k in (0, 1))  # near the wells at +-1


def test_jump_frequencies_take_the_main_multi_valued_interval():
    from runner.kinds.frequency_sweep import hysteresis_islands, jump_frequencies

    w = np.arange(10.0)
    down = np.ones(10)
    up = np.array([1, 1, 2, 1, 5, 6, 7, 1, 1, 1.0])  # a small island at 2, the main one at 4-6
    assert len(hysteresis_islands(w, up, down, 0.05)) == 2
    assert jump_frequencies(w, up, down, 0.05) == (6.5, 3.5)
    up[7:] = [8, 9, 10]  # the upper branch runs off the grid: no jump of the up sweep inside it
    j_up, j_down = jump_frequencies(w, up, down, 0.05)
    assert np.isnan(j_up) and j_down == 3.5
    assert jump_frequencies(w, down, down, 0.05) == pytest.approx((np.nan, np.nan), nan_ok=True)
