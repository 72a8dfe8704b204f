"""Where a result came from: study file hash, git commit, package versions, code checksum."""

from __future__ import annotations

import hashlib
import platform
import subprocess
import sys
from datetime import datetime, timezone
from functools import lru_cache
from importlib import metadata
from pathlib import Path
from typing import Any

PACKAGES = ("compliant-joint", "numpy", "scipy", "pandas", "pyarrow", "matplotlib", "pydantic", "pint",
            "pyyaml", "fmpy", "pythonfmu", "dask", "distributed")

from .paths import ROOT  # noqa: E402  (re-exported)


def now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


def file_sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


# The code that computes a case: the model core, the FMU sources, the backends, the study kinds and the
# analysis numerics. Not the plotting layer, the reports, the comparison or the runner around them: a change
# there alters no number in a case file, so it must not rerun cached cases (tests/test_case_key_scope.py).
CASE_CODE = ("fmu_src/model", "fmu_src/fmu", "runner/backends", "runner/kinds", "runner/analysis")


@lru_cache(maxsize=1)
def code_checksum() -> str:
    """Hash of the code in CASE_CODE; part of every case key, so a change of that code reruns cases."""
    h = hashlib.sha256()
    for folder in CASE_CODE:
        for path in sorted(p for p in (ROOT / folder).rglob("*") if p.suffix in (".py", ".c", ".h")):
            h.update(path.relative_to(ROOT).as_posix().encode())
            h.update(path.read_bytes())
    return h.hexdigest()[:16]


@lru_cache(maxsize=1)
def git_commit() -> str | None:
    try:
        out = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=5)
        if out.returncode != 0:
            return None
        dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=5).stdout.strip()
        return out.stdout.strip() + ("+dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return None


def versions() -> dict[str, str]:
    return dict(_versions())


@lru_cache(maxsize=1)
def _versions() -> tuple[tuple[str, str], ...]:
    """Read once per process: each lookup parses a package's metadata (5 s for the 41 studies of a run)."""
    out = []
    for name in PACKAGES:
        try:
            out.append((name, metadata.version(name)))
        except metadata.PackageNotFoundError:
            continue
    return tuple(out)


def fmu_provenance(cases_by_backend: dict[str, list[int]]) -> dict[str, Any]:
    """The FMUs a study ran on (a result names the FMU it came from): per backend that runs one (it has an
    ``identity()``), the file, SHA-256, FMI version and model identifier, and the cases run on it."""
    from .backends import get_backend

    fmus = {}
    for name in sorted(cases_by_backend):
        identity = getattr(get_backend(name), "identity", None)
        if identity is not None:
            fmus[name] = {**identity(), "cases": cases_by_backend[name]}
    return {"fmu_sha256": {n: f["sha256"] for n, f in fmus.items()}, "fmus": fmus} if fmus else {}


def provenance(study_path: Path, content_hash: str, started: str, finished: str, extra: dict[str, Any]) -> dict[str, Any]:
    return {
        "study_file": str(study_path),
        "study_file_sha256": file_sha256(study_path) if Path(study_path).exists() else None,
        "study_content_sha256": content_hash,
        "git_commit": git_commit(),
        "code_checksum": code_checksum(),
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "packages": versions(),
        "command": sys.argv,
        "started": started,
        "finished": finished,
        **extra,
    }
