"""Load and validate study files: YAML -> schema -> one validated model per case.

Everything that can be wrong with a study is found here, before anything is run or
written, and reported as Problems naming file, line and field.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from .problems import Problem, StudyError
from .expand import SweepError, apply_points, sweep_points
from .explain import MAX_PROBLEMS, clip, problems_of, shown_value
from .limits import Limits, current
from .work import excess
from .yaml_source import line_of, load_value_text, load_yaml, load_yaml_text


@dataclass
class Study:
    """A validated study: its source, its cases, and what identifies it for resume."""

    path: Path
    raw: dict[str, Any]
    spec: BaseModel
    cases: list[BaseModel]
    points: list[dict[str, Any]]  # the swept values of each case, as written
    content_hash: str
    overrides: dict[str, Any] = field(default_factory=dict)

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def kind(self) -> str:
        return self.spec.kind


def parse_override(text: str) -> tuple[str, Any]:
    """``key.path=value`` from the command line; the value is read as YAML under the study-file limits.

    Problems name the argument (``--set key=...``), not a study file."""
    where = f"--set {clip(text)}"
    if "=" not in text:
        raise StudyError([Problem(where, None, "", "expected key.path=value")])
    key, value = text.split("=", 1)
    key = key.strip()
    if not key or len(key) > 200 or not all(p.isidentifier() for p in key.split(".")):
        raise StudyError([Problem(where, None, clip(key), "expected a dotted key such as model.damping")])
    if not value.strip():
        return key, ""
    try:
        return key, load_value_text(value, where)
    except StudyError as exc:  # text that is not YAML (``--set title=Fig. 4: x``) is taken as written
        if all(p.message.startswith("not valid YAML") for p in exc.problems) and len(value) <= 10_000:
            return key, value
        raise


def load_study(path: Path, overrides: dict[str, Any] | None = None, limits: Limits | None = None) -> Study:
    """Read, validate and expand one study file; raises StudyError with every problem found."""
    from ..kinds import study_adapter

    path = Path(path)
    raw, lines = load_yaml(path)
    return _validate(path, raw, lines, overrides or {}, study_adapter(), limits or current())


def load_study_text(text: str, overrides: dict[str, Any] | None = None, path: str = "<string>",
                    limits: Limits | None = None) -> Study:
    from ..kinds import study_adapter

    raw, lines = load_yaml_text(text, path)
    return _validate(Path(path), raw, lines, overrides or {}, study_adapter(), limits or current())


def _validate(path: Path, raw: dict, lines: dict, overrides: dict[str, Any], adapter, limits: Limits) -> Study:
    try:
        return _validate_cases(path, raw, lines, overrides, adapter, limits)
    except (RecursionError, OverflowError, MemoryError) as exc:  # a last guard: the limits should prevent these
        raise StudyError([Problem(path, None, "", f"cannot validate the study ({type(exc).__name__})")]) from None


def _validate_cases(path: Path, raw: dict, lines: dict, overrides: dict[str, Any], adapter, limits: Limits) -> Study:
    data = apply_points(raw, overrides)
    # file paths in a study are relative to it; the step cap applies when a file is read (SimulationSpec)
    context = {"study_dir": str(path.parent), "max_steps": limits.max_steps}
    try:
        spec = adapter.validate_python(data, context=context)
    except ValidationError as exc:
        raise StudyError(problems_of(exc, path, lines, data, overrides)) from None
    base = {k: v for k, v in data.items() if k != "sweep"}
    try:
        points = sweep_points(spec.sweep, limits.max_cases)
    except SweepError as exc:
        where = ("sweep", "parameters", exc.parameter)
        raise StudyError([Problem(path, line_of(lines, where), ".".join(where), str(exc))]) from None
    except ValueError as exc:
        raise StudyError([Problem(path, line_of(lines, ("sweep",)), "sweep", str(exc))]) from None
    point_lines = {key: line_of(lines, ("sweep", "parameters", key)) or 0 for key in (spec.sweep.parameters if spec.sweep else {})}
    cases, problems = [], []
    for index, point in enumerate(points):
        case_data = apply_points(base, point)
        try:
            cases.append(adapter.validate_python(case_data, context=context))
        except ValidationError as exc:
            problems.extend(problems_of(exc, path, lines, case_data, overrides,
                                        context=_case_context(index, point), point_lines=point_lines))
        else:
            problems.extend(_work_problems(cases[-1], path, lines, limits, lambda: _case_context(index, point)
                                           if point else "", point_lines))
            if len(problems) >= MAX_PROBLEMS:
                problems = problems[:MAX_PROBLEMS]
                problems.append(Problem(path, None, "sweep", "... further sweep cases not checked"))
                break
    if problems:
        raise StudyError(problems)
    digest = hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode()).hexdigest()
    return Study(path=path, raw=data, spec=spec, cases=cases, points=points, content_hash=digest, overrides=overrides)


def _case_context(index: int, point: dict[str, Any]) -> str:
    """How a problem names a sweep case: its index and swept values."""
    shown = clip(", ".join(f"{k}={shown_value(v)}" for k, v in point.items()), 100)
    return f"sweep case {index} ({shown}): "


def _work_problems(case: BaseModel, path: Path, lines: dict, limits: Limits, context_of,
                   point_lines: dict[str, int]) -> list[Problem]:
    """The case refused when its estimated work (runner.study.work) passes the step cap (``context_of()``:
    how the problem names the case, made only for a refused case)."""
    found = excess(case, limits.max_steps)
    if found is None:
        return []
    work, message = found
    context = context_of()
    dotted = ".".join(work.where)
    swept = [n for key, n in point_lines.items() if n and context and key.split(".")[0] == work.where[0]]
    line = (swept or [n for n in point_lines.values() if n and context] or [line_of(lines, work.where)])[0]
    return [Problem(path, line, dotted, context + message)]


def find_study_files(target: Path) -> list[Path]:
    """A study file, or every *.yaml / *.yml under a folder (sorted, for a stable order)."""
    target = Path(target)
    if target.is_dir():
        files = sorted(p for p in target.rglob("*") if p.suffix in (".yaml", ".yml") and p.is_file())
        if not files:
            raise StudyError([Problem(target, None, "", "no study files (*.yaml) in this folder")])
        return files
    if not target.exists():
        raise StudyError([Problem(target, None, "", "no such file or folder")])
    return [target]


def load_studies(targets: list[Path], overrides: dict[str, Any] | None = None,
                 limits: Limits | None = None) -> list[Study]:
    """Validate every file first; any problem in any file stops everything (nothing is written)."""
    studies, problems = [], []
    for target in targets:
        try:
            files = find_study_files(target)
        except StudyError as exc:
            problems.extend(exc.problems)
            continue
        for file in files:
            try:
                studies.append(load_study(file, overrides, limits))
            except StudyError as exc:
                problems.extend(exc.problems)
    names: dict[str, Path] = {}
    for s in studies:
        if s.name in names:
            problems.append(Problem(s.path, None, "name", f"study name {s.name!r} is also used by {names[s.name]}"))
        names[s.name] = s.path
    if problems:
        raise StudyError(problems)
    return studies
