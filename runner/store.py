"""The only code that writes results: one Parquet file per case, a manifest, provenance.

Layout under the chosen results folder:

    <out>/<study name>/cases/case-0000.parquet   time series, units in field metadata
    <out>/<study name>/cases.parquet             manifest: case, status, error, wall time, parameters, scalars
    <out>/<study name>/provenance.json           study hash, git commit, versions, times
    <out>/<study name>/plots/*.png               figures drawn from the stored results

Every file is written to a temporary name and renamed, so a killed run never leaves a
half-written file under a final name. Paths are checked to stay inside the folder.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

META_KEY = b"cjoint"
TMP_MARK = ".tmp-"


class StoreError(RuntimeError):
    """A result folder cannot be written or read as asked."""


def _inside(root: Path, path: Path) -> Path:
    root_r, path_r = root.resolve(), path.resolve()
    if root_r != path_r and root_r not in path_r.parents:
        raise StoreError(f"refusing to write {path} outside the results folder {root}")
    return path


def atomic_write_bytes(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}{TMP_MARK}{os.getpid()}")
    tmp.write_bytes(data)
    os.replace(tmp, path)


def _atomic_parquet(table: pa.Table, path: Path) -> None:
    """Write to a hidden temporary name, then rename: a reader never sees a half-written file.

    Dictionary encoding only for non-float columns: series of floats rarely repeat, and trying
    the dictionary first made a typical case file 18 % larger and its write 7 % slower."""
    tmp = path.with_name(f".{path.name}{TMP_MARK}{os.getpid()}")
    dictionary = [f.name for f in table.schema if not pa.types.is_floating(f.type)]
    pq.write_table(table, tmp, compression="zstd", use_dictionary=dictionary)
    os.replace(tmp, path)


def _column_table(columns: dict[str, np.ndarray], units: dict[str, str], meta: dict[str, Any]) -> pa.Table:
    fields, arrays = [], []
    for name, values in columns.items():
        arr = pa.array(np.asarray(values))
        unit = units.get(name)
        fields.append(pa.field(name, arr.type, metadata={b"unit": unit.encode()} if unit else None))
        arrays.append(arr)
    schema = pa.schema(fields, metadata={META_KEY: json.dumps(meta, default=str).encode()})
    return pa.Table.from_arrays(arrays, schema=schema)


@dataclass
class StudyStore:
    """Writes and reads one study's folder under the results root."""

    root: Path
    name: str

    def __post_init__(self) -> None:
        self.root = Path(self.root)
        self.dir = _inside(self.root, self.root / self.name)

    # -- paths ----------------------------------------------------------------------------
    def case_path(self, index: int) -> Path:
        return self.dir / "cases" / f"case-{index:04d}.parquet"

    @property
    def manifest_path(self) -> Path:
        return self.dir / "cases.parquet"

    @property
    def plots_dir(self) -> Path:
        return self.dir / "plots"

    def prepare(self) -> None:
        (self.dir / "cases").mkdir(parents=True, exist_ok=True)
        self.plots_dir.mkdir(exist_ok=True)
        for stale in (self.dir / "cases").glob(f".*{TMP_MARK}*"):  # left by a killed run
            stale.unlink(missing_ok=True)

    # -- cases ----------------------------------------------------------------------------
    def write_case(self, index: int, time: np.ndarray | None, columns: dict[str, np.ndarray],
                   units: dict[str, str], meta: dict[str, Any]) -> Path:
        """Write a case's columns; ``time`` first when the case is a time series (None otherwise)."""
        cols = dict(columns) if time is None else {"time": time, **columns}
        units = dict(units) if time is None else {"time": "s", **units}
        path = self.case_path(index)
        _atomic_parquet(_column_table(cols, units, meta), path)
        return path

    def case_meta(self, index: int) -> dict[str, Any] | None:
        """The metadata of a stored case, or None when there is no readable file."""
        path = self.case_path(index)
        if not path.exists():
            return None
        try:
            raw = pq.read_schema(path).metadata or {}
            return json.loads(raw[META_KEY])
        except Exception:  # unreadable or foreign file: treat as absent, it will be rewritten
            return None

    def read_case(self, index: int) -> tuple[pd.DataFrame, dict[str, str]]:
        table = pq.read_table(self.case_path(index))
        units = {f.name: (f.metadata or {}).get(b"unit", b"").decode() for f in table.schema}
        return table.to_pandas(), units

    # -- manifest and provenance ----------------------------------------------------------
    def write_manifest(self, records: list[dict[str, Any]], units: dict[str, str], meta: dict[str, Any],
                       types: dict[str, pa.DataType] | None = None) -> Path:
        frame = with_study_column(pd.DataFrame.from_records(records).sort_values("case").reset_index(drop=True), meta)
        cols = {c: frame[c].to_numpy() for c in frame.columns}
        fields, arrays = [], []
        for name, values in cols.items():
            arr = typed_array(frame[name].tolist(), (types or {}).get(name))
            unit = units.get(name)
            fields.append(pa.field(name, arr.type, metadata={b"unit": unit.encode()} if unit else None))
            arrays.append(arr)
        table = pa.Table.from_arrays(arrays, schema=pa.schema(fields, metadata={META_KEY: json.dumps(meta, default=str).encode()}))
        _atomic_parquet(table, self.manifest_path)
        return self.manifest_path

    def read_manifest(self) -> pd.DataFrame:
        if not self.manifest_path.exists():
            raise StoreError(f"no manifest at {self.manifest_path}: run the study first")
        return pq.read_table(self.manifest_path).to_pandas()

    def manifest_units(self) -> dict[str, str]:
        schema = pq.read_schema(self.manifest_path)
        return {f.name: (f.metadata or {}).get(b"unit", b"").decode() for f in schema}

    def manifest_meta(self) -> dict[str, Any]:
        raw = pq.read_schema(self.manifest_path).metadata or {}
        return json.loads(raw.get(META_KEY, b"{}"))

    def write_json(self, filename: str, data: dict[str, Any]) -> Path:
        path = _inside(self.dir, self.dir / filename)
        atomic_write_bytes(path, (json.dumps(data, indent=2, default=str) + "\n").encode())
        return path

    def plot_path(self, filename: str) -> Path:
        return _inside(self.dir, self.plots_dir / filename)

    # -- appended: cases written by the client for workers that cannot see the folder -----
    def write_case_bytes(self, index: int, data: bytes) -> Path:
        """Store a case file a worker made elsewhere (Dask return mode), byte for byte, atomically.

        The bytes must be a readable case file of this store's format: a truncated or foreign
        transfer is refused instead of being stored under a final name."""
        path = _inside(self.dir, self.case_path(index))
        try:
            pq.ParquetFile(pa.BufferReader(data)).schema_arrow.metadata[META_KEY]
        except Exception as exc:
            raise StoreError(f"case {index}: the returned bytes are not a case file ({type(exc).__name__}: {exc})") from None
        atomic_write_bytes(path, data)
        return path


@dataclass
class StoredStudy:
    """Read access to a finished study folder, for plots and reports (never writes cases)."""

    store: StudyStore
    manifest: pd.DataFrame
    meta: dict[str, Any]

    @classmethod
    def open(cls, store: StudyStore) -> "StoredStudy":
        return cls(store, store.read_manifest(), store.manifest_meta())

    def ok_cases(self) -> Iterable[tuple[dict[str, Any], pd.DataFrame, dict[str, str]]]:
        for _, row in self.manifest[self.manifest["status"] == "ok"].iterrows():
            if self.store.case_path(int(row["case"])).exists():
                frame, units = self.store.read_case(int(row["case"]))
                yield row.to_dict(), frame, units

    def label(self, row: dict[str, Any]) -> str:
        swept = self.meta.get("swept", [])
        if not swept:
            return self.meta.get("study", "case")
        return ", ".join(f"{k.split('.')[-1]}={_short(row.get(k))}" for k in swept)


def _short(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


# -- appended: manifests that readers other than pyarrow see as they are (issue 16) -------
STUDY_COLUMN = "study"  # the first column of every manifest: the study's name, so concatenated manifests say whose


def with_study_column(frame: pd.DataFrame, meta: dict[str, Any]) -> pd.DataFrame:
    """The manifest with the study's name as its first column (when ``meta`` names the study)."""
    if STUDY_COLUMN not in frame.columns and meta.get("study"):
        frame.insert(0, STUDY_COLUMN, str(meta["study"]))
    return frame


def typed_array(values: list[Any], declared: pa.DataType | None) -> pa.Array:
    """The column as Arrow infers it, but with the declared type where the values alone give none:
    all None (Arrow null, which no reader can type) or only empty lists (list<null>)."""
    arr = pa.array(values)
    if declared is not None and _untyped(arr.type):
        arr = pa.array(values, type=declared)
    return arr


def _untyped(t: pa.DataType) -> bool:
    return pa.types.is_null(t) or (pa.types.is_list(t) and _untyped(t.value_type))
