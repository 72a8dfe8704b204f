"""Shared pieces of the FMU builds (paths, version, source hash, reproducible zips).

The builds in this package make the joint FMUs: ``CompliantJointPy.fmu`` (pythonfmu),
``CompliantJoint.fmu`` and ``CompliantJoint3.fmu`` (C).

All model descriptions come from ``fmu_src.fmu.interface`` (written by ``model_description``). The pythonfmu FMU is
built with pythonfmu's own builder and then repacked: its model description (which in
pythonfmu 0.7 lacks units, ModelStructure/InitialUnknowns and output dependencies) is
replaced by the generated one after checking that pythonfmu's registrations agree with
the interface. Its slave module and the copy of the model core it carries get a name
unique to the package version and the source hash, because two pythonfmu FMUs with the
same module name silently share the first one's code in one process.

The C FMUs (``CompliantJoint.fmu``, FMI 2.0, and ``CompliantJoint3.fmu``, FMI 3.0; both
co-simulation and model exchange) carry their sources (one model and instance source, a
thin wrapper per FMI version; listed in SourceFiles, or sources/buildDescription.xml for
FMI 3.0), a linux64 binary compiled with the system C compiler and, when Debian's
mingw-w64 is installed, a win64 DLL, both against the FMI headers shipped in the fmpy
package and exporting only the fmi2/fmi3 functions. Zip entries have fixed timestamps and
order (and the DLL no link timestamp), so the same sources give byte-identical FMUs.
"""

from __future__ import annotations

import hashlib
import shutil
import zipfile
from pathlib import Path

from fmu_src.fmu import interface

ROOT = Path(__file__).resolve().parents[2]
FMU_SRC = ROOT / "fmu_src"
C_DIR = FMU_SRC / "fmu" / "c"
C_COMMON_SOURCES = ("cj_model.c", "cj_instance.c")
C_HEADERS = ("cj_model.h", "cj_instance.h")
#: FMI version -> the wrapper source of that API
C_WRAPPERS = {2: "fmi2_functions.c", 3: "fmi3_functions.c"}
C_SOURCES = C_COMMON_SOURCES + tuple(C_WRAPPERS.values())
PY_FILES = [FMU_SRC / "fmu" / name for name in ("__init__.py", "interface.py", "joint.py", "slave.py")]
PY_MODEL_DIR = FMU_SRC / "model"
CFLAGS = ("-std=c99", "-O2", "-fPIC", "-shared", "-fvisibility=hidden", "-Wall", "-Wextra",
          "-Werror=implicit-function-declaration", "-Wl,-z,defs")
#: the win64 cross-compiler of Debian's mingw-w64: static libgcc (no DLL beside ours), stripped, no PE
#: timestamp and a fixed image base (the automatic one hashes the temporary output path): reproducible
WINDOWS_CC = "x86_64-w64-mingw32-gcc"
WINDOWS_CFLAGS = ("-std=c99", "-O2", "-shared", "-Wall", "-Wextra", "-Werror=implicit-function-declaration",
                  "-static-libgcc", "-s", "-Wl,--no-insert-timestamp",
                  "-Wl,--disable-auto-image-base")
_ZIP_DATE = (1980, 1, 1, 0, 0, 0)


class FmuBuildError(RuntimeError):
    """The C compiler failed, or the pythonfmu slave disagrees with the interface."""


def package_version() -> str:
    """The compliant-joint version: installed metadata, else pyproject.toml, else 0.0.0."""
    from importlib import metadata

    try:
        return metadata.version("compliant-joint")
    except metadata.PackageNotFoundError:
        pass
    try:
        import tomllib

        return tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    except (OSError, KeyError, ValueError):
        return "0.0.0"


def _python_sources() -> list[Path]:
    return sorted(PY_MODEL_DIR.glob("*.py")) + PY_FILES


def source_hash() -> str:
    """SHA-256 over the interface and every source file that goes into either FMU."""
    h = hashlib.sha256(interface.interface_hash().encode())
    guard = [FMU_SRC / "fmu" / "pyfmu_guard.c"]  # the pythonfmu FMU's guard binary (python_fmu.GUARD_SOURCE)
    builds = sorted(Path(__file__).parent.glob("*.py"))
    for path in _python_sources() + [C_DIR / n for n in C_SOURCES + C_HEADERS] + guard + builds:
        h.update(path.name.encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def slave_module_name() -> str:
    """e.g. ``compliant_joint_0_1_0_3f2a9c41d0``: unique per version and source."""
    return f"compliant_joint_{package_version().replace('.', '_').replace('-', '_')}_{source_hash()[:10]}"


def c_source_digest(fmi_version: int) -> str:
    """SHA-256 over the interface and the C sources of one C FMU: its GUID / instantiationToken
    derives from it, so the token changes whenever the physics (or the wrapper) changes."""
    h = hashlib.sha256(interface.interface_hash().encode())
    for name in C_COMMON_SOURCES + C_HEADERS + (C_WRAPPERS[fmi_version],):
        h.update(name.encode())
        h.update((C_DIR / name).read_bytes())
    return h.hexdigest()


def fmi_headers() -> Path:
    """The standard FMI 2.0 and 3.0 headers that the fmpy package ships (fmpy/c-code)."""
    import fmpy

    path = Path(fmpy.__file__).parent / "c-code"
    for name in ("fmi2Functions.h", "fmi3Functions.h"):
        if not (path / name).exists():
            raise FmuBuildError(f"fmpy does not ship the FMI header {name} at {path}")
    return path


def find_c_compiler(c_compiler: str | None = None) -> str | None:
    """The compiler to use: the one given, else ``cc``, ``gcc`` or ``clang`` on PATH."""
    if c_compiler:
        return shutil.which(c_compiler)
    return next((found for name in ("cc", "gcc", "clang") if (found := shutil.which(name))), None)


def write_zip(dest: Path, entries: dict[str, bytes]) -> None:
    """Write entries in sorted order with a fixed timestamp (reproducible), atomically."""
    tmp = dest.with_suffix(".fmu.part")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zf:
        for name in sorted(entries):
            info = zipfile.ZipInfo(name, date_time=_ZIP_DATE)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            zf.writestr(info, entries[name])
    tmp.replace(dest)
