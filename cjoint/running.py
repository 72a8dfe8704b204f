"""Run a study file from Python, the same way `cjoint run STUDY.yaml --set KEY=VALUE` does."""

from __future__ import annotations

import os
import warnings
from collections.abc import Mapping
from pathlib import Path
from typing import Any


def run(path: str | os.PathLike[str], out: str | os.PathLike[str] = "results", *,
        overrides: Mapping[str, Any] | None = None, backend: str | None = None, executor: str = "local",
        workers: int | None = None, scheduler: str | None = None, force: bool = False, progress: bool = True,
        report: bool = True, reference_dir: str | os.PathLike[str] | None = None,
        report_dir: str | os.PathLike[str] | None = None, **dotted: Any):
    """Run one study file into ``out/<study name>/`` and return its summary (``.folder`` is the study folder).

    Overrides are the command line's ``--set``: dotted keys in ``overrides`` or as keyword
    arguments, with ``__`` for the dot (``model__damping=0.01``) or unpacked
    (``**{"model.damping": 0.01}``). A string value is read like ``--set`` reads it, so
    ``"22 N*mm*s/rad"`` is a quantity and ``"0.01"`` a number.

        >>> s = cjoint.run("studies/thesis/fig4_2_linear_tau2.yaml", out="results",
        ...                **{"model.damping": 0.01})                        # doctest: +SKIP
        >>> s.ok, s.failed, s.folder                                         # doctest: +SKIP
        (1, 0, PosixPath('results/fig4_2_linear_tau2'))

    ``out`` may be an object store URL (``"s3://bucket/prefix"``, docs/cluster.md): then the
    results go there, and the plots and reports to a local copy in ``report_dir`` (default
    results/<protocol>/<bucket>/<prefix>; ``report=False``: no copy, no plots, no reports);
    ``.local_copy`` of the summary is that copy.

    Cases whose results are stored with the same inputs are reused unless ``force``.
    Writes report.html and the results folder's index.html unless ``report=False``
    (``reference_dir``: the claims files, default results/reference/ of the project).
    Invalid files or overrides raise ``runner.study.StudyError`` before anything is written;
    failed cases give a warning (their errors are in ``cjoint.load(s.folder)["error"]``);
    an interrupted run keeps the finished cases and raises KeyboardInterrupt.
    """
    from runner.execution import RunOptions, one_pool_per_run
    from runner.locations import check_executor, default_report_dir, is_url, out_location
    from runner.paths import REFERENCE_DIR
    from runner.preflight import load_checked_studies
    from runner.run import run_study
    from runner.study import Problem, StudyError

    path = Path(path)
    if path.is_dir():
        raise StudyError([Problem(path, None, "", "cjoint.run takes one study file; call it once per file")])
    if workers is not None and workers < 1:
        raise ValueError("workers must be >= 1")
    values = {**dict(overrides or {}), **{key.replace("__", "."): value for key, value in dotted.items()}}
    reference = Path(reference_dir) if reference_dir is not None else REFERENCE_DIR
    out = out_location(os.fspath(out))  # a local folder or a supported URL; OutLocationError otherwise
    check_executor(out, executor, workers or os.cpu_count())
    local = None
    if is_url(out) and report:
        local = Path(report_dir) if report_dir is not None else default_report_dir(out)
    # the checks of `cjoint run`: a bad study, backend or claims file stops the run before anything is written
    study = load_checked_studies([path], dict(_override(key, value) for key, value in values.items()), backend,
                                 reference, out, local)[0]
    opts = RunOptions(executor=executor, workers=workers or os.cpu_count(), scheduler=scheduler, force=force,
                      backend=backend, progress=progress)
    with one_pool_per_run():  # the workers of this call only: they see its environment, and end with it
        summary = run_study(study, out, opts, local, reference if report else None)  # its report drawn with it
    if summary.interrupted:
        raise KeyboardInterrupt(f"{summary.line()}: finished cases are kept; run again to resume")
    if report:
        from runner.report import write_reports

        judged = {} if summary.verdicts is None else {summary.name: summary.verdicts}
        write_reports(local or out, reference, judged=judged)  # the index, and reports of the folder's other studies
    if summary.failed:
        warnings.warn(f"{summary.failed} of {summary.cases} cases of {summary.name} failed; their errors are in "
                      f"the 'error' column of cjoint.load({str(summary.local_copy or summary.folder)!r})", RuntimeWarning, stacklevel=2)
    return summary


def _override(key: str, value: Any) -> tuple[str, Any]:
    """Check the key as ``--set`` does; read a string value as ``--set`` reads it (a YAML scalar)."""
    from runner.study import parse_override

    if isinstance(value, str):
        return parse_override(f"{key}={value}")
    return parse_override(f"{key}=")[0], value
