"""``IntactCheck`` (a cached sweep's digests checked on numpy columns) gives the verdict of the per-case
``case_is_intact`` for every case of a batch: intact, with a changed value, with its rows moved onto another
case's, with a column missing, and for a file with nulls or text (which it checks case by case)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pyarrow as pa
import pytest

from runner.case_batches import CaseOutput, IntactCheck, batch_table, case_is_intact, footer_copies
from runner.store import DIGEST_KEY, META_KEY


def batch(n_cases: int = 4, rows: int = 6) -> tuple[pa.Table, list]:
    outputs = [CaseOutput(i, {"time": np.linspace(0, 1, rows), "theta": np.cos(np.arange(rows) + i),
                              "hit": np.arange(rows) % 2 == i % 2, "n": np.arange(rows, dtype=np.int32)},
                          {"time": "s", "theta": "rad"}, {"case": i, "key": f"k{i}"}) for i in range(n_cases)]
    table = batch_table(outputs, 1, META_KEY)
    import json
    return table, [c for _, c in footer_copies("batch-000000-0123abcd.parquet", json.loads(table.schema.metadata[META_KEY]))]


def variants(copies):
    """Each copy as written, and altered in its footer the ways a damaged or foreign file can be."""
    for c in copies:
        yield c
        yield dataclasses.replace(c, rows=(c.rows[0] + 1, c.rows[1]))  # rows shifted onto the next case's
        yield dataclasses.replace(c, rows=(c.rows[0], c.rows[1] + 3))  # rows past the case's own
        yield dataclasses.replace(c, meta={**c.meta, "columns": ["time", "nope"]})
        yield dataclasses.replace(c, meta={**c.meta, "columns": ["theta", "time", "hit", "n"]})  # other order
        yield dataclasses.replace(c, meta={**c.meta, DIGEST_KEY: "0" * 64})
        yield dataclasses.replace(c, meta={k: v for k, v in c.meta.items() if k != DIGEST_KEY})


def verdicts(table, copies):
    fast = IntactCheck(table)
    return [(fast.intact(c, DIGEST_KEY), case_is_intact(table, c, DIGEST_KEY)) for c in variants(copies)]


def test_the_numpy_check_agrees_with_the_per_case_check_on_intact_and_altered_copies():
    table, copies = batch()
    assert IntactCheck(table).columns is not None  # the fast path is the one tested
    pairs = verdicts(table, copies)
    assert [a for a, _ in pairs] == [b for _, b in pairs]
    assert sum(a for a, _ in pairs) == len(copies)  # exactly the copies as written are intact


@pytest.mark.parametrize("column", ["theta", "hit", "n"])
def test_a_changed_value_fails_in_both(column):
    table, copies = batch()
    values = table.column(column).to_numpy(zero_copy_only=False).copy()
    values[8] = not values[8] if values.dtype == bool else values[8] + 1  # row 8: case 1's third row
    damaged = table.set_column(table.column_names.index(column), table.schema.field(column), pa.array(values))
    pairs = verdicts(damaged, copies)
    assert [a for a, _ in pairs] == [b for _, b in pairs]
    assert [c.meta["case"] for c in copies if IntactCheck(damaged).intact(c, DIGEST_KEY)] == [0, 2, 3]


def test_a_file_with_nulls_or_text_is_checked_case_by_case():
    table, copies = batch()
    theta = table.column("theta").to_pylist()
    theta[2] = None
    with_null = table.set_column(table.column_names.index("theta"), table.schema.field("theta"), pa.array(theta))
    with_text = table.append_column("label", pa.array(["x"] * table.num_rows))
    for other in (with_null, with_text):
        assert IntactCheck(other).columns is None
        pairs = verdicts(other, copies)
        assert [a for a, _ in pairs] == [b for _, b in pairs]
