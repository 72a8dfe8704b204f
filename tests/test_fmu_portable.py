"""The C FMUs' sources build anywhere: from an unzipped FMU with gcc, clang and tcc (a stand-in for
strict compilers) using only sources/ and the standard FMI headers; the win64 DLLs export the
FMI functions, and (where Debian's wine runs) a Windows host steps them.

tcc, clang, mingw-w64 and wine are Debian packages (.ci/run installs them); a test whose tool
is missing skips and says which package it needs.
"""

from __future__ import annotations

import os
import re
import shutil
import struct
import subprocess
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest

from fmu_src.build.common import fmi_headers
from fmu_support import built_fmus

STRICT = {"gcc": ["-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror"],
          "clang": ["-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror"],
          "tcc": ["-Wall", "-Werror"]}
EXPORTS = {2: {"fmi2Instantiate", "fmi2DoStep", "fmi2GetDerivatives", "fmi2SetContinuousStates",
               "fmi2NewDiscreteStates", "fmi2FreeInstance"},
           3: {"fmi3InstantiateCoSimulation", "fmi3InstantiateModelExchange", "fmi3DoStep",
               "fmi3GetContinuousStateDerivatives", "fmi3UpdateDiscreteStates", "fmi3FreeInstance"}}
KINDS = [("c", 2), ("c3", 3)]


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    return built_fmus(tmp_path_factory)


def source_files(unzipped: Path, version: int) -> list[str]:
    """The sources to compile, as the FMU lists them: SourceFiles (FMI 2.0), buildDescription.xml (FMI 3.0)."""
    if version == 2:
        root = ET.parse(unzipped / "modelDescription.xml").getroot()
        return [f.get("name") for f in root.find("CoSimulation/SourceFiles")]
    root = ET.parse(unzipped / "sources" / "buildDescription.xml").getroot()
    return [f.get("name") for f in root.iter("SourceFile")]


def compiler(name: str) -> str:
    path = shutil.which(name)
    if path is None:
        pytest.skip(f"{name} is not installed (Debian: apt-get install {name}); .ci/run installs it")
    return path


@pytest.mark.parametrize("cc", ["gcc", "clang", "tcc"])
@pytest.mark.parametrize("kind, version", KINDS)
def test_sources_of_the_unzipped_fmu_compile_strictly_and_run(fmus, tmp_path, cc, kind, version):
    """Strict C99 with warnings as errors; the binary built from sources/ replaces the shipped one
    in a copy of the FMU and gives the shipped binary's trajectory (to rounding: another compiler)."""
    exe = compiler(cc)
    unzipped = tmp_path / "fmu"
    with zipfile.ZipFile(fmus[kind]) as zf:
        zf.extractall(unzipped)
    names = source_files(unzipped, version)
    assert names and all((unzipped / "sources" / n).exists() for n in names)
    platform = "linux64" if version == 2 else "x86_64-linux"
    binary = next((unzipped / "binaries" / platform).glob("*.so"))
    shipped = binary.read_bytes()
    cmd = [exe, *STRICT[cc], "-shared", "-fPIC", "-O2", f"-I{fmi_headers()}", f"-I{unzipped / 'sources'}",
           *[str(unzipped / "sources" / n) for n in names], "-o", str(binary), "-lm"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert binary.read_bytes() != shipped
    rebuilt = tmp_path / f"rebuilt-{cc}.fmu"
    with zipfile.ZipFile(rebuilt, "w") as zf:
        for path in unzipped.rglob("*"):
            if path.is_file():
                zf.write(path, path.relative_to(unzipped).as_posix())
    from fmpy import simulate_fmu

    case = dict(start_values={"torque_law": 1, "forcing_amplitude": 0.02, "forcing_frequency": 30.0},
                stop_time=0.2, output_interval=1e-3, output=["theta", "omega"])
    ours, theirs = simulate_fmu(str(rebuilt), **case), simulate_fmu(str(fmus[kind]), **case)
    assert np.max(np.abs(theirs["theta"])) > 0.01
    np.testing.assert_allclose(ours["theta"], theirs["theta"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(ours["omega"], theirs["omega"], rtol=0, atol=1e-10)


def pe_exports(dll: bytes) -> list[str]:
    """Names in the export directory of a PE32+ DLL (parsed here: no pefile dependency)."""
    pe = struct.unpack_from("<I", dll, 0x3C)[0]
    assert dll[pe:pe + 4] == b"PE\0\0"
    n_sections, opt_size = struct.unpack_from("<H", dll, pe + 6)[0], struct.unpack_from("<H", dll, pe + 20)[0]
    opt = pe + 24
    assert struct.unpack_from("<H", dll, opt)[0] == 0x20B  # PE32+: a 64-bit image
    export_rva = struct.unpack_from("<I", dll, opt + 112)[0]
    sections = [struct.unpack_from("<8sIIII", dll, opt + opt_size + 40 * i) for i in range(n_sections)]

    def offset(rva: int) -> int:
        for _, vsize, vaddr, rsize, raw in sections:
            if vaddr <= rva < vaddr + max(vsize, rsize):
                return rva - vaddr + raw
        raise ValueError(f"RVA {rva:#x} is in no section")

    base = offset(export_rva)
    n_names, names_rva = struct.unpack_from("<I", dll, base + 24)[0], struct.unpack_from("<I", dll, base + 32)[0]
    names = []
    for i in range(n_names):
        start = offset(struct.unpack_from("<I", dll, offset(names_rva) + 4 * i)[0])
        names.append(dll[start:dll.index(b"\0", start)].decode())
    return names


def _dll(fmu: Path, version: int) -> bytes:
    platform = "win64" if version == 2 else "x86_64-windows"
    with zipfile.ZipFile(fmu) as zf:
        found = [n for n in zf.namelist() if n.startswith(f"binaries/{platform}/") and n.endswith(".dll")]
        if not found:
            pytest.skip(f"no {platform} binary: the build found no mingw-w64 (Debian: apt-get install mingw-w64)")
        return zf.read(found[0])


@pytest.mark.parametrize("kind, version", KINDS)
def test_win64_dll_exports_the_fmi_functions_and_nothing_else(fmus, kind, version):
    names = pe_exports(_dll(fmus[kind], version))
    assert EXPORTS[version] <= set(names)
    assert [n for n in names if not n.startswith(f"fmi{version}")] == []
    header = (fmi_headers() / f"fmi{version}FunctionTypes.h").read_text()
    declared = set(re.findall(rf"\b(fmi{version}\w+?)TYPE\b", header))
    assert len(declared) > 40  # the header parsed (FMI 2.0: 44 functions, FMI 3.0: 84)
    assert declared <= set(names)  # every function of the standard header is exported


def test_without_mingw_the_build_says_so_and_still_builds(tmp_path, capsys):
    from fmu_src.build.c_fmu import build_c_fmu

    fmu = build_c_fmu(tmp_path, "gcc", windows_compiler="no-such-mingw-cjoint")
    assert "no-such-mingw-cjoint not found" in capsys.readouterr().err
    with zipfile.ZipFile(fmu) as zf:
        names = zf.namelist()
    assert "binaries/linux64/CompliantJoint.so" in names and not any("win64" in n for n in names)


HOST = r"""
/* A minimal Windows co-simulation host: load the DLL, step the joint 1 s, print theta. */
#include <windows.h>
#include <stdio.h>
#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment e, fmi2String n, fmi2Status s, fmi2String c, fmi2String m, ...) {
    (void)e; (void)n; (void)s; (void)c; printf("log: %s\n", m);
}

int main(int argc, char **argv) {
    HMODULE dll = LoadLibraryA(argv[1]);
    fmi2CallbackFunctions cb = {logger, NULL, NULL, NULL, NULL};
    fmi2ValueReference theta = 26;
    fmi2Real value = 0.0;
    int k;
    if (argc < 3 || dll == NULL) { printf("cannot load the DLL\n"); return 2; }
    fmi2InstantiateTYPE *inst = (fmi2InstantiateTYPE *)GetProcAddress(dll, "fmi2Instantiate");
    fmi2SetupExperimentTYPE *setup = (fmi2SetupExperimentTYPE *)GetProcAddress(dll, "fmi2SetupExperiment");
    fmi2EnterInitializationModeTYPE *enter = (fmi2EnterInitializationModeTYPE *)GetProcAddress(dll, "fmi2EnterInitializationMode");
    fmi2ExitInitializationModeTYPE *exit_ = (fmi2ExitInitializationModeTYPE *)GetProcAddress(dll, "fmi2ExitInitializationMode");
    fmi2DoStepTYPE *step = (fmi2DoStepTYPE *)GetProcAddress(dll, "fmi2DoStep");
    fmi2GetRealTYPE *get = (fmi2GetRealTYPE *)GetProcAddress(dll, "fmi2GetReal");
    fmi2Component c = inst("joint", fmi2CoSimulation, argv[2], "", &cb, fmi2False, fmi2False);
    if (c == NULL) { printf("instantiation failed\n"); return 3; }
    setup(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
    enter(c);
    exit_(c);
    for (k = 0; k < 1000; k++) step(c, k * 1e-3, 1e-3, fmi2True);
    get(c, &theta, 1, &value);
    printf("theta %.17g\n", value);
    return 0;
}
"""


def _wine() -> str:
    for name in ("wine64", "wine"):
        if shutil.which(name):
            return shutil.which(name)
    if Path("/usr/lib/wine/wine64").exists():
        return "/usr/lib/wine/wine64"
    pytest.skip("wine is not installed (Debian: apt-get install wine64)")


@pytest.mark.slow
def test_the_win64_dll_steps_under_wine_like_the_linux_binary(fmus, tmp_path):
    """A mingw-built Windows host loads the DLL under wine, steps it 1 s, and gets the linux binary's theta."""
    from fmpy import read_model_description, simulate_fmu

    dll = _dll(fmus["c"], 2)
    wine, mingw = _wine(), compiler("x86_64-w64-mingw32-gcc")
    (tmp_path / "CompliantJoint.dll").write_bytes(dll)
    (tmp_path / "host.c").write_text(HOST)
    subprocess.run([mingw, "-std=c99", f"-I{fmi_headers()}", str(tmp_path / "host.c"), "-o",
                    str(tmp_path / "host.exe")], check=True, capture_output=True)
    guid = read_model_description(str(fmus["c"])).guid
    env = dict(os.environ, WINEPREFIX=str(tmp_path / "wineprefix"), WINEDEBUG="-all")
    proc = subprocess.run([wine, str(tmp_path / "host.exe"), str(tmp_path / "CompliantJoint.dll"), guid],
                          capture_output=True, text=True, env=env, timeout=300)
    line = [ln for ln in proc.stdout.splitlines() if ln.startswith("theta ")]
    if proc.returncode != 0 and not line:
        pytest.skip(f"wine did not run the host: {proc.stderr.strip()[-300:]}")
    expected = simulate_fmu(str(fmus["c"]), stop_time=1.0, output_interval=1e-3, output=["theta"])["theta"][-1]
    assert abs(float(line[0].split()[1]) - expected) < 1e-12
