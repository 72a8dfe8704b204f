"""The only code that writes results: one Parquet file per batch of cases, a manifest, provenance.

Layout under the chosen results folder:

    <out>/<study name>/cases/batch-000000-<token>.parquet   the cases one worker task computed
                                                 together: their series, a ``case`` column, units
                                                 in field metadata, every case's key and digest
                                                 in the footer (``runner.case_batches``)
    <out>/<study name>/cases.parquet             manifest: case, status, error, wall time, parameters, scalars
    <out>/<study name>/provenance.json           study hash, git commit, versions, times
    <out>/<study name>/plots/*.png               figures drawn from the stored results

Every file is written to a temporary name and renamed, so a killed run never leaves a
half-written file under a final name (``runner.files``). Paths are checked to stay inside the
folder, and its folders must not be symbolic links. Every case carries a digest of its content,
checked before the case is reused. A run holds ``<out>/<study>/.cjoint.lock`` while it writes.

Everything that addresses a case goes through this class (``read_case``, ``case_meta``,
``stored_cases``, ``verified_metas``): it finds the case's current copy from the files' footers.
A case recomputed into a new batch supersedes its old copy; ``settle`` (run by the parent at the
end of every run and before one starts) rewrites or removes the files holding superseded copies,
so a settled folder holds each case once and ``pyarrow.dataset.dataset(<study>/cases)`` reads the
whole study in one call. Until then (a run killed with -9) the footers' generations say which copy
is current. Folders of the previous layout (``cases/case-0000.parquet``) are read as they are; a
run into one recomputes their cases into batch files (and says so).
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

from .case_batches import (BATCH_GLOB, CASE_COLUMN, LEGACY_GLOB, CaseOutput, Copy, IntactCheck, batch_name,
                           batch_table, case_is_intact, footer_copies, is_case_file, slice_case)
from .paths import RESERVED_NAMES, reserved_name_problem
from .files import (TMP_MARK, FolderLock, StoreError, atomic_write, atomic_write_bytes,
                    remove_stale_temporaries)

__all__ = ["CaseOutput", "META_KEY", "RESERVED_NAMES", "TMP_MARK", "StoreError", "StoredStudy", "StudyStore", "atomic_write",
           "atomic_write_bytes", "reserved_name_problem"]

META_KEY = b"cjoint"
DIGEST_KEY = "digest"  # in each case's metadata: ``table_digest`` of its own columns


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


@dataclass
class StudyStore:
    """Writes and reads one study's folder under the results root."""

    root: Path
    name: str

    # caches of what this object read of the folder (class attributes, not dataclass fields: no annotation)
    _index = None  # the case index (``case_index``)
    _last = None  # (index, stamps, schemas) of the last read of the footers: reused while ``_stamps`` match
    _held = None  # (file name, table) of the batch file read last: readers of cases in a row read it once
    unreadable = ()  # names of case files whose footer could not be read (at the last ``case_index``)

    def __post_init__(self) -> None:
        self.root = Path(self.root)
        self.dir = _inside(self.root, self.root / self.name)

    def _forget(self) -> None:
        """Drop what this object cached of the folder (after it wrote into it)."""
        self._index = self._held = self._last = None

    # -- paths ----------------------------------------------------------------------------
    def case_file(self, index: int) -> Path | None:
        """The file holding the current copy of a case (a batch file, or an old-layout case file), or None."""
        copy = self.copy_of(index)
        return None if copy is None else self._join("cases", copy.file)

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

    def _list(self, pattern: str) -> list[Path]:
        return sorted(self._join("cases").glob(pattern))

    def _read_tables(self, paths: list[Path]) -> list[pa.Table | Exception]:
        """Whole files, each read or its error (the object store fetches them concurrently)."""
        out: list[pa.Table | Exception] = []
        for path in paths:
            try:
                out.append(self._read_table(path))
            except Exception as exc:  # noqa: BLE001 - absent or damaged: the caller decides
                out.append(exc)
        return out

    def data_files(self) -> list[Path]:
        """The stored results files of the cases (batch files, then old-layout case files), by name."""
        return [p for p in self._list(BATCH_GLOB) + self._list(LEGACY_GLOB) if is_case_file(_basename(p))]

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
        self.settle()  # a run killed before it settled left superseded copies

    def remove_dead_temporaries(self) -> int:
        """Remove the temporary files of processes that are gone (e.g. this run's stopped workers)."""
        return sum(remove_stale_temporaries(f) for f in (self.dir, self.dir / "cases", self.plots_dir))

    # -- cases ----------------------------------------------------------------------------
    def case_index(self, refresh: bool = False) -> dict[int, list[Copy]]:
        """case -> its copies, the current one first (``Copy.precedence``), from the files' footers only.

        Cached on this object (its own writes refresh it); ``refresh`` re-reads the folder, which
        other processes (workers) write into. A file whose footer cannot be read is left out (its
        cases are absent: run again) and listed in ``unreadable``."""
        if refresh or self._index is None:
            files = self.data_files()
            stamps = self._stamps(files)
            if self._last is not None and stamps is not None and stamps == self._last[1]:
                self._index = self._last[0]  # no case file changed since it was read: a run's refreshes are free
                return self._index
            self._held = None
            index: dict[int, list[Copy]] = {}
            self.unreadable = []
            schemas = self._case_schemas(files)
            for path, footer in zip(files, self._footers(schemas)):
                copies = footer_copies(_basename(path), footer) if footer is not None else []
                if not copies:
                    self.unreadable.append(_basename(path))
                for case, copy in copies:
                    index.setdefault(case, []).append(copy)
            for copies in index.values():
                copies.sort(key=lambda c: c.precedence, reverse=True)
            self._index = index
            self._last = (index, stamps, dict(zip(files, schemas)))
        return self._index

    @staticmethod
    def _stamps(paths: list[Path]) -> tuple | None:
        """What says a local case file changed (name, inode, size, change time: every write renames a new file
        into place); None where there is no cheap check (an object store's paths are strings: always read)."""
        if not all(isinstance(p, Path) for p in paths):
            return None
        try:
            return tuple((p.name, st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns) for p in paths
                         for st in [p.stat()])
        except OSError:
            return None

    def _case_schemas(self, paths: list[Path]) -> list[Any]:
        """Each file's schema, or the error reading it."""
        try:
            return list(self._read_schemas(paths))
        except Exception:  # noqa: BLE001 - one unreadable file: read them one by one
            schemas: list[Any] = []
            for path in paths:
                try:
                    schemas.append(self._read_schema(path))
                except Exception as exc:  # noqa: BLE001
                    schemas.append(exc)
            return schemas

    @staticmethod
    def _footers(schemas: list[Any]) -> list[dict[str, Any] | None]:
        out: list[dict[str, Any] | None] = []
        for schema in schemas:
            try:
                out.append(json.loads((schema.metadata or {})[META_KEY]))
            except Exception:  # noqa: BLE001 - damaged footer, foreign file
                out.append(None)
        return out

    def copy_of(self, index: int) -> Copy | None:
        """The current copy of a case, or None."""
        copies = self.case_index().get(int(index))
        return copies[0] if copies else None

    def stored_cases(self) -> list[int]:
        """The cases that have a stored copy, in order."""
        return sorted(self.case_index())

    def legacy_files(self) -> list[Path]:
        """Case files of the previous layout (one file per case) in this study folder."""
        return [p for p in self._list(LEGACY_GLOB) if is_case_file(_basename(p))]

    def next_generation(self) -> int:
        """One above every generation in the folder: the generation of a new run's batches."""
        gens = [c.generation for copies in self.case_index(refresh=True).values() for c in copies]
        return max(gens, default=0) + 1

    def write_batch(self, outputs: list[CaseOutput], generation: int | None = None, settle: bool = False) -> str:
        """Write cases computed together as one batch file (atomically); returns its name.

        ``settle``: also remove the cases' older copies at once (single-process use; a run's
        parent settles all its batches at its end, since workers must not rewrite each other's files)."""
        if not outputs:
            raise ValueError("a batch needs at least one case")
        generation = self.next_generation() if generation is None else generation
        table = batch_table(outputs, generation, META_KEY)
        name = batch_name(min(o.index for o in outputs))
        self._write_table(table, self._join("cases", name))
        self._forget()
        if settle:
            self.settle({o.index: name for o in outputs})
        return name

    def write_case(self, index: int, time: np.ndarray | None, columns: dict[str, np.ndarray],
                   units: dict[str, str], meta: dict[str, Any]) -> Path:
        """Write one case as a one-case batch (``time`` first when it is a time series, None otherwise),
        superseding any older copy of it."""
        cols = dict(columns) if time is None else {"time": time, **columns}
        units = dict(units) if time is None else {"time": "s", **units}
        name = self.write_batch([CaseOutput(index, cols, units, meta)], settle=True)
        return self._join("cases", name)

    def has_case(self, index: int) -> bool:
        return self.copy_of(index) is not None

    def has_file(self, name: str) -> bool:
        return is_case_file(name) and self._exists(self._join("cases", name))

    def remove_case(self, index: int) -> None:
        """Remove every copy of a case (its case failed: an older result must not pass for this run's)."""
        self.settle({int(index): None})

    def case_meta(self, index: int) -> dict[str, Any] | None:
        """The metadata of a case's current copy (key, digest, scalars...), or None (footers only)."""
        copy = self.copy_of(index)
        return None if copy is None else copy.meta

    def verified_case_meta(self, index: int, key: str | None = None) -> dict[str, Any] | None:
        """The metadata of a stored case whose content matches its digest (and whose key is ``key``,
        when given), or None: a damaged, truncated or unverifiable copy is run again, never reused."""
        return self.verified_metas({int(index): key}, legacy=True).get(int(index))

    def verified_metas(self, keys: dict[int, str | None], legacy: bool = False) -> dict[int, dict[str, Any]]:
        """The cases that can be reused (case -> key; None: any key): per case the metadata of its newest
        copy with that key whose content matches its digest, with ``stored_in`` naming the file.

        The keys are matched in the footers; then each file holding a candidate is read once and
        its candidates' contents checked. Old-layout files are candidates only with ``legacy`` (a run
        recomputes them into batches: ``execute``)."""
        index = self.case_index(refresh=True)
        wanted: dict[int, list[Copy]] = {}
        for case, key in keys.items():
            wanted[case] = [c for c in index.get(int(case), []) if (key is None or c.meta.get("key") == key)
                            and c.meta.get(DIGEST_KEY) and (legacy or c.rows is not None)]
        files = sorted({c.file for copies in wanted.values() for c in copies})
        tables = dict(zip(files, self._read_tables([self._join("cases", f) for f in files])))
        checks = {f: IntactCheck(t) for f, t in tables.items() if isinstance(t, pa.Table)}
        found = {}
        for case, copies in wanted.items():
            for copy in copies:
                check = checks.get(copy.file)
                if check is not None and check.intact(copy, DIGEST_KEY):
                    found[case] = {**copy.meta, "stored_in": copy.file}
                    break
        return found

    def case_table(self, index: int, verify: bool = False) -> pa.Table:
        """A case's current copy as its own table: units in the field metadata, its metadata (key,
        scalars...) as the schema metadata; with ``verify`` a copy not matching its digest raises
        ``StoreError`` (old-layout files written before digests were recorded are read as they are)."""
        return next(self.case_tables([int(index)], verify))[1]

    def case_tables(self, indices: Iterable[int], verify: bool = False) -> Iterable[tuple[int, pa.Table]]:
        """(case, table) of each case, each file read once for a run of its cases (cases in order share files;
        the file read last is kept for the next call, e.g. a reference claim reading case after case)."""
        for index in indices:
            copy = self.copy_of(index)
            if copy is None:
                raise FileNotFoundError(f"{self.location}: case {index} has no stored copy")
            path = self._join("cases", copy.file)
            if self._held is None or self._held[0] != copy.file:
                self._held = (copy.file, self._read_table(path))
            table = self._held[1]
            if verify and copy.meta.get(DIGEST_KEY) and not case_is_intact(table, copy, DIGEST_KEY):
                raise StoreError(f"{path}: case {index}'s content does not match its recorded checksum "
                                 "(the file is damaged)")
            part = slice_case(table, copy)
            yield index, part.replace_schema_metadata({META_KEY: json.dumps(copy.meta, default=str).encode()})

    def read_cases(self, indices: Iterable[int], verify: bool = False
                   ) -> Iterable[tuple[int, pd.DataFrame, dict[str, str]]]:
        """(case, columns, units) of the given cases, each batch file read once for its cases in a row."""
        for index, table in self.case_tables(indices, verify):
            yield index, table.to_pandas(), _all_units(table.schema)

    def read_case(self, index: int, verify: bool = False) -> tuple[pd.DataFrame, dict[str, str]]:
        """A case's columns and units (see ``case_table`` for ``verify``)."""
        _, frame, units = next(iter(self.read_cases([int(index)], verify)))
        return frame, units

    def case_dataset(self):
        """Every stored case as one ``pyarrow.dataset`` (one call reads the whole study; a settled
        folder of the batch layout holds each case once, in files whose ``case`` column says whose)."""
        import pyarrow.dataset as ds

        return ds.dataset([str(p) for p in self.data_files()], format="parquet")

    def settle(self, decisions: dict[int, str | None] | None = None) -> int:
        """Leave each case in one file: ``decisions`` says, for the cases a run decided, which file holds
        the current copy (None: no copy, the case failed); other cases keep their copy of highest
        precedence. Files holding superseded copies are rewritten without them (atomically) or, when
        nothing current is left in them, removed; unreadable case files are removed. Returns the files
        changed. Crash-safe: until a file is rewritten, the precedence of its copies says they are old."""
        decisions = decisions or {}
        index = self.case_index(refresh=True)
        keep: dict[str, set[int]] = {}
        holds: dict[str, dict[int, Copy]] = {}
        for case, copies in index.items():
            current = decisions[case] if case in decisions else copies[0].file
            for copy in copies:
                holds.setdefault(copy.file, {})[case] = copy
                if copy.file == current:
                    keep.setdefault(copy.file, set()).add(case)
        changed = 0
        for name in self.unreadable:
            self._remove(self._join("cases", name))
            changed += 1
        for name, cases in holds.items():
            kept = keep.get(name, set())
            if kept == set(cases):
                continue
            changed += 1
            if not kept:
                self._remove(self._join("cases", name))
            else:
                self._rewrite_without(name, {c: cases[c] for c in sorted(kept)})
        if changed:
            self._forget()
        else:  # nothing changed here; other processes may write next: the next use checks the stamps
            self._index = self._held = None
        return changed

    def _rewrite_without(self, name: str, kept: dict[int, Copy]) -> None:
        """Rewrite a batch file with only the ``kept`` cases (their rows and metadata as they are)."""
        path = self._join("cases", name)
        table = self._read_table(path)
        footer = json.loads(table.schema.metadata[META_KEY])
        parts, cases, start = [], {}, 0
        for case, copy in kept.items():
            first, rows = copy.rows  # type: ignore[misc]
            parts.append(table.slice(first, rows))
            cases[str(case)] = {**copy.meta, "rows": [start, rows]}
            start += rows
        out = pa.concat_tables(parts).replace_schema_metadata(
            {META_KEY: json.dumps({**footer, "cases": cases}, default=str).encode()})
        self._write_table(out, path)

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
        self.case_index(refresh=True)  # free when the files are as the index read them; it keeps their schemas
        kept = self._last[2] if self._last is not None else {}
        schemas = list(kept.values()) if kept and all(isinstance(s, pa.Schema) for s in kept.values()) else \
            self._read_schemas(self.data_files())
        for schema in schemas:
            for name, unit in _field_units(schema).items():
                if name != CASE_COLUMN:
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

    # -- appended: batches written by the client for workers that cannot see the folder -----
    def write_batch_bytes(self, name: str, data: bytes) -> Path:
        """Store a batch file a worker made elsewhere (Dask return mode), byte for byte, atomically.

        The bytes must be a readable batch file of this store's format under a batch file's name: a
        truncated or foreign transfer is refused instead of being stored under a final name."""
        from .case_batches import BATCH_NAME

        if not BATCH_NAME.match(name):
            raise StoreError(f"{name!r} is not a batch file's name")
        try:
            footer = json.loads(pq.ParquetFile(pa.BufferReader(data)).schema_arrow.metadata[META_KEY])
            if not footer_copies(name, footer):
                raise ValueError("the footer names no case")
        except Exception as exc:
            raise StoreError(f"{name}: the returned bytes are not a batch file ({type(exc).__name__}: {exc})") from None
        path = self._join("cases", name)
        self._write_bytes(path, data)
        self._forget()
        return path

    def read_file_bytes(self, name: str) -> bytes:
        """A case data file's bytes (for return mode and the object store's local copy)."""
        path = self._join("cases", name)
        return Path(path).read_bytes()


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
        """(row, frame, units) of the given manifest rows whose case is stored (a batch file read once
        for its cases in a row)."""
        rows = [r for r in rows if self.store.has_case(int(r["case"]))]
        for row, (_, frame, units) in zip(rows, self.store.read_cases(int(r["case"]) for r in rows)):
            yield row, frame, units

    def ok_cases(self) -> Iterable[tuple[dict[str, Any], pd.DataFrame, dict[str, str]]]:
        """Every successful case with its file: reads them all (figures take a sample, ``plotting.common``)."""
        return self.read_cases(self.ok_rows())

    def label(self, row: dict[str, Any]) -> str:
        swept = self.meta.get("swept", [])
        if not swept:
            return self.meta.get("study", "case")
        return ", ".join(f"{k.split('.')[-1]}={_short(row.get(k))}" for k in swept)


def _basename(path: Path | str) -> str:
    return str(path).replace("\\", "/").rsplit("/", 1)[-1]


def _all_units(schema: pa.Schema) -> dict[str, str]:
    """column -> unit ("" for none) of every column, as ``read_case`` gives them."""
    return {f.name: (f.metadata or {}).get(b"unit", b"").decode() for f in schema}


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
