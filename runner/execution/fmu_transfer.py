"""FMUs travel to the Dask workers: a worker that never built an FMU runs the client's.

The ``fmu`` and ``fmu_py`` backends take their default FMUs from a cache folder
(``runner.backends.fmu.cache_dir()``), building them there on first use. A worker on
another machine has no such build (and maybe no C compiler), and one with its own build
might run other bytes than those whose SHA-256 the client records in provenance. So the
client ships its FMU files once per run as a Dask worker plugin: each worker (also one that
joins later) writes them into a worker-local cache folder keyed by their SHA-256 and
points the backend's cache there (``$CJOINT_FMU_CACHE`` of the worker process), so every
worker runs exactly the client's FMUs. The bytes go through the scheduler once per worker,
not once per case.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path
from typing import Any

from distributed.diagnostics.plugin import WorkerPlugin

from .tasks import CaseTask

FMU_BACKENDS = {"fmu": "c", "fmu_py": "py"}  # backend name -> FMU kind of runner.backends.fmu
_BASE_CACHE: list[Path] = []  # the worker's own cache root, before the first upload redirected it


def _backends_in(value: Any) -> set[str]:
    """Every ``backend`` value in a case's JSON (kinds keep it under simulation.backend or elsewhere)."""
    found: set[str] = set()
    if isinstance(value, dict):
        for key, item in value.items():
            if key == "backend" and isinstance(item, str):
                found.add(item)
            else:
                found |= _backends_in(item)
    elif isinstance(value, list):
        for item in value:
            found |= _backends_in(item)
    return found


def fmus_needed(tasks: list[CaseTask]) -> set[str]:
    """The FMU kinds ("c", "py") the tasks run on: the run's --backend, else the cases' own."""
    names: set[str] = set()
    for task in tasks:
        names |= {task.backend} if task.backend else _backends_in(task.case)
    return {FMU_BACKENDS[n] for n in names if n in FMU_BACKENDS}


def client_fmus(kinds: set[str]) -> dict[str, bytes]:
    """The client's default FMU files (built here if missing), by file name.

    Every FMU of the client's cache folder goes, not only those asked for: the backend
    treats the folder as one build and would otherwise build the missing one."""
    from ..backends.fmu import FMU_FILES, default_fmu

    folder = {default_fmu(kind).parent for kind in sorted(kinds)}.pop()
    return {name: (folder / name).read_bytes() for name in FMU_FILES.values() if (folder / name).exists()}


def digest_of(files: dict[str, bytes]) -> str:
    h = hashlib.sha256()
    for name in sorted(files):
        h.update(name.encode() + b"\0" + hashlib.sha256(files[name]).digest())
    return h.hexdigest()


def install(files: dict[str, bytes], digest: str) -> Path:
    """On a worker: publish the files as the backend's default FMUs, in a cache folder of this
    worker keyed by ``digest``; returns that folder. Idempotent (atomic publication)."""
    from ..backends import fmu

    if not _BASE_CACHE:
        _BASE_CACHE.append(fmu.cache_root())
    os.environ["CJOINT_FMU_CACHE"] = str(_BASE_CACHE[0] / "uploaded" / digest[:24])
    final = fmu.cache_dir()
    if not all((final / name).exists() for name in files):
        fmu._publish(final, lambda stage: [(stage / name).write_bytes(data) for name, data in files.items()])
    return final


class FmuUpload(WorkerPlugin):
    """Worker plugin carrying the client's FMU files (see the module docstring)."""

    def __init__(self, files: dict[str, bytes]):
        self.files = files
        self.digest = digest_of(files)
        self.name = f"cjoint-fmu-{self.digest[:16]}"

    def setup(self, worker) -> None:
        install(self.files, self.digest)


def upload_fmus(client, tasks: list[CaseTask]) -> dict[str, str]:
    """Ship the FMUs the tasks need to every worker, once; returns their SHA-256 by file name
    (empty when no task runs on an FMU)."""
    kinds = fmus_needed(tasks)
    if not kinds:
        return {}
    files = client_fmus(kinds)
    client.register_plugin(FmuUpload(files))
    return {name: hashlib.sha256(data).hexdigest() for name, data in files.items()}
