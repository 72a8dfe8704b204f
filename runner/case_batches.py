"""The batch file: the cases one worker computed together, in one Parquet file (issue 14).

A batch file ``cases/batch-<first case>-<token>.parquet`` holds its cases' columns one case
after the other, with a ``case`` column saying whose each row is. Its footer (the schema
metadata under ``META_KEY``) says, per case, everything resume and the readers need without
reading the data: the case key, the digest of the case's own columns (``table_digest`` of its
rows, ``case`` left out), its columns, its rows (first row, count), its scalars. Units are in
the field metadata, as in every results file.

The older layout, one file per case (``cases/case-0000.parquet``, the case's metadata as the
footer), is still read: ``Copy`` describes a case's copy in either layout.

Precedence: a run writes its batches with a ``generation`` one above every generation already
in the folder (an old-layout file is generation 0), so when a case has copies in several files
(a run killed before it tidied up), the copy of the highest generation is the current one;
ties (the same run retrying a case after a worker crash) go to the later file name.
"""

from __future__ import annotations

import hashlib
import json
import re
import secrets
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np
import pyarrow as pa

from .files import table_digest

LAYOUT = "batch-1"  # the footer's "layout" value of a batch file
CASE_COLUMN = "case"
BATCH_GLOB = "batch-*.parquet"
LEGACY_GLOB = "case-*.parquet"  # the previous layout: one file per case
BATCH_NAME = re.compile(r"^batch-\d{6,}-[0-9a-f]{8}\.parquet$")
LEGACY_NAME = re.compile(r"^case-(\d{4,})\.parquet$")


@dataclass
class CaseOutput:
    """One case's stored columns (``time`` first for a time series) and its metadata (key, scalars...)."""

    index: int
    columns: dict[str, np.ndarray]
    units: dict[str, str]
    meta: dict[str, Any]


@dataclass(frozen=True)
class Copy:
    """Where one copy of a case is: its file (a name in ``cases/``), the file's generation, the case's
    metadata (footer) and its rows in the file (``rows`` None: an old-layout file, the whole file)."""

    file: str
    generation: int
    meta: dict[str, Any]
    rows: tuple[int, int] | None = None

    @property
    def precedence(self) -> tuple[int, str]:
        return (self.generation, self.file)


def batch_name(first_case: int) -> str:
    """A new batch file's name: sorted by its first case, unique by a random token."""
    return f"batch-{first_case:06d}-{secrets.token_hex(4)}.parquet"


def is_case_file(name: str) -> bool:
    """Whether ``name`` (in ``cases/``) is a results file of either layout."""
    return bool(BATCH_NAME.match(name) or LEGACY_NAME.match(name))


def _case_table(columns: dict[str, np.ndarray], units: dict[str, str]) -> pa.Table:
    fields, arrays = [], []
    for name, values in columns.items():
        if name == CASE_COLUMN:
            raise ValueError(f"a case may not store a column named {CASE_COLUMN!r} (the batch file's own)")
        arr = pa.array(np.asarray(values))
        unit = units.get(name)
        fields.append(pa.field(name, arr.type, metadata={b"unit": unit.encode()} if unit else None))
        arrays.append(arr)
    return pa.Table.from_arrays(arrays, schema=pa.schema(fields))


def case_table(output: CaseOutput) -> pa.Table:
    """A case's columns as a table, with its ``case`` column (raises for columns Arrow cannot store)."""
    table = _case_table(output.columns, output.units)
    return table.append_column(CASE_COLUMN, pa.array(np.full(table.num_rows, output.index, np.int64)))


def plain_columns(output: CaseOutput) -> bool:
    """Whether every column is a 1-D array of numbers or booleans (what the batched fast path stores)."""
    return all(getattr(v, "ndim", None) == 1 and v.dtype.kind in "fiub" for v in output.columns.values()) \
        and CASE_COLUMN not in output.columns


def batch_table(outputs: Sequence[CaseOutput], generation: int, meta_key: bytes) -> pa.Table:
    """The batch file's table: the cases' columns one case after the other (in case order), every
    case's key, digest, columns and rows in the footer.

    When the cases share their columns and dtypes (a sweep), each column is concatenated in numpy
    and its digests taken of the arrays (``array_digest``: what ``table_digest`` gives for the
    case's slice of the file); otherwise through one table per case, the digests taken of the
    batch's own slices. Either way a reader recomputes the digest from the file."""
    order = sorted(outputs, key=lambda o: o.index)
    if all(plain_columns(o) for o in order) and len({_signature(o) for o in order}) == 1:
        return _uniform_batch(order, generation, meta_key)
    tables = [case_table(o) for o in order]
    table = pa.concat_tables(tables, promote_options="default")
    cases, start = {}, 0
    for out, part_table in zip(order, tables):
        rows = part_table.num_rows
        names = [c for c in part_table.column_names if c != CASE_COLUMN]
        part = table.slice(start, rows).select(names)
        cases[str(out.index)] = {**out.meta, "case": out.index, "columns": names, "rows": [start, rows],
                                 "digest": table_digest(part)}
        start += rows
    return _with_footer(table, generation, cases, meta_key)


def _signature(output: CaseOutput) -> tuple:
    return tuple((name, np.asarray(v).dtype.str) for name, v in output.columns.items())


def _uniform_batch(order: Sequence[CaseOutput], generation: int, meta_key: bytes) -> pa.Table:
    names = list(order[0].columns)
    units = order[0].units
    arrays = {n: np.concatenate([np.ascontiguousarray(o.columns[n]) for o in order]) if order else [] for n in names}
    lengths = [len(next(iter(o.columns.values()))) if o.columns else 0 for o in order]
    for o, n_rows in zip(order, lengths):
        if any(len(v) != n_rows for v in o.columns.values()):
            raise ValueError(f"case {o.index}: its columns differ in length")
    fields = [pa.field(n, pa.from_numpy_dtype(arrays[n].dtype), metadata={b"unit": units[n].encode()} if units.get(n) else None)
              for n in names]
    case_ids = np.repeat(np.array([o.index for o in order], np.int64), lengths)
    table = pa.Table.from_arrays([pa.array(arrays[n]) for n in names] + [pa.array(case_ids)],
                                 schema=pa.schema([*fields, pa.field(CASE_COLUMN, pa.int64())]))
    heads = [_column_head(n, arrays[n].dtype) for n in names]  # the same for every case of the batch
    cases, start = {}, 0
    for o, rows in zip(order, lengths):
        h = hashlib.sha256()
        for n, head in zip(names, heads):
            h.update(head)
            h.update(arrays[n][start:start + rows].tobytes())  # a slice of a contiguous 1-D array: contiguous
        cases[str(o.index)] = {**o.meta, "case": o.index, "columns": names, "rows": [start, rows],
                               "digest": h.hexdigest()}
        start += rows
    return _with_footer(table, generation, cases, meta_key)


def _column_head(name: str, dtype: np.dtype) -> bytes:
    """What ``table_digest`` hashes before a column's values: its name and Arrow type."""
    return json.dumps([name, str(pa.from_numpy_dtype(dtype))]).encode()


def array_digest(columns: dict[str, np.ndarray]) -> str:
    """``table_digest`` of a table of these 1-D numeric columns, from the arrays themselves (no nulls:
    a NaN is a value in Arrow made from numpy), without building the table."""
    h = hashlib.sha256()
    for name, values in columns.items():
        h.update(_column_head(name, values.dtype))
        h.update(np.ascontiguousarray(values).tobytes())
    return h.hexdigest()


def _with_footer(table: pa.Table, generation: int, cases: dict[str, Any], meta_key: bytes) -> pa.Table:
    footer = {"layout": LAYOUT, "generation": generation, "cases": cases}
    return table.replace_schema_metadata({meta_key: json.dumps(footer, default=str).encode()})


def footer_copies(name: str, footer: dict[str, Any]) -> list[tuple[int, Copy]]:
    """(case, Copy) of every case a file's footer names (either layout); [] for a foreign footer."""
    if footer.get("layout") == LAYOUT:
        gen = int(footer.get("generation", 0))
        return [(int(i), Copy(name, gen, meta, tuple(meta["rows"]))) for i, meta in footer.get("cases", {}).items()]
    match = LEGACY_NAME.match(name)
    return [(int(match.group(1)), Copy(name, 0, footer))] if match else []


def slice_case(table: pa.Table, copy: Copy) -> pa.Table:
    """A case's own table out of its file's table: its rows and columns, units in the field metadata,
    its metadata as the schema metadata (as the old one-file-per-case layout had it)."""
    if copy.rows is None:
        return table
    start, rows = copy.rows
    names = [c for c in copy.meta.get("columns", []) if c in table.column_names]
    return table.slice(start, rows).select(names).replace_schema_metadata(None)


def case_is_intact(table: pa.Table, copy: Copy, digest_key: str) -> bool:
    """Whether a case's slice matches its recorded digest (and, in a batch file, its rows are its own)."""
    try:
        part = slice_case(table, copy)
        if copy.rows is not None:
            start, rows = copy.rows
            owner = table.column(CASE_COLUMN).slice(start, rows).to_numpy()
            if len(owner) != rows or (rows and not (owner == int(copy.meta["case"])).all()):
                return False
            if part.column_names != list(copy.meta.get("columns", [])):
                return False
        return bool(copy.meta.get(digest_key)) and table_digest(part) == copy.meta[digest_key]
    except Exception:  # noqa: BLE001 - damaged in any way: not intact
        return False


class IntactCheck:
    """``case_is_intact`` for many cases of one file's table, without a table per case: when every column
    of the file is fixed-width and without nulls (a sweep's batch), its columns are turned into numpy
    once and each case's digest is taken of its rows' bytes, as ``table_digest`` hashes them (tested
    equal); any other file is checked case by case through ``case_is_intact``. Checking the 10,000 cases
    of a cached sweep had cost ~1.5 ms each in per-case tables and column lists."""

    def __init__(self, table: pa.Table) -> None:
        self.table = table
        self.columns: dict[str, tuple[bytes, np.ndarray]] | None = None
        if CASE_COLUMN in table.column_names and all(_plain_field(f) for f in table.schema):
            arrays = {f.name: table.column(f.name).combine_chunks() for f in table.schema}
            if all(a.null_count == 0 for a in arrays.values()):
                self.columns = {f.name: (json.dumps([f.name, str(f.type)]).encode(),
                                         arrays[f.name].to_numpy(zero_copy_only=False)) for f in table.schema}

    def intact(self, copy: Copy, digest_key: str) -> bool:
        if self.columns is None or copy.rows is None:
            return case_is_intact(self.table, copy, digest_key)
        try:
            start, rows = copy.rows
            names = list(copy.meta.get("columns", []))
            owner = self.columns[CASE_COLUMN][1][start:start + rows]
            if start < 0 or len(owner) != rows or (rows and not (owner == int(copy.meta["case"])).all()):
                return False
            if not all(n in self.columns for n in names) or not copy.meta.get(digest_key):
                return False
            h = hashlib.sha256()
            for name in names:
                head, values = self.columns[name]
                h.update(head)
                h.update(values[start:start + rows].tobytes())
            return h.hexdigest() == copy.meta[digest_key]
        except Exception:  # noqa: BLE001 - damaged in any way: not intact
            return False


def _plain_field(field: pa.Field) -> bool:
    t = field.type
    return pa.types.is_integer(t) or pa.types.is_floating(t) or pa.types.is_boolean(t)
