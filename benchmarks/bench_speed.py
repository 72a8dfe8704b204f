"""Benchmark (d), issue 14 "Speed": start-up, a one-case study, a cached main-job re-run, and hbm_vs_time's
compiled RK4 reference against its DOP853 path.

Every command runs as a fresh process, in interleaved rounds with the reference
``python -c "import pandas, pyarrow.parquet"`` (what any command that reads results must
pay); the ratios to it are printed with the min and the median over the rounds, and the
machine's load. hbm_vs_time is timed in process on one case of ch5_3_beyond_tau1_hardening
(w = 2.5 rad/s from rest: 404 transient periods), the study's RK4 settings against the DOP853
settings it had before (rtol 1e-10), in alternating rounds.

    python benchmarks/bench_speed.py                      # fills a main-job folder in /tmp first (minutes)
    python benchmarks/bench_speed.py --main DIR           # DIR: a folder `cjoint run studies/thesis` filled
                                                          # (or CJOINT_BENCH_MAIN=DIR, as run_all.py passes none)
    python benchmarks/bench_speed.py --rounds 5 --skip-main
    python benchmarks/bench_speed.py --skip-main --before REV  # also schema, validate, a cached one-case run at REV
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import ROOT, machine, ratios, slug

REFERENCE = [sys.executable, "-c", "import pandas, pyarrow.parquet"]
CJOINT = [sys.executable, "-m", "runner.cli"]
ONE_CASE = ROOT / "studies" / "thesis" / "fig2_5_torque_fit_N3_F20.yaml"
HBM_STUDY = ROOT / "studies" / "thesis" / "ch5_3_beyond_tau1_hardening.yaml"


def _env(source: Path = ROOT) -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": os.pathsep.join([str(source), os.environ.get("PYTHONPATH", "")])}


def wall(cmd: list[str], prepare=None, source: Path = ROOT) -> float:
    """Seconds one fresh process of ``cmd`` takes in the checkout ``source`` (``prepare()`` first, untimed)."""
    if prepare is not None:
        prepare()
    start = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=source,
                   env=_env(source))
    return time.perf_counter() - start


def interleaved(rounds: int, commands: dict[str, tuple]) -> dict[str, list[float]]:
    """Each command once per round, in turn (A B C A B C ...), so that load drifts hit them alike.
    A command is (argv, prepare or None[, the checkout it runs in])."""
    times: dict[str, list[float]] = {name: [] for name in commands}
    for _ in range(rounds):
        for name, command in commands.items():
            times[name].append(wall(*command))
    return times


def report(times: dict[str, list[float]], reference: str) -> None:
    ref_min, ref_med = min(times[reference]), statistics.median(times[reference])
    width = max(len(name) for name in times)
    print(f"{'':{width}s} {'min s':>8s} {'median s':>9s} {'min / ref':>10s} {'median / ref':>13s}")
    for name, ts in times.items():
        print(f"{name:{width}s} {min(ts):8.2f} {statistics.median(ts):9.2f} {min(ts) / ref_min:10.2f} "
              f"{statistics.median(ts) / ref_med:13.2f}")
    for name, ts in times.items():
        if name != reference:
            ratios(f"speed.{slug(name)}_vs_import_pandas_pyarrow", min(ts) / ref_min, statistics.median(ts) / ref_med)


def fill_main(folder: Path) -> None:
    """Run the main job into ``folder`` until a re-run has nothing left to compute or draw (two runs)."""
    for label in ("run 1 (computes what is missing, redraws what changed)", "run 2 (cached)"):
        start = time.perf_counter()
        subprocess.run(CJOINT + ["run", "studies/thesis", "--out", str(folder), "-q"], check=True,
                       stdout=subprocess.DEVNULL, cwd=ROOT, env=_env())
        print(f"main job, {label}: {time.perf_counter() - start:.0f} s", flush=True)


def bench_commands(rounds: int, main: Path | None, before: str | None = None) -> None:
    tmp = Path(tempfile.mkdtemp(prefix="cjoint-bench-"))
    one_case_out = tmp / "one-case"
    cached_one = tmp / "one-case-cached"
    subprocess.run(CJOINT + ["run", str(ONE_CASE), "--out", str(cached_one), "-q"], check=True,
                   stdout=subprocess.DEVNULL, cwd=ROOT, env=_env())
    old = tmp / "before"
    if before:  # the earlier commit in a detached worktree, its one-case folder filled by itself
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "-q", "--detach", str(old), before], check=True)
        subprocess.run(CJOINT + ["run", str(ONE_CASE), "--out", str(tmp / "one-case-cached-before"), "-q"],
                       check=True, stdout=subprocess.DEVNULL, cwd=old, env=_env(old))

    def fresh_folder() -> None:
        subprocess.run(["rm", "-rf", str(one_case_out)], check=True)

    commands = {
        "import pandas, pyarrow.parquet": (REFERENCE, None),
        "cjoint --help": (CJOINT + ["--help"], None),
        "cjoint schema": (CJOINT + ["schema"], None),
        "cjoint validate studies/thesis": (CJOINT + ["validate", "studies/thesis"], None),
        "cjoint run one-case study (fresh)": (CJOINT + ["run", str(ONE_CASE), "--out", str(one_case_out), "-q"],
                                              fresh_folder),
        "cjoint run one-case study (cached)": (CJOINT + ["run", str(ONE_CASE), "--out", str(cached_one), "-q"], None),
    }
    if main is not None:
        commands["cjoint run studies/thesis (cached)"] = (CJOINT + ["run", "studies/thesis", "--out", str(main), "-q"],
                                                          None)
    compared = {"cjoint schema": CJOINT + ["schema"], "cjoint validate studies/thesis": CJOINT + ["validate",
                                                                                                 "studies/thesis"],
                "cjoint run one-case study (cached)": CJOINT + ["run", str(ONE_CASE), "--out",
                                                                str(tmp / "one-case-cached-before"), "-q"]}
    if before:
        for name, argv in compared.items():
            commands[f"{name} at {before}"] = (argv, None, old)
    try:
        times = interleaved(rounds, commands)
    finally:
        if before:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(old)], check=False)
    report(times, "import pandas, pyarrow.parquet")
    if before:
        print(f"this tree against {before} (the same command in the same rounds):")
        for name in compared:
            now, then = times[name], times[f"{name} at {before}"]
            print(f"  {name:34s} min {min(then):6.2f} -> {min(now):6.2f} s, median {statistics.median(then):6.2f} -> "
                  f"{statistics.median(now):6.2f} s")
            ratios(f"speed.{slug(name)}_vs_{before}", min(now) / min(then),
                   statistics.median(now) / statistics.median(then))


def bench_hbm(rounds: int) -> None:
    sys.path.insert(0, str(ROOT))
    from runner.kinds import get_kind
    from runner.study import load_study, parse_override

    kind = get_kind("hbm_vs_time")
    pick = ("forcing.frequency", 2.5), ("start", "given")

    def case(*overrides: str):
        study = load_study(HBM_STUDY, dict(parse_override(o) for o in overrides))
        return next(c for c in study.cases if c.forcing.frequency == pick[0][1] and c.start == pick[1][1])

    rk4 = case()
    dop = case("integration.method=dop853", "integration.rtol=1e-10", "integration.atol=1e-12",
               "integration.substeps=1")
    kind.run_case(rk4)  # compile (or load) the kernels outside the timing
    times: dict[str, list[float]] = {"DOP853 rtol 1e-10 (before)": [], "compiled RK4, 4 substeps (now)": []}
    results = {}
    for _ in range(rounds):
        for name, c in zip(times, (dop, rk4)):
            start = time.perf_counter()
            results[name] = kind.run_case(c).scalars
            times[name].append(time.perf_counter() - start)
    (dn, dt), (rn, rt) = times.items()
    print(f"hbm_vs_time, {HBM_STUDY.stem}, w = 2.5 rad/s from rest ({results[rn]['transient_periods']} transient "
          f"periods), {rounds} alternating rounds:")
    for name, ts in times.items():
        print(f"  {name:32s} min {min(ts):7.2f} s, median {statistics.median(ts):7.2f} s")
    print(f"  DOP853 / RK4: min {min(dt) / min(rt):.0f}x, median {statistics.median(dt) / statistics.median(rt):.0f}x")
    ratios("speed.hbm_vs_time_dop853_vs_compiled_rk4", min(dt) / min(rt), statistics.median(dt) / statistics.median(rt))
    d, r = results[dn], results[rn]
    print(f"  amplitude_time: DOP853 {d['amplitude_time']:.12f}, RK4 {r['amplitude_time']:.12f} rad "
          f"(|diff| {abs(d['amplitude_time'] - r['amplitude_time']):.1e}; RK4 integration_error "
          f"{r['integration_error']:.1e} rad)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--main", type=Path, default=os.environ.get("CJOINT_BENCH_MAIN") or None,
                        help="a results folder of `cjoint run studies/thesis` (default: $CJOINT_BENCH_MAIN, else one "
                             "filled in the temporary folder first)")
    parser.add_argument("--skip-main", action="store_true", help="leave out the cached main-job re-run")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--before", metavar="REV", default=None,
                        help="also time schema, validate and a cached one-case run at the commit REV (a temporary "
                             "git worktree), in the same rounds")
    args = parser.parse_args()
    print(machine())
    main_dir = None
    if not args.skip_main:
        main_dir = Path(args.main) if args.main else Path(tempfile.gettempdir()) / "cjoint-bench-main"
        fill_main(main_dir)  # cheap when main_dir is filled already: two cached runs, the second stamps nothing
    bench_commands(args.rounds, main_dir, args.before)
    bench_hbm(max(2, args.rounds - 1))
    print(machine())  # the load after the run too


if __name__ == "__main__":
    main()
