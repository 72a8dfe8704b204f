"""Flatten a validated case into dotted parameter columns with their SI units and Arrow types (for the manifest).

Readers other than pyarrow (pandas, polars, duckdb, CSV) must see the parameters as what
they are, so a case is flattened without encodings: a list stays a list (an Arrow
``list<double>`` column, never its Python repr), and an unset optional value keeps the
type its field declares (``simulation.step``: float64 with nulls, not Arrow's null type,
which no reader can give a type to). An unset optional sub-model (``published: None``)
becomes its fields, all unset, so a study whose cases set it in some cases and not in
others has the same columns in every row.
"""

from __future__ import annotations

import enum
import functools
import types
import typing
from dataclasses import dataclass
from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel

from .quantities import unit_of

SKIP = {"name", "kind", "title", "source", "notes", "reference", "sweep"}


def flatten(model: BaseModel, prefix: str = "") -> tuple[dict[str, Any], dict[str, str]]:
    """(column -> value, column -> SI unit) of a case's parameters; lists as lists, unset values as None."""
    values: dict[str, Any] = {}
    units: dict[str, str] = {}
    for key, value, field in _leaves(model, prefix):
        values[key] = list(value) if isinstance(value, tuple) else value
        if field.unit:
            units[key] = field.unit
    return values, units


def column_types(cases: typing.Iterable[BaseModel]) -> dict[str, Any]:
    """column -> the Arrow type its field declares (for columns whose values alone cannot tell, e.g. all None).

    Columns of annotations without a plain Arrow equivalent (dicts, unions of kinds) are left
    out: the writer infers their type from the values."""
    import pyarrow as pa  # imported here: `cjoint --help` and the workers do not need it

    out: dict[str, Any] = {}
    seen: set[str] = set()
    for case in cases:
        for key, _, field in _leaves(case, ""):
            if key not in seen:
                seen.add(key)
                arrow = _arrow_type(field.annotation, pa)
                if arrow is not None:
                    out[key] = arrow
    return out


@dataclass(frozen=True)
class _Field:
    """What a model field's class alone tells about its column: computed once per class (``_fields``), so
    flattening 10,000 sweep cases walks their values only, not their annotations again."""

    name: str
    annotation: Any
    unit: str | None  # its SI unit, or its list items' unit
    sub: type[BaseModel] | None  # the sub-model of an optional ``Model | None`` field (its columns when unset)


@functools.lru_cache(maxsize=None)
def _fields(cls: type[BaseModel], top: bool) -> tuple[_Field, ...]:
    return tuple(_Field(name, info.annotation, unit_of(info) or _item_unit(info.annotation), _only_model(info.annotation))
                 for name, info in cls.model_fields.items() if not (top and name in SKIP))


@functools.lru_cache(maxsize=None)
def _is_model(cls: type) -> bool:
    """isinstance(value, BaseModel) by the value's class, cached: pydantic's ABC metaclass makes the plain check slow."""
    return issubclass(cls, BaseModel)


def _leaves(model: BaseModel, prefix: str) -> list[tuple[str, Any, _Field]]:
    """(column, value, field) of every leaf field of ``model``."""
    out: list[tuple[str, Any, _Field]] = []
    _collect(type(model), model, prefix, not prefix, out)
    return out


def _collect(cls: type[BaseModel], model: BaseModel | None, prefix: str, top: bool,
             out: list[tuple[str, Any, _Field]]) -> None:
    """Append the leaves of ``model`` (None: an unset sub-model, whose fields are all unset) to ``out``."""
    for field in _fields(cls, top):
        value = getattr(model, field.name) if model is not None else None
        key = prefix + field.name
        if _is_model(type(value)):
            _collect(type(value), value, key + ".", False, out)
        elif value is None and field.sub is not None:  # an unset optional sub-model: its fields, unset
            _collect(field.sub, None, key + ".", False, out)
        else:
            out.append((key, value, field))


def _strip(annotation: Any) -> Any:
    while typing.get_origin(annotation) is Annotated:
        annotation = typing.get_args(annotation)[0]
    return annotation


def _options(annotation: Any) -> list[Any]:
    """The non-None members of a union (or the annotation itself)."""
    annotation = _strip(annotation)
    if typing.get_origin(annotation) in (Union, types.UnionType):
        return [_strip(a) for a in typing.get_args(annotation) if a is not type(None)]
    return [annotation]


def _only_model(annotation: Any) -> type[BaseModel] | None:
    """The model of ``Model | None`` (one model only: a union of several has no single set of fields)."""
    options = _options(annotation)
    if len(options) == 1 and isinstance(options[0], type) and issubclass(options[0], BaseModel):
        return options[0]
    return None


def _item_unit(annotation: Any) -> str | None:
    """The unit of a list's items (``probes: list[Q("rad/s")]`` -> rad/s)."""
    options = _options(annotation)
    if len(options) == 1 and typing.get_origin(options[0]) in (list, tuple):
        args = [a for a in typing.get_args(options[0]) if a is not Ellipsis]
        if len(args) == 1:
            return next((m["unit"] for m in getattr(args[0], "__metadata__", ()) if isinstance(m, dict) and "unit" in m),
                        None)
    return None


def _arrow_type(annotation: Any, pa) -> Any:
    found = {str(t): t for t in (_one_type(o, pa) for o in _options(annotation))}
    return next(iter(found.values())) if len(found) == 1 and None not in found.values() else None


def _one_type(annotation: Any, pa) -> Any:
    origin = typing.get_origin(annotation)
    if origin is Literal:
        return _one_type(type(typing.get_args(annotation)[0]), pa) if len(
            {type(a) for a in typing.get_args(annotation)}) == 1 else None
    if origin in (list, tuple):
        args = [a for a in typing.get_args(annotation) if a is not Ellipsis]
        item = _arrow_type(args[0], pa) if len(set(map(str, args))) == 1 else None
        return pa.list_(item) if item is not None else None
    if not isinstance(annotation, type):
        return None
    if issubclass(annotation, bool):
        return pa.bool_()
    if issubclass(annotation, enum.Enum):
        return None
    if issubclass(annotation, int):
        return pa.int64()
    if issubclass(annotation, float):
        return pa.float64()
    if issubclass(annotation, str):
        return pa.string()
    return None
