"""What a worker reports for one case (``CaseRecord``) and the manifest's fixed columns, defined here once.

A record is plain data, so it crosses process boundaries (local pool, Dask) by pickling.
The manifest (``cases.parquet``) has one row per record: the fixed columns below in this
order, then the case's parameters, then its derived scalars. Readers of manifests
(reference claims, ``cjoint diff``, the reports) take the column names from here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Any


def _column(default: Any, volatile: bool = False):
    """A manifest column; ``volatile`` when it changes from run to run without the result changing."""
    return field(default=default, metadata={"manifest": True, "volatile": volatile})


@dataclass
class CaseRecord:
    """One case's outcome as the parent collects it (the field order is the manifest's column order)."""

    case: int = field(metadata={"manifest": True, "volatile": False})
    status: str = _column("ok")  # "ok" | "failed"
    error: str = _column("")
    wall_time_s: float = _column(math.nan, volatile=True)
    cached: bool = _column(False, volatile=True)  # reused from an earlier run's file
    key: str = _column("", volatile=True)  # the case key (runner.execution.tasks.case_key)
    backend: str = _column("")  # the backend the case ran on (--backend wins over the study's simulation.backend)
    scalars: dict[str, Any] = field(default_factory=dict)
    scalar_units: dict[str, str] = field(default_factory=dict)
    file: str = ""  # the batch file (in the study's cases/) holding this case's copy; "" for none

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    def manifest_row(self, params: dict[str, Any]) -> dict[str, Any]:
        """The manifest row: fixed columns, then parameters, then derived scalars."""
        row = {name: getattr(self, name) for name in MANIFEST_COLUMNS}
        row["cached"] = bool(row["cached"])
        row.update(params)
        row.update(self.scalars)
        return row


#: the fixed columns every manifest starts with, in order
MANIFEST_COLUMNS: tuple[str, ...] = tuple(f.name for f in fields(CaseRecord) if f.metadata.get("manifest"))
#: bookkeeping that differs between two runs of the same code (never compared by ``cjoint diff``)
VOLATILE_COLUMNS: tuple[str, ...] = tuple(f.name for f in fields(CaseRecord) if f.metadata.get("volatile"))
MANIFEST_UNITS = {"wall_time_s": "s"}


@dataclass
class Outcome:
    """What ``execute`` did with a study's tasks."""

    records: list[CaseRecord] = field(default_factory=list)
    ran: int = 0
    skipped: int = 0
    interrupted: bool = False
    store_mode: str | None = None  # who wrote the case files: shared | return | url (None: no case ran on Dask)
    store_mode_reason: str = ""

    def add(self, record: CaseRecord) -> None:
        """A case run (not reused) by this execution."""
        self.records.append(record)
        self.ran += 1

    @property
    def failed(self) -> int:
        return sum(1 for r in self.records if not r.ok)

    @property
    def ok(self) -> int:
        return sum(1 for r in self.records if r.ok)
