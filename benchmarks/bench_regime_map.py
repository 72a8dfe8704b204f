"""Benchmark: a regime map (period and largest Lyapunov exponent over T0 x w) against a hand-written numba loop.

The thesis's Ch. 4 tau1 in its normalised form, theta'' + 0.0295 theta' + 1.8356 theta + 2.5744 theta^3
= T0 cos(w t), from (0.8, 0), at the Ch. 4 settings of forced_response (RK4 128 steps per period,
300 transient periods, a 64-period window classified for periods up to 16 to 1e-6 of the attractor
size, then the Floquet exponent over the period found or Benettin's over 300 periods). Grid:
T0 = 4 .. 10, w = 1.2 .. 2.6, N x N points (100 x 100; 20 x 20 with --quick).

Methods, in this process, in alternating rounds:
- kind: ``RegimeMapKind.run_case`` on the validated study, all of it (lanes, kernels, classification,
  the table), with the compiled tangent kernels on 1 thread (CJOINT_NUMBA_THREADS=1), and on all;
- hand loop (limit): one numba function for this one equation doing the same steps per lane (state
  through transient and window with its bounds, the period test, then the 2x2 monodromy over the
  period or the Benettin run), one lane after another on one thread, a cosine table per period.
The ratio kind / hand loop (min and median of the rounds) is the figure; the target is <= 3.

Run: python benchmarks/bench_regime_map.py [--quick]  (or benchmarks/run_all.py regime_map)
"""

from __future__ import annotations

import math
import os
import statistics
import sys
import time

import numpy as np

from _common import machine, ratios

import numba

from runner.kinds import get_kind
from runner.study import load_study_text
from runner.study.limits import Limits

QUICK = "--quick" in sys.argv
N = 20 if QUICK else 100
ROUNDS = 3
I, B, A, Y = 1.0, 0.0295, 1.8356288902, 2.5743876963
SPP, TRANSIENT, WINDOW, MAX_PERIOD, RTOL, LYAP = 128, 300, 64, 16, 1e-6, 300
STUDY = f"""
name: bench_regime_map
kind: regime_map
model: {{inertia: {I}, damping: {B}, torque: {{law: polynomial, a: {A}, y: {Y}}}}}
forcing: {{amplitude: 5.5, frequency: 1.5}}
initial: {{theta: [0.8], omega: [0.0]}}
grid:
  x: {{parameter: forcing.amplitude, start: 4.0, stop: 10.0, num: {N}}}
  y: {{parameter: forcing.frequency, start: 1.2, stop: 2.6, num: {N}}}
integration: {{steps_per_period: {SPP}, transient_periods: {TRANSIENT}, window_periods: {WINDOW},
               max_period: {MAX_PERIOD}, period_rtol: {RTOL}, lyapunov_periods: {LYAP}}}
"""


@numba.njit(cache=True, inline="always")
def _acc(th, om, c, fc, bb, aa, yy):
    return fc * c - bb * om - aa * th - yy * th * th * th


@numba.njit(cache=True)
def hand_map(t0s, ws, th0, om0, spp, transient, window, max_period, rtol, lyap, period_out, exp_out):
    """Per lane, in the forcing phase tau = w t (h = 2 pi / spp): the steps regime_map takes."""
    h = 2.0 * math.pi / spp
    tab = np.cos(0.5 * h * np.arange(2 * spp + 1))
    strobe = np.empty((window + 1, 2))
    for lane in range(t0s.size):
        w = ws[lane]
        iw = 1.0 / (I * w)
        fc, bb, aa, yy, vw = t0s[lane] * iw, B * iw, A * iw, Y * iw, 1.0 / w
        th, om = th0, om0
        lo0, hi0, lo1, hi1 = th, th, om, om
        for k in range(transient + window):
            if k == transient:
                lo0, hi0, lo1, hi1 = th, th, om, om
                strobe[0, 0], strobe[0, 1] = th, om
            for i in range(spp):
                c0, c1, c2 = tab[2 * i], tab[2 * i + 1], tab[2 * i + 2]
                k1t, k1o = om * vw, _acc(th, om, c0, fc, bb, aa, yy)
                k2t, k2o = (om + 0.5 * h * k1o) * vw, _acc(th + 0.5 * h * k1t, om + 0.5 * h * k1o, c1, fc, bb, aa, yy)
                k3t, k3o = (om + 0.5 * h * k2o) * vw, _acc(th + 0.5 * h * k2t, om + 0.5 * h * k2o, c1, fc, bb, aa, yy)
                k4t, k4o = (om + h * k3o) * vw, _acc(th + h * k3t, om + h * k3o, c2, fc, bb, aa, yy)
                th += h / 6.0 * (k1t + 2.0 * k2t + 2.0 * k3t + k4t)
                om += h / 6.0 * (k1o + 2.0 * k2o + 2.0 * k3o + k4o)
                if k >= transient:
                    lo0, hi0, lo1, hi1 = min(lo0, th), max(hi0, th), min(lo1, om), max(hi1, om)
            if k >= transient:
                strobe[k - transient + 1, 0], strobe[k - transient + 1, 1] = th, om
        scale = max(hi0 - lo0, hi1 - lo1)
        period = 0
        for p in range(1, max_period + 1):
            worst = 0.0
            for n in range(window + 1 - p):
                d0, d1 = strobe[n + p, 0] - strobe[n, 0], strobe[n + p, 1] - strobe[n, 1]
                worst = max(worst, math.sqrt(d0 * d0 + d1 * d1))
            if worst <= rtol * scale:
                period = p
                break
        period_out[lane] = period
        # tangent: two columns (monodromy) for a periodic lane, one (Benettin) otherwise
        cols = 2 if period else 1
        runs = period if period else lyap
        x = np.array([[1.0, 0.0], [0.0, 1.0]])
        total = 0.0
        for k in range(runs):
            for i in range(spp):
                c0, c1, c2 = tab[2 * i], tab[2 * i + 1], tab[2 * i + 2]
                s1 = aa + 3.0 * yy * th * th
                k1t, k1o = om * vw, _acc(th, om, c0, fc, bb, aa, yy)
                t2, o2 = th + 0.5 * h * k1t, om + 0.5 * h * k1o
                s2 = aa + 3.0 * yy * t2 * t2
                k2t, k2o = o2 * vw, _acc(t2, o2, c1, fc, bb, aa, yy)
                t3, o3 = th + 0.5 * h * k2t, om + 0.5 * h * k2o
                s3 = aa + 3.0 * yy * t3 * t3
                k3t, k3o = o3 * vw, _acc(t3, o3, c1, fc, bb, aa, yy)
                t4, o4 = th + h * k3t, om + h * k3o
                s4 = aa + 3.0 * yy * t4 * t4
                k4t, k4o = o4 * vw, _acc(t4, o4, c2, fc, bb, aa, yy)
                for j in range(cols):
                    v, u = x[0, j], x[1, j]
                    a1, b1 = u * vw, -s1 * v - bb * u
                    a2, b2 = (u + 0.5 * h * b1) * vw, -s2 * (v + 0.5 * h * a1) - bb * (u + 0.5 * h * b1)
                    a3, b3 = (u + 0.5 * h * b2) * vw, -s3 * (v + 0.5 * h * a2) - bb * (u + 0.5 * h * b2)
                    a4, b4 = (u + h * b3) * vw, -s4 * (v + h * a3) - bb * (u + h * b3)
                    x[0, j] = v + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
                    x[1, j] = u + h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4)
                th += h / 6.0 * (k1t + 2.0 * k2t + 2.0 * k3t + k4t)
                om += h / 6.0 * (k1o + 2.0 * k2o + 2.0 * k3o + k4o)
            if not period:
                norm = math.sqrt(x[0, 0] ** 2 + x[1, 0] ** 2)
                total += math.log(norm)
                x[0, 0], x[1, 0] = x[0, 0] / norm, x[1, 0] / norm
        if period:
            tr, det = x[0, 0] + x[1, 1], x[0, 0] * x[1, 1] - x[0, 1] * x[1, 0]
            disc = 0.25 * tr * tr - det
            mu = math.sqrt(det) if disc < 0 else max(abs(0.5 * tr + math.sqrt(disc)), abs(0.5 * tr - math.sqrt(disc)))
            exp_out[lane] = math.log(mu) / (period * 2.0 * math.pi / w)
        else:
            exp_out[lane] = total / (lyap * 2.0 * math.pi / w)


def main() -> None:
    print(machine())
    case = load_study_text(STUDY, limits=Limits(max_steps=1e12)).cases[0]
    kind = get_kind("regime_map")
    xs, ys = case.axes()
    gx, gy = np.meshgrid(xs, ys)
    t0s, ws = gx.ravel().copy(), gy.ravel().copy()
    period, exponent = np.zeros(t0s.size, np.int64), np.zeros(t0s.size)
    print(f"problem: tau1 regime map {N} x {N} over T0 = 4..10, w = 1.2..2.6 from (0.8, 0); {SPP} steps per period, "
          f"{TRANSIENT} + {WINDOW} periods, periods up to {MAX_PERIOD}, Floquet or {LYAP} Benettin periods")
    start = time.perf_counter()
    hand_map(t0s[:2], ws[:2], 0.8, 0.0, 8, 2, 3, 1, RTOL, 2, period[:2], exponent[:2])
    print(f"first call of the hand loop (numba compile, or load from its disk cache): {time.perf_counter() - start:.2f} s")
    start = time.perf_counter()
    small = load_study_text(STUDY.replace(f"num: {N}", "num: 2")).cases[0]
    kind.run_case(small)
    print(f"first small kind run (kernels compile or load from the disk cache): {time.perf_counter() - start:.2f} s")

    threads = numba.config.NUMBA_NUM_THREADS
    results: dict[str, object] = {}

    def kind_run(n_threads: int):
        def run():
            os.environ["CJOINT_NUMBA_THREADS"] = str(n_threads)
            try:
                results[f"kind{n_threads}"] = kind.run_case(case)
            finally:
                os.environ.pop("CJOINT_NUMBA_THREADS", None)
        return run

    methods = {"kind (RegimeMapKind.run_case), 1 thread": kind_run(1),
               "hand loop (limit), 1 thread": lambda: hand_map(t0s, ws, 0.8, 0.0, SPP, TRANSIENT, WINDOW, MAX_PERIOD,
                                                               RTOL, LYAP, period, exponent)}
    if threads > 1:
        methods[f"kind, {threads} threads"] = kind_run(threads)
    times: dict[str, list[float]] = {name: [] for name in methods}
    loads = []
    for _ in range(ROUNDS):
        for name, fn in methods.items():
            t = time.perf_counter()
            fn()
            times[name].append(time.perf_counter() - t)
        loads.append(os.getloadavg()[0])
    limit = "hand loop (limit), 1 thread"
    lo, med = min(times[limit]), statistics.median(times[limit])
    print(f"\n{N} x {N} = {N * N} lanes ({ROUNDS} interleaved rounds)")
    print(f"  {'method':44s} {'min':>9s} {'median':>9s}   {'min/limit':>9s} {'median/limit':>12s}")
    for name, ts in times.items():
        print(f"  {name:44s} {min(ts):8.2f}s {statistics.median(ts):8.2f}s   {min(ts) / lo:9.2f} "
              f"{statistics.median(ts) / med:12.2f}")
    for name in methods:
        if name != limit:
            tag = "kind_1_thread" if name.endswith("1 thread") else f"kind_{threads}_threads"
            ratios(f"regime_map.{N}x{N}_{tag}_vs_loop", min(times[name]) / lo, statistics.median(times[name]) / med,
                   "<=3" if N == 100 else "-")
    table = results["kind1"].trajectory.columns
    kind_period = np.nan_to_num(np.asarray(table["period"], dtype=float)).astype(int)
    same = kind_period == period
    both = same & (period > 0)
    print(f"  agreement: period equal on {same.mean():.4f} of the lanes; exponent of the periodic lanes "
          f"max |diff| {np.max(np.abs(np.asarray(table['lyapunov_exponent'])[both] - exponent[both])):.2e} 1/s; "
          f"periodic {np.mean(period > 0):.3f}, Floquet lanes {np.mean(np.asarray(table['lyapunov_method']) == 'floquet'):.3f}")
    print(f"  load average (1 min) after each round: {' '.join(f'{x:.2f}' for x in loads)}")


if __name__ == "__main__":
    main()
