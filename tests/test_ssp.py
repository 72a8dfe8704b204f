"""``SeriesElasticJoint.ssp`` (fmu_src/build/ssp.py) in the two SSP hosts: the ecos CLI and libcosim.

Both hosts run the package as it is written by ``cjoint fmu build``, with fixed-step masters
that hand each output over after the step (Jacobi). Checked:
- the package's parameters are the runner's own SEA coupling (``series_elastic_values``);
- libcosim running the package equals libcosim running the same two instances connected by
  hand (tests/test_fmu_hosts.py), to 1e-12: the package encodes exactly that system;
- ecos and libcosim agree to the ecos CSV's six decimals;
- both stay within 1 % of the pendulum's swing of the native SEA (LSODA, rtol 1e-11) at
  master steps of 1 ms and 0.5 ms. Measured: 0.357 % and 0.450 % (libcosim), 0.357 % and
  0.446 % (ecos): the error does not shrink with the master step in this range (order about
  -0.3; 0.55 % at 0.25 ms), as docs/fmu.md explains for this transfer of the light motor.
"""

from __future__ import annotations

import csv
import subprocess
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

from fmu_src.build import ssp
from fmu_src.fmu.interface import BY_NAME, defaults
from fmu_src.model import Gravity, Harmonic, PolynomialTorque, SeriesElastic
from fmu_support import built_fmus
from runner.backends import SolverOptions, TimeGrid, get_backend
from runner.backends.fmu import series_elastic_values
from test_fmu_hosts import _ecos, _libcosim, _libcosim_sea

# The system the package describes, built from the model core independently of ssp.py's numbers
# (thesis Ch. 6 motor and pendulum, as in tests/test_fmu_hosts.py and tests/test_fmu_backend.py).
SEA = SeriesElastic(0.554e-6, 746.4011e-6, 22e-3, PolynomialTorque(1.3734157, 1.9261543),
                    Gravity("exact", 0.05138, 0.0932, 9.81), Harmonic(0.005, 10.0))
T_END = 0.5
STEPS = (1e-3, 5e-4)
SWING_FRACTION = 0.01  # the stated master-step error bound, of max |theta| (measured <= 0.45 %)
CSV_ATOL = 0.5e-6 + 1e-12


@pytest.fixture(scope="module")
def package(tmp_path_factory):
    return built_fmus(tmp_path_factory)["ssp"]


@pytest.fixture(scope="module")
def native():
    """theta of the native SEA on the grids of both master steps."""
    out = {}
    for h in STEPS:
        traj = get_backend("native").simulate(SEA, np.zeros(4), TimeGrid(T_END, h),
                                              SolverOptions(method="lsoda", rtol=1e-11, atol=1e-14))
        out[h] = np.asarray(traj["theta"])
    assert np.max(np.abs(out[STEPS[0]])) > 0.1  # a case that moves
    return out


def _ssd(package) -> ET.Element:
    with zipfile.ZipFile(package) as zf:
        assert sorted(zf.namelist()) == ["SystemStructure.ssd", "resources/CompliantJoint.fmu"]
        return ET.fromstring(zf.read("SystemStructure.ssd"))


def test_the_package_binds_the_runners_sea_values_and_connections(package):
    root = _ssd(package)
    q = {k: f"{{{v}}}" for k, v in ssp.NS.items()}
    motor, pendulum = series_elastic_values(SEA, np.zeros(4), ssp.INTERNAL_STEP)
    expected = {"motor": motor, "pendulum": pendulum}
    components = root.findall(f"{q['ssd']}System/{q['ssd']}Elements/{q['ssd']}Component")
    assert [c.get("name") for c in components] == ["motor", "pendulum"]
    for comp in components:
        assert comp.get("source") == "resources/CompliantJoint.fmu"
        bound = {}
        for p in comp.iter(f"{q['ssv']}Parameter"):
            (value,) = list(p)
            bound[p.get("name")] = float(value.get("value"))
        want = expected[comp.get("name")]
        for name, value in bound.items():  # every bound value is the runner's for that instance
            assert BY_NAME[name].causality == "parameter"
            assert value == float(want[name]), name
        # and the instance the host makes (start values, then the bindings) is the runner's
        params = [n for n, v in BY_NAME.items() if v.causality == "parameter"]
        effective = {**{n: float(v) for n, v in defaults().items()}, **bound}
        assert {n: effective[n] for n in params} == {n: float({**defaults(), **want}[n]) for n in params}
    connections = {(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
                   for c in root.iter(f"{q['ssd']}Connection")}
    assert connections == {("pendulum", "theta", "motor", "input_angle"),
                           ("pendulum", "omega", "motor", "input_velocity"),
                           ("motor", "joint_torque", "pendulum", "external_torque")}


def _libcosim_ssp(package, h: float) -> np.ndarray:
    CosimExecution, CosimObserver, _ = _libcosim()
    execution = CosimExecution.from_ssp_file(str(package), step_size=round(h * 1e9))
    pendulum = execution.slave_index_from_instance_name("pendulum")
    assert pendulum is not None
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    rows = [[0.0, 0.0]]
    for _ in range(round(T_END / h)):
        assert execution.step()
        rows.append(observer.last_real_values(pendulum, [BY_NAME["theta"].vr, BY_NAME["omega"].vr]))
    return np.array(rows)


def _ecos_ssp(package, h: float, tmp_path) -> np.ndarray:
    exe = _ecos()
    config = tmp_path / "CsvConfig.xml"
    config.write_text('<?xml version="1.0" encoding="UTF-8"?>\n'
                      '<ecos:CsvConfig xmlns:ecos="http://github.com/Ecos-platform/libecos/resources/schema/CsvConfig">'
                      '<ecos:components><ecos:component name="pendulum"><ecos:variable name="theta"/>'
                      '<ecos:variable name="omega"/></ecos:component></ecos:components></ecos:CsvConfig>\n')
    # ecos applies an SSP parameter set only when it is named (without it: the FMU's start values)
    cmd = [str(exe), "simulate", "--path", str(package), "--parameterSet", ssp.PARAMETER_SET, "--csvConfig",
           str(config), "--stopTime", repr(T_END), "--stepSize", repr(h), "--noParallel", "-l", "warn"]
    proc = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr + proc.stdout
    with open(tmp_path / "SeriesElasticJoint.csv", newline="") as f:
        rows = list(csv.reader(f, skipinitialspace=True))
    cols = [rows[0].index(c) for c in ("time", "pendulum::theta[REAL]", "pendulum::omega[REAL]")]
    out = np.array([[float(r[c]) for c in cols] for r in rows[1:]])
    np.testing.assert_allclose(out[:, 0], h * np.arange(len(out)), rtol=0, atol=1e-9)
    return out[:, 1:]


def _error(theta: np.ndarray, native: np.ndarray) -> float:
    return float(np.max(np.abs(theta - native[:len(theta)])) / np.max(np.abs(native)))


def test_libcosim_runs_the_package_as_the_hand_connected_instances_and_near_the_native_sea(package, native, fmus_c):
    errors = []
    for h in STEPS:
        got = _libcosim_ssp(package, h)
        by_hand = _libcosim_sea(fmus_c, h, T_END)  # tests/test_fmu_hosts.py: connect_real_variables
        np.testing.assert_allclose(got, by_hand, rtol=0, atol=1e-12)
        errors.append(_error(got[:, 0], native[h]))
    assert max(errors) < SWING_FRACTION, errors


def test_ecos_runs_the_package_like_libcosim_and_near_the_native_sea(package, native, tmp_path):
    errors = []
    for h in STEPS:
        got = _ecos_ssp(package, h, tmp_path)  # ecos logs t = 0 .. T_END - h
        reference = _libcosim_ssp(package, h)[:len(got)]
        np.testing.assert_allclose(got, reference, rtol=0, atol=CSV_ATOL)
        errors.append(_error(got[:, 0], native[h]))
    assert max(errors) < SWING_FRACTION, errors


@pytest.fixture(scope="module")
def fmus_c(tmp_path_factory):
    return built_fmus(tmp_path_factory)["c"]


def test_the_package_is_reproducible(package, fmus_c, tmp_path):
    again = ssp.build_ssp(tmp_path, fmus_c)
    assert again.name == package.name and again.read_bytes() == package.read_bytes()
