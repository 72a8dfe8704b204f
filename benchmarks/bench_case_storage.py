"""One Parquet file per case against one per batch, for a 10,000-case sweep of small cases.

    python benchmarks/bench_case_storage.py [--cases N] [--batch B] [--samples S] [--rounds R]

Issue 14 asks whether one file per batch (with the per-case keys and checksums that resume needs)
beats one file per case. Both layouts are written through the project's own store code: per case
`StudyStore.write_case` (digest, metadata, atomic write), per batch the same table builder and
atomic write with a `case` column and every case's digest in the footer. Timed, in alternating
rounds: writing the study, the resume check (per case: `verified_metas`, footer + content digest;
per batch: the footer, then each batch's content digest), and reading the whole study back with one
`pyarrow.dataset` call. Prints min and median per layout and their ratios.
"""

from __future__ import annotations

import argparse
import json
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.dataset as ds

from _common import machine
from runner.store import DIGEST_KEY, META_KEY, StudyStore, _column_table, table_digest


def case_columns(i: int, samples: int) -> dict[str, np.ndarray]:
    """A decaying oscillation of case i: what a small free-vibration sweep stores."""
    t = np.linspace(0.0, 2.0, samples)
    theta = 0.01 * (1 + i % 7) * np.exp(-0.3 * t) * np.cos(6.0 * t)
    return {"time": t, "theta": theta, "omega": np.gradient(theta, t)}


UNITS = {"time": "s", "theta": "rad", "omega": "rad/s"}


def write_per_case(root: Path, n: int, samples: int) -> StudyStore:
    store = StudyStore(root, "per_case")
    (store.dir / "cases").mkdir(parents=True, exist_ok=True)
    for i in range(n):
        cols = case_columns(i, samples)
        store.write_case(i, cols.pop("time"), cols, {k: UNITS[k] for k in cols}, {"key": f"k{i}"})
    return store


def write_per_batch(root: Path, n: int, samples: int, batch: int) -> Path:
    folder = root / "per_batch" / "cases"
    folder.mkdir(parents=True, exist_ok=True)
    store = StudyStore(root, "per_batch")
    for start in range(0, n, batch):
        tables, digests = [], {}
        for i in range(start, min(start + batch, n)):
            table = _column_table(case_columns(i, samples), UNITS, {})
            digests[i] = {"key": f"k{i}", DIGEST_KEY: table_digest(table)}
            tables.append(table.append_column("case", pa.array(np.full(samples, i, np.int32))))
        table = pa.concat_tables(tables)
        table = table.replace_schema_metadata({META_KEY: json.dumps({"cases": digests}).encode()})
        store._write_table(table, folder / f"batch-{start:06d}.parquet")
    return folder


def resume_per_case(store: StudyStore, n: int) -> int:
    return len(store.verified_metas({i: f"k{i}" for i in range(n)}))


def resume_per_batch(folder: Path) -> int:
    """Footer of each batch, then each case's slice against its digest (what reuse would have to verify)."""
    import pyarrow.parquet as pq

    ok = 0
    for path in sorted(folder.glob("batch-*.parquet")):
        digests = json.loads(pq.read_schema(path).metadata[META_KEY])["cases"]
        table = pq.read_table(path)
        cases = table.column("case").to_numpy()
        body = table.drop_columns(["case"])
        for i, meta in digests.items():
            rows = np.flatnonzero(cases == int(i))
            part = body.slice(int(rows[0]), len(rows)).replace_schema_metadata(None)
            ok += table_digest(_column_table({c: part.column(c).to_numpy() for c in part.column_names}, UNITS,
                                             {})) == meta[DIGEST_KEY]
    return ok


def read_all(folder: Path) -> int:
    return ds.dataset(str(folder), format="parquet").to_table().num_rows


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=10_000)
    parser.add_argument("--batch", type=int, default=250)
    parser.add_argument("--samples", type=int, default=201)
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args(argv)
    print(machine())
    print(f"{args.cases} cases of {args.samples} samples x 3 columns; batches of {args.batch}")
    times: dict[str, list[float]] = {}

    def clock(name: str, fn):
        start = time.perf_counter()
        value = fn()
        times.setdefault(name, []).append(time.perf_counter() - start)
        return value

    for _ in range(args.rounds):
        with tempfile.TemporaryDirectory(prefix="cjoint-bench-storage-") as tmp:
            root = Path(tmp)
            store = clock("write per case", lambda: write_per_case(root, args.cases, args.samples))
            folder = clock("write per batch", lambda: write_per_batch(root, args.cases, args.samples, args.batch))
            assert clock("resume per case", lambda: resume_per_case(store, args.cases)) == args.cases
            assert clock("resume per batch", lambda: resume_per_batch(folder)) == args.cases
            rows = clock("read per case", lambda: read_all(store.dir / "cases"))
            assert clock("read per batch", lambda: read_all(folder)) == rows == args.cases * args.samples
            size = {k: sum(p.stat().st_size for p in f.glob("*.parquet"))
                    for k, f in (("case", store.dir / "cases"), ("batch", folder))}
            shutil.rmtree(root / "per_case")
    for name, values in times.items():
        print(f"{name:18s} min {min(values):8.3f} s  median {statistics.median(values):8.3f} s")
    for what in ("write", "resume", "read"):
        a, b = times[f"{what} per batch"], times[f"{what} per case"]
        print(f"{what}: per batch / per case  min {min(a) / min(b):.3f}  median "
              f"{statistics.median(a) / statistics.median(b):.3f}")
    print(f"bytes: per case {size['case'] / 1e6:.1f} MB, per batch {size['batch'] / 1e6:.1f} MB")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
