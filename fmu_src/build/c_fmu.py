"""The self-contained C FMUs: sources plus binaries (linux64 from the system C compiler, win64 from mingw-w64).

``CompliantJoint.fmu`` is FMI 2.0 and ``CompliantJoint3.fmu`` FMI 3.0, both co-simulation
and model exchange in one binary, from the same model and instance sources
(``fmu_src/fmu/c``) with a thin wrapper per FMI version.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from . import model_description as md
from .common import (C_COMMON_SOURCES, C_DIR, C_HEADERS, C_WRAPPERS, CFLAGS, WINDOWS_CC, WINDOWS_CFLAGS,
                     FmuBuildError, c_source_digest, fmi_headers, package_version, write_zip)
from .documentation import documentation_html

MODEL_IDENTIFIERS = {2: "CompliantJoint", 3: "CompliantJoint3"}
#: binaries/<platform>/ per FMI version: (linux, windows)
PLATFORMS = {2: ("linux64", "win64"), 3: ("x86_64-linux", "x86_64-windows")}
_DESCRIPTION = "Pendulum on a compliant joint (C; fixed-step RK4 inside in co-simulation); inputs zero-order held"
_CS_FLAGS_2 = {
    "needsExecutionTool": "false", "canHandleVariableCommunicationStepSize": "true",
    "canInterpolateInputs": "false", "maxOutputDerivativeOrder": "0",
    "canRunAsynchronuously": "false", "canBeInstantiatedOnlyOncePerProcess": "false",
    "canNotUseMemoryManagementFunctions": "true", "canGetAndSetFMUstate": "true",
    "canSerializeFMUstate": "true", "providesDirectionalDerivative": "false",
}
_ME_FLAGS_2 = {
    "needsExecutionTool": "false", "completedIntegratorStepNotNeeded": "true",
    "canBeInstantiatedOnlyOncePerProcess": "false", "canNotUseMemoryManagementFunctions": "true",
    "canGetAndSetFMUstate": "true", "canSerializeFMUstate": "true", "providesDirectionalDerivative": "false",
}
_CS_FLAGS_3 = {
    "canGetAndSetFMUState": "true", "canSerializeFMUState": "true", "canHandleVariableCommunicationStepSize": "true",
    "hasEventMode": "false", "providesIntermediateUpdate": "false", "canReturnEarlyAfterIntermediateUpdate": "false",
}
_ME_FLAGS_3 = {"canGetAndSetFMUState": "true", "canSerializeFMUState": "true", "needsCompletedIntegratorStep": "false"}


def c_sources(fmi_version: int) -> list[str]:
    """The .c files of the FMU of ``fmi_version``, in compile order."""
    return [*C_COMMON_SOURCES, C_WRAPPERS[fmi_version]]


def c_model_description(model_identifier: str = "CompliantJoint", fmi_version: int = 2) -> bytes:
    generation_tool = f"compliant-joint {package_version()} (fmu_src.build)"
    digest = c_source_digest(fmi_version)
    if fmi_version == 3:
        return md.fmi3(model_identifier, description=_DESCRIPTION, generation_tool=generation_tool,
                       version=package_version(), cosimulation=_CS_FLAGS_3, model_exchange=_ME_FLAGS_3,
                       guid_digest=digest)
    return md.fmi2(model_identifier, description=_DESCRIPTION, generation_tool=generation_tool,
                   version=package_version(), cosimulation=_CS_FLAGS_2, model_exchange=_ME_FLAGS_2,
                   source_files=c_sources(2), guid_digest=digest)


def _compile(cmd: list[str], cwd: str) -> None:
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd)
    if proc.returncode != 0:
        raise FmuBuildError(f"C compiler failed ({' '.join(cmd)}):\n{proc.stderr}")


def find_windows_compiler(windows_compiler: str | None = None) -> str | None:
    """mingw-w64's cross-compiler (``windows_compiler`` or x86_64-w64-mingw32-gcc on PATH), or None."""
    return shutil.which(windows_compiler or WINDOWS_CC)


def build_c_fmu(out_dir: Path, c_compiler: str, model_identifier: str | None = None, empty_step: bool = False,
                fmi_version: int = 2, windows_compiler: str | None = None, windows: bool = True) -> Path:
    """Compile and pack one C FMU; ``empty_step`` builds the do-nothing-step benchmark baseline.

    With ``windows`` (the default) the win64 DLL is cross-built when mingw-w64 is found, else
    the build says so on stderr and packs the linux64 binary only.
    """
    model_identifier = model_identifier or MODEL_IDENTIFIERS[fmi_version]
    linux, win = PLATFORMS[fmi_version]
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    names = c_sources(fmi_version)
    sources = {name: (C_DIR / name).read_bytes() for name in [*names, *C_HEADERS]}
    sources["cj_interface.h"] = md.c_header(model_identifier, c_source_digest(fmi_version)).encode()
    defines = ["-DCJ_EMPTY_STEP"] if empty_step else []
    entries: dict[str, bytes] = {}
    with tempfile.TemporaryDirectory(prefix="cjoint_cfmu_") as tmp:
        src = Path(tmp) / "sources"
        src.mkdir()
        for name, data in sources.items():
            (src / name).write_bytes(data)
        includes = [f"-I{fmi_headers()}", f"-I{src}"]
        files = [str(src / n) for n in names]
        binary = Path(tmp) / f"{model_identifier}.so"
        _compile([c_compiler, *CFLAGS, *includes, *defines, *files, "-o", str(binary), "-lm"], tmp)
        entries[f"binaries/{linux}/{model_identifier}.so"] = binary.read_bytes()
        mingw = find_windows_compiler(windows_compiler) if windows else None
        if mingw is not None:
            dll = Path(tmp) / f"{model_identifier}.dll"
            _compile([mingw, *WINDOWS_CFLAGS, *includes, *defines, *files, "-o", str(dll), "-lm"], tmp)
            entries[f"binaries/{win}/{model_identifier}.dll"] = dll.read_bytes()
        elif windows:
            print(f"{windows_compiler or WINDOWS_CC} not found (Debian: apt-get install mingw-w64): "
                  f"{model_identifier}.fmu has no {win} binary", file=sys.stderr)
    entries.update({f"sources/{name}": data for name, data in sources.items()})
    if fmi_version == 3:
        entries["sources/buildDescription.xml"] = md.build_description(model_identifier, names)
    description = c_model_description(model_identifier, fmi_version)
    entries["modelDescription.xml"] = description
    entries["documentation/index.html"] = documentation_html(description, sorted(entries))
    dest = out_dir / f"{model_identifier}.fmu"
    write_zip(dest, entries)
    return dest
