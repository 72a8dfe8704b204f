"""Benchmark (not a test): microseconds per fmi2DoStep of both joint FMUs under FMPy, against
an FMU of the same interface whose fmi2DoStep does nothing (the C FMU built with
-DCJ_EMPTY_STEP by the same build machinery), all in one run.

    python benchmarks/bench_fmu.py [--steps N] [--internal]

Each step is what a host does per communication point: fmi2DoStep then fmi2GetReal of the
five outputs, with 10 and with 100 internal RK4 steps per 1 ms communication step. The
empty FMU measures the call overhead of FMPy (ctypes) alone, so "minus empty" is the cost
of the physics. Best of seven repeats; the ratios are what to compare between machines,
not the absolute figures.

Then the C FMU's internal RK4 alone: one fmi2DoStep over INTERNAL_PERIODS forcing periods of
bench_sweep's joint (polynomial law, gravity off, inertia 1; 100 internal steps per period), against
bench_sweep's hand-written numba loop on the same steps, in interleaved rounds (min and median of the
per-round ratios): the per-call overhead of FMPy is then negligible.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fmu_src.fmu.interface import defaults  # noqa: E402
from runner.backends.fmu import OUTPUT_NAMES, load_fmu  # noqa: E402
from fmu_src.build import build_c_fmu, build_fmus, find_c_compiler  # noqa: E402
from _common import machine, ratio, ratios  # noqa: E402

H = 1e-3  # communication step [s]
INTERNAL_PERIODS, INTERNAL_ROUNDS = 2000, 9


def _time_steps(inst, steps: int, internal_step: float) -> float:
    """Seconds per (doStep + getReal of the outputs) over ``steps`` steps from a fresh start."""
    inst.reset()
    inst.initialize({**defaults(), "internal_step": internal_step})
    start = time.perf_counter()
    for k in range(steps):
        inst.step(k * H, H)
        inst.get(OUTPUT_NAMES)
    return (time.perf_counter() - start) / steps


def measure(fmus: dict[str, Path], steps: dict[str, int], internal_step: float, repeats: int = 7) -> dict[str, float]:
    """Best-of-``repeats`` microseconds per step of each FMU; the FMUs take turns within each
    repeat, so that a load change on a shared machine hits all of them alike."""
    instances = {label: load_fmu(path).instantiate("bench") for label, path in fmus.items()}
    best = {label: float("inf") for label in fmus}
    try:
        for _ in range(repeats):
            for label, inst in instances.items():
                best[label] = min(best[label], _time_steps(inst, steps[label], internal_step))
    finally:
        for inst in instances.values():
            inst.free()
    return {label: t * 1e6 for label, t in best.items()}


def internal_rate(c_fmu: Path) -> None:
    """The C FMU's internal RK4 steps per second against the hand loop (same law, same steps)."""
    import numpy as np
    from bench_sweep import A0, B0, SPP, T0, Y0, compiled_loop
    w = 1.3
    h = 2 * np.pi / w / SPP
    steps = INTERNAL_PERIODS * SPP
    params = {**defaults(), "inertia": 1.0, "damping": B0, "gravity_mode": 0, "torque_law": 0, "poly_a": A0,
              "poly_y": Y0, "forcing_amplitude": T0, "forcing_frequency": w, "initial_angle": 0.0,
              "internal_step": h}
    inst = load_fmu(c_fmu).instantiate("bench_internal")
    amps = np.empty(1)
    omegas = np.array([w])
    end = {}

    def fmu() -> None:
        inst.reset()
        inst.initialize(params)
        inst.step(0.0, steps * h)
        end["fmu"] = inst.get(OUTPUT_NAMES[:1])[0]

    def loop() -> None:
        end["loop"] = compiled_loop(omegas, np.zeros(1), np.zeros(1), True, INTERNAL_PERIODS, SPP, amps)[0]

    try:
        fmu(), loop()
        tf, tl = [], []
        for _ in range(INTERNAL_ROUNDS):
            for fn, ts in ((fmu, tf), (loop, tl)):
                start = time.perf_counter()
                fn()
                ts.append(time.perf_counter() - start)
    finally:
        inst.free()
    per_round = np.array(tf) / np.array(tl)
    print(f"\nC FMU internal RK4: one fmi2DoStep of {steps:.0e} steps (bench_sweep's joint, w = {w}), "
          f"{INTERNAL_ROUNDS} interleaved rounds")
    print(f"  C FMU {min(tf) / steps * 1e9:.1f} ns/step (median {np.median(tf) / steps * 1e9:.1f}), hand numba loop "
          f"{min(tl) / steps * 1e9:.1f} ns/step (median {np.median(tl) / steps * 1e9:.1f}); C / loop: "
          f"min {per_round.min():.2f} x, median {np.median(per_round):.2f} x; final angles differ by "
          f"{abs(end['fmu'] - end['loop']):.1e} rad")
    ratios("fmu.c_internal_step_vs_loop", float(per_round.min()), float(np.median(per_round)), "<=1.5")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=2000, help="communication steps per repeat for the C FMUs "
                        "(the pythonfmu FMU takes a tenth of them; default 2000)")
    parser.add_argument("--internal", action="store_true", help="only the C FMU's internal RK4 against the hand loop")
    args = parser.parse_args(argv)
    cc = find_c_compiler()
    if cc is None:
        print("no C compiler: the C FMU and the empty-step FMU cannot be built", file=sys.stderr)
        return 1
    with tempfile.TemporaryDirectory(prefix="cjoint_bench_") as tmp:
        os.environ["CJOINT_FMU_CACHE"] = str(Path(tmp) / "cache")  # extractions go here, not to ~/.cache
        built = build_fmus(Path(tmp))
        if args.internal:
            internal_rate(built["c"])
            print(machine())
            return 0
        empty = build_c_fmu(Path(tmp), cc, model_identifier="CompliantJointEmpty", empty_step=True)
        fmus = {"empty step (C, -DCJ_EMPTY_STEP)": empty, "CompliantJoint.fmu (C)": built["c"],
                "CompliantJointPy.fmu (pythonfmu)": built["py"]}
        steps = dict(zip(fmus, (args.steps, args.steps, max(1, args.steps // 10))))
        print(f"FMPy, fmi2DoStep + fmi2GetReal(5 outputs) per {H * 1e3:g} ms step, best of 7")
        for internal_step in (1e-4, 1e-5):
            times = measure(fmus, steps, internal_step)
            _report(times, round(H / internal_step))
        internal_rate(built["c"])
        print(machine())
    return 0


def _report(times: dict[str, float], n_rk4: int) -> None:
    (empty, base), (c_label, c), (py_label, py) = times.items()
    print(f"\n{n_rk4} internal RK4 steps per communication step")
    print(f"{'FMU':36s} {'us/step':>10s} {'x empty':>9s} {'minus empty':>12s}")
    for label, t in times.items():
        print(f"{label:36s} {t:10.2f} {t / base:9.2f} {t - base:12.2f}")
    line = f"pythonfmu / C: {py / c:.1f} x per step"
    if c - base > 0.1 * base:  # the C physics stands out of FMPy's call overhead
        line += f", {(py - base) / (c - base):.0f} x for the physics alone"
    else:
        line += "; the C physics is within the noise of FMPy's call overhead"
    print(line)
    ratio(f"fmu.c_step_{n_rk4}_internal_vs_empty_step:min", c / base, "<=1.3" if n_rk4 == 10 else "-")
    ratio(f"fmu.pythonfmu_vs_c_step_{n_rk4}_internal:min", py / c)


if __name__ == "__main__":
    sys.exit(main())
