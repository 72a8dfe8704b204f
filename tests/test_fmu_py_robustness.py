"""The pythonfmu FMU in hosts that go wrong: no numpy, bad steps, a discarded step, process exit.

Hosts are real processes: a host without numpy is the project's Python with
``import numpy`` made to fail by a ``sitecustomize`` on PYTHONPATH (``sys.modules["numpy"] =
None``), driving the FMU through a ctypes FMI host (tests/fmu_hosts/ctypes_host.py: FMPy
itself needs numpy) and through libcosim. The exit test runs many short host processes
(FMPy and libcosim) that load, step and free the FMU and counts the ones that die.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import zipfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

from fmu_support import built_fmus, run, start_values
from runner.backends.fmu import FMI_ERROR, FmuCallError, load_fmu

HOSTS = Path(__file__).parent / "fmu_hosts"
H = 1e-3
ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    return built_fmus(tmp_path_factory)


def _no_numpy_env(tmp_path: Path) -> dict:
    site = tmp_path / "no-numpy"
    site.mkdir(exist_ok=True)
    (site / "sitecustomize.py").write_text('import sys\nsys.modules["numpy"] = None  # import numpy fails\n')
    return dict(os.environ, PYTHONPATH=os.pathsep.join([str(site), str(ROOT)]))


def _host(script: str, *args, env: dict | None = None, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(HOSTS / script), *map(str, args)], env=env, capture_output=True,
                          text=True, timeout=timeout)


@pytest.mark.parametrize("logging_on", [1, 0])
def test_a_host_without_numpy_keeps_running_and_sees_why_instantiation_failed(fmus, tmp_path, logging_on):
    proc = _host("ctypes_host.py", fmus["py"], logging_on, env=_no_numpy_env(tmp_path))
    assert proc.returncode == 0, proc.stderr  # the host survived the failed fmi2Instantiate
    report = json.loads(proc.stdout.splitlines()[-1])
    assert report["numpy_importable"] is False and report["component"] is None
    assert report["alive_after"] is True
    reason = "CompliantJointPy cannot start: ModuleNotFoundError('import of numpy halted"
    if logging_on:  # through the FMI logger: the reason and what to do
        assert any(reason in m and "install numpy" in m for _, m in report["messages"]), report["messages"]
        assert max(s for s, _ in report["messages"]) >= FMI_ERROR
    assert reason in proc.stderr  # and on stderr in any case (a host that logs nothing still shows it)


def test_libcosim_without_numpy_reports_the_failure_instead_of_a_slave(fmus, tmp_path):
    """libcosim's cosim_local_slave_create returns NULL with the reason as its last error; libcosimpy
    0.0.6 passes that NULL on unchecked (add_local_slave then segfaults), so the host checks it."""
    pytest.importorskip("libcosimpy")
    proc = _host("libcosim_host.py", "no-numpy", fmus["py"], env=_no_numpy_env(tmp_path))
    assert proc.returncode == 0, proc.stderr
    report = json.loads(proc.stdout.splitlines()[-1])
    assert report["slave_created"] is False and report["alive_after"] is True
    assert "CompliantJointPy cannot start" in proc.stderr


def _ecos_or_skip():
    from test_fmu_hosts import _ecos

    return _ecos()


def _ecos_run(exe: Path, fmu: Path, cwd: Path, env: dict) -> subprocess.CompletedProcess:
    cmd = [str(exe), "simulate", "--path", str(fmu), "--stopTime", "0.02", "--stepSize", "0.001", "--noParallel"]
    return subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=120)


def test_the_ecos_cli_without_numpy_keeps_running_and_shows_why(fmus, tmp_path):
    """ecos ignores a failed fmi2Instantiate and calls on with the NULL instance (pythonfmu's bare
    binary then segfaults: exit code -11); the FMU's guard binary refuses each such call."""
    exe = _ecos_or_skip()
    env = {k: v for k, v in _no_numpy_env(tmp_path).items() if k != "LD_PRELOAD"}
    proc = _ecos_run(exe, fmus["py"], tmp_path, env)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-2000:]
    assert "CompliantJointPy cannot start: ModuleNotFoundError('import of numpy halted" in out
    assert "on a NULL instance (did fmi2Instantiate fail?): refused" in out


def test_a_c_host_that_cannot_load_libpython_gets_a_clear_message(fmus, tmp_path):
    """The guard of an FMU whose libpython cannot be opened (here: one built to look for a
    library that does not exist) fails fmi2Instantiate with the reason, in a C++ host (ecos)."""
    exe = _ecos_or_skip()
    from fmu_src.build.python_fmu import guard_binary

    guard = guard_binary(libpython=("libpython-absent.so.1.0", "/nonexistent/libpython-absent.so.1.0"))
    if guard is None:
        pytest.skip("no guard binary on this platform or without a C compiler")
    variant = tmp_path / "CompliantJointPy.fmu"
    with zipfile.ZipFile(fmus["py"]) as src, zipfile.ZipFile(variant, "w") as dst:
        for name in src.namelist():
            dst.writestr(name, guard if name == "binaries/linux64/CompliantJointPy.so" else src.read(name))
    env = {k: v for k, v in os.environ.items() if k not in ("LD_PRELOAD", "PYTHONPATH")}
    proc = _ecos_run(exe, variant, tmp_path, env)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-2000:]
    assert "CompliantJointPy needs libpython in the host process: none is loaded" in out
    assert "libpython-absent.so.1.0" in out and "LD_PRELOAD=" in out


def test_errors_are_logged_with_logging_off_and_are_recoverable(fmus):
    """The guard forwards warnings and errors whatever loggingOn says (pythonfmu alone drops them)."""
    inst = load_fmu(fmus["py"]).instantiate("quiet", logging_on=False)
    with pytest.raises(FmuCallError) as info:
        inst.initialize(start_values(inertia=-1.0))
    assert info.value.status == FMI_ERROR
    assert any("inertia must be > 0" in m for m in info.value.messages), info.value.messages
    assert not any("Fatal py exception" in m for m in info.value.messages)  # the reason once, not its wrapper
    inst.reset()
    assert run(inst, start_values(), 3, H).shape == (4, 5)
    assert not any(status == 0 for status, _, _ in inst.messages)  # and no debug chatter with logging off
    inst.free()


def _blow_up_values() -> dict:
    """A joint so stiff for its RK4 step that the state overflows within a few steps."""
    return start_values(poly_a=1e12, poly_y=1e20, internal_step=1e-3, initial_angle=0.5)


def test_a_non_positive_or_non_finite_step_is_refused_and_the_instance_stays_usable(fmus):
    inst = load_fmu(fmus["py"]).instantiate("bad-step")
    reference = run(load_fmu(fmus["py"]).instantiate("good"), start_values(), 5, H)
    inst.initialize(start_values())
    for h in (-H, 0.0, float("nan"), float("inf")):
        with pytest.raises(FmuCallError) as info:
            inst.step(0.0, h)
        assert info.value.status == FMI_ERROR
        assert any("communicationStepSize must be > 0" in m for m in info.value.messages), info.value.messages
    with pytest.raises(FmuCallError) as info:  # a communication point that is not the FMU's time
        inst.step(0.5, H)
    assert any("is not the FMU's time" in m for m in info.value.messages), info.value.messages
    got = [inst.get(["theta", "omega", "alpha", "joint_torque", "input_power"])]
    for k in range(5):  # the refused calls left the state alone
        inst.step(k * H, H)
        got.append(inst.get(["theta", "omega", "alpha", "joint_torque", "input_power"]))
    assert np.array_equal(np.array(got), reference)
    inst.free()


def test_after_a_discarded_step_the_fmu_does_not_carry_on_from_a_stale_state(fmus):
    inst = load_fmu(fmus["py"]).instantiate("discard")
    inst.initialize(_blow_up_values())
    slave = inst.slave
    state = slave.getFMUstate()  # at t = 0, before any step
    t, discarded_at = 0.0, None
    with np.errstate(all="ignore"):
        for _ in range(50):
            try:
                inst.step(t, H)
            except FmuCallError as exc:
                assert exc.status == 2, exc  # fmi2Discard
                discarded_at = t
                break
            t += H
    assert discarded_at is not None, "the stiff case did not blow up"
    before = inst.get(["theta", "omega"])
    assert np.all(np.isfinite(before))  # outputs stay at the last good state
    for t_next in (discarded_at, discarded_at + H):  # neither a retry nor the next step carries on
        with pytest.raises(FmuCallError) as info:
            inst.step(t_next, H)
        assert info.value.status == FMI_ERROR
        assert any("was discarded" in m for m in info.value.messages), info.value.messages
    assert inst.get(["theta", "omega"]) == before
    slave.setFMUstate(state)  # a stored state recovers it ...
    inst.step(0.0, H)
    slave.freeFMUstate(state)
    inst.reset()  # ... and so does a reset
    assert run(inst, start_values(), 3, H).shape == (4, 5)
    inst.free()


# ---- process exit -----------------------------------------------------------------------
def _exit_codes(fmu: Path, host: str, n: int, workers: int = 2) -> list[int]:
    def one(_):
        return _host("exit_host.py", host, fmu, timeout=300).returncode

    with ThreadPoolExecutor(workers) as pool:
        return list(pool.map(one, range(n)))


def _hosts() -> list[str]:
    try:
        import libcosimpy  # noqa: F401
    except ImportError:
        return ["fmpy"]
    return ["fmpy", "libcosim"]


def _check_exits(fmus, n: int) -> None:
    for host in _hosts():
        codes = _exit_codes(fmus["py"], host, n)
        died = [c for c in codes if c != 0]
        assert not died, f"{len(died)} of {n} {host} host processes died at exit: return codes {died}"


def test_host_processes_that_load_step_and_free_the_fmu_exit_cleanly(fmus):
    """A smoke test (8 processes): 40 took 26 s on the shared 2-core machine, over the 20 s a
    default test may take; the 40- and 500-process runs are marked slow."""
    _check_exits(fmus, 4)  # x 2 hosts


@pytest.mark.slow
def test_40_host_processes_exit_cleanly(fmus):
    _check_exits(fmus, 20)  # x 2 hosts


@pytest.mark.slow
def test_500_host_processes_exit_cleanly(fmus):
    _check_exits(fmus, 250)  # x 2 hosts: 500 processes


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("valgrind") is None, reason="valgrind is not installed")
def test_no_use_after_free_in_pythonfmu_at_exit_under_valgrind(fmus):
    """The exit crash is rare, its cause is not: pythonfmu 0.7's library wrote into its freed
    interpreter-state block at every exit (slave._guard_exit_order). valgrind sees each one."""
    proc = subprocess.run(["valgrind", "--error-limit=no", "--num-callers=12", sys.executable,
                           str(HOSTS / "exit_host.py"), "fmpy", str(fmus["py"])],
                          env=dict(os.environ, PYTHONMALLOC="malloc"), capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "ERROR SUMMARY" in proc.stderr  # valgrind did run
    # each "Invalid read/write" report: the access's own stack comes before its "Address" line
    bad = [b for b in proc.stderr.split("Invalid ")[1:] if "CompliantJointPy" in b.split("Address")[0]]
    assert not bad, "Invalid " + (bad[0][:1500] if bad else "")
