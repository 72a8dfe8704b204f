"""The kind contract: each kind names the backends it runs on, a wrong backend stops a run before anything
runs, and every kind's figures come from the plotting layer's registry."""

from __future__ import annotations

import pytest

from runner.backends.base import BACKENDS, get_backend
from runner.cli import main
from runner.kinds import BatchedKind, UnsupportedBackend, check_backend, check_backends, get_kind, load_kinds
from runner.plotting import load_plots
from runner.study import load_studies

FREE = """\
name: free_fmu
kind: free_vibration
model:
  inertia: 1.0
  damping: 0.1
  torque: {law: polynomial, a: 1.0, y: 0.5}
initial: {theta: 0.2}
simulation: {t_end: 1, dt: 0.05, backend: fmu}
"""

SEA_ON_FMU = """\
name: sea_fmu
kind: sea_dynamics
form: error_equation
actuator:
  motor_inertia: 0.554
  inertia: 746.4011
  damping: 22.0
  torque: {law: polynomial, a: 1373.4157, y: 1926.1543}
  gravity: {mode: "off"}
motor_torque: {type: harmonic, amplitude: 2000.0, frequency: 1.8}
initial: {error: 0.01, error_rate: 0.0}
simulation: {t_end: 1.5, dt: 0.005, backend: fmu}
"""

TORQUE_FIT = """\
name: fit
kind: torque_fit
torque: {law: cable, N: 1, k: 2.8 N/mm, F0: 20 N}
"""


def test_every_kind_declares_known_backends_and_has_its_figures():
    for name in ("native", "fmu", "fmu_py"):
        get_backend(name)  # registers it
    kinds = load_kinds()
    for kind in kinds.values():
        assert kind.backends and kind.backends <= set(BACKENDS), kind.name
        assert "native" in kind.backends, kind.name  # every kind runs without an FMU
    assert set(load_plots()) == set(kinds)  # a figure function per kind, and none for a kind that does not exist


def test_check_backend_names_the_kind_and_the_backend():
    check_backend("free_vibration", "fmu_py")
    check_backend("frequency_sweep", "fmu")  # the forced kinds run on the FMUs too
    check_backend("backbone", None)  # None: the kind's own choice
    with pytest.raises(UnsupportedBackend, match="'backbone'.*'fmu'"):
        check_backend(get_kind("backbone"), "fmu")


def test_a_study_files_own_backend_is_checked_too(write_study):
    free = load_studies([write_study(FREE, "free.yaml")], {})
    check_backends(free, None)  # free vibration on the C FMU: fine
    sea = load_studies([write_study(SEA_ON_FMU, "sea.yaml")], {})
    with pytest.raises(UnsupportedBackend, match="sea_fmu.*'sea_dynamics'.*'fmu'"):
        check_backends(sea, None)
    check_backends(sea, "native")  # --backend overrides the file


def test_run_with_an_unsupported_backend_stops_before_anything_is_written(write_study, tmp_path, capsys):
    free = write_study(FREE.replace("backend: fmu", "backend: native"), "free.yaml")
    fit = write_study(TORQUE_FIT, "fit.yaml")
    out = tmp_path / "res"
    assert main(["run", str(free), str(fit), "--backend", "fmu", "--out", str(out), "-q"]) == 1
    assert "'torque_fit'" in capsys.readouterr().err
    assert not out.exists()  # not even the free-vibration study, which could have run, has started


def test_batched_kinds_run_one_case_as_a_batch_of_one():
    for name in ("forced_response", "frequency_sweep"):
        kind = get_kind(name)
        assert isinstance(kind, BatchedKind) and kind.batchable
        assert type(kind).run_case is BatchedKind.run_case  # no copy of the pattern in the kind
