"""Build the joint FMUs (``cjoint fmu build``): the C FMUs (FMI 2.0 and 3.0) and the pythonfmu FMU of one interface.

``common`` holds what the builds share, ``model_description`` and ``documentation`` write
the generated files, ``c_fmu`` and ``python_fmu`` do one build each.
"""

from __future__ import annotations

import sys
from pathlib import Path

from .c_fmu import build_c_fmu, c_model_description
from .documentation import ensure_documentation
from .common import FmuBuildError, find_c_compiler, package_version, slave_module_name, source_hash
from .python_fmu import build_py_fmu, py_model_description

__all__ = ["FmuBuildError", "build_c_fmu", "build_fmus", "build_py_fmu", "c_model_description", "find_c_compiler",
           "package_version", "py_model_description", "slave_module_name", "source_hash"]


def build_fmus(out_dir: Path, c_compiler: str | None = None, windows_compiler: str | None = None) -> dict[str, Path]:
    """Build the FMUs into ``out_dir``: {"py": path, "c": FMI 2.0 C FMU, "c3": FMI 3.0 C FMU}.

    Without a C compiler only "py"; without mingw-w64 the C FMUs have no win64 binary (said on stderr).
    """
    out = {"py": build_py_fmu(out_dir)}
    ensure_documentation(out["py"])
    cc = find_c_compiler(c_compiler)
    if cc is None:
        print(f"no C compiler found ({c_compiler or 'cc, gcc, clang'}): CompliantJoint.fmu and "
              "CompliantJoint3.fmu not built", file=sys.stderr)
    else:
        out["c"] = build_c_fmu(out_dir, cc, windows_compiler=windows_compiler)
        out["c3"] = build_c_fmu(out_dir, cc, fmi_version=3, windows_compiler=windows_compiler)
        from .ssp import build_ssp  # SeriesElasticJoint.ssp: the SEA as two instances of the C FMU

        out["ssp"] = build_ssp(out_dir, out["c"])
    return out
