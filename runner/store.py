"""The only code that writes results: one Parquet file per case, a manifest, provenance.

Layout under the chosen results folder:

    <out>/<study name>/cases/case-0000.parquet   time series, units in field metadata
    <out>/<study name>/cases.parquet             manifest: case, status, error, wall time, parameters, scalars
    <out>/<study name>/provenance.json           study hash, git commit, versions, times
    <out>/<study name>/plots/*.png               figures drawn from the stored results

Every file is written to a temporary name and renamed, so a killed run never leaves a
half-written file under a final name (``runner.files``). Paths are checked to stay inside the
folder, and its folders must not be symbolic links. A case file carries a digest of its content,
checked before the case is reused. A run holds ``<out>/<study>/.cjoint.lock`` while it writes.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from .paths import RESERVED_NAMES, reserved_name_problem
from .files import (TMP_MARK, FolderLock, StoreError, atomic_write, atomic_write_bytes,
                    remove_stale_temporaries, table_digest)

__all__ = ["META_KEY", "RESERVED_NAMES", "TMP_MARK", "StoreError", "StoredStudy", "StudyStore", "atomic_write",
           "atomic_write_bytes", "reserved_name_problem"]

META_KEY = b"cjoint"
DIGEST_KEY = "digest"  # in a case file's metadata: ``table_digest`` of its columns


def _inside(root: Path, path: Path) -> Path:
    root_r, path_r = root.resolve(), path.resolve()
    if root_r != path_r and root_r not in path_r.parents:
        raise StoreError(f"refusing to write {path} outside the results folder {root}")
    return path


def _no_symlink(path: Path) -> Path:
    """A study's folders are real folders: a symlink could send case files anywhere (or into another study)."""
    if path.is_symlink():
        raise StoreError(f"refusing to write into {path}: it is a symbolic link (results folders must be real "
                         "folders; remove the link)")
    return path


def _atomic_parquet(table: pa.Table, path: Path) -> None:
    """Write to a hidden temporary name, then rename: a reader never sees a half-written file.

    Dictionary encoding only for non-float columns: series of floats rarely repeat, and trying
    the dictionary first made a typical case file 18 % larger and its write 7 % slower."""
    atomic_write(path, lambda tmp: pq.write_table(table, tmp, **parquet_options(table)))


def parquet_options(table: pa.Table) -> dict[str, Any]:
    """The writer options of every results file (local or in an object store: the same bytes)."""
    return {"compression": "zstd", "use_dictionary": [f.name for f in table.schema if not pa.types.is_floating(f.type)]}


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
        return self._join("cases", f"case-{index:04d}.parquet")

    @property
    def manifest_path(self) -> Path:
        return self._join("cases.parquet")

    @property
    def plots_dir(self) -> Path:
        return self._join("plots")

    @property
    def location(self) -> Path | str:
        """The study folder as a user names it (a path here, a URL for an object store)."""
        return self.dir

    # -- the file operations; ``runner.object_store.UrlStudyStore`` has the same on fsspec ------
    def _join(self, *parts: str) -> Path:
        return self.dir.joinpath(*parts)

    def _exists(self, path: Path) -> bool:
        return path.exists()

    def _write_table(self, table: pa.Table, path: Path) -> None:
        _atomic_parquet(table, path)

    def _write_bytes(self, path: Path, data: bytes) -> None:
        atomic_write_bytes(_inside(self.dir, path), data)

    def _read_table(self, path: Path) -> pa.Table:
        return pq.read_table(path)

    def _read_schema(self, path: Path) -> pa.Schema:
        return pq.read_schema(path)

    def _read_schemas(self, paths: list[Path]) -> list[pa.Schema]:
        return [self._read_schema(p) for p in paths]

    def _remove(self, path: Path) -> None:
        path.unlink(missing_ok=True)

    def case_files(self) -> list[Path]:
        """The stored case files, in order of their names."""
        return sorted(self._join("cases").glob("case-*.parquet"))

    def check_layout(self) -> None:
        """Refuse a reserved study name and symbolic links where the study's files go (before anything is written)."""
        problem = reserved_name_problem(self.name)
        if problem:
            raise StoreError(problem)
        for path in (self.dir, self.dir / "cases", self.plots_dir):
            _no_symlink(path)
            if path.exists() and not path.is_dir():
                raise StoreError(f"refusing to write into {path}: it is a file, not a folder")
        _inside(self.root, self.dir / "cases")

    def lock(self, on_wait=None) -> FolderLock:
        """Hold the study folder for this run (a second run into it waits, ``on_wait`` told why)."""
        self.check_layout()
        return FolderLock(self.dir).acquire(on_wait)

    def prepare(self) -> None:
        """Create the study's folders and remove temporary files of runs that are gone.

        Call with the folder's lock held (``lock``): then no other run writes here, and a
        temporary file whose process is alive is that process's (e.g. an orphaned worker's)."""
        self.check_layout()
        (self.dir / "cases").mkdir(parents=True, exist_ok=True)
        self.plots_dir.mkdir(exist_ok=True)
        self.remove_dead_temporaries()

    def remove_dead_temporaries(self) -> int:
        """Remove the temporary files of processes that are gone (e.g. this run's stopped workers)."""
        return sum(remove_stale_temporaries(f) for f in (self.dir, self.dir / "cases", self.plots_dir))

    # -- cases ----------------------------------------------------------------------------
    def write_case(self, index: int, time: np.ndarray | None, columns: dict[str, np.ndarray],
                   units: dict[str, str], meta: dict[str, Any]) -> Path:
        """Write a case's columns; ``time`` first when the case is a time series (None otherwise).

        The metadata gets the digest of the columns (``DIGEST_KEY``), checked before reuse."""
        cols = dict(columns) if time is None else {"time": time, **columns}
        units = dict(units) if time is None else {"time": "s", **units}
        path = self.case_path(index)
        table = _column_table(cols, units, {})
        meta = {**meta, DIGEST_KEY: table_digest(table)}
        table = table.replace_schema_metadata({META_KEY: json.dumps(meta, default=str).encode()})
        self._write_table(table, path)
        return path

    def has_case(self, index: int) -> bool:
        return self._exists(self.case_path(index))

    def remove_case(self, index: int) -> None:
        """Remove a case's file (its case failed this time: an older result must not pass for this run's)."""
        self._remove(self.case_path(index))

    def case_meta(self, index: int) -> dict[str, Any] | None:
        """The metadata of a stored case, or None when there is no readable file (reads the footer only)."""
        path = self.case_path(index)
        if not self._exists(path):
            return None
        try:
            raw = self._read_schema(path).metadata or {}
            return json.loads(raw[META_KEY])
        except Exception:  # unreadable or foreign file: treat as absent, it will be rewritten
            return None

    def verified_case_meta(self, index: int, key: str | None = None) -> dict[str, Any] | None:
        """The metadata of a stored case whose content matches its digest (and whose key is ``key``,
        when given), or None: a damaged, truncated or unverifiable file is run again, never reused."""
        meta = self.case_meta(index)
        if not meta or (key is not None and meta.get("key") != key) or not meta.get(DIGEST_KEY):
            return None
        try:
            table = self._read_table(self.case_path(index))
        except Exception:  # damaged pages: run again
            return None
        return meta if table_digest(table) == meta[DIGEST_KEY] else None

    def verified_metas(self, keys: dict[int, str]) -> dict[int, dict[str, Any]]:
        """``verified_case_meta`` of many cases (case -> key): the metadata of those that can be reused."""
        return {index: meta for index, key in keys.items() if (meta := self.verified_case_meta(index, key))}

    def read_case(self, index: int, verify: bool = False) -> tuple[pd.DataFrame, dict[str, str]]:
        """A case's columns and units; with ``verify``, a file whose content does not match its recorded
        digest raises ``StoreError`` (files written before digests were recorded are read as they are)."""
        path = self.case_path(index)
        table = self._read_table(path)
        if verify:
            digest = json.loads((table.schema.metadata or {}).get(META_KEY, b"{}")).get(DIGEST_KEY)
            if digest and table_digest(table) != digest:
                raise StoreError(f"{path}: the content does not match its recorded checksum (the file is damaged)")
        units = {f.name: (f.metadata or {}).get(b"unit", b"").decode() for f in table.schema}
        return table.to_pandas(), units

    # -- manifest and provenance ----------------------------------------------------------
    def write_manifest(self, records: list[dict[str, Any]], units: dict[str, str], meta: dict[str, Any],
                       columns: Iterable[str] = ("case",), types: dict[str, pa.DataType] | None = None) -> Path:
        """Write the manifest, one row per record; with no records (a run stopped before any case
        finished) an empty table of ``columns``. ``types``: the Arrow type each parameter declares,
        for columns whose values alone give none (all None)."""
        frame = pd.DataFrame.from_records(records)
        if len(frame):
            frame = frame.sort_values("case").reset_index(drop=True)
        else:
            frame = pd.DataFrame({c: [] for c in dict.fromkeys(["case", *columns])})
        frame = with_study_column(frame, meta)
        fields, arrays = [], []
        for name in frame.columns:
            arr = typed_array(frame[name].tolist(), (types or {}).get(name))
            unit = units.get(name)
            fields.append(pa.field(name, arr.type, metadata={b"unit": unit.encode()} if unit else None))
            arrays.append(arr)
        table = pa.Table.from_arrays(arrays, schema=pa.schema(fields, metadata={META_KEY: json.dumps(meta, default=str).encode()}))
        self._write_table(table, self.manifest_path)
        return self.manifest_path

    def read_manifest(self) -> pd.DataFrame:
        if not self._exists(self.manifest_path):
            raise StoreError(f"no manifest at {self.manifest_path}: run the study first")
        return self._read_table(self.manifest_path).to_pandas()

    def manifest_units(self) -> dict[str, str]:
        schema = self._read_schema(self.manifest_path)
        return {f.name: (f.metadata or {}).get(b"unit", b"").decode() for f in schema}

    def manifest_meta(self) -> dict[str, Any]:
        raw = self._read_schema(self.manifest_path).metadata or {}
        return json.loads(raw.get(META_KEY, b"{}"))

    def units(self) -> dict[str, dict[str, str]]:
        """``{"manifest": {column: unit}, "cases": {column: unit}}`` (columns that have a unit), for units.json.

        The case files of one study share their columns' units (each case file also keeps them in
        its own field metadata, which stays the authority)."""
        cases: dict[str, str] = {}
        for schema in self._read_schemas(self.case_files()):
            for name, unit in _field_units(schema).items():
                cases.setdefault(name, unit)
        return {"manifest": _field_units(self._read_schema(self.manifest_path)), "cases": cases}

    def write_json(self, filename: str, data: dict[str, Any]) -> Path:
        path = self._join(filename)
        self._write_bytes(path, (json.dumps(data, indent=2, default=str) + "\n").encode())
        return path

    def write_file(self, filename: str, data: bytes) -> None:
        self._write_bytes(self._join(filename), data)

    def read_bytes(self, filename: str) -> bytes | None:
        """A file of the study folder (e.g. provenance.json), or None when there is none."""
        path = self._join(filename)
        return path.read_bytes() if path.is_file() else None

    def remove_file(self, filename: str) -> None:
        self._remove(self._join(filename))

    def plot_path(self, filename: str) -> Path:
        return _inside(self.dir, self.plots_dir / filename)

    # -- appended: cases written by the client for workers that cannot see the folder -----
    def write_case_bytes(self, index: int, data: bytes) -> Path:
        """Store a case file a worker made elsewhere (Dask return mode), byte for byte, atomically.

        The bytes must be a readable case file of this store's format: a truncated or foreign
        transfer is refused instead of being stored under a final name."""
        path = self.case_path(index)
        try:
            pq.ParquetFile(pa.BufferReader(data)).schema_arrow.metadata[META_KEY]
        except Exception as exc:
            raise StoreError(f"case {index}: the returned bytes are not a case file ({type(exc).__name__}: {exc})") from None
        self._write_bytes(path, data)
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

    def ok_rows(self) -> list[dict[str, Any]]:
        """The manifest rows of the cases that succeeded, in case order: every case's scalars, no case file read."""
        return self.manifest[self.manifest["status"] == "ok"].to_dict("records")

    def read_cases(self, rows: Iterable[dict[str, Any]]
                   ) -> Iterable[tuple[dict[str, Any], pd.DataFrame, dict[str, str]]]:
        """(row, frame, units) of the given manifest rows whose case file is there, read one at a time."""
        for row in rows:
            if self.store.has_case(int(row["case"])):
                frame, units = self.store.read_case(int(row["case"]))
                yield row, frame, units

    def ok_cases(self) -> Iterable[tuple[dict[str, Any], pd.DataFrame, dict[str, str]]]:
        """Every successful case with its file: reads them all (figures take a sample, ``plotting.common``)."""
        return self.read_cases(self.ok_rows())

    def label(self, row: dict[str, Any]) -> str:
        swept = self.meta.get("swept", [])
        if not swept:
            return self.meta.get("study", "case")
        return ", ".join(f"{k.split('.')[-1]}={_short(row.get(k))}" for k in swept)


def _field_units(schema: pa.Schema) -> dict[str, str]:
    """column -> unit from Parquet field metadata (columns without a unit are left out)."""
    return {f.name: unit for f in schema if (unit := (f.metadata or {}).get(b"unit", b"").decode())}


def open_store(root: Path | str, name: str) -> StudyStore:
    """The store of study ``name`` under ``root``: a local folder, or an object store for a URL root
    (``runner.locations``; a task's root is a string, a URL or a local path)."""
    from .locations import is_url

    if is_url(root):
        from .object_store import UrlStudyStore

        return UrlStudyStore(root, name)
    return StudyStore(Path(root), name)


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
