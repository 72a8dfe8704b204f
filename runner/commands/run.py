"""`cjoint run STUDY.yaml|DIR`: run studies into Parquet results, plots, reports and a summary."""

from __future__ import annotations

import os
import sys
from contextlib import closing
from pathlib import Path


def register(sub) -> None:
    from ..paths import BASELINE_DIR, REFERENCE_DIR

    p = sub.add_parser("run", help="run study files into Parquet results, plots and reports",
                       description="Run study files (or every *.yaml under folders). All files, and the reference "
                                   "claims files they name, are validated first; an invalid file stops everything "
                                   "before anything is written (exit 2). Then each study's report.html and "
                                   "verdicts.json and the index.html of the results folder are written. Exit 0 when every case "
                                   "succeeded, 1 when some case failed (a failed reference claim is a finding "
                                   "shown in the report, not an error).")
    p.add_argument("targets", nargs="+", type=Path, metavar="STUDY.yaml|DIR", help="study files or folders")
    p.add_argument("--out", type=_out, default=Path("results"), metavar="DIR|URL",
                   help="results folder (default: results/), or an object store URL: s3://BUCKET/PREFIX (needs "
                        "s3fs; credentials and endpoint from the AWS variables, e.g. AWS_ENDPOINT_URL), gs://, "
                        "az://, memory:// (docs/cluster.md)")
    p.add_argument("--report-dir", type=Path, default=None, metavar="DIR",
                   help="with a URL --out: the local folder that gets a copy of the results, the plots and the "
                        "reports (default: results/<protocol>/<bucket>/<prefix>); --no-report: none of them")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY.PATH=VALUE",
                   help="override a study value, e.g. --set model.damping='22 N*mm*s/rad' (repeatable)")
    p.add_argument("--backend", choices=["native", "fmu", "fmu_py"], default=None,
                   help="override the studies' backend (native: scipy/RK4 in process; fmu: FMPy on the C FMU; "
                        "fmu_py: FMPy on the pythonfmu FMU)")
    p.add_argument("--executor", choices=["local", "dask"], default="local",
                   help="local worker processes (default) or a Dask cluster")
    p.add_argument("--workers", type=int, default=None, help="worker processes (default: CPU count)")
    p.add_argument("--scheduler", default=None, help="Dask scheduler address (default: a LocalCluster)")
    p.add_argument("--store-mode", choices=["auto", "shared", "return"], default="auto",
                   help="dask: workers write case files into --out (shared; with a URL --out: into the object "
                        "store, mode url), or return them to this process, which writes them (return: for workers "
                        "that cannot see --out); auto (default) probes whether the workers see --out")
    p.add_argument("--force", action="store_true", help="rerun every case, even those with matching results")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    p.add_argument("--no-report", action="store_true",
                   help="do not write report.html and index.html (with a URL --out: no local copy and no plots either)")
    p.add_argument("--reference", type=Path, default=REFERENCE_DIR, metavar="DIR",
                   help="folder of the reference claims files (default: results/reference/ of the project)")
    p.add_argument("--update-baseline", action="store_true",
                   help="accept the results: rerun every case (implies --force) and copy the studies that are "
                        "small and fast enough into the baseline folder, for `cjoint diff` and CI")
    p.add_argument("--baseline", type=Path, default=BASELINE_DIR, metavar="DIR",
                   help="baseline folder for --update-baseline (default: results/baseline/ of the project)")
    p.set_defaults(handler=handle)


def _out(text: str):
    """--out: a local folder or a supported URL; anything else URL-like is refused (exit 2)."""
    import argparse

    from ..locations import OutLocationError, out_location

    try:
        return out_location(text)
    except OutLocationError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def handle(args) -> int:
    """Ctrl-C at any moment stops the run with exit 130, finished cases kept (``interrupt_guard``)."""
    from ..interrupts import interrupt_guard

    with interrupt_guard():
        return _handle(args)


def _handle(args) -> int:
    from ..drawing import Drawings, finish
    from ..execution import RunOptions, one_pool_per_run
    from ..preflight import load_checked_studies
    from ..progress import begin_run, finished_line
    from ..pipeline import compute_studies
    from ..study import StudyError, parse_override
    from ..study.problems import Problem

    if args.workers is not None and args.workers < 1:
        raise ValueError("--workers must be >= 1")
    if args.update_baseline and (args.overrides or args.backend):
        raise StudyError([Problem("--update-baseline", None, "--set/--backend",
                                  "the baseline is the study files as they stand (CI re-runs them): drop --set and "
                                  "--backend")])
    from ..locations import OutLocationError, check_executor, default_report_dir, is_url

    remote = is_url(args.out)
    try:
        check_executor(args.out, args.executor, args.workers or os.cpu_count())
    except OutLocationError as exc:
        raise StudyError([Problem("--out", None, "", str(exc))]) from None
    if args.update_baseline and args.no_report:
        raise StudyError([Problem("--update-baseline", None, "--no-report", "the baseline keeps each study's "
                                  "verdicts.json, which --no-report does not write" + (
                                      " (with a URL --out the baseline is taken from the local copy, which "
                                      "--no-report leaves out)" if remote else "") + ": drop --no-report")])
    if args.executor == "local":  # its imports overlap the validation and planning below (fixed cost, issue 14)
        from ..execution.local_pool import start_forkserver

        start_forkserver()
    local = None if not remote or args.no_report else (args.report_dir or default_report_dir(args.out))
    overrides = dict(parse_override(o) for o in args.overrides)
    studies = load_checked_studies(args.targets, overrides, args.backend, args.reference, args.out, local)
    opts = RunOptions(executor=args.executor, workers=args.workers or os.cpu_count(), scheduler=args.scheduler,
                      force=args.force or args.update_baseline, backend=args.backend, progress=not args.quiet,
                      store_mode=args.store_mode)
    begin_run([len(study.cases) for study in studies])
    reference = None if args.no_report else args.reference
    summaries: list = []

    def drawn(done) -> None:  # the studies drawn, in their order, with any warning of their drawing
        for pending in done:
            summaries.append(finish(pending))
            if pending.drawn is not None and pending.drawn.warning:
                print(f"warning: {pending.drawn.warning}", file=sys.stderr)

    # the studies share the local workers, which end with the studies: a later study's cases start while an
    # earlier one's still run (runner.pipeline); each study is drawn in a drawer process while the next ones
    # compute (one study alone: here, nothing to overlap)
    with one_pool_per_run(), Drawings(opts.workers if len(studies) > 1 else 0) as drawings, \
            closing(compute_studies(studies, args.out, opts, local, reference)) as computed:
        interrupted = []
        for pending in computed:
            print(finished_line(pending.summary.line()), flush=True)  # its cases are done; its figures follow
            drawings.add(pending)
            if pending.summary.interrupted:  # Ctrl-C: the studies opened by then are written down as interrupted
                interrupted.append(pending)
            else:
                drawn(drawings.finished())
        if interrupted:  # the drawings still going are stopped, not waited for
            for stopped in drawings.stop():
                if all(stopped is not p for p in interrupted):
                    print(f"{stopped.summary.name}: drawing stopped; run again to draw it")
            print("interrupted: finished cases are kept; run again to resume")
            return 130
        drawn(drawings.finished(wait=True))
    worst = 1 if any(s.failed for s in summaries) else 0
    if not args.no_report:
        _report(local or args.out, args.reference, {s.name: s.verdicts for s in summaries if s.verdicts is not None})
    if args.update_baseline:
        from ..regression.baseline import BaselineEntry, update_baseline

        entries = [BaselineEntry(study.name, study.path, summary.wall_time_s, summary.failed)
                   for study, summary in zip(studies, summaries)]
        for message in update_baseline(local or args.out, entries, args.baseline):
            print(message)
    print(f"results in {args.out if remote else args.out.resolve()}")
    if local is not None:
        print(f"local copy, plots and reports in {local.resolve()}")
    return worst


def _report(root: Path, reference: Path, judged: dict) -> None:
    from ..report import write_reports
    from .report import summary

    written = write_reports(root, reference, judged=judged)  # the run's studies were reported with their drawing
    print(summary(written))
    for error in written.errors:  # studies of earlier runs in the folder; this run's claims were checked up front
        print(f"warning: {error}", file=sys.stderr)
