"""Shared helpers of the benchmarks: the machine they ran on and interleaved timing.

The machine may be shared (other processes on the same cores), so absolute seconds
wander; the benchmarks report ratios of times measured in the same run, and time
competing methods in alternating rounds, keeping each method's best round.
"""

from __future__ import annotations

import os
import platform
import re
import sys
import subprocess
import time
from contextlib import contextmanager
from importlib import metadata
from pathlib import Path
from typing import Callable, Iterator

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:  # run as `python benchmarks/x.py` from anywhere
    sys.path.insert(0, str(ROOT))


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def machine() -> str:
    """One line naming the machine and the versions that matter for these timings."""
    def version(name: str) -> str:
        try:
            return metadata.version(name)
        except metadata.PackageNotFoundError:
            return "absent"

    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    return (f"machine: {os.cpu_count()} CPUs ({cpu_model()}), Python {platform.python_version()}, "
            f"numpy {version('numpy')}, scipy {version('scipy')}, numba {version('numba')}, "
            f"dask {version('distributed')}; load average {load}")


def best_of(rounds: int, methods: dict[str, Callable[[], object]]) -> dict[str, float]:
    """Best wall time of each method over ``rounds`` alternating rounds (A B C A B C ...)."""
    best = {name: float("inf") for name in methods}
    for _ in range(rounds):
        for name, fn in methods.items():
            start = time.perf_counter()
            fn()
            best[name] = min(best[name], time.perf_counter() - start)
    return best


def timed(fn: Callable[[], object]) -> tuple[float, object]:
    start = time.perf_counter()
    value = fn()
    return time.perf_counter() - start, value


def ratio(name: str, value: float, target: str = "-") -> None:
    """Print the line ``RATIO <name> <value> <target>`` that benchmarks/run_all.py gathers into its summary.

    ``name`` has no spaces and ends in ``:min`` (ratio of the best times, or the least of per-round ratios) or
    ``:median``; ``target`` is ``<=X``, ``>=X`` or ``-`` (none set). A benchmark prints its own table as well:
    this line is what run_all compares with the target.
    """
    if " " in name or ":" not in name:
        raise ValueError(f"a ratio's name is 'bench.what:stat' without spaces, got {name!r}")
    print(f"RATIO {name} {value:.4g} {target}", flush=True)


def ratios(name: str, low: float, median: float, target: str = "-") -> None:
    """``ratio`` of the min and of the median of a pair of interleaved timings (or of per-round ratios)."""
    ratio(f"{name}:min", low, target)
    ratio(f"{name}:median", median, target)


def slug(text: str) -> str:
    """A ratio name made of a method's label: 'shoot_orbit, 1 lane(s)' -> 'shoot_orbit_1_lane_s'."""
    return re.sub(r"[^A-Za-z0-9.]+", "_", text).strip("_").lower()


def load() -> str:
    return "load average " + " ".join(f"{x:.2f}" for x in os.getloadavg())


@contextmanager
def detached_checkout(rev: str, folder: Path) -> Iterator[Path]:
    """The commit ``rev`` of this repository checked out in ``folder`` (`git worktree add --detach`), for
    old-against-new benchmarks run with the same interpreter; the worktree is removed on leaving."""
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "-q", "--detach", str(folder), rev], check=True)
    try:
        yield folder
    finally:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(folder)], check=False)
