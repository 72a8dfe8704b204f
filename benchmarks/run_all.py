"""Run every benchmark of this folder, each in its own process, and sum up every ratio against its target.

    python benchmarks/run_all.py                  # all of ORDER, with the settings of SETTINGS (see "How long")
    python benchmarks/run_all.py --full           # each benchmark's own defaults (more cases and rounds: longer)
    python benchmarks/run_all.py sweep tangent    # a selection, in the order given
    CJOINT_BENCH_BASE=REV python benchmarks/run_all.py main_job   # the main job against REV (default 3498a93)
    CJOINT_BENCH_MAIN=DIR python benchmarks/run_all.py speed      # speed: re-run a filled main-job folder DIR

Each benchmark prints its own tables as it runs (shown here as they come) and one line
``RATIO <name> <value> <target>`` per ratio (``_common.ratio``); at the end run_all prints a table of every
ratio (min and median of interleaved rounds) against its target, each benchmark's exit code and time, and
the load average. A benchmark whose file is absent is skipped; one that fails is listed and the rest run.

Benchmarks are not tests: they measure ratios of times taken in one run (see BENCHMARKS.md for recorded
figures) and assert nothing about speed.

How long: see BENCHMARKS.md, "run_all and the benchmarks of issue 14" (the main job, two rounds of the release
and of this tree with numba compiling on both sides in the first, is the longest part).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from _common import load

HERE = Path(__file__).resolve().parent
ORDER = ("startup", "sweep", "tangent", "shooting", "regime_map", "small_sweep", "case_storage", "plotting",
         "dask", "cluster", "object_store", "fmu", "fmu_sweep", "speed", "main_job")
BASE = os.environ.get("CJOINT_BENCH_BASE", "3498a93")  # the release issue 14 was filed against
#: arguments of each benchmark in a default run_all (not with --full): enough rounds and cases for a ratio,
#: fewer than each benchmark's own defaults where those take long
SETTINGS: dict[str, list[str]] = {
    "shooting": ["--no-cold"],  # the cold-cache compile: a fresh numba cache in a subprocess, ~1 min
    "case_storage": ["--rounds", "2"],
    "plotting": ["--quick"],
    "dask": ["--cases", "1000", "--rounds", "3"],
    "cluster": ["--cases", "1000", "--rounds", "3"],
    "object_store": ["--cases", "200", "--rounds", "2"],
    "fmu_sweep": ["3"],
    "main_job": [BASE, "--rounds", "2"],  # ~5 min a round (both sides): round 1 compiles numba's kernels, 2 is warm
}
FULL: dict[str, list[str]] = {"main_job": [BASE]}  # --full: the benchmarks' defaults, the main job against BASE
RATIO_LINE = re.compile(r"^RATIO (\S+):(min|median) (\S+) (\S+)$")


@dataclass
class Outcome:
    name: str
    code: int | None = None  # None: skipped (no file)
    seconds: float = 0.0
    ratios: dict[str, dict[str, float]] = field(default_factory=dict)  # name -> {"min": v, "median": v}
    targets: dict[str, str] = field(default_factory=dict)


def run(name: str, args: list[str]) -> Outcome:
    """Run bench_<name>.py with ``args``, echoing its output and keeping its RATIO lines."""
    outcome = Outcome(name)
    script = HERE / f"bench_{name}.py"
    if not script.exists():
        print(f"== {name}: no {script.name}, skipped\n", flush=True)
        return outcome
    print(f"== {name} ({script.name} {' '.join(args)}; {load()})", flush=True)
    start = time.perf_counter()
    with subprocess.Popen([sys.executable, str(script), *args], cwd=HERE, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, bufsize=1) as proc:
        assert proc.stdout is not None
        for line in proc.stdout:
            print(line, end="", flush=True)
            m = RATIO_LINE.match(line.strip())
            if m:
                what, stat, value, target = m.groups()
                outcome.ratios.setdefault(what, {})[stat] = float(value)
                outcome.targets[what] = target
    outcome.code, outcome.seconds = proc.returncode, time.perf_counter() - start
    print(f"== {name}: exit {outcome.code}, {outcome.seconds:.0f} s\n", flush=True)
    return outcome


def met(value: float | None, target: str) -> bool | None:
    """Whether ``value`` meets ``target`` (``<=X`` / ``>=X``); None without a value or a target."""
    if value is None or target == "-":
        return None
    bound = float(target[2:])
    return value <= bound if target.startswith("<=") else value >= bound


def verdict(values: dict[str, float], target: str) -> str:
    on_min, on_median = met(values.get("min"), target), met(values.get("median"), target)
    if on_min is None and on_median is None:
        return ""
    if on_median is None:
        return "met (min)" if on_min else "NOT met"
    return "met" if on_median else ("min only" if on_min else "NOT met")


def summary(outcomes: list[Outcome], loads: tuple[str, str]) -> None:
    print("== summary: every ratio measured in this run (min and median of interleaved rounds) against its target")
    print(f"   {loads[0]} at the start, {loads[1]} at the end")
    rows = [(o.name, what, v, o.targets[what]) for o in outcomes for what, v in o.ratios.items()]
    width = max([len(what) for _, what, _, _ in rows] + [5])
    print(f"{'ratio':{width}s} {'min':>9s} {'median':>9s} {'target':>8s}  verdict")
    for _, what, v, target in rows:
        cells = [f"{v[s]:9.3g}" if s in v else f"{'-':>9s}" for s in ("min", "median")]
        print(f"{what:{width}s} {cells[0]} {cells[1]} {target:>8s}  {verdict(v, target)}")
    for o in outcomes:
        state = "skipped (no file)" if o.code is None else f"exit {o.code}, {o.seconds:.0f} s"
        note = "" if o.ratios or o.code is None else "; printed no RATIO line"
        print(f"  {o.name}: {state}{note}")


def main(argv: list[str]) -> int:
    full = "--full" in argv
    names = [a for a in argv if a != "--full"]
    unknown = [n for n in names if n not in ORDER]
    if unknown:
        print(f"unknown benchmark(s): {', '.join(unknown)} (known: {', '.join(ORDER)})", file=sys.stderr)
        return 2
    start_load = load()
    outcomes = [run(name, (FULL if full else SETTINGS).get(name, [])) for name in names or ORDER]
    summary(outcomes, (start_load, load()))
    failed = [o.name for o in outcomes if o.code]
    if failed:
        print(f"failed: {', '.join(failed)}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
