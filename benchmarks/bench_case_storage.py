"""One Parquet file per case against one per batch, for a 10,000-case sweep of small cases.

    python benchmarks/bench_case_storage.py [--cases N] [--batch B] [--samples S] [--rounds R]

Issue 14 asked whether one file per batch (with the per-case keys and checksums that resume needs)
beats one file per case; the store now writes one file per batch. Both layouts are written through
the real store (``StudyStore.write_batch``: table builder, per-case digests in the footer, atomic
write): "per case" as one-case batches (the degenerate batch, i.e. one file per case), "per batch"
as batches of B cases. Timed, in alternating rounds: writing the study, the resume check
(``StudyStore.verified_metas``: keys from the footers, then each file holding a candidate read once
and every case's content checked against its digest), and reading the whole study back with one
``pyarrow.dataset`` call (``StudyStore.case_dataset``). Prints min and median per layout and their
ratios.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from _common import machine
from runner.store import CaseOutput, StudyStore


def case_output(i: int, samples: int) -> CaseOutput:
    """A decaying oscillation of case i: what a small free-vibration sweep stores."""
    t = np.linspace(0.0, 2.0, samples)
    theta = 0.01 * (1 + i % 7) * np.exp(-0.3 * t) * np.cos(6.0 * t)
    return CaseOutput(i, {"time": t, "theta": theta, "omega": np.gradient(theta, t)}, UNITS,
                      {"key": f"k{i}", "scalars": {"theta_max_abs": float(np.max(np.abs(theta)))}})


UNITS = {"time": "s", "theta": "rad", "omega": "rad/s"}


def write(root: Path, name: str, n: int, samples: int, batch: int) -> StudyStore:
    store = StudyStore(root, name)
    store.prepare()
    for start in range(0, n, batch):
        store.write_batch([case_output(i, samples) for i in range(start, min(start + batch, n))], generation=1)
    return store


def resume(store: StudyStore, n: int) -> int:
    return len(store.verified_metas({i: f"k{i}" for i in range(n)}))


def read_all(store: StudyStore) -> int:
    return store.case_dataset().to_table().num_rows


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
            one = clock("write per case", lambda: write(root, "per_case", args.cases, args.samples, 1))
            many = clock("write per batch", lambda: write(root, "per_batch", args.cases, args.samples, args.batch))
            assert clock("resume per case", lambda: resume(one, args.cases)) == args.cases
            assert clock("resume per batch", lambda: resume(many, args.cases)) == args.cases
            rows = clock("read per case", lambda: read_all(one))
            assert clock("read per batch", lambda: read_all(many)) == rows == args.cases * args.samples
            size = {k: sum(p.stat().st_size for p in s.data_files()) for k, s in (("case", one), ("batch", many))}
            shutil.rmtree(one.dir)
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
