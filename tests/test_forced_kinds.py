"""The forced-dynamics kinds end to end through `cjoint run`: Parquet case files, manifest columns, plots,
and their numbers against independent references: the analytic Floquet exponent, and orbits, folds and
the period doubling of the exact equations computed here with scipy's DOP853 at rtol 1e-11
(tests/duffing_reference.py: the right-hand side written out, Newton with the variational equation),
the one-term folds from the discriminant of the one-term amplitude cubic (numpy only)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy.optimize import brentq, fsolve

from duffing_reference import closed_orbit, first_harmonic, half_peak_to_peak, period_map
from cjoint import load_case
from runner.store import StudyStore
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
    assert StudyStore(folder.parent, folder.name).stored_cases() == sorted(manifest["case"])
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
    series = load_case(folder, 0)
    assert {"time", "theta", "omega", "strobe", "steady"} <= set(series.columns)
    assert np.all(np.diff(series["time"]) > 0)
    assert series["strobe"].sum() == 30 + 33 + 1 and series["steady"].sum() == 33 * 64 + 1
    # the orbit of the exact equation (DOP853, closed by Newton): RK4 at 64 steps per period is within ~1e-7
    for k, force in enumerate((0.1, 0.3)):
        p = closed_orbit(np.zeros(2), 2.5, 1.0, 1.0, 0.5, force)
        assert m.loc[k, "amplitude"] == pytest.approx(half_peak_to_peak(p, 2.5, 1.0, 1.0, 0.5, force), rel=1e-5)
        assert m.loc[k, "first_harmonic"] == pytest.approx(first_harmonic(p, 2.5, 1.0, 1.0, 0.5, force), rel=1e-5)


DUFFING = dict(B=0.04, A=1.0, Y=0.5, F=0.15)  # the SWEEP study's oscillator


def one_term_folds(B: float, A: float, Y: float, F: float, lo: float, hi: float) -> list[float]:
    """Folds of the one-term balance u [(A - w^2 + 3/4 Y u)^2 + (B w)^2] = F^2 (u = amplitude^2): the
    frequencies where its cubic in u has a double root, i.e. where the cubic's discriminant vanishes."""
    def discriminant(w):
        k = A - w * w
        a3, a2, a1, a0 = (0.75 * Y) ** 2, 1.5 * Y * k, k * k + (B * w) ** 2, -F * F
        return (18 * a3 * a2 * a1 * a0 - 4 * a2**3 * a0 + a2**2 * a1**2 - 4 * a3 * a1**3 - 27 * a3**2 * a0**2)

    grid = np.linspace(lo, hi, 2001)
    d = np.array([discriminant(w) for w in grid])
    return [brentq(discriminant, grid[i], grid[i + 1], xtol=1e-15) for i in np.flatnonzero(np.diff(np.sign(d)))]


def exact_fold(p: np.ndarray, w: float) -> float:
    """The fold of the exact period map next to (p, w): Phi(P) = P and det(DPhi - I) = 0, by fsolve."""
    def equations(u):
        phi, jac = period_map(u[:2], u[2], **DUFFING)
        return np.concatenate([phi - u[:2], [np.linalg.det(jac - np.eye(2))]])

    u, _, ok, msg = fsolve(equations, np.concatenate([p, [w]]), xtol=1e-12, full_output=True)
    assert ok == 1, msg
    return float(u[2])


@pytest.fixture(scope="module")
def fsweep(tmp_path_factory):
    base = tmp_path_factory.mktemp("fsweep")
    folder, m = _run(lambda text, name: (base / name).write_text(text) and base / name, base, SWEEP, "fsweep")
    table = load_case(folder, 0)
    frequency = table["forcing_frequency"] if "forcing_frequency" in table else table["omega"]
    return m.iloc[0], table, frequency, folder


def test_the_response_figure_shows_the_refined_jumps_against_the_folds(fsweep):
    from matplotlib.image import imread

    from runner.plotting.forced import jump_span

    row, table, frequency, folder = fsweep
    height, width = imread(folder / "plots" / "frequency_response.png").shape[:2]
    assert (width, height) == (18 * 110, round(5.6 * 110))  # three panels: amplitude, phase, jumps minus folds
    # the upward jump's arrow: from the branch's amplitude where the refinement last found it to the downward
    # sweep's amplitude at the jump (the branch landed on), interpolated between its grid points
    start, end = jump_span(row, table, "up", row["jump_frequency_up"])
    assert start == row["jump_up_amplitude_on"] and start > 2.0
    down = table[table["curve"] == "sweep_down"]
    assert end == pytest.approx(np.interp(row["jump_frequency_up"], frequency[down.index], down["amplitude"]))
    assert end < 0.5 * start


def test_frequency_sweep_against_the_one_term_folds_and_the_exact_orbits(fsweep):
    # lightly damped hardening Duffing, zeta = 0.02: one-term folds at 1.175 (jump down) and 1.688 (jump up)
    row, table, frequency, _ = fsweep
    low, high = one_term_folds(**DUFFING, lo=0.9, hi=1.8)
    assert row["hbm_fold_low"] == pytest.approx(low, rel=1e-10)
    assert row["hbm_fold_high"] == pytest.approx(high, rel=1e-10)
    assert row["jump"] and row["bend"] == "hardening" and row["probe0_branches"] == 2
    assert set(table["curve"]) == {"sweep_up", "sweep_down", "hbm_one_term"}
    assert not frequency.isna().any()
    for d, near in (("up", high), ("down", low)):  # the one-term fold only approximates the exact one
        assert abs(row[f"jump_frequency_{d}"] - near) <= SWEEP_STEP
    # away from the folds there is one orbit: the sweep's first harmonic against the exact one
    up = table[table["curve"] == "sweep_up"]
    for w in (0.9, 1.8):
        at = up[np.isclose(frequency[up.index], w)]
        p = closed_orbit(np.zeros(2), w, **DUFFING)
        assert at["first_harmonic"].item() == pytest.approx(first_harmonic(p, w, **DUFFING), rel=1e-4)


def test_frequency_sweep_jumps_at_the_exact_folds(fsweep):
    # each refined jump against the fold of the exact equation, found from the sweep's last orbit on the branch
    # before it, within the bracket plus RK4's shift of the fold (test_jump_refinement: 1e-4 at 64 steps)
    row, table, frequency, _ = fsweep
    for d in ("up", "down"):
        jump = row[f"jump_frequency_{d}"]
        curve = table[table["curve"] == f"sweep_{d}"]
        w_all = frequency[curve.index].to_numpy()
        before = np.flatnonzero(w_all < jump) if d == "up" else np.flatnonzero(w_all > jump)
        k = before[np.argmax(w_all[before])] if d == "up" else before[np.argmin(w_all[before])]
        w = float(w_all[k])
        assert abs(jump - exact_fold(_start_of(curve.iloc[k], w), w)) < 0.005, (d, jump)


def _start_of(point, w: float) -> np.ndarray:
    """A start for the reference orbit at the sweep point: the one-harmonic orbit with its amplitude and lag."""
    a, lag = float(point["first_harmonic"]), float(point["phase"])
    return np.array([a * np.cos(lag), a * w * np.sin(lag)])


WELL = dict(B=0.3, A=-1.0, Y=1.0)  # the AMPLITUDE study's double well, forced at w = 1.2


def well_doubling() -> float:
    """The forcing amplitude where the right well's period-1 orbit doubles: the exact map's multiplier -1."""
    p = np.array([1.0, 0.0])
    for _ in range(100):  # settle in the right well at gamma = 0.2
        p = period_map(p, 1.2, **WELL, F=0.2)[0]
    p = closed_orbit(p, 1.2, **WELL, F=0.265)

    def equations(u):
        phi, jac = period_map(u[:2], 1.2, **WELL, F=u[2])
        return np.concatenate([phi - u[:2], [np.linalg.det(jac + np.eye(2))]])

    u, _, ok, msg = fsolve(equations, np.concatenate([p, [0.265]]), xtol=1e-12, full_output=True)
    assert ok == 1, msg
    return float(u[2])


def test_amplitude_sweep_finds_the_period_doubling(write_study, tmp_path):
    folder, m = _run(write_study, tmp_path, AMPLITUDE, "asweep")
    table = load_case(folder, 0)
    up = table[table["direction"] == "up"].groupby("forcing_amplitude")["period"].first()
    # the exact equation's doubling (0.2655; Guckenheimer & Holmes' cascade): period 1 on the grid below it,
    # period 2 on the first grid amplitudes above it (the next doubling comes only near 0.28-0.29)
    doubling = well_doubling()
    assert 0.26 < doubling < 0.27
    grid = up.index.to_numpy()
    assert (up[grid < doubling] == 1).all()
    assert up.loc[np.isclose(grid, 0.27)].item() == 2 and up.loc[np.isclose(grid, 0.28)].item() == 2
    assert m.loc[0, "first_amplitude_not_period1_up"] == pytest.approx(grid[grid > doubling].min(), rel=1e-12)
    assert m.loc[0, "max_period_found_up"] >= 2


def test_basin_map_separates_the_two_wells(write_study, tmp_path):
    folder, m = _run(write_study, tmp_path, BASINS, "basins")
    row = m.iloc[0]
    assert row["attractors"] == 2 and list(row["attractor_periods"]) == [1, 1]
    table = load_case(folder, 0)
    shares = [float(np.mean(table["label"] == k)) for k in (0, 1)]  # counted from the labelled grid
    assert list(row["attractor_shares"]) == pytest.approx(shares, rel=1e-15) and sum(shares) == pytest.approx(1.0)
    assert row["largest_basin_share"] == max(shares)
    assert row["not_periodic_share"] == 0 and row["escaped_share"] == 0
    assert np.sign(row["attractor0_theta"]) != np.sign(row["attractor1_theta"])
    # each attractor's stroboscopic point against the exact orbit in that well (DOP853, Newton from the well)
    for k in (0, 1):
        well = np.sign(row[f"attractor{k}_theta"])
        p = closed_orbit(np.array([well, 0.0]), 1.0, 0.5, -1.0, 1.0, 0.05)
        assert [row[f"attractor{k}_theta"], row[f"attractor{k}_omega"]] == pytest.approx(p, abs=1e-5)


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
