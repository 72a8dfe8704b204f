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

Second part, every figure of the main job, this tree against an earlier commit (default a195c8b, the
landing before the drawing was cut; issue 14):

    python benchmarks/bench_plotting.py --main-job [--folder DIR] [--rev REV] [--rounds N]

DIR is a filled main-job folder (``cjoint run studies/thesis --out DIR``; default CJOINT_BENCH_MAIN; without
either the main job is run once into a temporary folder first). The earlier commit's ``runner`` and claims are
unpacked with ``git archive`` into a temporary folder; each side draws its own copy of DIR in a fresh
process (``draw_every_figure.py``: kind figures and claim figures, timed inside that process, imports and
claim judging excluded), alternating old/new and swapping the order every round. Printed: each round's
drawing seconds (wall and CPU: in a main job the drawers share the cores with the cases, so CPU is what the
figures cost there) and the load average, min and median per side, and their ratios new/old. When
CJOINT_BENCH_MAIN is set, ``run_all.py plotting`` runs this part too.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

from _common import ROOT, machine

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


def draw_folder(source: Path, folder: Path) -> dict:
    """``draw_every_figure.py`` on ``folder`` in a fresh process with ``source``'s ``runner`` first on the path."""
    env = {**os.environ, "PYTHONPATH": str(source), "MPLBACKEND": "Agg"}
    done = subprocess.run([sys.executable, str(Path(__file__).with_name("draw_every_figure.py")), str(folder)],
                          cwd=source, env=env, check=True, capture_output=True, text=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main_job(argv: list[str]) -> None:
    parser = argparse.ArgumentParser(description="every figure of the main job: this tree against REV")
    parser.add_argument("--main-job", action="store_true")
    parser.add_argument("--folder", type=Path, default=os.environ.get("CJOINT_BENCH_MAIN"))
    parser.add_argument("--rev", default="a195c8b")
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args(argv)
    print(machine())
    with tempfile.TemporaryDirectory(prefix="cjoint-bench-figures-") as tmp:
        base = Path(tmp)
        old = base / "old-tree"
        old.mkdir()
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", args.rev, "runner", "results/reference"],
                                 check=True, capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", str(old)], input=archive, check=True)
        folder = args.folder
        if folder is None:
            folder = base / "filled"
            print("no --folder: running the main job once to fill one ...", flush=True)
            subprocess.run([sys.executable, "-m", "runner.cli", "run", "studies/thesis", "--out", str(folder), "-q"],
                           cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)}, check=True,
                           stdout=subprocess.DEVNULL)
        sides = {"old": old, "new": ROOT}
        copies = {side: base / f"{side}-folder" for side in sides}
        for side, copy in copies.items():
            shutil.copytree(folder, copy)
        times: dict[str, list[float]] = {side: [] for side in sides}
        cpu: dict[str, list[float]] = {side: [] for side in sides}
        for k in range(args.rounds):
            for side in (("old", "new") if k % 2 == 0 else ("new", "old")):
                load = os.getloadavg()[0]
                got = draw_folder(sides[side], copies[side])
                times[side].append(got["total_s"])
                cpu[side].append(got.get("cpu_s", float("nan")))
                print(f"round {k + 1} {side}: {got['figures']} figures of {got['studies']} studies, "
                      f"{got['total_s']:.1f} s (kind figures {got['kind_s']:.1f} s, claim figures "
                      f"{got['claims_s']:.1f} s; CPU {cpu[side][-1]:.1f} s), load {load:.1f} -> "
                      f"{os.getloadavg()[0]:.1f}", flush=True)
        for what, measured in (("wall", times), ("CPU", cpu)):
            for side, t in measured.items():
                print(f"{side} {what}: min {min(t):.1f} s, median {statistics.median(t):.1f} s")
            new, old_t = measured["new"], measured["old"]
            print(f"new / old {what}: min {min(new) / min(old_t):.2f}, "
                  f"median {statistics.median(new) / statistics.median(old_t):.2f} "
                  f"({args.rounds} alternating rounds against {args.rev})")


if __name__ == "__main__":
    if "--main-job" in sys.argv:
        main_job(sys.argv[1:])
    else:
        run()
        if os.environ.get("CJOINT_BENCH_MAIN"):
            main_job(["--main-job"])
