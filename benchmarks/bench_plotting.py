"""Benchmark: drawing the figure of a 2,000-case free-vibration sweep, all case files read against a sample.

The study is run once (RK4, t_end 1 s, dt 0.01 s: 101 samples per case) into a temporary folder; then,
in this process and in alternating rounds, the free_vibration figure is drawn two ways:
- before: what the plotting layer did until issue 14: every case file read (``StoredStudy.ok_cases``,
  listed), the first ``MAX_PLOTTED_CASES`` of them drawn;
- after: ``plot_study`` as it is now: a sample of ``MAX_PLOTTED_CASES`` cases chosen from the manifest
  (evenly spread, first and last), only their case files read.
Both draw the same figure (``time_and_phase``, 12 lines) from the same Parquet files, so the ratio is the cost of
reading the rest. Printed: min and median of the rounds, the ratio of each, the case files read, the memory
held by the read frames (tracemalloc peak, one extra round each), and the load average.

Run: python benchmarks/bench_plotting.py [--quick]  (--quick: 500 cases)
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

from _common import machine

from runner.cli import main
from runner.plotting import common, plot_study
from runner.store import StoredStudy, StudyStore

QUICK = "--quick" in sys.argv
CASES = 500 if QUICK else 2000
ROUNDS = 5

STUDY = f"""\
name: sweep
kind: free_vibration
title: "free vibration from {CASES} starts"
model:
  inertia: 1.0
  damping: 0.1
  torque: {{law: polynomial, a: 1.0, y: 0.5}}
  gravity: {{mode: off}}
initial: {{theta: 0.1, omega: 0}}
simulation: {{t_end: 1, dt: 0.01}}
sweep:
  parameters:
    initial.theta: {{start: 0.01, stop: 1.0, num: {CASES}}}
"""


def before(store: StudyStore) -> int:
    """The plotting layer before issue 14: every case file read, the first MAX_PLOTTED_CASES drawn."""
    stored = StoredStudy.open(store)
    cases = list(stored.ok_cases())
    first = cases[:common.MAX_PLOTTED_CASES]
    sample = common.Sample([row for row, _, _ in first], len(first))  # the old figure: no sample note
    common.time_and_phase(stored, store.plot_path("free_vibration.png"), common.title_of(stored),
                          difference=True, sample=sample, cases=first)
    return len(cases)


def after(store: StudyStore) -> int:
    reads = []
    original = store.read_case

    def counted(index, verify=False):
        reads.append(index)
        return original(index, verify)

    store.read_case = counted  # this store object only: counts the files this way reads
    try:
        plot_study("free_vibration", StoredStudy.open(store))
    finally:
        del store.read_case
    return len(reads)


def run() -> None:
    with tempfile.TemporaryDirectory(prefix="cjoint-bench-plotting-") as tmp:
        (Path(tmp) / "sweep.yaml").write_text(STUDY)
        start = time.perf_counter()
        assert main(["run", str(Path(tmp) / "sweep.yaml"), "--out", str(Path(tmp) / "out"), "-q",
                     "--workers", "1", "--no-report"]) == 0
        print(f"study: {CASES} cases run and stored in {time.perf_counter() - start:.1f} s")
        store = StudyStore(Path(tmp) / "out", "sweep")
        methods = {"before (every case file read)": before, "after (a sample read)": after}
        times: dict[str, list[float]] = {name: [] for name in methods}
        read: dict[str, int] = {}
        for _ in range(ROUNDS):
            for name, fn in methods.items():
                t0 = time.perf_counter()
                read[name] = fn(store)
                times[name].append(time.perf_counter() - t0)
        held = {}
        for name, fn in methods.items():
            tracemalloc.start()
            fn(store)
            held[name] = tracemalloc.get_traced_memory()[1] / 2**20
            tracemalloc.stop()
        base = times["before (every case file read)"]
        for name in methods:
            t = times[name]
            print(f"{name:32s} min {min(t):7.3f} s  median {statistics.median(t):7.3f} s  "
                  f"({1e3 * min(t) / CASES:.2f} ms per case)  case files read {read[name]:5d}  "
                  f"peak traced memory {held[name]:6.1f} MiB")
        a = times["after (a sample read)"]
        median = statistics.median(base) / statistics.median(a)
        print(f"ratio before/after: min {min(base) / min(a):.1f}x, median {median:.1f}x ({ROUNDS} alternating rounds)")
        print(machine())


if __name__ == "__main__":
    run()
