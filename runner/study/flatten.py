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
import types
import typing
from typing import Annotated, Any, Iterator, Literal, Union

from pydantic import BaseModel

from .quantities import unit_of

SKIP = {"name", "kind", "title", "source", "notes", "reference", "sweep"}


def flatten(model: BaseModel, prefix: str = "") -> tuple[dict[str, Any], dict[str, str]]:
    """(column -> value, column -> SI unit) of a case's parameters; lists as lists, unset values as None."""
    values: dict[str, Any] = {}
    units: dict[str, str] = {}
    for key, value, info, _ in _leaves(type(model), model, prefix):
        values[key] = list(value) if isinstance(value, tuple) else value
        unit = unit_of(info) or _item_unit(info.annotation)
        if unit:
            units[key] = unit
    return values, units


def column_types(cases: typing.Iterable[BaseModel]) -> dict[str, Any]:
    """column -> the Arrow type its field declares (for columns whose values alone cannot tell, e.g. all None).

    Columns of annotations without a plain Arrow equivalent (dicts, unions of kinds) are left
    out: the writer infers their type from the values."""
    import pyarrow as pa  # imported here: `cjoint --help` and the workers do not need it

    out: dict[str, Any] = {}
    for case in cases:
        for key, _, _, annotation in _leaves(type(case), case, ""):
            if key not in out:
                arrow = _arrow_type(annotation, pa)
                if arrow is not None:
                    out[key] = arrow
    return out


def _leaves(cls: type[BaseModel], model: BaseModel | None, prefix: str) -> Iterator[tuple[str, Any, Any, Any]]:
    """(column, value, field info, annotation) of every leaf field; ``model`` None: an unset sub-model."""
    for name, info in cls.model_fields.items():
        if not prefix and name in SKIP:
            continue
        value = getattr(model, name) if model is not None else None
        key = f"{prefix}{name}"
        if isinstance(value, BaseModel):
            yield from _leaves(type(value), value, key + ".")
            continue
        sub = _only_model(info.annotation) if value is None else None
        if sub is not None:  # an unset optional sub-model: its fields, unset
            yield from _leaves(sub, None, key + ".")
        else:
            yield key, value, info, info.annotation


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
