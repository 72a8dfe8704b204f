"""Pydantic validation errors -> Problems a person can act on: the key as written, its line,
a short message and, for a misspelling, the name that was probably meant.

Values set with ``--set`` are blamed on the command-line argument, not on the study file.
"""

from __future__ import annotations

import types
import typing
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from .problems import Problem
from .limits import suggest
from .yaml_source import line_of

MAX_PROBLEMS = 5  # per file; the rest are counted, so a message stays a few lines
_VALUE_CHARS = 60


def clip(text: Any, limit: int = _VALUE_CHARS) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def shown_value(value: Any) -> str:
    return clip(repr(value))


def clean_loc(loc: tuple, data: Any, missing: bool = True) -> tuple:
    """Pydantic's location without union-member tags ('cable', 'float', 'function-before[...]'):
    walk the data and keep only the keys and indices that are there (and the last, missing one)."""
    out: list[Any] = []
    node = data
    for i, part in enumerate(loc):
        last = i == len(loc) - 1
        if isinstance(node, dict) and part in node:
            out.append(part)
            node = node[part]
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            out.append(part)
            node = node[part]
        elif last and missing and isinstance(node, dict) and isinstance(part, str):
            out.append(part)  # a missing key
        # anything else is a union member's name: drop it
    return tuple(out)


def _models_of(annotation: Any, part: Any) -> list[Any]:
    """The types a value at ``part`` under ``annotation`` may have (models, lists and dicts unwrapped)."""
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _models_of(typing.get_args(annotation)[0], part)
    if origin in (typing.Union, types.UnionType):
        return [t for a in typing.get_args(annotation) for t in _models_of(a, part)]
    return [annotation]


def field_names(model: type[BaseModel], parts: tuple) -> set[str]:
    """The keys allowed at ``parts`` below ``model`` (every union member's), for 'did you mean'."""
    current: list[Any] = [model]
    for part in parts:
        following: list[Any] = []
        for node in current:
            for typ in _models_of(node, part):
                origin = typing.get_origin(typ)
                if isinstance(typ, type) and issubclass(typ, BaseModel) and isinstance(part, str):
                    info = typ.model_fields.get(part)
                    if info is not None:
                        following.append(info.annotation)
                elif origin in (list, tuple) and isinstance(part, int):
                    following.extend(typing.get_args(typ)[:1])
                elif origin is dict:
                    following.extend(typing.get_args(typ)[1:2])
        current = following
    names: set[str] = set()
    for node in current:
        for typ in _models_of(node, None):
            if isinstance(typ, type) and issubclass(typ, BaseModel):
                names.update(typ.model_fields)
    return names


def _study_model(data: Any) -> type[BaseModel] | None:
    from ..kinds import KINDS

    kind = data.get("kind") if isinstance(data, dict) else None
    entry = KINDS.get(kind) if isinstance(kind, str) else None
    return entry.Study if entry is not None else None


def _message(err: dict, loc: tuple, data: Any) -> str:
    kind = err["type"]
    ctx = err.get("ctx") or {}
    if kind == "extra_forbidden":
        model = _study_model(data)
        names = field_names(model, loc[:-1]) if model is not None else set()
        return "unknown key (not part of the schema)" + (suggest(loc[-1], names) if names else "; check the spelling")
    if kind == "missing":
        return "required field is missing"
    if kind == "union_tag_invalid":
        tags = [t.strip(" '") for t in str(ctx.get("expected_tags", "")).split(",") if t.strip()]
        hint = suggest(ctx.get("tag"), tags)
        return (f"unknown {ctx.get('discriminator', 'tag').strip(chr(39))} {clip(ctx.get('tag'), 40)!r}{hint}"
                + ("" if hint else f" (known: {clip(', '.join(tags), 200)})"))
    if kind == "union_tag_not_found":
        return f"required field {str(ctx.get('discriminator', '')).strip(chr(39))!r} is missing"
    msg = err["msg"].removeprefix("Value error, ")
    if kind == "literal_error":
        expected = [t.strip(" '") for t in str(ctx.get("expected", "")).replace(" or ", ",").split(",")]
        msg = clip(msg, 200) + suggest(err.get("input"), [e for e in expected if e])
    if "input" in err and not isinstance(err["input"], (dict, list)) and clip(err["input"], 40) not in msg:
        msg += f" (got {shown_value(err['input'])})"
    return msg


def problems_of(exc: ValidationError, path: Path, lines: dict, data: Any, overrides: dict[str, Any],
                context: str = "", point_lines: dict[str, int] | None = None) -> list[Problem]:
    """One Problem per error; at most MAX_PROBLEMS, then a count of the rest."""
    out: list[Problem] = []
    errors = _without_other_branches(_without_implied_missing(exc.errors(include_url=False), data), data)
    for err in errors:
        loc = clean_loc(tuple(err["loc"]), data, err["type"] == "missing")
        if err["type"] in ("union_tag_invalid", "union_tag_not_found"):
            loc = loc + (str((err.get("ctx") or {}).get("discriminator", "")).strip("'"),)
        dotted = ".".join(str(x) for x in loc)
        line = None
        if point_lines:  # a sweep case's error is on the line of the swept value (or below its section)
            for swept, swept_line in point_lines.items():
                if dotted == swept or dotted.startswith(swept + ".") or swept.startswith(dotted + "."):
                    line = swept_line
        message = context + _message(err, loc, data)
        blamed = _override_of(dotted, overrides)
        if blamed is not None:
            out.append(Problem(f"--set {blamed}", None, dotted, f"{message} (for {path})"))
        else:
            out.append(Problem(path, line or line_of(lines, loc), dotted, message))
        if len(out) == MAX_PROBLEMS and len(errors) > MAX_PROBLEMS:
            out.append(Problem(path, None, "", f"... and {len(errors) - MAX_PROBLEMS} more problems"))
            break
    return out


def _without_implied_missing(errors: list[dict], data: Any) -> list[dict]:
    """Drop "field is missing" when an unknown key beside it is its misspelling (``simulaton``):
    the unknown key's "did you mean 'simulation'?" says it all, on the right line."""
    missing = {tuple(e["loc"]): e for e in errors if e["type"] == "missing"}
    extra = [tuple(e["loc"]) for e in errors if e["type"] == "extra_forbidden"]
    implied = set()
    for loc in extra:
        for mloc in missing:
            if mloc[:-1] == loc[:-1] and isinstance(loc[-1], str) and suggest(loc[-1], [mloc[-1]]):
                implied.add(mloc)
    return [e for e in errors if tuple(e["loc"]) not in implied]


_SHAPE_ERRORS = {"list_type", "dict_type", "model_type", "model_attributes_type"}


def _without_other_branches(errors: list[dict], data: Any) -> list[dict]:
    """Of a union (a sweep's list or range), keep the branch whose shape the value has: drop
    "should be a valid list" when the same place also has errors inside a range, and so on."""
    cleaned = [clean_loc(tuple(e["loc"]), data, e["type"] == "missing") for e in errors]
    keep = []
    for err, loc in zip(errors, cleaned):
        branch = len(loc) < len(err["loc"])
        deeper = any(len(other) > len(loc) and other[: len(loc)] == loc for other in cleaned)
        if not (err["type"] in _SHAPE_ERRORS and branch and deeper):
            keep.append(err)
    return keep or errors


def _override_of(dotted: str, overrides: dict[str, Any]) -> str | None:
    for key in overrides:
        if dotted == key or dotted.startswith(key + "."):
            return key
    return None
