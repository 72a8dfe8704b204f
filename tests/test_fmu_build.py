"""The two FMUs: built from one interface, valid, reproducible, C exports only fmi2 functions."""

from __future__ import annotations

import shutil
import subprocess
import xml.etree.ElementTree as ET
import zipfile

import pytest
from fmpy.validation import validate_fmu

from fmu_src.fmu import interface
from fmu_support import built_fmus


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    return built_fmus(tmp_path_factory)


@pytest.mark.parametrize("kind", ["c", "py"])
def test_fmpy_validate_reports_no_problems(fmus, kind):
    assert validate_fmu(str(fmus[kind])) == []


def _variables(fmu_path):
    with zipfile.ZipFile(fmu_path) as zf:
        root = ET.fromstring(zf.read("modelDescription.xml"))
    rows = []
    for sv in root.iter("ScalarVariable"):
        kind = next(iter(sv))
        rows.append((sv.get("name"), int(sv.get("valueReference")), sv.get("causality"), sv.get("variability"),
                     kind.tag, kind.get("unit"), kind.get("start"), sv.get("description")))
    return root, rows


def test_both_model_descriptions_declare_the_same_interface(fmus):
    root_c, rows_c = _variables(fmus["c"])
    root_py, rows_py = _variables(fmus["py"])
    assert rows_c == rows_py
    assert [r[0] for r in rows_c] == [v.name for v in interface.VARIABLES]
    # every variable is described, every unit is declared in UnitDefinitions
    assert all(r[7] for r in rows_c)
    declared = {u.get("name") for u in root_c.iter("Unit")}
    assert {r[5] for r in rows_c if r[5]} <= declared
    # start values round-trip to the interface's doubles
    for r, v in zip(rows_c, interface.VARIABLES):
        if v.start is not None:
            assert type(v.start)(r[6]) == v.start
    # ModelStructure: every output in Outputs and InitialUnknowns
    for root in (root_c, root_py):
        outs = [u.get("index") for u in root.find("ModelStructure/Outputs")]
        init = [u.get("index") for u in root.find("ModelStructure/InitialUnknowns")]
        assert outs == init == [str(v.vr + 1) for v in interface.OUTPUTS]


def test_c_fmu_carries_its_sources_and_lists_them(fmus):
    with zipfile.ZipFile(fmus["c"]) as zf:
        names = set(zf.namelist())
        root = ET.fromstring(zf.read("modelDescription.xml"))
    listed = [f.get("name") for f in root.iter("File")]
    assert listed and all(f"sources/{n}" in names for n in listed)
    assert "sources/cj_interface.h" in names and "binaries/linux64/CompliantJoint.so" in names


@pytest.mark.skipif(shutil.which("nm") is None, reason="nm (binutils) not installed")
@pytest.mark.parametrize("kind, binary, prefix", [("c", "binaries/linux64/CompliantJoint.so", "fmi2"),
                                                  ("c3", "binaries/x86_64-linux/CompliantJoint3.so", "fmi3")])
def test_c_binary_exports_only_fmi_functions(fmus, tmp_path, kind, binary, prefix):
    with zipfile.ZipFile(fmus[kind]) as zf:
        zf.extract(binary, tmp_path)
    out = subprocess.run(["nm", "-D", "--defined-only", str(tmp_path / binary)],
                         capture_output=True, text=True, check=True).stdout
    symbols = [line.split()[-1] for line in out.splitlines() if line.strip()]
    assert f"{prefix}DoStep" in symbols and f"{prefix}GetVersion" in symbols
    assert [s for s in symbols if not s.startswith(prefix)] == []


def test_pythonfmu_slave_module_is_unique_per_version_and_source(fmus):
    from fmu_src.build import package_version, slave_module_name, source_hash

    name = slave_module_name()
    assert package_version().replace(".", "_") in name and source_hash()[:10] in name
    with zipfile.ZipFile(fmus["py"]) as zf:
        assert zf.read("resources/slavemodule.txt").decode().strip() == name
        assert f"resources/{name}.py" in zf.namelist()
        # the model core travels under the unique name too, so two versions never share it
        assert f"resources/{name}_pkg/model/systems.py" in zf.namelist()


def test_build_is_reproducible(fmus, tmp_path):
    from fmu_src.build import build_fmus

    again = build_fmus(tmp_path)
    for kind in ("c", "c3", "py"):
        assert again[kind].read_bytes() == fmus[kind].read_bytes()


def test_without_a_c_compiler_the_build_says_so_and_builds_the_pythonfmu_fmu(tmp_path, capsys):
    from fmu_src.build import build_fmus

    built = build_fmus(tmp_path, c_compiler="no-such-compiler-cjoint")
    assert set(built) == {"py"} and built["py"].exists()
    assert "no C compiler" in capsys.readouterr().err


def test_cli_registers_fmu_build(tmp_path):
    import argparse

    from runner.commands import fmu as fmu_command

    parser = argparse.ArgumentParser(prog="cjoint")
    fmu_command.register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["fmu", "build", "--out", str(tmp_path)])
    assert args.handler(args) == 0
    assert (tmp_path / "CompliantJointPy.fmu").exists() and (tmp_path / "CompliantJoint3.fmu").exists()
    assert parser.parse_args(["fmu", "build"]).out.as_posix() == "results/fmu"
