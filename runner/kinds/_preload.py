"""Imported by the runner's forkserver (``runner.execution.local_pool.forkserver_context``), from which the
local executor's pools and the runner's Dask LocalCluster fork their workers: every kind module,
and what it imports (scipy, numba), is loaded once in the server, so each worker starts ready
instead of paying ~2 s of imports for every pool, i.e. for every study of a ``cjoint run``. numba kernels are not run here: running one would start
its thread pool in the server, and forked children must not inherit threads. numba's CPU target is
initialised here, though (``fmu_src.model.compiled.ready_target``): the ~0.4 s that a process's first compiled call spends there,
before any kernel loads from the disk cache (~15 ms each), is then paid once, not by every worker.

The kind modules import their integrators inside the functions that compute (so that ``cjoint validate``
and ``schema`` never load numba or scipy.integrate); those imports are read from the modules' source
here, so that a kind's new compute import is preloaded without a list to keep."""

from __future__ import annotations

import ast
import importlib
import importlib.util
import pkgutil
from pathlib import Path

from .. import kinds as _kinds


def compute_imports() -> list[str]:
    """Every module the modules of runner.kinds import anywhere in their source, by absolute name
    (``from X import y`` gives X.y when y is a module, else X)."""
    names: set[str] = set()
    for info in pkgutil.iter_modules(_kinds.__path__):
        source = Path(_kinds.__path__[0], f"{info.name}.py")
        for node in ast.walk(ast.parse(source.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                names.update(alias.name for alias in node.names)
            elif isinstance(node, ast.ImportFrom) and node.module != "__future__":
                base = importlib.util.resolve_name("." * node.level + (node.module or ""), _kinds.__name__)
                for alias in node.names:
                    sub = f"{base}.{alias.name}"
                    names.add(sub if importlib.util.find_spec(base).submodule_search_locations is not None
                              and importlib.util.find_spec(sub) is not None else base)
    return sorted(names)


_kinds.load_kinds()
for _name in compute_imports():
    importlib.import_module(_name)
from fmu_src.model.compiled import ready_target  # noqa: E402

ready_target()
