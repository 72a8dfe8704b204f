"""The FMUs in hosts other than FMPy, installed from PyPI: the ``ecos`` CLI of ecospy (a C++
program, run as a separate process) and libcosim's C++ core through libcosimpy.

Each host runs the same forced cable-law case as FMPy; the trajectories must agree. The
ecos CLI writes its CSV with six decimals, so its tolerance is half a unit of the sixth
decimal; libcosim hands over the doubles themselves, so its tolerance is 1e-12.
The commands here are the ones docs/fmu.md gives. Last, libcosim as the master of the SEA:
two instances of the C FMU connected in libcosim against the model core's SeriesElastic.
"""

from __future__ import annotations

import csv
import functools
import os
import shutil
import subprocess
import sysconfig
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from fmu_src.fmu.interface import BY_NAME
from fmu_src.model import Gravity, Harmonic, PolynomialTorque, SeriesElastic
from fmu_support import built_fmus, run, start_values
from runner.backends import SolverOptions, TimeGrid, get_backend
from runner.backends.fmu import load_fmu, series_elastic_values

H, N = 1e-3, 500  # communication step and steps: 0.5 s, about seven forcing periods
CASE = dict(forcing_amplitude=0.02, forcing_frequency=30.0, initial_angle=0.05, torque_law=1, cable_N=3,
            cable_F0=150.0)
CSV_ATOL = 0.5e-6 + 1e-12  # the ecos CSV writer prints six decimals: rounding to the sixth decimal


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    return built_fmus(tmp_path_factory)


@pytest.fixture(scope="module")
def reference(fmus):
    """The case under FMPy on the C FMU: rows (theta, omega) at t = 0, H, ..., N H."""
    inst = load_fmu(fmus["c"]).instantiate("reference")
    out = run(inst, start_values(**CASE), N, H, names=("theta", "omega"))
    inst.free()
    assert np.max(np.abs(out[:, 0])) > 0.01  # a case that moves
    return out


# ---- the ecos CLI -----------------------------------------------------------------------
@functools.lru_cache(maxsize=1)
def _executable_copy(binaries: Path) -> Path:
    """ecospy's wheel installs its binaries without the execute bit (pip keeps the wheel's modes):
    run a copy with it set, leaving the installed package untouched."""
    target = Path(tempfile.mkdtemp(prefix="cjoint-ecos-"))
    for f in binaries.iterdir():
        shutil.copy2(f, target / f.name)
        (target / f.name).chmod(0o755)
    return target


def _ecos() -> Path:
    ecospy = pytest.importorskip("ecospy")
    exe = Path(ecospy.__file__).parent / "binaries" / "ecos"
    if not exe.exists():
        pytest.skip(f"ecospy ships no ecos binary at {exe}")
    if not os.access(exe, os.X_OK):
        exe = _executable_copy(exe.parent) / "ecos"
    probe = subprocess.run([str(exe), "--version"], capture_output=True, text=True)
    if probe.returncode != 0:  # typically libtbb.so.12 missing (apt-get install libtbb12)
        pytest.skip(f"the ecos CLI does not start: {probe.stderr.strip()[:200]}")
    return exe


def write_ssp(folder: Path, fmu: Path, values: dict) -> Path:
    """An SSP folder with one component ``joint`` and a parameter set ``case`` holding ``values``."""
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
          "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon"}
    for prefix, uri in ns.items():
        ET.register_namespace(prefix, uri)
    (folder / "resources").mkdir(parents=True)
    shutil.copyfile(fmu, folder / "resources" / fmu.name)
    root = ET.Element(f"{{{ns['ssd']}}}SystemStructureDescription", {"name": "JointCase", "version": "1.0"})
    system = ET.SubElement(root, f"{{{ns['ssd']}}}System", {"name": "JointSystem"})
    comp = ET.SubElement(ET.SubElement(system, f"{{{ns['ssd']}}}Elements"), f"{{{ns['ssd']}}}Component",
                         {"name": "joint", "source": f"resources/{fmu.name}"})
    binding = ET.SubElement(ET.SubElement(comp, f"{{{ns['ssd']}}}ParameterBindings"),
                            f"{{{ns['ssd']}}}ParameterBinding")
    pset = ET.SubElement(ET.SubElement(binding, f"{{{ns['ssd']}}}ParameterValues"), f"{{{ns['ssv']}}}ParameterSet",
                         {"version": "1.0", "name": "case"})
    params = ET.SubElement(pset, f"{{{ns['ssv']}}}Parameters")
    for name, value in values.items():
        kind = BY_NAME[name].type
        p = ET.SubElement(params, f"{{{ns['ssv']}}}Parameter", {"name": name})
        ET.SubElement(p, f"{{{ns['ssv']}}}{kind}", {"value": repr(float(value)) if kind == "Real" else str(int(value))})
    ET.ElementTree(root).write(folder / "SystemStructure.ssd", encoding="UTF-8", xml_declaration=True)
    (folder / "CsvConfig.xml").write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<ecos:CsvConfig xmlns:ecos="http://github.com/Ecos-platform/libecos/resources/schema/CsvConfig">\n'
        '  <ecos:components><ecos:component name="joint">'
        '<ecos:variable name="theta"/><ecos:variable name="omega"/></ecos:component></ecos:components>\n'
        '</ecos:CsvConfig>\n')
    return folder


def ecos_simulate(exe: Path, ssp: Path, env: dict | None = None) -> subprocess.CompletedProcess:
    """``ecos simulate`` on the SSP folder; the CSV lands in the working folder as <folder name>.csv."""
    cmd = [str(exe), "simulate", "--path", str(ssp), "--parameterSet", "case", "--csvConfig",
           str(ssp / "CsvConfig.xml"), "--stopTime", repr(N * H), "--stepSize", repr(H), "--noParallel", "-l", "warn"]
    return subprocess.run(cmd, cwd=ssp.parent, env=env, capture_output=True, text=True, timeout=120)


def read_ecos_csv(path: Path) -> np.ndarray:
    """Rows (time, theta, omega) of an ecos CSV (header: iterations, time, joint::theta[REAL], ...)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f, skipinitialspace=True))
    header = rows[0]
    cols = [header.index("time"), header.index("joint::theta[REAL]"), header.index("joint::omega[REAL]")]
    return np.array([[float(r[c]) for c in cols] for r in rows[1:]])


def _check_against(reference: np.ndarray, got: np.ndarray) -> None:
    assert got.shape == (N, 3)  # ecos logs t = 0 .. (N - 1) H
    np.testing.assert_allclose(got[:, 0], H * np.arange(N), rtol=0, atol=1e-9)
    np.testing.assert_allclose(got[:, 1], reference[:N, 0], rtol=0, atol=CSV_ATOL)
    np.testing.assert_allclose(got[:, 2], reference[:N, 1], rtol=0, atol=CSV_ATOL)


def test_c_fmu_in_the_ecos_cli_gives_the_fmpy_trajectory(fmus, reference, tmp_path):
    exe = _ecos()
    ssp = write_ssp(tmp_path / "joint_case", fmus["c"], CASE)
    proc = ecos_simulate(exe, ssp)
    assert proc.returncode == 0, proc.stderr + proc.stdout
    _check_against(reference, read_ecos_csv(tmp_path / "joint_case.csv"))


def _libpython() -> Path:
    lib = Path(sysconfig.get_config_var("LIBDIR") or "") / (sysconfig.get_config_var("INSTSONAME") or "")
    if not lib.is_file():
        pytest.skip(f"this Python has no shared libpython ({lib}): a C++ host cannot embed it")
    return lib


def test_pythonfmu_fmu_in_the_ecos_cli_runs_with_or_without_libpython_preloaded(fmus, reference, tmp_path):
    """pythonfmu's binary does not link libpython; the FMU's guard binary opens the building
    Python's libpython when the host has none loaded, so a C/C++ host needs no LD_PRELOAD (it
    still needs numpy importable in that Python: PYTHONPATH here)."""
    exe = _ecos()
    ssp = write_ssp(tmp_path / "joint_case", fmus["py"], CASE)
    import numpy

    bare = {k: v for k, v in os.environ.items() if k not in ("LD_PRELOAD", "PYTHONPATH")}
    bare["PYTHONPATH"] = str(Path(numpy.__file__).parents[1])
    for env in (bare, dict(bare, LD_PRELOAD=str(_libpython()))):
        proc = ecos_simulate(exe, ssp, env=env)
        assert proc.returncode == 0, proc.stderr + proc.stdout
        _check_against(reference, read_ecos_csv(tmp_path / "joint_case.csv"))


# ---- libcosim (libcosimpy) -----------------------------------------------------------------
def _libcosim():
    pytest.importorskip("libcosimpy")
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.WARNING)
    return CosimExecution, CosimObserver, CosimLocalSlave


def _set_start_values(execution, slave: int, values: dict) -> None:
    for name, value in values.items():
        if BY_NAME[name].type == "Real":
            assert execution.real_initial_value(slave, BY_NAME[name].vr, float(value))
        else:
            assert execution.integer_initial_value(slave, BY_NAME[name].vr, int(value))


def test_c_fmu_in_libcosim_gives_the_fmpy_trajectory_to_1e_12(fmus, reference):
    CosimExecution, CosimObserver, CosimLocalSlave = _libcosim()
    execution = CosimExecution.from_step_size(round(H * 1e9))  # libcosim counts time in nanoseconds
    joint = execution.add_local_slave(CosimLocalSlave(fmu_path=str(fmus["c"]), instance_name="joint"))
    _set_start_values(execution, joint, CASE)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    vrs = [BY_NAME["theta"].vr, BY_NAME["omega"].vr]
    got = []
    for _ in range(N):
        assert execution.step()
        got.append(observer.last_real_values(joint, vrs))
    got = np.array(got)  # after steps 1..N
    scale = np.max(np.abs(reference), axis=0)
    np.testing.assert_allclose(got, reference[1:], rtol=0, atol=1e-12 * max(1.0, float(np.max(scale))))


# Thesis Ch. 6 motor and pendulum, as in tests/test_fmu_backend.py (where FMPy is the master).
SEA = SeriesElastic(0.554e-6, 746.4011e-6, 22e-3, PolynomialTorque(1.3734157, 1.9261543),
                    Gravity("exact", 0.05138, 0.0932, 9.81), Harmonic(0.005, 10.0))


def _libcosim_sea(fmu: Path, h: float, t_end: float) -> np.ndarray:
    """The SEA in libcosim: the motor-side and pendulum-side instances of runner.backends.fmu
    (series_elastic_values), connected by libcosim; rows (theta, omega) at t = 0, h, ..."""
    CosimExecution, CosimObserver, CosimLocalSlave = _libcosim()
    execution = CosimExecution.from_step_size(round(h * 1e9))
    motor = execution.add_local_slave(CosimLocalSlave(fmu_path=str(fmu), instance_name="motor"))
    pendulum = execution.add_local_slave(CosimLocalSlave(fmu_path=str(fmu), instance_name="pendulum"))
    motor_values, pendulum_values = series_elastic_values(SEA, np.zeros(4), 1e-5)
    _set_start_values(execution, motor, motor_values)
    _set_start_values(execution, pendulum, pendulum_values)
    vr = {name: v.vr for name, v in BY_NAME.items()}
    for source, output, target, input_ in ((pendulum, "theta", motor, "input_angle"),
                                           (pendulum, "omega", motor, "input_velocity"),
                                           (motor, "joint_torque", pendulum, "external_torque")):
        assert execution.connect_real_variables(source, vr[output], target, vr[input_]) == 0  # 0: success
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    rows = [[0.0, 0.0]]
    for _ in range(round(t_end / h)):
        assert execution.step()
        rows.append(observer.last_real_values(pendulum, [vr["theta"], vr["omega"]]))
    return np.array(rows)


def test_libcosim_couples_two_c_fmu_instances_into_the_native_series_elastic(fmus):
    """libcosim's fixed-step master passes each output after the step, so the pendulum gets the
    motor side's torque against the plate it has just stepped with: the light motor's
    equilibrium torque, which leaves out only the motor's own inertial load. The result stays
    within 1 % of the pendulum's swing at h = 1 ms and 0.5 ms (measured 0.36 % and 0.45 %;
    this transfer does not converge in h in this range, see docs/fmu.md)."""
    native = get_backend("native").simulate(SEA, np.zeros(4), TimeGrid(0.5, 1e-3),
                                            SolverOptions(method="lsoda", rtol=1e-11, atol=1e-14))
    swing = np.max(np.abs(native["theta"]))
    assert swing > 0.1
    for h, stride in ((1e-3, 1), (5e-4, 2)):
        got = _libcosim_sea(fmus["c"], h, 0.5)[::stride]
        np.testing.assert_allclose(got[:, 0], native["theta"], rtol=0, atol=0.01 * swing)
