"""The thesis studies' case compute, study by study, against the same at an earlier commit.

    python benchmarks/bench_case_compute.py [REV] [--rounds N] [--studies a,b,...]

What the main job's cases cost without the runner around them: each study's cases run in one process
(batchable kinds in batches of the worker's size, as a pool worker runs them), every study of
studies/thesis one after another as the main process would, twice: the first pass pays the process's
loads (numba's target, each kernel from the disk cache), the second is warm. Rounds alternate the two
checkouts (old, new, old, new ...) in fresh processes, so both see the same machine; the earlier commit
is checked out with `git worktree add --detach` into a temporary folder (its numba cache is cold in
round 1: that round's first pass pays compiles, later rounds' do not). Prints per study the min and
median of the warm and first passes, both sides, their ratio, the sums, and the load.

``--cpu`` prints the warm pass's CPU time of the process (``time.process_time``) beside its wall time:
on a shared machine (load above the core count) wall time mostly measures the other users, while the
main job is bound by the CPU its cases take. ``--warm-repeats N`` times the warm pass N times per round
(min taken), so a round of a few short studies is less at the mercy of one busy moment.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from contextlib import nullcontext
from pathlib import Path

from _common import ROOT, detached_checkout, machine

BATCH = 32  # runner.execution.worker.BATCH


def measure(names: list[str], warm_repeats: int = 1) -> dict[str, list[float]]:
    """{study: [first pass s, warm pass s, first pass CPU s, warm pass CPU s]} for the checkout in the
    working directory (a fresh process); the warm pass is the fastest of ``warm_repeats``."""
    sys.path.insert(0, os.getcwd())  # before _common's ROOT: the side measured, not this checkout
    from runner.kinds import get_kind
    from runner.study.load import load_study

    def run(kind, cases):
        if kind.batchable and len(cases) > 1:
            for start in range(0, len(cases), BATCH):
                kind.run_batch(cases[start:start + BATCH], None)
        else:
            for case in cases:
                kind.run_case(case, None)

    out: dict[str, list[float]] = {}
    for name in names:
        study = load_study(Path("studies/thesis") / f"{name}.yaml")
        kind = get_kind(study.kind)
        cases = [kind.Study.model_validate(c.model_dump(mode="json")) for c in study.cases]
        walls, cpus = [], []
        for _ in range(1 + max(1, warm_repeats)):
            start, cpu = time.perf_counter(), time.process_time()
            run(kind, cases)
            walls.append(time.perf_counter() - start)
            cpus.append(time.process_time() - cpu)
        out[name] = [walls[0], min(walls[1:]), cpus[0], min(cpus[1:])]
    return out


def run_side(source: Path, names: list[str], warm_repeats: int = 1) -> dict[str, list[float]]:
    env = {**os.environ, "PYTHONPATH": str(source)}
    done = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--measure", ",".join(names),
                           "--warm-repeats", str(warm_repeats)],
                          cwd=source, env=env, check=True, capture_output=True, text=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("rev", nargs="?", default=os.environ.get("CJOINT_BENCH_BASE", "HEAD~1"))
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--studies", default="", help="comma-separated study names (default: all of studies/thesis)")
    parser.add_argument("--old-source", default=None,
                        help="an existing checkout of REV to run as the old side (its numba cache warm) instead of a "
                             "fresh worktree")
    parser.add_argument("--cpu", action="store_true", help="also print the warm passes' CPU time and its ratio")
    parser.add_argument("--warm-repeats", type=int, default=1, help="warm passes per round (the fastest counts)")
    parser.add_argument("--measure", default=None, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.measure is not None:
        print(json.dumps(measure(args.measure.split(","), args.warm_repeats)))
        return 0
    names = (args.studies.split(",") if args.studies
             else sorted(p.stem for p in (ROOT / "studies/thesis").glob("*.yaml")))
    print(machine())
    times: dict[str, list[dict[str, list[float]]]] = {"old": [], "new": []}
    with tempfile.TemporaryDirectory(prefix="cjoint-bench-compute-") as tmp:
        checkout = (nullcontext(Path(args.old_source)) if args.old_source
                    else detached_checkout(args.rev, Path(tmp) / "old"))
        with checkout as old:
            for k in range(args.rounds):
                for side, source in (("old", old), ("new", ROOT)):
                    load = os.getloadavg()[0]
                    got = run_side(source, [n for n in names if (source / "studies/thesis" / f"{n}.yaml").exists()],
                                   args.warm_repeats)
                    times[side].append(got)
                    print(f"round {k + 1} {side}: warm sum {sum(v[1] for v in got.values()):.1f} s, first sum "
                          f"{sum(v[0] for v in got.values()):.1f} s (load {load:.2f} .. {os.getloadavg()[0]:.2f})",
                          flush=True)

    def stats(side: str, name: str, which: int) -> tuple[float, float]:
        values = [r[name][which] for r in times[side] if name in r]
        return (min(values), statistics.median(values)) if values else (float("nan"), float("nan"))

    print(f"{'study':48s} {'old warm min/med':>17s} {'new warm min/med':>17s} {'ratio':>6s} "
          f"{'old first med':>13s} {'new first med':>13s}")
    totals = {key: 0.0 for key in ("ow", "nw", "of", "nf")}
    for name in names:
        (ow, owm), (nw, nwm) = stats("old", name, 1), stats("new", name, 1)
        of, nf = stats("old", name, 0)[1], stats("new", name, 0)[1]
        for key, value in zip(totals, (owm, nwm, of, nf)):
            totals[key] += 0.0 if value != value else value
        print(f"{name:48s} {ow:8.2f}/{owm:8.2f} {nw:8.2f}/{nwm:8.2f} {nwm / owm if owm else float('nan'):6.2f} "
              f"{of:13.2f} {nf:13.2f}")
    print(f"{'sum of medians':48s} {'':8s} {totals['ow']:8.2f} {'':8s} {totals['nw']:8.2f} "
          f"{totals['nw'] / totals['ow']:6.2f} {totals['of']:13.2f} {totals['nf']:13.2f}")
    if args.cpu:
        print(f"\nwarm pass, CPU time of the process [s]\n{'study':48s} {'old min/med':>17s} {'new min/med':>17s} "
              f"{'ratio min':>9s} {'ratio med':>9s}")
        sums = [0.0, 0.0, 0.0, 0.0]  # old min, old median, new min, new median
        for name in names:
            (oc, ocm), (nc, ncm) = stats("old", name, 3), stats("new", name, 3)
            if oc != oc or nc != nc:
                continue
            sums = [a + b for a, b in zip(sums, (oc, ocm, nc, ncm))]
            print(f"{name:48s} {oc:8.2f}/{ocm:8.2f} {nc:8.2f}/{ncm:8.2f} {nc / oc:9.2f} {ncm / ocm:9.2f}")
        print(f"{'sums':48s} {sums[0]:8.2f}/{sums[1]:8.2f} {sums[2]:8.2f}/{sums[3]:8.2f} "
              f"{sums[2] / sums[0]:9.2f} {sums[3] / sums[1]:9.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
