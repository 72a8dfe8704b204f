"""Benchmark (c): start-up time of ``cjoint --help`` (target < 0.5 s), against a bare interpreter.

Each is run REPEATS times as a fresh process; the best and the median are printed (the
best is the least disturbed by other processes on a shared machine).

Run: python benchmarks/bench_startup.py
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time
from pathlib import Path

from _common import machine, ratios

REPEATS = 10


def wall(cmd: list[str]) -> list[float]:
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        times.append(time.perf_counter() - start)
    return times


def main() -> None:
    print(machine())
    script = Path(sys.executable).with_name("cjoint")
    cjoint = [str(script)] if script.exists() else [sys.executable, "-m", "runner.cli"]
    bare = wall([sys.executable, "-c", "pass"])
    helped = wall(cjoint + ["--help"])
    print(f"python -c pass: best {min(bare):.3f} s, median {statistics.median(bare):.3f} s")
    print(f"cjoint --help:  best {min(helped):.3f} s, median {statistics.median(helped):.3f} s "
          f"(target < 0.5 s; {REPEATS} runs of {' '.join(cjoint)} --help)")
    ratios("startup.help_vs_python_pass", min(helped) / min(bare), statistics.median(helped) / statistics.median(bare))


if __name__ == "__main__":
    main()
