"""Model exchange and FMI 3.0: FMPy simulates both C FMUs as CS and as ME; ME, CS and the native
DOP853 solution agree; the FMI 3.0 FMU steps exactly as the FMI 2.0 one; all three FMUs pass
``fmpy validate`` and fmu-manipulation-toolbox's checker; documentation/ is in every FMU.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from fmu_src.fmu.interface import BY_NAME, DERIVATIVE_OF, ENUMERATIONS
from fmu_support import CASES, built_fmus
from runner.backends import SolverOptions, TimeGrid, get_backend
from runner.backends.fmu import system_values

GRID = TimeGrid(0.5, 1e-3)
REFERENCE = SolverOptions(method="dop853", rtol=1e-12, atol=1e-14)
ME_CASES = ["free", "forced", "base"]


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    return built_fmus(tmp_path_factory)


def _simulate(fmu, case: str, fmi_type: str, internal_step: float = 1e-5) -> np.ndarray:
    system, y0 = CASES[case]
    values = system_values(system, y0, internal_step)
    kwargs = dict(relative_tolerance=1e-11) if fmi_type == "ModelExchange" else {}
    res = simulate_fmu(str(fmu), fmi_type=fmi_type, start_values=values, stop_time=GRID.t_end,
                       output_interval=GRID.dt, output=["theta", "omega"], **kwargs)
    assert np.allclose(res["time"], GRID.points(), rtol=0, atol=1e-12)
    return np.array([res["theta"], res["omega"]])


@pytest.mark.parametrize("case", ME_CASES)
@pytest.mark.parametrize("kind", ["c", "c3"])
def test_model_exchange_cosimulation_and_native_agree_within_1e_6_rad(fmus, case, kind):
    system, y0 = CASES[case]
    native = get_backend("native").simulate(system, y0, GRID, REFERENCE)["theta"]
    me = _simulate(fmus[kind], case, "ModelExchange")[0]
    cs = _simulate(fmus[kind], case, "CoSimulation")[0]
    assert np.max(np.abs(native)) > 0.01  # a case that moves
    for a, b in ((me, native), (cs, native), (me, cs)):
        assert np.max(np.abs(a - b)) < 1e-6


@pytest.mark.parametrize("case", list(CASES))
def test_fmi3_cosimulation_equals_fmi2_cosimulation_to_1e_12(fmus, case):
    two = _simulate(fmus["c"], case, "CoSimulation", 1e-4)
    three = _simulate(fmus["c3"], case, "CoSimulation", 1e-4)
    assert np.max(np.abs(two[0])) > 0.01
    np.testing.assert_allclose(three, two, rtol=0, atol=1e-12)


def test_model_structure_declares_the_states_and_their_derivatives(fmus):
    with zipfile.ZipFile(fmus["c"]) as zf:
        root2 = ET.fromstring(zf.read("modelDescription.xml"))
    with zipfile.ZipFile(fmus["c3"]) as zf:
        root3 = ET.fromstring(zf.read("modelDescription.xml"))
    assert root2.find("ModelExchange") is not None and root2.find("CoSimulation") is not None
    assert root3.find("ModelExchange") is not None and root3.find("CoSimulation") is not None
    variables = list(root2.iter("ScalarVariable"))
    derivatives = [variables[int(u.get("index")) - 1].get("name") for u in root2.find("ModelStructure/Derivatives")]
    assert derivatives == ["omega", "alpha"]  # der(theta) = omega, der(omega) = alpha
    for name in derivatives:
        state = variables[int(next(iter(variables[BY_NAME[name].vr])).get("derivative")) - 1].get("name")
        assert state == DERIVATIVE_OF[name]
    # alpha depends on both states and all three inputs; the state outputs on nothing
    alpha = next(u for u in root2.find("ModelStructure/Outputs") if u.get("index") == str(BY_NAME["alpha"].vr + 1))
    assert sorted(variables[int(i) - 1].get("name") for i in alpha.get("dependencies").split()) == sorted(
        ["theta", "omega", "external_torque", "input_angle", "input_velocity"])
    ders3 = [u.get("valueReference") for u in root3.find("ModelStructure").iter("ContinuousStateDerivative")]
    assert ders3 == [str(BY_NAME["omega"].vr), str(BY_NAME["alpha"].vr)]
    # FMI 3.0: the enumerations are Enumeration types with the interface's items
    enums = {e.get("name"): [(i.get("name"), int(i.get("value"))) for i in e] for e in root3.iter("EnumerationType")}
    assert enums == {name: [(item, code) for item, code, _ in items] for name, (_, items) in ENUMERATIONS.items()}
    kinds = {v.get("name"): (v.tag, v.get("declaredType")) for v in root3.find("ModelVariables")}
    assert kinds["torque_law"] == ("Enumeration", "TorqueLaw") and kinds["gravity_mode"] == ("Enumeration", "GravityMode")


def test_enumerations_are_settable_in_fmi3(fmus):
    """torque_law = cable through the FMI 3.0 enumeration (Int64) gives the FMI 2.0 Integer's result."""
    case = dict(start_values={"torque_law": 1, "cable_N": 3, "cable_F0": 150.0, "gravity_mode": 2},
                stop_time=0.2, output_interval=1e-3, output=["theta"])
    two, three = simulate_fmu(str(fmus["c"]), **case), simulate_fmu(str(fmus["c3"]), **case)
    default = simulate_fmu(str(fmus["c3"]), stop_time=0.2, output_interval=1e-3, output=["theta"])
    assert np.array_equal(two["theta"], three["theta"])
    assert np.max(np.abs(three["theta"] - default["theta"])) > 1e-3  # the law did change


@pytest.mark.parametrize("kind", ["c", "c3", "py"])
def test_fmpy_validate_reports_no_problems(fmus, kind):
    assert validate_fmu(str(fmus[kind])) == []


def _fmutool() -> list[str]:
    pytest.importorskip("fmu_manipulation_toolbox", reason="pip install fmu-manipulation-toolbox (the [test] extra)")
    exe = shutil.which("fmutool") or str(__import__("pathlib").Path(sys.executable).with_name("fmutool"))
    return [exe]


@pytest.mark.parametrize("kind", ["c", "c3", "py"])
def test_fmu_manipulation_toolbox_check_is_clean(fmus, kind):
    proc = subprocess.run([*_fmutool(), "-input", str(fmus[kind]), "-check"], capture_output=True, text=True,
                          timeout=120)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out
    assert "seems to be compliant" in out and "No semantic error" in out and "ERROR" not in out


def test_fmu_manipulation_toolbox_check_catches_a_broken_description(fmus, tmp_path):
    """The checker is live: an input without its start value is an error against the standard."""
    broken = tmp_path / "Broken.fmu"
    with zipfile.ZipFile(fmus["c"]) as src, zipfile.ZipFile(broken, "w") as dst:
        for name in src.namelist():
            data = src.read(name)
            if name == "modelDescription.xml":
                data = data.replace(b'<Real unit="N.m" start="0.0" />', b'<Real unit="N.m" />', 1)
                assert data != src.read(name)
            dst.writestr(name, data)
    proc = subprocess.run([*_fmutool(), "-input", str(broken), "-check"], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode != 0 and "error" in (proc.stdout + proc.stderr).lower()


@pytest.mark.parametrize("kind", ["c", "c3", "py"])
def test_documentation_carries_the_interface_and_a_reference_result_the_fmu_reproduces(fmus, kind):
    from fmu_src.build.documentation import reference_result

    with zipfile.ZipFile(fmus[kind]) as zf:
        page = zf.read("documentation/index.html").decode()
    for v in BY_NAME.values():
        assert f"<td>{v.name}</td>" in page
    assert "<td>kg.m2</td>" in page and "<td>deg</td>" in page and "<td>mm</td>" in page
    ref = np.array(reference_result())
    assert f"{ref[-1, 1]:.9f}" in page
    res = simulate_fmu(str(fmus[kind]), stop_time=1.0, output_interval=0.1, output=["theta", "omega"])
    np.testing.assert_allclose(res["theta"], ref[:, 1], rtol=0, atol=1e-7)  # RK4 at 1e-4 s: ~1e-8
