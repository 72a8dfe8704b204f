"""numba's cold cost of the kernels a main job uses, per function, against an earlier commit.

    python benchmarks/bench_numba_compile.py [REV] [--rounds N]   # REV: default HEAD~1

Why: the main job on an empty numba cache (a fresh clone, a CPU or source change) spent ~23 s more
than on a warm one. This benchmark calls, in a fresh process with an empty NUMBA_CACHE_DIR, every
compiled entry the main job reaches (advance kernels polynomial law, gravity off/exact, serial and on
threads, forced phase and grid; the stroboscopic, Lyapunov and monodromy kernels serial and on
threads; the adaptive solvers' right-hand side), and records numba's own compile events
(``numba.core.event``, "numba:compile") per top-level function and signature. Then a second process on
the now filled cache gives the warm (cache load) cost. Both trees run with this interpreter and their
own source first on PYTHONPATH, alternating; prints per round the cold and warm wall time of the whole
set, the compile time per function of the last round, and the ratios new / old of the CPU time
(process time: on a shared machine wall time mostly measures the neighbours).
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
from pathlib import Path

from _common import ROOT, detached_checkout, machine, ratio

# Run in the child: the main job's kernel set, at sizes that take milliseconds once compiled.
CHILD = r"""
import json, os, sys, time
from numba.core import event as ev

events, stack = [], []


class Recorder(ev.Listener):
    # top-level compiles only (a callee's compile is inside its caller's), in wall and process CPU time
    # (the steadier one under load)

    def on_start(self, event):
        stack.append((time.perf_counter(), time.process_time()))

    def on_end(self, event):
        wall, cpu = stack.pop()
        if not stack:
            events.append([event.data["dispatcher"].py_func.__qualname__, str(event.data["args"]),
                           time.perf_counter() - wall, time.process_time() - cpu])


ev.register("numba:compile", Recorder())


ev.register("numba:compile", Recorder())
import numpy as np
from fmu_src.model import compiled, compiled_tangent as ct
from fmu_src.model.forcing import Harmonic
from fmu_src.model.gravity import Gravity
from fmu_src.model.systems import PendulumJoint

start, cpu = time.perf_counter(), time.process_time()
compiled.ready_target()
for mode in ("off", "exact"):
    joint = PendulumJoint(inertia=np.ones(2), forcing=Harmonic(1.0, 1.0), gravity=Gravity(mode=mode))
    for threads in (1, 2):
        # 2 cases x 110,000 steps: over PARALLEL_MIN_CASE_STEPS, so threads=2 takes the threaded kernel
        compiled.rk4_forced_periods(joint, np.zeros(2), 860, 128, sample_every=128, threads=threads)
        compiled.rk4_grid_batch(joint, np.array([0.0, 1.0]), np.zeros(2), 1e-5, threads=threads)
        ct.monodromy(joint, np.zeros(2), 860, 128, threads=threads)
    if mode == "off":
        for threads in (1, 2):
            ct.stroboscopic(joint, np.zeros(2), 860, 128, threads=threads)
            ct.lyapunov(joint, np.zeros(2), 860, 128, threads=threads)
    packed = compiled.pack(joint, (2,))
    compiled.lanes_rhs(packed.law, packed.gravity, packed.params, 1.0 / packed.params[:, 0], 0.0, np.zeros(4))
print(json.dumps({"wall": time.perf_counter() - start, "cpu": time.process_time() - cpu, "events": events}))
"""


def child(source: Path, cache: Path) -> dict:
    env = {**os.environ, "PYTHONPATH": str(source), "NUMBA_CACHE_DIR": str(cache)}
    out = subprocess.run([sys.executable, "-c", CHILD], cwd=source, env=env, check=True, capture_output=True,
                         text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("rev", nargs="?", default="HEAD~1", help="the earlier commit (default HEAD~1)")
    parser.add_argument("--rounds", type=int, default=2)
    args = parser.parse_args(argv)
    print(machine())
    walls: dict[str, dict[str, list[float]]] = {s: {"cold": [], "warm": []} for s in ("old", "new")}
    last: dict[str, list] = {}
    with tempfile.TemporaryDirectory(prefix="cjoint-bench-compile-") as tmp:
        with detached_checkout(args.rev, Path(tmp) / "old") as old:
            for k in range(args.rounds):
                for side, source in (("old", old), ("new", ROOT)):
                    cache = Path(tmp) / f"numba-{side}-{k}"
                    load = os.getloadavg()[0]
                    cold = child(source, cache)
                    warm = child(source, cache)
                    walls[side]["cold"].append(cold["cpu"])
                    walls[side]["warm"].append(warm["cpu"])
                    last[side] = cold["events"]
                    print(f"round {k + 1} {side}: cold {cold['wall']:.1f} s wall, {cold['cpu']:.1f} s CPU "
                          f"({sum(e[3] for e in cold['events']):.1f} s CPU in {len(cold['events'])} top-level "
                          f"compiles); warm {warm['wall']:.2f} s wall, {warm['cpu']:.2f} s CPU "
                          f"(load {load:.2f} .. {os.getloadavg()[0]:.2f})", flush=True)
    for side in ("old", "new"):
        print(f"{side}: top-level compiles of the last round")
        for name, sig, wall, cpu in sorted(last[side], key=lambda e: -e[3]):
            print(f"  {cpu:6.2f} s CPU ({wall:6.2f} s wall)  {name}  {sig[:90]}")
    for phase in ("cold", "warm"):
        for stat in (min, statistics.median):
            o, n = stat(walls["old"][phase]), stat(walls["new"][phase])
            print(f"{phase} CPU {stat.__name__}: old ({args.rev}) {o:.2f} s, new {n:.2f} s, new/old {n / o:.2f}")
            ratio(f"numba_compile.{phase}.vs_{args.rev}:{stat.__name__}", n / o, "<=1")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
