"""Run every benchmark in this folder, each in its own process, and print what each measured.

    python benchmarks/run_all.py            # all: startup, sweep, tangent, shooting, regime_map, dask, fmu, speed, main_job (if present)
    python benchmarks/run_all.py sweep dask # a selection
    CJOINT_BENCH_MAIN=DIR python benchmarks/run_all.py speed   # speed: re-run a filled main-job folder DIR

Benchmarks are not tests: they print times and ratios measured in one run (see
BENCHMARKS.md for recorded figures) and assert nothing about speed.
"""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ORDER = ("startup", "sweep", "tangent", "shooting", "regime_map", "dask", "fmu", "speed", "main_job", "plotting")


def main(argv: list[str]) -> int:
    names = argv or [n for n in ORDER if (HERE / f"bench_{n}.py").exists()]
    failed = []
    for name in names:
        script = HERE / f"bench_{name}.py"
        if not script.exists():
            print(f"== {name}: no {script.name}, skipped")
            continue
        print(f"== {name} ({script.name})", flush=True)
        start = time.perf_counter()
        rc = subprocess.run([sys.executable, str(script)], cwd=HERE).returncode
        print(f"== {name}: exit {rc}, {time.perf_counter() - start:.0f} s\n", flush=True)
        if rc:
            failed.append(name)
    if failed:
        print(f"failed: {', '.join(failed)}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
