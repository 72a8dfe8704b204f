"""Turn a study's sweep into concrete cases: lists, linear/log ranges, grid or zip."""

from __future__ import annotations

import itertools
import math
from typing import Any

import numpy as np

from ..units import UnitError, si_unit_of
from .schema import RangeSpec, SweepSpec


def range_values(spec: RangeSpec) -> list[Any]:
    """The points of a range; with unit strings the points stay strings in SI base units."""
    unit = None
    bounds = []
    for end in (spec.start, spec.stop):
        if isinstance(end, str):
            try:
                value = float(end)
                this_unit = None
            except ValueError:
                value, this_unit = si_unit_of(end)
        else:
            value, this_unit = float(end), None
        if bounds and this_unit != unit:
            raise UnitError(f"start and stop of a range must have the same unit ({spec.start!r}, {spec.stop!r})")
        unit = this_unit
        bounds.append(value)
    start, stop = bounds
    if not all(math.isfinite(b) for b in bounds):
        raise ValueError("start and stop of a range must be finite numbers")
    if spec.spacing == "log":
        if start <= 0 or stop <= 0:
            raise ValueError("a log range needs start and stop > 0")
        points = np.geomspace(start, stop, spec.num)
    else:
        points = np.linspace(start, stop, spec.num)
    return [float(p) if unit is None else f"{float(p)!r} {unit}" for p in points]


class SweepError(ValueError):
    """A problem with one swept parameter (``parameter`` names it, for the line in the file)."""

    def __init__(self, parameter: str, message: str):
        super().__init__(message)
        self.parameter = parameter


def _column(name: str, values: Any) -> list[Any]:
    if isinstance(values, list):
        if not values:
            raise SweepError(name, "a swept parameter has no values")
        return values
    try:
        return range_values(values)
    except ValueError as exc:
        raise SweepError(name, str(exc)) from None


def case_count(sweep: SweepSpec | None) -> int:
    """How many cases the sweep expands to, from the sizes alone (nothing is built)."""
    if sweep is None:
        return 1
    sizes = [len(v) if isinstance(v, list) else v.num for v in sweep.parameters.values()]
    if sweep.mode == "zip":
        return max(sizes) if len(set(sizes)) == 1 else 0  # unequal lengths are reported by sweep_points
    return math.prod(sizes)


def sweep_points(sweep: SweepSpec | None, max_cases: int | None = None) -> list[dict[str, Any]]:
    """One dict {dotted path: value} per case; a study without a sweep has one empty case.

    ``max_cases`` is checked from the sizes before any point is built: a grid of 1e9 cases is
    refused at once, not after minutes and gigabytes.
    """
    if sweep is None:
        return [{}]
    count = case_count(sweep)
    if max_cases is not None and count > max_cases:
        sizes = [str(len(v) if isinstance(v, list) else v.num) for v in sweep.parameters.values()]
        shown = " x ".join(sizes[:6]) + (f" x ... ({len(sizes)} parameters)" if len(sizes) > 6 else "")
        amount = f"{count:.4g}" if count < 1e300 else "more than 1e300"
        raise ValueError(f"the sweep expands to {amount} cases ({sweep.mode} of {shown}), more than the limit "
                         f"of {max_cases:,}; raise it with --max-cases")
    names = list(sweep.parameters)
    columns = [_column(name, v) for name, v in sweep.parameters.items()]
    if sweep.mode == "zip":
        lengths = {len(c) for c in columns}
        if len(lengths) != 1:
            raise ValueError(f"zip sweep needs lists of equal length, got lengths {sorted(lengths)}")
        combos = zip(*columns)
    else:
        combos = itertools.product(*columns)
    return [dict(zip(names, combo)) for combo in combos]


def set_path(data: dict[str, Any], dotted: str, value: Any) -> dict[str, Any]:
    """A copy of ``data`` with ``dotted`` (a.b.c) set to ``value``, creating mappings as needed.

    Only the mappings on the path are copied; everything else is shared with ``data``, which stays as it was
    (nothing downstream mutates a study's data: validation builds new objects). A deep copy per case had
    been most of a 10,000-case sweep's expansion time."""
    out = dict(data)
    node = out
    parts = dotted.split(".")
    for part in parts[:-1]:
        child = node.get(part)
        child = dict(child) if isinstance(child, dict) else {}
        node[part] = child
        node = child
    node[parts[-1]] = value
    return out


def apply_points(base: dict[str, Any], point: dict[str, Any]) -> dict[str, Any]:
    """``base`` with every dotted path of ``point`` set (``set_path``); ``base`` itself is left unchanged."""
    out = base
    for dotted, value in point.items():
        out = set_path(out, dotted, value)
    return out
