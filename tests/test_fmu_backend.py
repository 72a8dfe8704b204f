"""The runner's ``fmu`` backend: default FMUs built into the cache on first use, each FMU
extracted once (not once per case), ``cjoint run --backend fmu`` agreeing with native on
thesis studies (free release and base excitation), and the SEA as two coupled instances of
the joint FMU reproducing the model core's ``SeriesElastic``.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import fmpy
import numpy as np
import pytest

from cjoint import load_case
from fmu_src.model import Gravity, Harmonic, PolynomialTorque, SeriesElastic
from fmu_support import CASES, built_fmus
from runner.backends import SolverOptions, TimeGrid, get_backend
from runner.backends import fmu as fmu_backend

ROOT = Path(__file__).resolve().parents[1]
FREE_RELEASE = ROOT / "studies" / "thesis" / "ch5_2_1_free_release.yaml"


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    return built_fmus(tmp_path_factory)


def _cjoint(*args: str, cache: Path) -> subprocess.CompletedProcess:
    env = dict(os.environ, CJOINT_FMU_CACHE=str(cache))
    return subprocess.run([sys.executable, "-m", "runner.cli", *args], cwd=ROOT, env=env, capture_output=True,
                          text=True, timeout=300)


def _theta(out: Path, study: str, case: int = 0) -> np.ndarray:
    return load_case(out / study, case)["theta"].to_numpy()


SWEEP_STUDY = """\
name: fmu_backend_sweep
kind: free_vibration
title: "four releases of the Table 3.1 pendulum, for the fmu backend test"
model:
  inertia: 748.1990 kg*mm^2
  damping: 22 N*mm*s/rad
  torque: {law: polynomial, a: 1373.4157 N*mm/rad, y: 1926.1543 N*mm/rad^3}
  gravity: {mode: exact, mass: 0.05138 kg, length: 93.20 mm}
initial: {theta: 0.1 rad, omega: 0}
simulation: {t_end: 0.5, dt: 0.001, step: 1.0e-5, rtol: 1.0e-12, atol: 1.0e-14}
sweep:
  parameters:
    initial.theta: [0.05, 0.1, 0.2, 0.4]
"""


SHORTEN = "simulation.t_end=0.5"  # keeps the run short: 7 periods of the ch5_2_1 release


@pytest.fixture(scope="module")
def fmu_run(tmp_path_factory):
    """`cjoint run` of the sweep study and the thesis ch5_2_1 study with --backend fmu on two workers,
    from an empty FMU cache: (cache, studies, results folder)."""
    base = tmp_path_factory.mktemp("fmu-backend")
    study = base / "fmu_backend_sweep.yaml"
    study.write_text(SWEEP_STUDY)
    cache, out = base / "cache", base / "out"
    proc = _cjoint("run", str(study), str(FREE_RELEASE), "--set", SHORTEN, "--backend", "fmu", "--out", str(out),
                   "--workers", "2", "-q", "--no-report", cache=cache)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return cache, [study, FREE_RELEASE], out


def _native_cases(study_path: Path) -> list[np.ndarray]:
    """theta of every case of a study file (with SHORTEN) run in this process on the native backend."""
    from runner.kinds import get_kind
    from runner.study import load_studies, parse_override

    study = load_studies([study_path], dict([parse_override(SHORTEN)]))[0]
    kind = get_kind(study.kind)
    return [kind.run_case(kind.Study.model_validate(case), "native").trajectory["theta"] for case in study.cases]


def test_fmu_backend_builds_the_default_fmus_into_the_cache_and_extracts_once(fmu_run):
    cache, _, _ = fmu_run
    built = sorted(p.name for p in cache.glob("*/*.fmu"))
    assert built == ["CompliantJoint.fmu", "CompliantJoint3.fmu", "CompliantJointPy.fmu"]  # built on first use, into the cache
    # five cases on two workers, one extraction: the workers share it, no case extracts its own
    extracted = list((cache / "extracted").iterdir())
    assert len(extracted) == 1 and (extracted[0] / "binaries" / "linux64" / "CompliantJoint.so").exists()
    assert not list(ROOT.glob("fmu_src/**/*.fmu"))  # nothing built into the source tree


def test_fmu_backend_sweep_agrees_with_native(fmu_run):
    _, (sweep, _), out = fmu_run
    native = _native_cases(sweep)
    assert len(native) == 4
    for case, ref in enumerate(native):
        got = _theta(out, "fmu_backend_sweep", case)
        assert len(got) == len(ref) == 501 and np.max(np.abs(ref)) >= 0.05
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-8)  # RK4 at 1e-5 s inside the FMU vs DOP853


def test_cjoint_run_backend_fmu_reproduces_the_ch5_2_1_free_release(fmu_run):
    """The thesis study file as it stands but 0.5 s long (RK4 step dt/10 = 0.1 ms inside the FMU):
    the release from 0.001 rad agrees with DOP853 to 1e-9 rad (1e-6 of the amplitude)."""
    _, (_, free_release), out = fmu_run
    (ref,) = _native_cases(free_release)
    got = _theta(out, "ch5_2_1_free_release")
    assert len(got) == len(ref) == 501 and abs(ref[0]) == 0.001
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-9)


def test_one_worker_loads_an_fmu_once_and_reuses_its_instance(fmus, tmp_path, monkeypatch):
    """Within a worker process: one extraction and one instance for any number of cases."""
    monkeypatch.setenv("CJOINT_FMU_CACHE", str(tmp_path / "cache"))
    fmu = shutil.copyfile(fmus["c"], tmp_path / "Joint.fmu")  # a path this process has not loaded yet
    extractions = []
    real_extract = fmpy.extract
    monkeypatch.setattr(fmpy, "extract", lambda *a, **k: extractions.append(a) or real_extract(*a, **k))
    backend = get_backend("fmu", fmu=str(fmu))
    system, _ = CASES["free"]
    instances = set()
    for theta0 in (0.05, 0.1, 0.2):
        traj = backend.simulate(system, np.array([theta0, 0.0]), TimeGrid(0.05, 1e-3), SolverOptions(step=1e-4))
        assert traj["theta"][0] == theta0
        instances.add(id(fmu_backend.shared_instance(Path(fmu))))
    assert len(extractions) == 1
    assert len(instances) == 1
    assert sum(1 for key in fmu_backend._LOADED if key[0] == str(Path(fmu).resolve())) == 1


def test_fmu_py_backend_runs_the_pythonfmu_fmu(fmus):
    backend = get_backend("fmu_py")
    assert backend.name == "fmu_py" and backend.path.name == "CompliantJointPy.fmu"
    system, y0 = CASES["free"]
    grid, options = TimeGrid(0.05, 1e-3), SolverOptions(step=1e-4)
    c = get_backend("fmu", fmu=str(fmus["c"])).simulate(system, y0, grid, options)
    np.testing.assert_allclose(backend.simulate(system, y0, grid, options)["theta"], c["theta"], rtol=0, atol=1e-12)


# ---- the SEA as two coupled instances --------------------------------------------------------
# Thesis Ch. 6 motor and pendulum (model.md section 3), tau1, exact gravity, a motor torque that
# swings the pendulum by ~0.17 rad. The light motor (I_m / B = 25 us) is resolved by the FMU's
# internal RK4 step of 10 us; the coupling error is first order in the communication step.
SEA = SeriesElastic(0.554e-6, 746.4011e-6, 22e-3, PolynomialTorque(1.3734157, 1.9261543),
                    Gravity("exact", 0.05138, 0.0932, 9.81), Harmonic(0.005, 10.0))


def test_sea_by_coupling_two_fmu_instances_converges_to_the_native_series_elastic(fmus):
    y0 = np.zeros(4)
    coarse, fine = TimeGrid(0.5, 1e-3), TimeGrid(0.5, 5e-4)
    # LSODA (stiff-capable: the motor mode is at -4e4 1/s) at rtol 1e-11 agrees with DOP853 at 1e-12 to 1e-11 rad
    native = get_backend("native").simulate(SEA, y0, coarse, SolverOptions(method="lsoda", rtol=1e-11, atol=1e-14))
    backend = get_backend("fmu", fmu=str(fmus["c"]))
    x1 = backend.simulate(SEA, y0, coarse, SolverOptions(step=1e-5))
    x2 = backend.simulate(SEA, y0, fine, SolverOptions(step=1e-5))
    for col in ("theta", "omega", "theta_motor", "joint_torque"):
        ref = native[col]
        e1 = np.max(np.abs(x1[col] - ref))
        e2 = np.max(np.abs(x2[col][::2] - ref))
        assert 1.8 < e1 / e2 < 2.2, (col, e1, e2)  # first order in the communication step
        if col != "joint_torque":  # the states: the first-order error extrapolated away (Richardson),
            extrapolated = 2.0 * x2[col][::2] - x1[col]  # the coupled FMUs meet the native model
            np.testing.assert_allclose(extrapolated, ref, rtol=0, atol=5e-3 * np.max(np.abs(ref)))
    assert np.max(np.abs(native["theta"])) > 0.1


def test_sea_with_an_internal_step_too_long_for_the_motor_fails_as_diverged_with_the_reason(fmus):
    from runner.backends import DivergenceError

    backend = get_backend("fmu", fmu=str(fmus["c"]))
    with pytest.raises(DivergenceError, match="must resolve the motor, I_m / B = 2.52e-05 s"):
        backend.simulate(SEA, np.zeros(4), TimeGrid(0.05, 1e-3), SolverOptions(step=1e-4))  # h B / I_m = 4 > 2.8


BASE_EXCITATION = ROOT / "studies" / "thesis" / "ch5_2_2_base_excitation_t45.yaml"


def test_base_excitation_study_runs_through_the_fmu_backend_as_natively(fmu_run, tmp_path):
    """The input plate moved by the FMU's own base-motion source (X sin wt), gravity off and exact,
    1 s of the thesis study: output angle and relative angle agree with the native solution."""
    from runner.kinds import get_kind
    from runner.study import load_studies, parse_override

    cache, _, _ = fmu_run
    shorten = "simulation.t_end=1.0"
    proc = _cjoint("run", str(BASE_EXCITATION), "--set", shorten, "--backend", "fmu", "--out", str(tmp_path),
                   "--workers", "1", "-q", "--no-report", cache=cache)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    study = load_studies([BASE_EXCITATION], dict([parse_override(shorten)]))[0]
    kind = get_kind(study.kind)
    for index, case in enumerate(study.cases):
        ref = kind.run_case(kind.Study.model_validate(case), "native").trajectory
        got = load_case(tmp_path / study.name, index)
        assert np.max(np.abs(ref["theta"])) > 0.5  # the plate carries the pendulum through a large angle
        for column in ("theta", "theta_rel"):
            np.testing.assert_allclose(got[column].to_numpy(), ref[column], rtol=0, atol=1e-7)


def test_manifest_records_the_backend_each_case_ran_on(fmu_run):
    """--backend fmu overrides the study's simulation.backend (native): the manifest says what ran."""
    import pandas as pd

    _, _, out = fmu_run
    for study in ("fmu_backend_sweep", "ch5_2_1_free_release"):
        manifest = pd.read_parquet(out / study / "cases.parquet")
        assert set(manifest["backend"]) == {"fmu"}
        assert set(manifest["simulation.backend"]) == {"native"}  # the study's own setting, kept beside it
