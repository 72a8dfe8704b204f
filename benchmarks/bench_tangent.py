"""Benchmark: the largest Lyapunov exponent of Ueda's oscillator with the compiled tangent kernels.

Ueda (1979): x'' + 0.05 x' + x^3 = 7.5 cos t, chaotic, largest exponent ~0.1 1/s. The run of
issue 14: 2,000 forcing periods x 256 RK4 steps, state and one tangent vector, renormalised
once per period, from (1, 0), no transient.

Methods, all in this process:
- kernel: ``fmu_src.model.compiled_tangent.lyapunov`` (general: any law, gravity mode, batch);
- hand loop: a minimal numba RK4 of the same state and tangent for this one equation (I = 1,
  nothing general), the forcing from a cosine table of one period's half steps as the kernels take it:
  the practical limit; and the same loop computing cos(t) at each stage (four cosines a step);
- numpy: ``runner.analysis.lyapunov.largest_lyapunov(kernels=False)`` (vectorised numpy variational RK4), timed
  on a shortened run and extrapolated per step (printed as such).
Then a batch of 64 starts: the kernel on 1 thread and on all threads against the hand loop run
64 times. Interleaved rounds (A B A B ...); min and median per method; ratios of each.

Run: python benchmarks/bench_tangent.py  (or benchmarks/run_all.py tangent)
"""

from __future__ import annotations

import math
import statistics
import time

import numpy as np

from _common import load, machine, ratios, timed

from fmu_src.model import Harmonic, PendulumJoint, PolynomialTorque
from fmu_src.model import compiled_tangent as ct
from runner.analysis.lyapunov import largest_lyapunov

import numba

PERIODS, SPP = 2000, 256
NUMPY_PERIODS = 10  # the numpy path takes minutes for the full run: timed on this many periods
BATCH, BATCH_PERIODS = 64, 200
ROUNDS = 15  # one case takes ~20 ms: many short rounds
UEDA = PendulumJoint(1.0, 0.05, PolynomialTorque(0.0, 1.0), forcing=Harmonic(7.5, 1.0))


@numba.njit(cache=True)
def _f(t, x, v, dx, dv):
    return v, 7.5 * math.cos(t) - 0.05 * v - x * x * x, dv, -3.0 * x * x * dx - 0.05 * dv


@numba.njit(cache=True)
def hand_loop(x0, v0, periods, spp):
    """Benettin by hand: RK4 of (x, v, dx, dv), renormalised each period; returns the exponent."""
    x, v, dx, dv = x0, v0, 1.0, 0.0
    h = 2.0 * math.pi / spp
    total = 0.0
    for p in range(periods):
        for i in range(spp):
            t = (p * spp + i) * h
            a1, b1, c1, d1 = _f(t, x, v, dx, dv)
            a2, b2, c2, d2 = _f(t + 0.5 * h, x + 0.5 * h * a1, v + 0.5 * h * b1, dx + 0.5 * h * c1, dv + 0.5 * h * d1)
            a3, b3, c3, d3 = _f(t + 0.5 * h, x + 0.5 * h * a2, v + 0.5 * h * b2, dx + 0.5 * h * c2, dv + 0.5 * h * d2)
            a4, b4, c4, d4 = _f(t + h, x + h * a3, v + h * b3, dx + h * c3, dv + h * d3)
            x += (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
            v += (h / 6.0) * (b1 + 2.0 * b2 + 2.0 * b3 + b4)
            dx += (h / 6.0) * (c1 + 2.0 * c2 + 2.0 * c3 + c4)
            dv += (h / 6.0) * (d1 + 2.0 * d2 + 2.0 * d3 + d4)
        norm = math.sqrt(dx * dx + dv * dv)
        total += math.log(norm)
        dx /= norm
        dv /= norm
    return total / (periods * 2.0 * math.pi)


@numba.njit(cache=True, inline="always")
def _g(c, x, v, dx, dv):
    return v, 7.5 * c - 0.05 * v - x * x * x, dv, -3.0 * x * x * dx - 0.05 * dv


@numba.njit(cache=True)
def table_loop(x0, v0, periods, spp):
    """The same Benettin run with the forcing from a cosine table of one period's half steps (w = 1, so the
    table repeats each period): no cosine in the loop, as the kernels do it. The practical limit."""
    x, v, dx, dv = x0, v0, 1.0, 0.0
    h = 2.0 * math.pi / spp
    tab = np.cos(0.5 * h * np.arange(2 * spp + 1))
    total = 0.0
    for p in range(periods):
        for i in range(spp):
            c0, c1, c2 = tab[2 * i], tab[2 * i + 1], tab[2 * i + 2]
            a1, b1, c1_, d1 = _g(c0, x, v, dx, dv)
            a2, b2, c2_, d2 = _g(c1, x + 0.5 * h * a1, v + 0.5 * h * b1, dx + 0.5 * h * c1_, dv + 0.5 * h * d1)
            a3, b3, c3_, d3 = _g(c1, x + 0.5 * h * a2, v + 0.5 * h * b2, dx + 0.5 * h * c2_, dv + 0.5 * h * d2)
            a4, b4, c4_, d4 = _g(c2, x + h * a3, v + h * b3, dx + h * c3_, dv + h * d3)
            x += (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
            v += (h / 6.0) * (b1 + 2.0 * b2 + 2.0 * b3 + b4)
            dx += (h / 6.0) * (c1_ + 2.0 * c2_ + 2.0 * c3_ + c4_)
            dv += (h / 6.0) * (d1 + 2.0 * d2 + 2.0 * d3 + d4)
        norm = math.sqrt(dx * dx + dv * dv)
        total += math.log(norm)
        dx /= norm
        dv /= norm
    return total / (periods * 2.0 * math.pi)


def interleaved(rounds: int, methods: dict) -> dict[str, list[float]]:
    """Wall times of each method over alternating rounds."""
    times: dict[str, list[float]] = {name: [] for name in methods}
    for _ in range(rounds):
        for name, fn in methods.items():
            start = time.perf_counter()
            fn()
            times[name].append(time.perf_counter() - start)
    return times


def report(title: str, times: dict[str, list[float]], limit: str, tags: dict[str, tuple[str, str]]) -> None:
    """The table of ``times`` against ``limit``, and a RATIO line per method in ``tags`` (name -> (tag, target))."""
    print(f"\n{title}  ({ROUNDS} interleaved rounds)")
    lo, med = min(times[limit]), statistics.median(times[limit])
    print(f"  {'method':48s} {'min':>9s} {'median':>9s}   {'min/limit':>9s} {'median/limit':>12s}")
    for name, ts in times.items():
        print(f"  {name:48s} {min(ts):8.3f}s {statistics.median(ts):8.3f}s   {min(ts) / lo:9.2f} "
              f"{statistics.median(ts) / med:12.2f}")
    for name, (tag, target) in tags.items():
        ratios(f"tangent.{tag}", min(times[name]) / lo, statistics.median(times[name]) / med, target)


def main() -> None:
    print(machine())
    print(f"problem: Ueda x'' + 0.05 x' + x^3 = 7.5 cos t, {PERIODS} periods x {SPP} RK4 steps "
          f"= {PERIODS * SPP:.3g} steps of state + tangent, from (1, 0)")
    y0 = np.array([1.0, 0.0])
    t_kernel, _ = timed(lambda: ct.lyapunov(UEDA, y0, 1, 8, threads=1))
    t_loop, _ = timed(lambda: (hand_loop(1.0, 0.0, 1, 8), table_loop(1.0, 0.0, 1, 8)))
    print(f"first call (numba compile, or load from its disk cache): kernel {t_kernel:.2f} s, hand loops {t_loop:.2f} s")

    kernel = ct.lyapunov(UEDA, y0, PERIODS, SPP, threads=1).exponent
    analysis = largest_lyapunov(UEDA, y0, transient_periods=0, periods=PERIODS, steps_per_period=SPP, kernels=True)
    loop, tabled = hand_loop(1.0, 0.0, PERIODS, SPP), table_loop(1.0, 0.0, PERIODS, SPP)
    print(f"exponents [1/s]: kernel {float(kernel):.4f}, largest_lyapunov {float(analysis.exponent):.4f} (converged: "
          f"{bool(analysis.converged)}), hand loop {tabled:.4f} (cos per stage: {loop:.4f}) (the trajectories decorrelate after ~60 periods, so "
          f"the kernel's and the loop's finite-time estimates agree statistically, not digit for digit)")
    kernel_name = "kernel (compiled_tangent.lyapunov), 1 thread"
    analysis_name = "largest_lyapunov (analysis layer, kernels)"
    times = interleaved(ROUNDS, {kernel_name: lambda: ct.lyapunov(UEDA, y0, PERIODS, SPP, threads=1),
                                 analysis_name: lambda: largest_lyapunov(UEDA, y0, transient_periods=0, periods=PERIODS,
                                                                         steps_per_period=SPP, kernels=True),
                                 "hand loop, cos(t) per stage": lambda: hand_loop(1.0, 0.0, PERIODS, SPP),
                                 "hand loop, cosine table (limit)": lambda: table_loop(1.0, 0.0, PERIODS, SPP)})
    t_np = [timed(lambda: largest_lyapunov(UEDA, y0, transient_periods=0, periods=NUMPY_PERIODS,
                                           steps_per_period=SPP, kernels=False))[0] for _ in range(2)]
    scale = PERIODS / NUMPY_PERIODS
    times[f"numpy largest_lyapunov (x{scale:.0f} from {NUMPY_PERIODS} periods)"] = [t * scale for t in t_np]
    report("one case", times, "hand loop, cosine table (limit)",
           {kernel_name: ("ueda_2000x256_kernel_vs_loop", "<=5"),
            analysis_name: ("ueda_2000x256_largest_lyapunov_vs_loop", "<=5"),
            "hand loop, cos(t) per stage": ("ueda_loop_cos_per_stage_vs_loop", "-"),
            next(n for n in times if n.startswith("numpy")): ("ueda_numpy_vs_loop_extrapolated", "-")})
    print(f"  {load()}")

    starts = np.array([np.linspace(0.5, 1.5, BATCH), np.zeros(BATCH)])
    threads = numba.config.NUMBA_NUM_THREADS
    ct.lyapunov(UEDA, starts, 1, 8, threads=threads)  # compile the parallel kernel outside the rounds

    def loop_batch():
        for k in range(BATCH):
            table_loop(starts[0, k], 0.0, BATCH_PERIODS, SPP)

    serial, parallel = "kernel, batch of 64, 1 thread", f"kernel, batch of 64, {threads} threads"
    times = interleaved(ROUNDS, {serial: lambda: ct.lyapunov(UEDA, starts, BATCH_PERIODS, SPP, threads=1),
                                 parallel: lambda: ct.lyapunov(UEDA, starts, BATCH_PERIODS, SPP, threads=threads),
                                 "hand loop x 64 (limit)": loop_batch})
    report(f"{BATCH} starts x {BATCH_PERIODS} periods x {SPP} steps", times, "hand loop x 64 (limit)",
           {serial: ("batch64_kernel_1_thread_vs_loop", "-"), parallel: (f"batch64_kernel_{threads}_threads_vs_loop", "-")})
    print(f"  {load()}")


if __name__ == "__main__":
    main()
