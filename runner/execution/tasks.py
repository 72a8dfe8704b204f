"""A case as plain data for a worker (``CaseTask``), its key, and the options of a run.

Workers receive plain data (the kind name, the case as JSON, the output folder and the
case key), never live objects: a worker validates the case again, so a task pickles
small and means the same in any process.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from typing import Any

from ..provenance import code_checksum

#: study fields that do not change what a case computes (labels, the sweep already expanded)
SKIP_FIELDS = {"name", "kind", "title", "source", "notes", "reference", "sweep"}


@dataclass(frozen=True)
class CaseTask:
    """Everything a worker needs for one case, as plain data."""

    kind: str
    index: int
    case: dict[str, Any]
    root: str
    study: str
    key: str
    backend: str | None = None
    fault: str | None = None  # test-only fault injection, read from CJOINT_FAULT_INJECT by the parent
    generation: int = 1  # of the batch files this run writes (``runner.case_batches``: newer copies win)


@dataclass
class RunOptions:
    executor: str = "local"  # local | dask
    workers: int | None = None
    scheduler: str | None = None
    force: bool = False
    backend: str | None = None
    progress: bool = True
    store_mode: str = "auto"  # dask: auto | shared | return (runner.execution.store_modes)


def case_key(kind: str, case_json: dict[str, Any], backend: str | None, inputs: str | None = None) -> str:
    """Identity of a case's result: its parameters, the kind, the backend, the code checksum and the
    digest of the input files it reads."""
    body = {k: v for k, v in case_json.items() if k not in SKIP_FIELDS}
    text = json.dumps({"kind": kind, "case": body, "backend": backend, "code": code_checksum(), "inputs": inputs},
                      sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:24]
