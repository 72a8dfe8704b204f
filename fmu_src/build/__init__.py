"""Build the joint FMUs (``cjoint fmu build``): the C FMU and the pythonfmu FMU of one interface.

``common`` holds what both builds share, ``c_fmu`` and ``python_fmu`` one build each.
"""

from __future__ import annotations

import sys
from pathlib import Path

from .c_fmu import build_c_fmu, c_model_description
from .common import FmuBuildError, find_c_compiler, package_version, slave_module_name, source_hash
from .python_fmu import build_py_fmu, py_model_description

__all__ = ["FmuBuildError", "build_c_fmu", "build_fmus", "build_py_fmu", "c_model_description", "find_c_compiler",
           "package_version", "py_model_description", "slave_module_name", "source_hash"]


def build_fmus(out_dir: Path, c_compiler: str | None = None) -> dict[str, Path]:
    """Build both FMUs into ``out_dir``; {"py": path, "c": path}. Without a C compiler only "py"."""
    out = {"py": build_py_fmu(out_dir)}
    cc = find_c_compiler(c_compiler)
    if cc is None:
        print(f"no C compiler found ({c_compiler or 'cc, gcc, clang'}): CompliantJoint.fmu not built",
              file=sys.stderr)
    else:
        out["c"] = build_c_fmu(out_dir, cc)
        from .ssp import build_ssp  # SeriesElasticJoint.ssp: the SEA as two instances of the C FMU

        out["ssp"] = build_ssp(out_dir, out["c"])
    return out
