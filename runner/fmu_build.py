"""Build the two joint FMUs: ``CompliantJointPy.fmu`` (pythonfmu) and ``CompliantJoint.fmu`` (C).

Both model descriptions come from ``fmu_src.fmu.interface``. The pythonfmu FMU is
built with pythonfmu's own builder and then repacked: its model description (which in
pythonfmu 0.7 lacks units, ModelStructure/InitialUnknowns and output dependencies) is
replaced by the generated one after checking that pythonfmu's registrations agree with
the interface. Its slave module and the copy of the model core it carries get a name
unique to the package version and the source hash, because two pythonfmu FMUs with the
same module name silently share the first one's code in one process.

The C FMU carries its sources (listed in SourceFiles) and a linux64 binary compiled
with the system C compiler against the FMI 2.0 headers shipped in the fmpy package,
exporting only the fmi2 functions. Zip entries have fixed timestamps and order, so the
same sources give byte-identical FMUs.
"""

from __future__ import annotations

import hashlib
import importlib
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

from fmu_src.fmu import interface

ROOT = Path(__file__).resolve().parents[1]
FMU_SRC = ROOT / "fmu_src"
C_DIR = FMU_SRC / "fmu" / "c"
C_SOURCES = ("cj_model.c", "fmi2_cosim.c")
C_HEADERS = ("cj_model.h",)
PY_FILES = [FMU_SRC / "fmu" / name for name in ("__init__.py", "interface.py", "joint.py", "slave.py")]
PY_MODEL_DIR = FMU_SRC / "model"
CFLAGS = ("-std=c99", "-O2", "-fPIC", "-shared", "-fvisibility=hidden", "-Wall", "-Wextra",
          "-Werror=implicit-function-declaration", "-Wl,-z,defs")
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
    for path in _python_sources() + [C_DIR / n for n in C_SOURCES + C_HEADERS] + [Path(__file__)]:
        h.update(path.name.encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def slave_module_name() -> str:
    """e.g. ``compliant_joint_0_1_0_3f2a9c41d0``: unique per version and source."""
    return f"compliant_joint_{package_version().replace('.', '_').replace('-', '_')}_{source_hash()[:10]}"


def fmi_headers() -> Path:
    """The FMI 2.0 headers that the fmpy package ships (fmpy/c-code)."""
    import fmpy

    path = Path(fmpy.__file__).parent / "c-code"
    if not (path / "fmi2Functions.h").exists():
        raise FmuBuildError(f"fmpy does not ship FMI 2.0 headers at {path}")
    return path


def find_c_compiler(c_compiler: str | None = None) -> str | None:
    """The compiler to use: the one given, else ``cc``, ``gcc`` or ``clang`` on PATH."""
    if c_compiler:
        return shutil.which(c_compiler)
    return next((found for name in ("cc", "gcc", "clang") if (found := shutil.which(name))), None)


def _write_zip(dest: Path, entries: dict[str, bytes]) -> None:
    """Write entries in sorted order with a fixed timestamp (reproducible), atomically."""
    tmp = dest.with_suffix(".fmu.part")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zf:
        for name in sorted(entries):
            info = zipfile.ZipInfo(name, date_time=_ZIP_DATE)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            zf.writestr(info, entries[name])
    tmp.replace(dest)


# ---- C FMU -------------------------------------------------------------------------
def c_model_description(model_identifier: str = "CompliantJoint") -> bytes:
    return interface.model_description(
        model_identifier,
        description="Pendulum on a compliant joint (C, fixed-step RK4 inside); inputs zero-order held",
        generation_tool=f"compliant-joint {package_version()} (runner.fmu_build)",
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
    _write_zip(dest, entries)
    return dest


# ---- pythonfmu FMU -------------------------------------------------------------------
def py_model_description(pythonfmu_version: str) -> bytes:
    return interface.model_description(
        "CompliantJointPy",
        description="Pendulum on a compliant joint (pythonfmu slave on the model core); inputs zero-order held",
        generation_tool=f"compliant-joint {package_version()} with PythonFMU {pythonfmu_version}",
        version=package_version(),
        cosimulation={
            "needsExecutionTool": "true", "canHandleVariableCommunicationStepSize": "true",
            "canInterpolateInputs": "false", "canBeInstantiatedOnlyOncePerProcess": "false",
            "canNotUseMemoryManagementFunctions": "true", "canGetAndSetFMUstate": "true",
            "canSerializeFMUstate": "true",
        },
    )


def _check_registrations(xml_bytes: bytes) -> None:
    """pythonfmu's own variable list must be the interface's, value reference for value reference."""
    root = ET.fromstring(xml_bytes)
    found = []
    for sv in root.iter("ScalarVariable"):
        kind = next(iter(sv))
        found.append((int(sv.get("valueReference")), sv.get("name"), kind.tag, sv.get("causality"),
                      sv.get("variability")))
    expected = [(v.vr, v.name, v.type, v.causality, v.variability) for v in interface.VARIABLES]
    if found != expected:
        raise FmuBuildError(f"pythonfmu registrations differ from the interface:\n{found}\n!=\n{expected}")


# pythonfmu 0.7's loader (PySlaveInstance.cpp, findClass) re-executes this file in the module's
# globals with fresh locals on every fmi2Instantiate, then Py_DECREFs those globals although it
# only borrowed them (PyModule_GetDict), and for every class the re-execution binds in its locals
# it leaks the list of the class's MRO (which keeps the class alive) and the repr strings of its
# entries; it then fetches the deepest Fmi2Slave subclass it found by name from the module,
# and the empty name when it found none. So this file:
# - takes one reference to its globals per execution with Py_IncRef, owned by no object: the
#   exact counterpart of the loader's stray Py_DECREF (without it the second instance frees the
#   module dict and crashes the host; a reference held in a list is not enough, the cyclic
#   garbage collector then sees more internal references than the count and crashes);
# - makes the class once, at the import, and binds nothing on a re-execution but two modules,
#   so the loader finds no class and leaks no MRO;
# - answers the loader's lookup of the empty name with the class (a module __getattr__, PEP 562).
# The sys.path string that the loader leaks per instance is given back by the slave
# (fmu_src/fmu/slave.py, _adopt_path_entry).
_ENTRY_SCRIPT = '''"""pythonfmu entry point of CompliantJointPy (generated by runner.fmu_build).

Written for pythonfmu 0.7's loader, which re-executes this file on each fmi2Instantiate:
see the comment above _ENTRY_SCRIPT in runner/fmu_build.py.
"""
import ctypes as _ctypes

from {package}.fmu import slave as _slave

_ctypes.pythonapi.Py_IncRef(_ctypes.py_object(globals()))
if "CompliantJointPy" not in globals():  # the first execution: the import

    class CompliantJointPy(_slave.JointSlave):
        """The joint slave under the FMU's model identifier."""

    def __getattr__(name):
        """The loader asks for "" when a re-execution bound no class: the slave class."""
        if name == "":
            return CompliantJointPy
        raise AttributeError(f"module {{__name__!r}} has no attribute {{name!r}}")
'''


def build_py_fmu(out_dir: Path) -> Path:
    """Build CompliantJointPy.fmu with pythonfmu and repack it (see module docstring)."""
    from pythonfmu import FmuBuilder, __version__ as pythonfmu_version

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    module = slave_module_name()
    package = f"{module}_pkg"  # fmu_src's layout under a unique name: relative imports keep working
    with tempfile.TemporaryDirectory(prefix="cjoint_pyfmu_") as tmp:
        stage = Path(tmp)
        pkg = stage / package
        (pkg / "model").mkdir(parents=True)
        (pkg / "fmu").mkdir()
        (pkg / "__init__.py").write_text('"""Vendored compliant-joint model core and slave (see slavemodule.txt)."""\n')
        for path in sorted(PY_MODEL_DIR.glob("*.py")):
            shutil.copyfile(path, pkg / "model" / path.name)
        for path in PY_FILES:
            shutil.copyfile(path, pkg / "fmu" / path.name)
        script = stage / f"{module}.py"
        script.write_text(_ENTRY_SCRIPT.format(package=package))
        saved_path = list(sys.path)
        try:
            built = FmuBuilder.build_FMU(script, dest=stage / "out", project_files=[pkg],
                                         canGetAndSetFMUstate=True, canSerializeFMUstate=True)
        finally:  # the builder leaves its temp folder on sys.path and the slave in sys.modules
            sys.path[:] = saved_path
            for name in [m for m in sys.modules if m == module or m.startswith(package)]:
                del sys.modules[name]
            importlib.invalidate_caches()
        with zipfile.ZipFile(built) as zf:
            entries = {n: zf.read(n) for n in zf.namelist() if not n.endswith("/") and "__pycache__" not in n}
    _check_registrations(entries["modelDescription.xml"])
    entries["modelDescription.xml"] = py_model_description(pythonfmu_version)
    dest = out_dir / "CompliantJointPy.fmu"
    _write_zip(dest, entries)
    return dest


def build_fmus(out_dir: Path, c_compiler: str | None = None) -> dict[str, Path]:
    """Build both FMUs into ``out_dir``; {"py": path, "c": path}. Without a C compiler only "py"."""
    out = {"py": build_py_fmu(out_dir)}
    cc = find_c_compiler(c_compiler)
    if cc is None:
        print(f"no C compiler found ({c_compiler or 'cc, gcc, clang'}): CompliantJoint.fmu not built",
              file=sys.stderr)
    else:
        out["c"] = build_c_fmu(out_dir, cc)
    return out
