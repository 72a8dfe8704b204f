"""Benchmark: Newton shooting, Floquet exponents and a settled sweep step on the compiled tangent kernels vs numpy.

Problem: the thesis's Ch. 4 tau1 joint at T0 = 0.5 (studies/thesis/ch4_fig4_3_frequency_response.yaml)
across its resonance, 48 RK4 steps per period as the thesis sweeps take. Three calls of the
analysis layer, each with ``kernels=True`` (fmu_src.model.compiled_tangent) and ``kernels=False``
(the numpy variational RK4 it replaced), in interleaved rounds (A B A B ...), same process:
- ``shoot_orbit``: Newton from a coarse settle, 1 lane and a batch of 40 frequencies;
- ``floquet_exponent``: the monodromy over period-1 orbits, batch of 40 at 128 steps;
- ``largest_lyapunov``: 100 periods x 128 steps of the T0 = 9, w = 1.5 case.
Reported: min and median per method and the ratio numpy / kernels of each (the speed-up).
Then, unless --no-cold: the cold-cache first call of one (law, gravity) pair per kernel kind
(the state kernel of fmu_src.model.compiled and the three tangent kinds),
in a fresh process with NUMBA_CACHE_DIR an empty temporary folder (what CI pays once).

Run: python benchmarks/bench_shooting.py [--no-cold]  (or benchmarks/run_all.py shooting)
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

from _common import ROOT, load, machine, ratios, slug

from fmu_src.model import Harmonic, PendulumJoint, PolynomialTorque
from fmu_src.model import compiled_tangent as ct
from runner.analysis.forced.shooting import shoot_orbit
from runner.analysis.lyapunov import floquet_exponent, largest_lyapunov

ROUNDS = 5
SPP = 48


def tau1(amplitude, frequency) -> PendulumJoint:
    return PendulumJoint(1.0, 0.0295, PolynomialTorque(1.8356288902, 2.5743876963),
                         forcing=Harmonic(amplitude, frequency))


def problems() -> dict[str, dict[bool, object]]:
    """name -> {kernels: call}: each call runs the analysis function on one path."""
    out = {}
    for lanes in (1, 40):
        w = np.linspace(0.8, 2.0, lanes) if lanes > 1 else np.array([1.4])
        joint = tau1(0.5, w)
        start = ct.stroboscopic(joint, np.array([0.3, 0.0]), 60, SPP).state
        scale = np.linalg.norm(start, axis=0)
        out[f"shoot_orbit, {lanes} lane(s), {SPP} steps/period"] = {
            k: (lambda j=joint, s=start, w=w, sc=scale, k=k: shoot_orbit(j, s, w, SPP, 1e-10, sc, kernels=k))
            for k in (True, False)}
    w = np.linspace(0.8, 2.0, 40)
    joint = tau1(0.5, w)
    orbit = ct.stroboscopic(joint, np.array([0.3, 0.0]), 300, 128).state
    out["floquet_exponent, 40 lanes, 128 steps"] = {
        k: (lambda k=k: floquet_exponent(joint, orbit, np.ones(40, dtype=int), 128, kernels=k)) for k in (True, False)}
    periodic = tau1(9.0, 1.5)
    y0 = ct.stroboscopic(periodic, np.array([1.8, 0.0]), 200, 128).state
    out["largest_lyapunov, 1 lane, 100 x 128 steps"] = {
        k: (lambda k=k: largest_lyapunov(periodic, y0, transient_periods=0, periods=100, steps_per_period=128,
                                         kernels=k)) for k in (True, False)}
    return out


COLD = """
import sys, time
import numpy as np
from fmu_src.model import Harmonic, PendulumJoint, PolynomialTorque
from fmu_src.model import compiled, compiled_tangent as ct
j = PendulumJoint(1.0, 0.05, PolynomialTorque(0.0, 1.0), forcing=Harmonic(7.5, 1.0))
calls = {"state (compiled.py)": lambda: compiled.rk4_forced_periods(j, np.zeros(2), 1, 4, threads=1),
         "monodromy": lambda: ct.monodromy(j, np.zeros(2), 1, 4, threads=1),
         "lyapunov": lambda: ct.lyapunov(j, np.zeros(2), 1, 4, threads=1),
         "stroboscopic": lambda: ct.stroboscopic(j, np.zeros(2), 1, 4, threads=1)}
for name, call in calls.items():
    s = time.perf_counter()
    call()
    print(f"  {name:19s} first call {time.perf_counter() - s:6.2f} s", flush=True)
"""


def cold_compile() -> None:
    """First calls of one (polynomial, gravity exact) pair per kind on an empty numba cache, then warm."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache, PYTHONPATH=str(ROOT))
        for label in ("cold cache (compiles)", "warm cache (loads, new process)"):
            print(f"\n{label}, {load()}")
            subprocess.run([sys.executable, "-c", COLD], env=env, cwd=ROOT, check=True)


def main(argv: list[str]) -> None:
    print(machine())
    calls = problems()
    for paths in calls.values():  # compile or load the kernels outside the rounds
        paths[True]()
    times = {(name, k): [] for name in calls for k in (True, False)}
    for _ in range(ROUNDS):
        for name, paths in calls.items():
            for k in (True, False):
                start = time.perf_counter()
                paths[k]()
                times[name, k].append(time.perf_counter() - start)
    print(f"\n{ROUNDS} interleaved rounds; kernels = compiled tangent kernels, numpy = numpy variational RK4")
    print(f"  {'call':44s} {'kernels min/med':>17s} {'numpy min/med':>17s}   {'ratio min':>9s} {'ratio med':>9s}")
    for name in calls:
        kc, kn = times[name, True], times[name, False]
        print(f"  {name:44s} {min(kc) * 1e3:7.2f}/{statistics.median(kc) * 1e3:7.2f} ms "
              f"{min(kn) * 1e3:7.1f}/{statistics.median(kn) * 1e3:7.1f} ms   {min(kn) / min(kc):9.0f} "
              f"{statistics.median(kn) / statistics.median(kc):9.0f}")
    for name in calls:  # the speed-up of the kernels: numpy / kernels
        kc, kn = times[name, True], times[name, False]
        ratios(f"shooting.{slug(name)}_numpy_vs_kernels", min(kn) / min(kc),
               statistics.median(kn) / statistics.median(kc))
    print(f"  {load()}")
    if "--no-cold" not in argv:
        cold_compile()


if __name__ == "__main__":
    main(sys.argv[1:])
