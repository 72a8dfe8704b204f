"""Accepted results (results/baseline/) and the diff of a results folder against them.

``diff_results(RESULTS, BASELINE)`` compares study by study, case by case and column by
column, with the comparisons of ``runner.compare``: each case file by the tolerance
tube (time series) or cell by cell (tables), the manifest by assert_allclose for
numbers and equality for everything else (status, parameters, labels). Timings and
bookkeeping (wall time, reuse flag, case key) and provenance are not compared: they
change from run to run without the results changing. Where both study folders hold a
verdicts.json (the report step writes it), each claim's verdict must be the same too;
a claim judged on one side only cannot be compared.

Exit code of ``cjoint diff`` (``ResultsDiff.exit_code``):

- 2, cannot compare: a folder is missing or holds no study, a study of the baseline is
  missing in the results, a study's cases differ (missing or extra), its kind changed, a
  manifest or case file is truncated, damaged (its content digest does not match) or
  unreadable (the path is named), or
  (when nothing failed) a column is new, gone, or changed unit or type;
- 1, regression: some value is outside the tolerances, or a claim's verdict changed;
- 0, same.

The baseline decides what is compared: a study only in the results (a study the
baseline does not keep, e.g. one too slow for CI) is listed as new and compared with
nothing; with ``strict`` it cannot be compared (exit 2).

"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd
import pyarrow as pa

from ..compare.frames import FrameComparison, FrameTolerances, compare_frames
from ..compare.scalar import ScalarTolerance
from ..compare.trajectory import TubeTolerance
from ..compare.verdict import Verdict
from ..execution.records import VOLATILE_COLUMNS
from ..paths import DIFF_ATOL, DIFF_RTOL, DIFF_XTOL
from ..reference.verdicts_file import VERDICTS_NAME, StudyVerdicts
from ..store import STUDY_COLUMN, StoreError, StudyStore
from .encodings import align_encodings, align_names
from ..wording import counted, with_unit

# wall time, reuse flag, case key: they change without the results changing; the study column repeats the
# manifest metadata's study name, which is compared first
IGNORED = (*VOLATILE_COLUMNS, STUDY_COLUMN)
TIMING = re.compile(r"(^|_)(wall_time|elapsed|cpu_time|run_time|runtime)(_|$)")


@dataclass(frozen=True)
class DiffTolerances:
    """Defaults of ``cjoint diff``: numbers of one code on two machines agree far better than this."""

    atol: float = DIFF_ATOL
    rtol: float = DIFF_RTOL
    xtol: float = DIFF_XTOL

    def frames(self) -> FrameTolerances:
        return FrameTolerances(series=TubeTolerance(xtol=self.xtol, atol=self.atol, rtol=self.rtol),
                               scalar=ScalarTolerance(atol=self.atol, rtol=self.rtol))


@dataclass(frozen=True)
class VerdictComparison:
    """One claim's verdict in the results against the baseline's (None: not judged on that side)."""

    claim: str
    result: str | None
    baseline: str | None

    @property
    def verdict(self) -> Verdict:
        if self.result is None or self.baseline is None:
            return Verdict.NOT_COMPARABLE
        return Verdict.PASS if self.result == self.baseline else Verdict.FAIL

    @property
    def reason(self) -> str:
        if self.result is None or self.baseline is None:
            side = "results" if self.result is None else "baseline"
            return f"the claim has no verdict in the {side}"
        if self.result == self.baseline:
            return f"{self.result} in both"
        return f"{self.baseline} in the baseline, {self.result} now"


@dataclass
class StudyDiff:
    name: str
    problem: str = ""  # why the study cannot be compared at all
    manifest: FrameComparison | None = None
    cases: dict[int, FrameComparison] = field(default_factory=dict)
    case_problems: dict[int, str] = field(default_factory=dict)
    verdicts: list[VerdictComparison] = field(default_factory=list)  # empty unless both have verdicts.json

    @property
    def verdict(self) -> Verdict:
        if self.problem or self.case_problems:
            return Verdict.NOT_COMPARABLE
        parts = ([self.manifest] if self.manifest else []) + list(self.cases.values()) + self.verdicts
        verdicts = {p.verdict for p in parts}
        if Verdict.FAIL in verdicts:
            return Verdict.FAIL
        return Verdict.NOT_COMPARABLE if Verdict.NOT_COMPARABLE in verdicts or not parts else Verdict.PASS


@dataclass
class ResultsDiff:
    results: Path
    baseline: Path
    tolerances: DiffTolerances
    studies: list[StudyDiff] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)  # folder-level: missing folders, different studies
    new_studies: list[str] = field(default_factory=list)  # in the results only: not compared
    missing_studies: list[str] = field(default_factory=list)  # in the baseline only: cannot compare
    strict: bool = False  # a new study cannot be compared (it is in ``problems`` too)

    @property
    def structural(self) -> list[str]:
        out = list(self.problems)
        for s in self.studies:
            out += [f"{s.name}: {s.problem}"] if s.problem else []
            out += [f"{s.name} case {c}: {p}" for c, p in s.case_problems.items()]
        return out

    @property
    def exit_code(self) -> int:
        if self.structural:
            return 2
        verdicts = {s.verdict for s in self.studies}
        if Verdict.FAIL in verdicts:
            return 1
        return 2 if Verdict.NOT_COMPARABLE in verdicts else 0

    def differences(self) -> list[dict]:
        """One row per column that is not the same (study, where, column, verdict, worst, unit, at, reason)."""
        rows = [_row("", "", "", Verdict.NOT_COMPARABLE, p) for p in self.structural]
        for s in self.studies:
            for where, col in column_outcomes(s):
                if col.verdict is not Verdict.PASS:
                    rows.append(_row(s.name, where, col.column, col.verdict, col.reason, col))
            rows += [_row(s.name, "verdicts", v.claim, v.verdict, v.reason)
                     for v in s.verdicts if v.verdict is not Verdict.PASS]
        return rows

    def worst(self) -> dict | None:
        """The largest deviation of all compared columns (see ``worst_of``); None when no number was compared."""
        return worst_of([(s.name, where, col) for s in self.studies for where, col in column_outcomes(s)])

    def summary(self) -> str:
        word = {0: "same", 1: "REGRESSION", 2: "CANNOT COMPARE"}[self.exit_code]
        n_cases = sum(len(s.cases) for s in self.studies)
        n_claims = sum(len(s.verdicts) for s in self.studies)
        claims = f", {counted(n_claims, 'claim verdict')}" if n_claims else ""
        new = (f"; {counted(len(self.new_studies), 'new study')} not in the baseline, not compared"
               f"{' (--strict: cannot compare)' if self.strict else ''}" if self.new_studies else "")
        return (f"{word}: {counted(len(self.studies), 'study')}, {counted(n_cases, 'case')}{claims} compared "
                f"against {self.baseline} (atol {self.tolerances.atol:g}, rtol {self.tolerances.rtol:g}, "
                f"xtol {self.tolerances.xtol:g}); {counted(len(self.differences()), 'difference')}{new}; "
                f"{worst_text(self.worst())}")


def column_outcomes(study: StudyDiff) -> list[tuple[str, Any]]:
    """(where, column comparison) of every compared column of a study: the manifest's, then each case file's."""
    parts = ([("manifest", study.manifest)] if study.manifest else []) + [(f"case {c}", d)
                                                                        for c, d in study.cases.items()]
    return [(where, col) for where, frame in parts for col in frame.columns.values()]


def worst_of(columns: list[tuple[str, str, Any]]) -> dict | None:
    """The worst of (study, where, column comparison): a failed column before a passed one, then the largest
    deviation (beyond the tube for series, |a - b| for numbers), in that column's unit.

    Deviations of columns with different units are ranked by their numbers alone: the unit is printed
    beside the value, so the reader sees what was compared. Exact columns (text, integers) have no number.
    """
    def rank(item: tuple[str, str, Any]) -> tuple[bool, float]:
        col = item[2]
        value = col.worst_deviation
        return col.verdict is Verdict.FAIL, (-math.inf if math.isnan(value) else value)

    numbered = [c for c in columns if not math.isnan(c[2].worst_deviation) or c[2].verdict is Verdict.FAIL]
    if not numbered:
        return None
    study, where, col = max(numbered, key=rank)
    return {"study": study, "where": where, "column": col.column, "verdict": str(col.verdict),
            "worst": _number(col.worst_deviation), "unit": col.unit, "at": _number(col.worst_at),
            "at_unit": "s" if col.method in ("tube", "range") else "row", "reason": col.reason}


def worst_text(worst: dict | None) -> str:
    """"worst deviation 1.2e-05 rad (demo case 0, theta at 2.5 s)"; every number with its unit."""
    if worst is None:
        return "no number compared"
    where = f"{worst['study']} {worst['where']}, {worst['column']}"
    if worst["worst"] is None:  # an exact column (text, integers) differs: no number to show
        return f"worst difference: {where} ({worst['reason']})"
    if worst["worst"] == 0:  # no column deviates at all (series: nothing outside its tube): no unit to name
        return "worst deviation 0 (every compared number within its tolerance, series inside their tubes)"
    value = f"{worst['worst']:.3g}"
    if worst["at"] is not None and worst["worst"]:
        where += f" at {worst['at']:.6g} s" if worst["at_unit"] == "s" else f" in row {int(worst['at'])}"
    return f"worst deviation {with_unit(value, worst['unit'], '(dimensionless)')} ({where})"


def _number(value: float) -> float | None:
    """A finite float, or None (JSON has no NaN or inf; an inf deviation means values appeared or vanished)."""
    return float(value) if value is not None and math.isfinite(value) else None


def _row(study: str, where: str, column: str, verdict: Verdict, reason: str, col: Any = None) -> dict:
    return {"study": study, "where": where, "column": column, "verdict": str(verdict),
            "worst": col.worst_deviation if col is not None else math.nan,
            "unit": col.unit if col is not None else "", "at": col.worst_at if col is not None else math.nan,
            "reason": reason}


def study_names(root: Path) -> dict[str, Path]:
    return {p.name: p for p in sorted(Path(root).iterdir()) if (p / "cases.parquet").is_file()}


def diff_results(results: Path, baseline: Path, tolerances: DiffTolerances = DiffTolerances(),
                 strict: bool = False) -> ResultsDiff:
    """Compare every study of ``baseline`` with the same study in ``results``; studies only in ``results``
    are new (listed, not compared), or cannot be compared when ``strict``."""
    results, baseline = Path(results), Path(baseline)
    diff = ResultsDiff(results, baseline, tolerances, strict=strict)
    for label, folder in (("results", results), ("baseline", baseline)):
        if not folder.is_dir():
            diff.problems.append(f"the {label} folder {folder} does not exist")
    if diff.problems:
        return diff
    ours, theirs = study_names(results), study_names(baseline)
    if not theirs:
        diff.problems.append(f"no study in the baseline folder {baseline}")
    if not ours:
        diff.problems.append(f"no study in the results folder {results}")
    diff.missing_studies = sorted(set(theirs) - set(ours))
    diff.problems += [f"study {n} is in the baseline but not in the results" for n in diff.missing_studies]
    diff.new_studies = sorted(set(ours) - set(theirs))
    if strict:
        diff.problems += [f"study {n} has no baseline (--strict)" for n in diff.new_studies]
    for name in sorted(set(ours) & set(theirs)):
        diff.studies.append(diff_study(ours[name], theirs[name], tolerances))
    return diff


def diff_study(result_dir: Path, baseline_dir: Path, tolerances: DiffTolerances = DiffTolerances()) -> StudyDiff:
    ours = StudyStore(result_dir.parent, result_dir.name)
    theirs = StudyStore(baseline_dir.parent, baseline_dir.name)
    out = StudyDiff(result_dir.name)
    try:
        m_ours, meta_ours, u_ours = _read_manifest(ours)
        m_theirs, meta_theirs, u_theirs = _read_manifest(theirs)
    except StoreError as exc:
        out.problem = str(exc)
        return out
    for key in ("study", "kind"):
        if meta_ours.get(key) != meta_theirs.get(key):
            out.problem = f"{key} differs: {meta_theirs.get(key)!r} in the baseline, {meta_ours.get(key)!r} now"
            return out
    cases_ours, cases_theirs = set(m_ours["case"]), set(m_theirs["case"])
    if cases_ours != cases_theirs:
        missing, extra = sorted(cases_theirs - cases_ours), sorted(cases_ours - cases_theirs)
        out.problem = "; ".join(filter(None, [missing and f"cases missing in the results: {missing}",
                                              extra and f"cases not in the baseline: {extra}"]))
        return out
    frames = tolerances.frames()
    m_theirs, u_theirs = align_names(m_ours, m_theirs, u_theirs)
    m_ours, m_theirs, units_ours = align_encodings(_by_case(m_ours), _by_case(m_theirs), u_ours, u_theirs)
    out.manifest = compare_frames(m_ours, m_theirs, x=None, tolerances=frames,
                                  ignore=_ignored(m_ours, m_theirs), result_units=units_ours,
                                  baseline_units=u_theirs)
    stored_ours, stored_theirs = set(_stored(ours)), set(_stored(theirs))
    unreadable = [store._join("cases", name) for store in (ours, theirs) for name in store.unreadable]
    if unreadable:  # its cases cannot be found, let alone compared
        out.problem = "; ".join(f"cannot read the case data file {path} (damaged or not a Parquet file)"
                                for path in unreadable)
        return out
    both = []
    for case in sorted(int(c) for c in cases_theirs):
        if case not in stored_theirs:
            if case in stored_ours:
                out.case_problems[case] = "a case is stored now but not in the baseline"
            continue
        if case not in stored_ours:
            out.case_problems[case] = "the case is not stored in the results"
            continue
        both.append(case)
    # each side read in case order, a batch file once for its cases (either side may be of the old layout)
    for (case, f_ours, cu_ours), (_, f_theirs, cu_theirs) in zip(_read_cases(ours, both), _read_cases(theirs, both)):
        if isinstance(f_ours, StoreError) or isinstance(f_theirs, StoreError):
            out.case_problems[case] = str(f_ours if isinstance(f_ours, StoreError) else f_theirs)
            continue
        f_theirs, cu_theirs = align_names(f_ours, f_theirs, cu_theirs)
        out.cases[case] = compare_frames(f_ours, f_theirs, x="time", tolerances=frames,
                                         ignore=_ignored(f_ours, f_theirs), result_units=cu_ours,
                                         baseline_units=cu_theirs)
    try:
        out.verdicts = diff_verdicts(result_dir, baseline_dir)
    except (OSError, ValueError, KeyError, TypeError) as exc:
        out.problem = f"cannot read a {VERDICTS_NAME}: {type(exc).__name__}: {exc}"
    return out


#: what pyarrow and the file system raise for a truncated, damaged or unreadable file
UNREADABLE = (OSError, ValueError, KeyError, pa.ArrowException)


def _read_manifest(store: StudyStore) -> tuple[pd.DataFrame, dict, dict[str, str]]:
    """A study's manifest, its metadata and units; an unreadable one is a ``StoreError`` naming the file."""
    try:
        return store.read_manifest(), store.manifest_meta(), store.manifest_units()
    except StoreError:
        raise
    except UNREADABLE as exc:
        raise StoreError(f"cannot read the manifest {store.manifest_path}: {type(exc).__name__}: {exc}") from exc


def _stored(store: StudyStore) -> list[int]:
    """The cases a study folder stores (footers only); an unreadable footer leaves its cases out."""
    return store.stored_cases() if store.dir.is_dir() else []


def _read_cases(store: StudyStore, cases: list[int]):
    """(case, frame, units) per case, its content checked against its recorded digest; an unreadable or
    damaged case gives a ``StoreError`` naming its file in place of the frame (the diff cannot compare
    it: exit 2, not a regression)."""
    reader = iter(store.read_cases(cases, verify=True))
    for position, case in enumerate(cases):
        try:
            yield next(reader)
        except StoreError as exc:
            yield case, exc, {}
            reader = iter(store.read_cases(cases[position + 1:], verify=True))
        except UNREADABLE as exc:
            yield case, StoreError(f"cannot read case {case} in {store.case_file(case)}: {type(exc).__name__}: {exc}"), {}
            reader = iter(store.read_cases(cases[position + 1:], verify=True))


def diff_verdicts(result_dir: Path, baseline_dir: Path) -> list[VerdictComparison]:
    """Claim by claim, when both study folders hold a verdicts.json (else nothing to compare)."""
    if not ((result_dir / VERDICTS_NAME).is_file() and (baseline_dir / VERDICTS_NAME).is_file()):
        return []
    ours, theirs = StudyVerdicts.read(result_dir), StudyVerdicts.read(baseline_dir)
    now = {c.claim: str(c.verdict) for c in ours.claims}
    before = {c.claim: str(c.verdict) for c in theirs.claims}
    order = list(before) + [c for c in now if c not in before]
    return [VerdictComparison(c, now.get(c), before.get(c)) for c in order]


def _by_case(manifest: pd.DataFrame) -> pd.DataFrame:
    return manifest.sort_values("case", kind="stable").reset_index(drop=True)


def _ignored(*frames: pd.DataFrame) -> list[str]:
    names = {c for f in frames for c in f.columns}
    return [c for c in names if c in IGNORED or TIMING.search(c)]
