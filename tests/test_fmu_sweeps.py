"""The forced kinds through the joint FMUs: forced periods, frequency and amplitude sweeps, basins, against native.

The native batched RK4 in forcing phase is the reference; the FMU, driven by its internal
harmonic source with its internal step set to the native steps per forcing period, runs the
same scheme, so the two agree to rounding on stable orbits (and the tests ask 1e-6 relative
for the sweeps, 1e-8 of the attractor for the forced periods, far looser than what they give).
"""

from __future__ import annotations

import hashlib
import json
import shutil
from dataclasses import replace

import numpy as np
import pytest

from cjoint import load_case
from fmu_src.model import Gravity, Harmonic, PendulumJoint, PolynomialTorque
from fmu_support import built_fmus
from runner.analysis.basins import basin_map
from runner.analysis.classify import run_forced
from runner.analysis.forced.fmu_periods import FD_FLOQUET, FmuEngine, FmuLanes, fmu_integrate_periods
from runner.analysis.forced.period_lanes import RK4
from runner.analysis.forced.period_map import fd_floquet_exponent
from runner.analysis.forced.phase_integration import integrate_periods
from runner.analysis.forced.sweep import amplitude_sweep, frequency_sweep
from runner.kinds.frequency_sweep import hysteresis_interval, jump_frequencies

# Figs. 4.11-4.12 of the thesis: tau1 in the normalised Ch. 4 form, T0 = 5.5, from (1.8, 0)
FIG4_11_12 = PendulumJoint(1.0, 0.0295, PolynomialTorque(1.8356288902, 2.5743876963), Gravity("off"),
                           Harmonic(5.5, np.array([2.1, 1.85]), 0.0))
# a hardening Duffing oscillator with one clear hysteresis loop inside 0.8-4.5 rad/s
HARDENING = PendulumJoint(1.0, 0.1, PolynomialTorque(1.0, 1.0), Gravity("off"), Harmonic(1.0, 1.0, 0.0))
SWEEP = dict(settle_periods=300, measure_periods=4, steps_per_period=48, initial_settle_periods=300,
             settle_tol=1e-8, check_every=5, predictor=True)


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    """The built FMUs, also placed where the ``fmu``/``fmu_py`` backends look (the session's FMU cache)."""
    from runner.backends.fmu import FMU_FILES, cache_dir

    built = built_fmus(tmp_path_factory)
    cache_dir().mkdir(parents=True, exist_ok=True)
    for kind, name in FMU_FILES.items():
        if kind in built and not (cache_dir() / name).exists():
            shutil.copy(built[kind], cache_dir() / name)
    return built


def test_periods_of_a_batch_equal_native_rk4(fmus):
    native = integrate_periods(FIG4_11_12, np.array([1.8, 0.0]), 20, 64, sample_every=8)
    fmu = fmu_integrate_periods(FIG4_11_12, np.array([1.8, 0.0]), 20, 64, sample_every=8, fmu=fmus["c"])
    assert fmu.y.shape == native.y.shape == (161, 2, 2)
    np.testing.assert_allclose(fmu.tau, native.tau, rtol=0, atol=1e-12)
    assert np.max(np.abs(fmu.y - native.y)) < 1e-10 * np.max(np.abs(native.y))


def test_set_state_restarts_the_lanes_it_changes_and_leaves_the_others_running(fmus):
    """A lane set is continued by ``advance`` and restarted by ``set_state``: lane 0 (unchanged) must go on as
    one unbroken native run, lane 1 (moved) as a native run from its new state."""
    y0, moved = np.array([1.8, 0.0]), np.array([-0.4, 2.0])
    with FmuLanes(FIG4_11_12, y0, 64, fmus["c"]) as lanes:
        lanes.advance(3, 64)
        lanes.set_state(np.stack([lanes.state[:, 0], moved], axis=1))
        end = lanes.advance(2, 64).y[-1]
    whole = integrate_periods(FIG4_11_12, y0, 5, 64, sample_every=64).y[-1]
    one = replace(FIG4_11_12, forcing=replace(FIG4_11_12.forcing, frequency=1.85))
    fresh = integrate_periods(one, moved, 2, 64, sample_every=64).y[-1]
    np.testing.assert_allclose(end[:, 0], whole[:, 0], rtol=1e-10)
    np.testing.assert_allclose(end[:, 1], fresh, rtol=1e-10)


def test_finite_difference_floquet_equals_the_variational_monodromy_on_native_lanes():
    """The central-difference Jacobian of the period map (what an FMU gets) against the exact tangent dynamics
    of the same RK4 map (``floquet_exponent``), on the period-1 and period-3 orbits of Figs. 4.11-4.12."""
    run = run_forced(FIG4_11_12, np.array([1.8, 0.0]), 300, 64, 128, 16, 1e-6, lyapunov_periods=10,
                     sample_every=128)
    assert run.lyapunov_method == "floquet"
    periods = np.array([p.period for p in run.periods])
    scales = np.array([p.scale for p in run.periods])
    fd = fd_floquet_exponent(RK4, FIG4_11_12, run.window.y[-1], periods, scales, 128)
    np.testing.assert_allclose(fd.exponent, run.lyapunov.exponent, rtol=1e-8)  # measured 9e-10


def test_forced_periods_equal_native_on_period1_and_period3_cases(fmus):
    """Fig. 4.11 (w = 2.1: period 1) and Fig. 4.12 (w = 1.85: period 3 on RK4 at 128 steps per period)."""
    args = (np.array([1.8, 0.0]), 300, 64, 128, 16, 1e-6)
    native = run_forced(FIG4_11_12, *args, lyapunov_periods=0, sample_every=128)
    fmu = run_forced(FIG4_11_12, *args, lyapunov_periods=10, sample_every=128, engine=FmuEngine(fmus["c"]))
    assert [p.period for p in native.periods] == [1, 3]
    assert [p.period for p in fmu.periods] == [1, 3]
    assert fmu.settled_at == native.settled_at
    size = np.max(np.ptp(native.window.y, axis=0))
    assert np.max(np.abs(fmu.window.y - native.window.y)) < 1e-8 * size
    # the exponent from finite differences of the FMU's period map against the variational monodromy
    native_floquet = run_forced(FIG4_11_12, *args, lyapunov_periods=10, sample_every=128).lyapunov
    assert fmu.lyapunov_method == FD_FLOQUET
    np.testing.assert_allclose(fmu.lyapunov.exponent, native_floquet.exponent, rtol=1e-5)
    assert np.all(native_floquet.exponent < 0)


def test_hardening_frequency_sweep_through_the_c_fmu_equals_native(fmus):
    w = np.linspace(0.8, 4.5, 12)
    native = frequency_sweep(HARDENING, w, **SWEEP)
    fmu = frequency_sweep(HARDENING, w, engine=FmuEngine(fmus["c"]), **SWEEP)
    jumps = jump_frequencies(w, native.up.amplitude, native.down.amplitude, 0.05)
    assert np.all(np.isfinite(jumps))  # both jumps inside the grid: the comparison below includes them
    assert jump_frequencies(w, fmu.up.amplitude, fmu.down.amplitude, 0.05) == jumps
    island = hysteresis_interval(w, native.up.amplitude, native.down.amplitude, 0.05)
    np.testing.assert_array_equal(hysteresis_interval(w, fmu.up.amplitude, fmu.down.amplitude, 0.05), island)
    # away from the folds: not the last point of a branch before its jump nor the first after it
    near = {island[0] - 1, island[0], island[-1], island[-1] + 1}
    away = np.array([i for i in range(w.size) if i not in near])
    for d in ("up", "down"):
        a, b = getattr(native, d).amplitude, getattr(fmu, d).amplitude
        np.testing.assert_allclose(b[away], a[away], rtol=1e-6)
        np.testing.assert_allclose(getattr(fmu, d).phase[away], getattr(native, d).phase[away], rtol=0, atol=1e-6)


def test_pythonfmu_runs_a_shorter_sweep_like_native(fmus):
    w = np.linspace(1.0, 3.0, 4)
    kw = dict(settle_periods=80, measure_periods=2, steps_per_period=32, initial_settle_periods=80,
              settle_tol=1e-6, check_every=5, predictor=True)
    native = frequency_sweep(HARDENING, w, **kw)
    fmu = frequency_sweep(HARDENING, w, engine=FmuEngine(fmus["py"]), **kw)
    for d in ("up", "down"):
        np.testing.assert_allclose(getattr(fmu, d).amplitude, getattr(native, d).amplitude, rtol=1e-6)
    np.testing.assert_array_equal(fmu.settle_periods, native.settle_periods)


def test_amplitude_sweep_and_basins_through_the_c_fmu_match_native(fmus):
    joint = PendulumJoint(1.0, 0.0295, PolynomialTorque(1.8356288902, 2.5743876963), Gravity("off"),
                          Harmonic(0.0, 1.5, 0.0))
    amps = np.array([2.0, 2.75, 4.0])
    args = (amps, np.array([1.8, 0.0]), 64, 150, 60, 17, 8, 1e-5)
    pts_n, per_n = amplitude_sweep(joint, *args)
    pts_f, per_f = amplitude_sweep(joint, *args, engine=FmuEngine(fmus["c"]))
    np.testing.assert_array_equal(per_f, per_n)
    assert np.max(np.abs(pts_f - pts_n)) < 1e-8 * np.max(np.abs(pts_n))
    forced = PendulumJoint(1.0, 0.1, PolynomialTorque(1.0, 1.0), Gravity("off"), Harmonic(1.0, 2.2, 0.0))
    grid = (np.linspace(-3, 3, 4), np.linspace(-3, 3, 3), 100, 17, 32, 4, 1e-5, 1e-3, 1e3)
    nat = basin_map(forced, *grid)
    fmu = basin_map(forced, *grid, engine=FmuEngine(fmus["c"]))
    np.testing.assert_array_equal(fmu.labels, nat.labels)
    assert len(nat.attractors) == 2  # the two branches of the hysteresis loop at 2.2 rad/s
    assert [a.period for a in fmu.attractors] == [a.period for a in nat.attractors]


def test_basins_with_escaping_initial_conditions_label_the_same_on_the_fmu(fmus):
    """A softening joint (tau = theta - theta^3): starts past the barrier escape. The FMU stops such a lane at
    ``escape``, the native batch runs it on; both must call it diverged and label the rest alike."""
    joint = PendulumJoint(1.0, 0.1, PolynomialTorque(1.0, -1.0), Gravity("off"), Harmonic(0.1, 1.2, 0.0))
    grid = (np.linspace(-2, 2, 5), np.linspace(-1, 1, 3), 60, 17, 32, 4, 1e-5, 1e-3, 1e3)
    with np.errstate(over="ignore", invalid="ignore"):
        nat = basin_map(joint, *grid)
        fmu = basin_map(joint, *grid, engine=FmuEngine(fmus["c"]))
    assert 0 < np.sum(nat.labels == -2) < nat.labels.size and np.sum(nat.labels >= 0) > 0  # both kinds present
    np.testing.assert_array_equal(fmu.labels, nat.labels)


FORCED_STUDY = """\
name: {name}
kind: forced_response
model:
  inertia: 1.0
  damping: 0.0295
  torque: {{law: polynomial, a: 1.8356288902, y: 2.5743876963}}
  gravity: {{mode: off}}
forcing: {{amplitude: 5.5, frequency: 2.1}}
initial: {{theta: 1.8, omega: 0.0}}
integration: {{steps_per_period: 128, transient_periods: 300, window_periods: 33, max_period: 16, lyapunov_periods: 20,
               samples_per_period: 16}}
sweep:
  parameters:
    forcing.frequency: [2.1, 1.85]
"""
SWEEP_STUDY = """\
name: {name}
kind: frequency_sweep
model:
  inertia: 1.0
  damping: 0.1
  torque: {{law: polynomial, a: 1.0, y: 1.0}}
  gravity: {{mode: off}}
forcing: {{amplitude: 1.0}}
frequencies: {{start: 0.8, stop: 4.5, num: 8}}
integration: {{steps_per_period: 32, settle_periods: 200, initial_settle_periods: 200, settle_tol: 1.0e-7,
               measure_periods: 2, shoot: false}}
hbm: {{one_term: false}}
"""


def _sha256_of_backend_fmu(kind: str) -> str:
    """SHA-256 of the FMU file the ``fmu`` ("c") or ``fmu_py`` ("py") backend runs, read here on its own."""
    from runner.backends.fmu import FMU_FILES, cache_dir

    return hashlib.sha256((cache_dir() / FMU_FILES[kind]).read_bytes()).hexdigest()


@pytest.mark.parametrize("text", [FORCED_STUDY, SWEEP_STUDY], ids=["forced_response", "frequency_sweep"])
def test_cjoint_run_backend_fmu_gives_the_native_manifest(fmus, write_study, tmp_path, text):
    import pandas as pd

    from runner.cli import main

    frames = {}
    for backend in ("native", "fmu"):
        path = write_study(text.format(name=f"s_{backend}"), f"s_{backend}.yaml")
        assert main(["run", str(path), "--out", str(tmp_path / "out"), "-q", "--workers", "1",
                     "--backend", backend]) == 0
        frames[backend] = m = pd.read_parquet(tmp_path / "out" / f"s_{backend}" / "cases.parquet")
        assert (m["status"] == "ok").all(), m["error"].tolist()
        prov = json.loads((tmp_path / "out" / f"s_{backend}" / "provenance.json").read_text())
        assert set(prov.get("fmus", {})) == ({"fmu"} if backend == "fmu" else set())
    assert prov["fmus"]["fmu"]["cases"] == list(range(len(frames["fmu"])))
    assert prov["fmus"]["fmu"]["sha256"] == _sha256_of_backend_fmu("c") == prov["fmu_sha256"]["fmu"]
    nat, fmu = frames["native"], frames["fmu"]
    if "response" in nat:
        assert list(fmu["response"]) == list(nat["response"]) == ["period-1", "period-3"]
        np.testing.assert_allclose(fmu["amplitude"], nat["amplitude"], rtol=1e-8)
        np.testing.assert_allclose(fmu["lyapunov_exponent"], nat["lyapunov_exponent"], rtol=1e-5)
        assert fmu["lyapunov_note"].str.contains("Floquet").all()
    else:
        for col in ("amplitude_max_up", "amplitude_max_down", "jump_frequency_up", "jump_frequency_down"):
            np.testing.assert_allclose(fmu[col], nat[col], rtol=1e-6)
        assert np.isfinite(nat["jump_frequency_up"]).all() and np.isfinite(nat["jump_frequency_down"]).all()
        # the refinement past the grid is native shooting: the FMU case says so, the native one has nothing to say
        assert fmu["jump_refinement_note"].str.contains("native RK4 shooting").all()
        assert "jump_refinement_note" not in nat


COMPARISON = """\
name: {name}
kind: backend_comparison
backends: [native, fmu, fmu_py]
targets:
  - kind: forced_response
    model: {{inertia: 1.0, damping: 0.1, torque: {{law: polynomial, a: 1.0, y: 1.0}}, gravity: {{mode: off}}}}
    forcing: {{amplitude: 1.0, frequency: 2.2}}
    integration: {{steps_per_period: 32, transient_periods: 60, window_periods: 17, max_period: 8, period_rtol: 1.0e-3,
                   lyapunov_periods: 10, samples_per_period: 16}}
  - kind: frequency_sweep
    model: {{inertia: 1.0, damping: 0.1, torque: {{law: polynomial, a: 1.0, y: 1.0}}, gravity: {{mode: off}}}}
    forcing: {{amplitude: 1.0}}
    frequencies: {{start: 1.0, stop: 3.0, num: 3}}
    integration: {{steps_per_period: 16, settle_periods: 40, initial_settle_periods: 40, settle_tol: 1.0e-4,
                   measure_periods: 1, shoot: false}}
    hbm: {{one_term: false}}
"""
# the reference integrates adaptively (DOP853), the FMUs by RK4 at a step of 0.05 s on a 5 rad/s oscillator:
# a real difference of the order of 1e-4, which the comparison must see
COARSE_FMU = """\
name: {name}
kind: backend_comparison
backends: [native, fmu]
targets:
  - kind: free_vibration
    model: {{inertia: 1.0, damping: 0.1, torque: {{law: polynomial, a: 25.0, y: 0.0}}, gravity: {{mode: off}}}}
    initial: {{theta: 0.2}}
    simulation: {{t_end: 2.0, dt: 0.05, step: 0.05}}
"""


def test_backend_comparison_reports_the_largest_difference_per_quantity(fmus, write_study, tmp_path):
    import pandas as pd

    from runner.cli import main

    out = tmp_path / "out"
    for name, text in (("same", COMPARISON), ("coarse", COARSE_FMU)):
        path = write_study(text.format(name=name), f"{name}.yaml")
        assert main(["run", str(path), "--out", str(out), "-q", "--workers", "1"]) == 0
    same = pd.read_parquet(out / "same" / "cases.parquet").iloc[0]
    assert same["status"] == "ok", same["error"]
    assert same["quantities_compared"] > 20 and bool(same["labels_agree"])
    assert same["max_rel_diff"] < 1e-6 and same["max_rel_diff_fmu_py"] < 1e-6
    assert same["rdiff_lyapunov_exponent"] < 1e-5  # period 1 at 2.2 rad/s: Floquet by differences on the FMUs
    # the FMUs the comparison ran on, named in its provenance (the case ran on both)
    fmus_used = json.loads((out / "same" / "provenance.json").read_text())["fmus"]
    assert set(fmus_used) == {"fmu", "fmu_py"}
    for backend, kind, name in (("fmu", "c", "CompliantJoint.fmu"), ("fmu_py", "py", "CompliantJointPy.fmu")):
        entry = fmus_used[backend]
        assert (entry["file"], entry["fmi_version"], entry["cases"]) == (name, "2.0", [0])
        assert entry["sha256"] == _sha256_of_backend_fmu(kind) and entry["model_identifier"]
    table = load_case(out / "same", 0)
    assert set(table["backend"]) == {"native", "fmu", "fmu_py"}
    coarse = pd.read_parquet(out / "coarse" / "cases.parquet").iloc[0]
    assert coarse["status"] == "ok", coarse["error"]
    assert 1e-6 < coarse["max_rel_diff"] < 1e-1 and coarse["rdiff_series_theta"] > 1e-6


@pytest.mark.slow
def test_thesis_fmu_comparison_study_passes_its_claims(fmus, tmp_path):
    import json

    from runner.cli import main
    from runner.paths import ROOT

    out = tmp_path / "out"
    study = ROOT / "studies" / "thesis" / "ch4_fmu_backend_comparison.yaml"
    assert main(["run", str(study), "--out", str(out), "-q", "--workers", "1"]) == 0
    verdicts = json.loads((out / "ch4_fmu_backend_comparison" / "verdicts.json").read_text())
    assert {c["claim"]: c["verdict"] for c in verdicts["claims"]} == {"fmu_equals_native": "pass",
                                                                      "fmu_labels_equal_native": "pass"}
