"""The self-contained C FMU: sources plus a binary compiled with the system C compiler."""

from __future__ import annotations

import subprocess
import tempfile
from pathlib import Path

from fmu_src.fmu import interface

from .common import C_DIR, C_HEADERS, C_SOURCES, CFLAGS, FmuBuildError, fmi_headers, package_version, write_zip


def c_model_description(model_identifier: str = "CompliantJoint") -> bytes:
    return interface.model_description(
        model_identifier,
        description="Pendulum on a compliant joint (C, fixed-step RK4 inside); inputs zero-order held",
        generation_tool=f"compliant-joint {package_version()} (fmu_src.build)",
        version=package_version(),
        cosimulation={
            "needsExecutionTool": "false", "canHandleVariableCommunicationStepSize": "true",
            "canInterpolateInputs": "false", "maxOutputDerivativeOrder": "0",
            "canRunAsynchronuously": "false", "canBeInstantiatedOnlyOncePerProcess": "false",
            "canNotUseMemoryManagementFunctions": "true", "canGetAndSetFMUstate": "true",
            "canSerializeFMUstate": "true", "providesDirectionalDerivative": "false",
        },
        source_files=list(C_SOURCES),
    )


def build_c_fmu(out_dir: Path, c_compiler: str, model_identifier: str = "CompliantJoint",
                empty_step: bool = False) -> Path:
    """Compile and pack the C FMU; ``empty_step`` builds the do-nothing-step benchmark baseline."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    sources = {name: (C_DIR / name).read_bytes() for name in C_SOURCES + C_HEADERS}
    sources["cj_interface.h"] = interface.c_header(model_identifier).encode()
    with tempfile.TemporaryDirectory(prefix="cjoint_cfmu_") as tmp:
        src = Path(tmp) / "sources"
        src.mkdir()
        for name, data in sources.items():
            (src / name).write_bytes(data)
        binary = Path(tmp) / f"{model_identifier}.so"
        cmd = [c_compiler, *CFLAGS, f"-I{fmi_headers()}", f"-I{src}",
               *(["-DCJ_EMPTY_STEP"] if empty_step else []),
               *[str(src / n) for n in C_SOURCES], "-o", str(binary), "-lm"]
        proc = subprocess.run(cmd, capture_output=True, text=True, cwd=tmp)
        if proc.returncode != 0:
            raise FmuBuildError(f"C compiler failed ({' '.join(cmd)}):\n{proc.stderr}")
        entries = {f"sources/{name}": data for name, data in sources.items()}
        entries[f"binaries/linux64/{model_identifier}.so"] = binary.read_bytes()
    entries["modelDescription.xml"] = c_model_description(model_identifier)
    dest = out_dir / f"{model_identifier}.fmu"
    write_zip(dest, entries)
    return dest
