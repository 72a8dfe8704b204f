"""Stored results as pandas DataFrames that carry their units and their study (for notebooks and export).

The Parquet files keep each column's unit in the field metadata, which pandas drops on
read; here it is put back in ``DataFrame.attrs["units"]`` (column -> unit, only the
columns that have one), with the study's name, kind, fixed parameters, swept parameters
and provenance beside it, so a frame handed to a plot or another tool still says what
its numbers are. Reads only; nothing here writes.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pandas as pd
import pyarrow.parquet as pq

from .execution.records import MANIFEST_COLUMNS
from .store import META_KEY, STUDY_COLUMN, StudyStore

# manifest columns that describe the run of a case, neither parameters nor results (CaseRecord's, defined once)
BOOKKEEPING = (STUDY_COLUMN, *MANIFEST_COLUMNS)
UNITS_NAME = "units.json"  # per study folder: column -> unit of the manifest and of the case files


def study_store(study_dir: Path | str) -> StudyStore:
    """The store of a finished study folder; a clear error when the folder holds no manifest."""
    study_dir = Path(study_dir)
    if not study_dir.is_dir():
        raise FileNotFoundError(f"no such study folder: {study_dir}")
    store = StudyStore(study_dir.parent, study_dir.name)
    if not store.manifest_path.is_file():
        hint = ""
        if any((p / "cases.parquet").is_file() for p in study_dir.iterdir() if p.is_dir()):
            hint = " (this looks like a results folder: pass one of its study folders)"
        raise FileNotFoundError(f"{study_dir} is not a study folder: no cases.parquet{hint}")
    return store


def _units(schema) -> dict[str, str]:
    """column -> unit from Parquet field metadata (columns without a unit are left out)."""
    out = {}
    for f in schema:
        unit = (f.metadata or {}).get(b"unit", b"").decode()
        if unit:
            out[f.name] = unit
    return out


def _meta(schema) -> dict[str, Any]:
    raw = (schema.metadata or {}).get(META_KEY)
    return json.loads(raw) if raw else {}


def manifest_frame(study_dir: Path | str) -> pd.DataFrame:
    """The manifest (one row per case) with units, study description and provenance in ``attrs``.

    attrs keys: ``units``, ``study`` (name), ``kind``, ``title``, ``source``, ``reference``,
    ``swept`` (swept parameter columns), ``parameters`` (parameter column -> value, for those
    equal in every case), ``scalars`` (derived result columns), ``provenance`` (provenance.json).
    """
    store = study_store(study_dir)
    table = pq.read_table(store.manifest_path)
    frame = table.to_pandas()
    meta = _meta(table.schema)
    scalars = _scalar_names(store, frame)
    parameters = {}
    for column in frame.columns:
        if column in BOOKKEEPING or column in scalars:
            continue
        values = distinct_values(frame[column])
        if len(values) <= 1:  # the same in every case (or never set): a fixed parameter of the study
            parameters[column] = values[0] if values else None
    frame.attrs.update({
        "units": _units(table.schema),
        "study": meta.get("study", store.name),
        "kind": meta.get("kind"),
        "title": meta.get("title"),
        "source": meta.get("source"),
        "reference": meta.get("reference"),
        "swept": list(meta.get("swept", [])),
        "parameters": parameters,
        "scalars": [c for c in frame.columns if c in scalars],
        "provenance": _provenance(store),
    })
    return frame


def case_frame(study_dir: Path | str, case: int) -> pd.DataFrame:
    """One case's stored columns (time series or table) with ``attrs``: ``units``, ``study``,
    ``case``, ``kind``, ``scalars`` (the case's derived scalars) and ``scalar_units``."""
    store = study_store(study_dir)
    case = int(case)
    if not store.has_case(case):
        raise FileNotFoundError(_missing_case(store, case))
    return next(iter(case_frames(store, [case])))


def case_frames(store: StudyStore, cases: list[int]):
    """``case_frame`` of many cases of one study, each batch file read once for its cases in a row."""
    for case, table in store.case_tables(cases):
        frame = table.to_pandas()
        meta = _meta(table.schema)
        frame.attrs.update({
            "units": _units(table.schema),
            "study": meta.get("study", store.name),
            "case": case,
            "kind": meta.get("kind"),
            "scalars": dict(meta.get("scalars", {})),
            "scalar_units": dict(meta.get("scalar_units", {})),
        })
        yield frame


def study_units(study_dir: Path | str) -> dict[str, dict[str, str]]:
    """``{"manifest": {column: unit}, "cases": {column: unit}}`` (columns that have a unit), for units.json.

    The case files of one study share their columns' units (each case file also keeps them in
    its own field metadata, which stays the authority)."""
    return study_store(study_dir).units()


def case_numbers(study_dir: Path | str) -> list[int]:
    """The cases that have a stored copy, in order."""
    return study_store(study_dir).stored_cases()


def _missing_case(store: StudyStore, case: int) -> str:
    manifest = pq.read_table(store.manifest_path, columns=["case", "status", "error"]).to_pandas()
    row = manifest[manifest["case"] == case]
    if row.empty:
        cases = manifest["case"].tolist()
        span = f"{min(cases)}..{max(cases)}" if cases else "none"
        return f"study {store.name} has no case {case} (cases {span})"
    status, error = row.iloc[0]["status"], row.iloc[0]["error"]
    return f"case {case} of study {store.name} is not stored (status {status}{': ' + error if error else ''})"


def _scalar_names(store: StudyStore, manifest: pd.DataFrame) -> set[str]:
    """Derived scalars, as the cases' metadata names them (the manifest alone cannot tell them apart;
    footers only)."""
    names: set[str] = set()
    for case in manifest["case"]:
        names.update((store.case_meta(int(case)) or {}).get("scalars", {}))
    return names


def _provenance(store: StudyStore) -> dict[str, Any]:
    path = store.dir / "provenance.json"
    return json.loads(path.read_text()) if path.is_file() else {}


def distinct_values(column: pd.Series) -> list[Any]:
    """The column's distinct set values in order, as plain Python values (a list column's cells as lists)."""
    seen: dict[Any, Any] = {}
    for value in column.dropna().tolist():
        value = value.tolist() if hasattr(value, "tolist") and getattr(value, "ndim", 0) else _plain(value)
        seen.setdefault(repr(value), value)
    return list(seen.values())


def _plain(value: Any) -> Any:
    """numpy scalars -> Python scalars, so attrs print and serialise plainly."""
    return value.item() if hasattr(value, "item") else value
