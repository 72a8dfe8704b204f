"""The main job (`cjoint run studies/thesis`) against the same job at an earlier commit, as a ratio.

    python benchmarks/bench_main_job.py [REV] [--rounds N]    # REV: default CJOINT_BENCH_BASE or HEAD~1

Each round runs both checkouts into fresh result folders, alternating (old, new, old, new ...), so
both see the same machine; the earlier commit is checked out with `git worktree add --detach` into a
temporary folder and removed afterwards. Both run with this interpreter and their own source first on
PYTHONPATH, so the installed packages are the same. Each side gets its own empty numba cache
(NUMBA_CACHE_DIR in the temporary folder), so the first round pays numba's compilation on both sides
alike, whatever caches this tree holds already, and later rounds are warm on both. Prints each
round's wall time, the load average around it, min and median per side and their ratios (new / old).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import ROOT, detached_checkout, machine, ratio


def run_job(source: Path, out: Path, numba_cache: Path) -> float:
    """Wall time of one main job of the checkout ``source`` into the fresh folder ``out``."""
    env = {**os.environ, "PYTHONPATH": str(source), "NUMBA_CACHE_DIR": str(numba_cache)}
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "runner.cli", "run", "studies/thesis", "--out", str(out), "-q"],
                   cwd=source, env=env, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("rev", nargs="?", default=os.environ.get("CJOINT_BENCH_BASE", "HEAD~1"),
                        help="the earlier commit (default: CJOINT_BENCH_BASE or HEAD~1)")
    parser.add_argument("--rounds", type=int, default=2)
    args = parser.parse_args(argv)
    print(machine())
    times: dict[str, list[float]] = {"old": [], "new": []}
    with tempfile.TemporaryDirectory(prefix="cjoint-bench-main-") as tmp:
        with detached_checkout(args.rev, Path(tmp) / "old") as old:
            for k in range(args.rounds):
                for side, source in (("old", old), ("new", ROOT)):
                    load = os.getloadavg()[0]
                    wall = run_job(source, Path(tmp) / f"out-{side}-{k}", Path(tmp) / f"numba-{side}")
                    times[side].append(wall)
                    print(f"round {k + 1} {side}: {wall:.1f} s (load {load:.2f} .. {os.getloadavg()[0]:.2f})",
                          flush=True)
    for stat in (min, statistics.median):
        o, n = stat(times["old"]), stat(times["new"])
        print(f"{stat.__name__}: old ({args.rev}) {o:.1f} s, new {n:.1f} s, new/old {n / o:.2f}")
        ratio(f"main_job.vs_{args.rev}:{stat.__name__}", n / o, "<=0.2")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
