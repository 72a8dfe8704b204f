"""Benchmark: a 100-point frequency sweep, up and down, through the C FMU against the native batched RK4.

The hardening Duffing joint of tests/test_fmu_sweeps.py (I = 1, B = 0.1, tau = theta + theta^3,
T = 1 N m, gravity off), w from 0.8 to 4.5 rad/s (100 points, one hysteresis loop), 48 RK4
steps per period, a fixed 40 settling periods at each frequency (the same work on both
paths: no adaptive stop that rounding could move) and 4 measured periods. Native:
``forced.sweep.frequency_sweep`` (compiled RK4 kernels, the two directions one batch);
FMU: ``forced.sweep.frequency_sweep`` on ``fmu_periods.FmuEngine`` (FMPy on CompliantJoint.fmu, one instance,
the two directions as FMU state snapshots, one fmi2DoStep per period while settling, one per
RK4 step while measuring). The two are timed in interleaved rounds; the ratio is FMU / native
of the same round's figures (min and median over rounds). The amplitudes are compared too.

Run: python benchmarks/bench_fmu_sweep.py [rounds]
"""

from __future__ import annotations

import statistics
import sys
import time

import numpy as np

from _common import machine, ratios

from fmu_src.model import Gravity, Harmonic, PendulumJoint, PolynomialTorque
from runner.analysis.forced.fmu_periods import FmuEngine
from runner.analysis.forced.sweep import frequency_sweep

JOINT = PendulumJoint(1.0, 0.1, PolynomialTorque(1.0, 1.0), Gravity("off"), Harmonic(1.0, 1.0, 0.0))
OMEGAS = np.linspace(0.8, 4.5, 100)
SETTINGS = dict(settle_periods=40, measure_periods=4, steps_per_period=48, initial_settle_periods=40,
                settle_tol=None, predictor=True)


def main(rounds: int = 5) -> None:
    print(machine())
    methods = {"native": lambda: frequency_sweep(JOINT, OMEGAS, **SETTINGS),
               "fmu": lambda: frequency_sweep(JOINT, OMEGAS, engine=FmuEngine("c"), **SETTINGS)}
    results = {name: fn() for name, fn in methods.items()}  # warm-up: compile, build, load the FMU
    times = {name: [] for name in methods}
    for _ in range(rounds):
        for name, fn in methods.items():
            start = time.perf_counter()
            fn()
            times[name].append(time.perf_counter() - start)
    per_round = [f / n for f, n in zip(times["fmu"], times["native"])]
    steps = 2 * OMEGAS.size * (SETTINGS["settle_periods"] + SETTINGS["measure_periods"]) * SETTINGS["steps_per_period"]
    print(f"100-point sweep up and down, {steps:,} RK4 steps in all, {rounds} interleaved rounds")
    for name, t in times.items():
        print(f"  {name:6s}: min {min(t) * 1e3:8.1f} ms, median {statistics.median(t) * 1e3:8.1f} ms")
    print(f"  ratio fmu / native (per round): min {min(per_round):.1f}, median {statistics.median(per_round):.1f}")
    ratios("fmu_sweep.fmu_vs_native", min(per_round), statistics.median(per_round))
    nat, fmu = results["native"], results["fmu"]
    diff = max(np.max(np.abs(fmu.up.amplitude / nat.up.amplitude - 1)),
               np.max(np.abs(fmu.down.amplitude / nat.down.amplitude - 1)))
    print(f"  largest relative amplitude difference fmu vs native: {diff:.2e}")
    print(machine().split("; ")[-1])


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
