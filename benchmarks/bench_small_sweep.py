"""A 10,000-case small sweep through `cjoint run` against its own compute-plus-write floor (issue 14, ≤ 2).

    python benchmarks/bench_small_sweep.py [--cases N] [--rounds R] [--workers W]

The sweep: free vibration of the joint from N starting angles, 2 s at dt = 0.01 (201 samples of
time, theta, omega, alpha per case, like BENCHMARKS.md (h)). Timed, in alternating rounds:

- **run**: `cjoint run STUDY --out TMP --no-report --workers W` in a fresh process (start-up,
  planning, the workers, one batch file per batch, the manifest, units, provenance, the figure);
- **floor**: in this process, the same cases computed through the kind's batched kernel
  (``Kind.run_batch`` over all cases at once, validated from the same study file) plus writing
  the same arrays to one Parquet file once (zstd, as the store writes). The floor does the per-case
  physics the study stores (the kind's scalars: the static equilibrium, the refined extremes, the
  period), not the kernel alone; what it leaves out is the runner's own work (start-up, planning,
  workers, per-batch files with keys and digests, manifest, provenance, the figure).

Prints min and median of each and run / floor. The floor runs on one core; the run uses W worker
processes (default: every core), as a user's run does.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import ROOT, machine, ratios

STUDY = """\
name: small_sweep
kind: free_vibration
model:
  inertia: 1.0
  damping: 0.05
  torque: {{law: polynomial, a: 1.0, y: 0.5}}
initial: {{theta: 0.1}}
simulation: {{t_end: 2, dt: 0.01, method: rk4, step: 0.01}}
sweep:
  parameters:
    initial.theta: {{start: 0.01, stop: 1.0, num: {cases}}}
"""


def run_cli(study: Path, workers: int) -> float:
    with tempfile.TemporaryDirectory(prefix="cjoint-bench-small-") as out:
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "runner.cli", "run", str(study), "--out", out, "-q", "--no-report",
                        "--workers", str(workers)], cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
        elapsed = time.perf_counter() - start
        cases = Path(out) / "small_sweep" / "cases"
        files = len(list(cases.glob("batch-*.parquet")))
        print(f"  run: {elapsed:.2f} s, {files} batch files", flush=True)
        return elapsed


def floor(study: Path) -> float:
    """Compute every case through the kind's batched kernel and write the arrays to Parquet once."""
    import numpy as np
    import pyarrow as pa
    import pyarrow.parquet as pq

    from runner.kinds import get_kind
    from runner.study.load import load_studies

    start = time.perf_counter()
    loaded = load_studies([study])[0]
    kind = get_kind(loaded.kind)
    cases = [kind.Study.model_validate(c.model_dump(mode="json")) for c in loaded.cases]
    results = kind.run_batch(cases, None)
    columns: dict[str, list[np.ndarray]] = {}
    for result in results:
        traj = result.trajectory
        for name, values in {"time": traj.time, **traj.columns}.items():
            columns.setdefault(name, []).append(np.asarray(values))
    table = pa.table({name: np.concatenate(parts) for name, parts in columns.items()})
    with tempfile.TemporaryDirectory(prefix="cjoint-bench-floor-") as out:
        pq.write_table(table, Path(out) / "all.parquet", compression="zstd")
    elapsed = time.perf_counter() - start
    print(f"  floor: {elapsed:.2f} s ({len(results)} cases, {table.num_rows} rows)", flush=True)
    return elapsed


def main(argv: list[str]) -> int:
    import os

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=10_000)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    args = parser.parse_args(argv)
    print(machine())
    times: dict[str, list[float]] = {"run": [], "floor": []}
    with tempfile.TemporaryDirectory(prefix="cjoint-bench-study-") as tmp:
        study = Path(tmp) / "small_sweep.yaml"
        study.write_text(STUDY.format(cases=args.cases))
        floor(study)  # warm the compiled kernels' caches and the imports once, untimed
        for _ in range(args.rounds):
            times["run"].append(run_cli(study, args.workers))
            times["floor"].append(floor(study))
    for name, values in times.items():
        print(f"{name:6s} min {min(values):7.2f} s  median {statistics.median(values):7.2f} s")
    print(f"run / floor ({args.cases} cases, {args.workers} workers): min {min(times['run']) / min(times['floor']):.2f}"
          f"  median {statistics.median(times['run']) / statistics.median(times['floor']):.2f}  (target <= 2)")
    ratios("small_sweep.run_vs_floor", min(times["run"]) / min(times["floor"]),
           statistics.median(times["run"]) / statistics.median(times["floor"]), "<=2")
    print(machine())
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
