"""Benchmark (a): a 200-point omega sweep, up and down, 200 periods per point, 100 RK4 steps per period.

The joint is the thesis's Ch. 4 tau1 in its normalised form (model.md section 5):
theta'' + 0.0295 theta' + 1.8356 theta + 2.5744 theta^3 = 0.6699 cos(w t), gravity off,
w from 0.5 to 3.0 rad/s.

Two shapes of the same work (4e6 RK4 steps per direction):
- sweep: a quasi-static sweep, the state carried from each frequency to the next (what
  forced.sweep.frequency_sweep does); the up and down sweeps are the batch (2 lanes);
- lanes: the 200 frequencies x 2 starts (rest, and theta = 1.5 rad) as 400 independent cases
  advanced together (the shape in which a batched path can amortise per-step overhead).

Methods: the native batched path (fmu_src.model.compiled, serial and on all threads; and the
vectorised numpy RK4 of compiled.numpy_forced_periods, the fallback without numba), a hand-written compiled
RK4 loop for the same steps (one case at a time: the practical limit), and a per-case scipy solve_ivp
DOP853 loop (rtol 1e-9, atol 1e-10; and at looser tolerances that match RK4's accuracy). The
numpy path and solve_ivp are timed on a subset of points and extrapolated (printed as such).
Accuracy: every method against DOP853 at rtol 1e-11 on the subset, from the same start states.
The kernel alone: one case, KERNEL_PERIODS periods in one call of the (polynomial, gravity off) kernel
against the hand loop on the same steps, in interleaved rounds (min and median of the per-round ratios).

Run: python benchmarks/bench_sweep.py [--kernel: the kernel-alone comparison only]  (or benchmarks/run_all.py)
"""

from __future__ import annotations

import math
import sys

import numpy as np

from _common import best_of, machine, ratio, ratios, timed

from fmu_src.model import Harmonic, PendulumJoint, PolynomialTorque
from fmu_src.model import compiled

import numba
from scipy.integrate import solve_ivp

B0, A0, Y0, T0 = 0.0295, 1373.4157 / 748.199, 1926.1543 / 748.199, 0.6699
OMEGAS = np.linspace(0.5, 3.0, 200)
PERIODS, SPP, SAMPLE, MEASURED = 200, 100, 10, 10  # amplitude = max |theta| over the last MEASURED periods
SUBSET = (60, 140)  # sweep points timed with the slow methods (both directions)
MATCHED_RTOL = (1e-6, 1e-7)  # DOP853 tolerances near the RK4 accuracy ("equal accuracy")
KERNEL_PERIODS, KERNEL_ROUNDS, KERNEL_OMEGA = 2000, 9, 1.3


def joint(freq) -> PendulumJoint:
    return PendulumJoint(inertia=1.0, damping=B0, torque=PolynomialTorque(A0, Y0), forcing=Harmonic(T0, freq))


def amplitude(samples: np.ndarray) -> np.ndarray:
    """max |theta| over the last MEASURED periods of samples (n, 2, ...) taken every SAMPLE steps."""
    tail = MEASURED * SPP // SAMPLE + 1
    return np.max(np.abs(samples[-tail:, 0]), axis=0)


# --------------------------------------------------------------------------- the practical limit

@numba.njit(cache=True)
def _f(t, th, om, w):
    return om, T0 * math.cos(w * t) - B0 * om - A0 * th - Y0 * th**3  # inertia 1


@numba.njit(cache=True)
def compiled_loop(omegas, th0, om0, carry, periods, spp, amps):
    """Plain scalar RK4, one case after another (state carried when ``carry``): no batching, no
    generality, nothing but the arithmetic. Returns the final state of the last case."""
    th, om = th0[0], om0[0]
    last = (periods - MEASURED) * spp
    for k in range(omegas.shape[0]):
        if not carry:
            th, om = th0[k], om0[k]
        w = omegas[k]
        h = 2.0 * math.pi / w / spp
        amp = abs(th) if last == 0 else 0.0
        for i in range(periods * spp):
            t = i * h
            a1, b1 = _f(t, th, om, w)
            a2, b2 = _f(t + 0.5 * h, th + 0.5 * h * a1, om + 0.5 * h * b1, w)
            a3, b3 = _f(t + 0.5 * h, th + 0.5 * h * a2, om + 0.5 * h * b2, w)
            a4, b4 = _f(t + h, th + h * a3, om + h * b3, w)
            th += (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
            om += (h / 6.0) * (b1 + 2.0 * b2 + 2.0 * b3 + b4)
            if i + 1 >= last and (i + 1) % SAMPLE == 0:
                amp = max(amp, abs(th))
        amps[k] = amp
    return th, om


# --------------------------------------------------------------------------- the native batched path

def sweep_batched(threads: int | None, periods: int = PERIODS, record: bool = False):
    """Up and down sweeps as one batch of 2, state carried; returns amplitudes (n, 2) on ascending omega
    [and the start states (n, 2, 2) of each step i of the sweep: up at OMEGAS[i], down at OMEGAS[n-1-i]]."""
    n = OMEGAS.size
    state = np.zeros((2, 2))
    amps, starts = np.empty((n, 2)), np.empty((n, 2, 2))
    for i in range(n):
        starts[i] = state
        out = compiled.rk4_forced_periods(joint(np.array([OMEGAS[i], OMEGAS[n - 1 - i]])), state, periods, SPP,
                                          SAMPLE, threads=threads)
        state = out[-1]
        amps[i, 0], amps[n - 1 - i, 1] = amplitude(out)  # both directions indexed by ascending omega
    return (amps, starts) if record else amps


def loop_sweep() -> np.ndarray:
    amps = np.empty((OMEGAS.size, 2))
    for d, omegas in enumerate((OMEGAS, OMEGAS[::-1].copy())):
        a = np.empty(OMEGAS.size)
        compiled_loop(omegas, np.zeros(1), np.zeros(1), True, PERIODS, SPP, a)
        amps[:, d] = a if d == 0 else a[::-1]
    return amps


def lane_states() -> tuple[np.ndarray, np.ndarray]:
    freq = np.concatenate([OMEGAS, OMEGAS])
    y0 = np.zeros((2, freq.size))
    y0[0, OMEGAS.size:] = 1.5
    return freq, y0


def lanes_batched(threads: int | None, periods: int = PERIODS) -> np.ndarray:
    freq, y0 = lane_states()
    return amplitude(compiled.rk4_forced_periods(joint(freq), y0, periods, SPP, SAMPLE, threads=threads))


def lanes_loop() -> np.ndarray:
    freq, y0 = lane_states()
    amps = np.empty(freq.size)
    compiled_loop(freq, y0[0].copy(), y0[1].copy(), False, PERIODS, SPP, amps)
    return amps


def numpy_periods(freq, y0: np.ndarray, periods: int) -> np.ndarray:
    """The vectorised numpy RK4 on the same steps (integrate_periods now takes the compiled path)."""
    return compiled.numpy_forced_periods(joint(freq), np.array(y0, dtype=float), periods * SPP, SAMPLE,
                                         2 * np.pi / SPP, 0.0)


def kernel_alone() -> None:
    """Per-step cost of the sweep kernel against the hand loop: one case, one call each, alternating."""
    w = np.array([KERNEL_OMEGA])
    amps = np.empty(1)

    def kernel():
        return compiled.rk4_forced_periods(joint(w), np.zeros(2), KERNEL_PERIODS, SPP, SPP, threads=1)

    def loop():
        return compiled_loop(w, np.zeros(1), np.zeros(1), True, KERNEL_PERIODS, SPP, amps)
    kernel(), loop()
    tk, tl = [], []
    for _ in range(KERNEL_ROUNDS):
        for fn, ts in ((kernel, tk), (loop, tl)):
            t, _ = timed(fn)
            ts.append(t)
    per_round = np.array(tk) / np.array(tl)
    steps = KERNEL_PERIODS * SPP
    print(f"\nthe kernel alone: 1 case, {steps:.0e} RK4 steps per call, {KERNEL_ROUNDS} interleaved rounds")
    print(f"  kernel {min(tk) / steps * 1e9:.1f} ns/step (median {np.median(tk) / steps * 1e9:.1f}), hand loop "
          f"{min(tl) / steps * 1e9:.1f} ns/step (median {np.median(tl) / steps * 1e9:.1f}); kernel / loop: "
          f"min {per_round.min():.2f} x, median {np.median(per_round):.2f} x")
    ratios("sweep.kernel_vs_loop_per_step", float(per_round.min()), float(np.median(per_round)), "<=1.5")


def dop853(w: float, y0: np.ndarray, rtol: float, atol: float) -> np.ndarray:
    """One case over PERIODS periods, sampled like the RK4 paths: (n, 2)."""
    n_out = PERIODS * SPP // SAMPLE
    t_eval = (2 * np.pi / w) * SAMPLE / SPP * np.arange(n_out + 1)
    sol = solve_ivp(joint(w).rhs, (0.0, t_eval[-1]), y0, method="DOP853", t_eval=t_eval, rtol=rtol, atol=atol)
    assert sol.success, sol.message
    return sol.y.T


def main() -> None:
    print(machine())
    print(f"problem: {OMEGAS.size} frequencies x (up, down), {PERIODS} periods each, {SPP} RK4 steps per period "
          f"= {OMEGAS.size * PERIODS * SPP:.3g} steps per direction")
    threads = numba.config.NUMBA_NUM_THREADS
    t_first, _ = timed(lambda: compiled.rk4_forced_periods(joint(np.array([1.0, 2.0])), np.zeros(2), 1, SPP, SAMPLE))
    t_first_loop, _ = timed(lambda: compiled_loop(np.ones(1), np.zeros(1), np.zeros(1), True, 1, SPP, np.empty(1)))
    print(f"first call (numba compile, or load from its disk cache): kernels {t_first:.2f} s, "
          f"hand loop {t_first_loop:.2f} s")

    # ---- sweep (state carried): batch of 2
    amps_b, starts = sweep_batched(1, record=True)
    times = best_of(2, {"batched compiled, 1 thread": lambda: sweep_batched(1),
                        f"batched compiled, {threads} threads": lambda: sweep_batched(threads),
                        "compiled loop (limit)": loop_sweep})
    amps_loop = loop_sweep()
    # numpy batched path and per-case solve_ivp on the subset points, from the sweep's own start states
    n, n_sub = OMEGAS.size, len(SUBSET)
    pairs = [np.array([OMEGAS[i], OMEGAS[n - 1 - i]]) for i in SUBSET]
    t_np, np_out = timed(lambda: [numpy_periods(p, starts[i], PERIODS) for p, i in zip(pairs, SUBSET)])
    times["batched numpy (extrapolated)"] = t_np * n / n_sub
    cases = [(p[d], starts[i][:, d]) for p, i in zip(pairs, SUBSET) for d in (0, 1)]
    t_ivp, ivp = timed(lambda: [dop853(w, y, 1e-9, 1e-10) for w, y in cases])
    times["solve_ivp DOP853 rtol 1e-9 per case (extrapolated)"] = t_ivp * 2 * n / len(cases)
    matched = {}
    for rtol in MATCHED_RTOL:
        t_m, matched[rtol] = timed(lambda: [dop853(w, y, rtol, rtol / 10) for w, y in cases])
        times[f"solve_ivp DOP853 rtol {rtol:g} per case (extrapolated)"] = t_m * 2 * n / len(cases)
    ref = [dop853(w, y, 1e-11, 1e-12) for w, y in cases]
    rk4 = [compiled.rk4_forced_periods(joint(w), y, PERIODS, SPP, SAMPLE, threads=1) for w, y in cases]
    numpy_lanes = [o[:, :, d] for o in np_out for d in (0, 1)]

    def err(runs):  # max |theta - theta_ref| over all samples, relative to the reference amplitude
        return max(float(np.max(np.abs(r[:, 0] - f[:, 0])) / np.max(np.abs(f[:, 0]))) for r, f in zip(runs, ref))

    report("sweep, state carried (up and down = a batch of 2)", times, "compiled loop (limit)")
    ratio("sweep.carried_batched_1_thread_vs_loop:min", times["batched compiled, 1 thread"]
          / times["compiled loop (limit)"], "<=2")
    ratio("sweep.carried_numpy_vs_loop:min", times["batched numpy (extrapolated)"] / times["compiled loop (limit)"])
    at_rk4_accuracy = f"solve_ivp DOP853 rtol {MATCHED_RTOL[0]:g} per case (extrapolated)"
    ratio(f"sweep.dop853_rtol{MATCHED_RTOL[0]:g}_per_case_vs_batched_1_thread:min",
          times[at_rk4_accuracy] / times["batched compiled, 1 thread"], ">=100")
    print(f"  accuracy vs DOP853 rtol 1e-11 on {len(cases)} subset cases (max |d theta| / amplitude, all samples): "
          f"RK4 compiled {err(rk4):.1e}, RK4 numpy {err(numpy_lanes):.1e}, DOP853 rtol 1e-9 {err(ivp):.1e}, "
          + ", ".join(f"DOP853 rtol {r:g} {err(m):.1e}" for r, m in matched.items()))
    diff = np.abs(amps_b - amps_loop)
    print(f"  batched vs hand loop amplitude curves: {int(np.sum(diff > 1e-6))} of {diff.size} points differ by "
          f"> 1e-6 rad (max {np.max(diff):.1e}; median {np.median(diff):.1e}); up and down differ by up to "
          f"{np.max(np.abs(amps_b[:, 0] - amps_b[:, 1])):.3f} rad (hysteresis)")

    # ---- independent lanes: batch of 400
    lane_periods = 20
    times = best_of(2, {"batched compiled, 1 thread": lambda: lanes_batched(1),
                        f"batched compiled, {threads} threads": lambda: lanes_batched(threads),
                        "compiled loop (limit)": lanes_loop})
    freq, y0 = lane_states()
    t_np, _ = timed(lambda: numpy_periods(freq, y0, lane_periods))
    times[f"batched numpy (extrapolated from {lane_periods} periods)"] = t_np * PERIODS / lane_periods
    times["solve_ivp DOP853 rtol 1e-9 per case (as above: same cases, same count)"] = t_ivp * 2 * n / len(cases)
    report("400 independent lanes (200 frequencies x 2 starts)", times, "compiled loop (limit)")
    ratio("sweep.lanes_batched_1_thread_vs_loop:min", times["batched compiled, 1 thread"]
          / times["compiled loop (limit)"], "<=2")
    kernel_alone()
    print(machine())


def report(title: str, times: dict[str, float], limit: str) -> None:
    print(f"\n{title}")
    base = times[limit]
    for name, t in times.items():
        print(f"  {name:62s} {t:9.3f} s   {t / base:8.2f} x limit")
    for slow, ts in times.items():
        if slow.startswith("solve_ivp"):
            fast = {name: t for name, t in times.items() if name.startswith("batched compiled")}
            print(f"  {slow.split(' per case')[0]} / batched compiled: "
                  + ", ".join(f"{ts / t:.0f} x ({name.split(', ')[1]})" for name, t in fast.items()))


if __name__ == "__main__":
    if "--kernel" in sys.argv[1:]:  # the kernel-alone comparison only
        print(machine())
        kernel_alone()
    else:
        main()
