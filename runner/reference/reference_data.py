"""Read reference data (a digitised thesis curve, a committed baseline) from CSV or Parquet, with units.

Units come from where each format keeps them:

- CSV: in the header, as ``name [unit]`` (``time [s], theta [deg]``); lines starting
  with ``#`` are comments, so a file can say where its numbers come from;
- Parquet: in each field's ``unit`` metadata, as ``runner.store`` writes them.

A column without a unit has unit "". Asked for ``units`` (column -> unit), values are
converted by pint (through ``runner.units``, so the same parser as the study files);
a column of a different dimension, or one with no unit to convert from, is an error.
Conversion is by a factor, which covers every unit of this project (no temperatures).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

import numpy as np
import pandas as pd
import pyarrow.parquet as pq

from ..units import NAME_UNIT_HEADER, UnitError, to_si



@dataclass(frozen=True, eq=False)
class ReferenceSeries:
    """One curve y(x) read from a file, in the units named."""

    x: np.ndarray
    y: np.ndarray
    x_unit: str
    y_unit: str
    source: str


def read_table(path: str | Path, units: Mapping[str, str] | None = None) -> tuple[pd.DataFrame, dict[str, str]]:
    """All columns of a CSV or Parquet file and their units, converted to ``units`` where given."""
    path = Path(path)
    if path.suffix.lower() == ".parquet":
        table = pq.read_table(path)
        frame = table.to_pandas()
        found = {f.name: (f.metadata or {}).get(b"unit", b"").decode() for f in table.schema}
    elif path.suffix.lower() == ".csv":
        frame = pd.read_csv(path, comment="#", skipinitialspace=True)
        names, found = [], {}
        for header in frame.columns:
            m = NAME_UNIT_HEADER.fullmatch(str(header))
            name, unit = (m["name"], m["unit"].strip()) if m else (str(header).strip(), "")
            names.append(name)
            found[name] = unit
        frame.columns = names
    else:
        raise ValueError(f"{path}: reference data must be .csv or .parquet")
    for name, target in (units or {}).items():
        if name not in frame.columns:
            raise KeyError(f"{path}: no column {name!r} (columns: {', '.join(frame.columns)})")
        source = found.get(name, "")
        if source != target:
            if not source:
                raise UnitError(f"{path}: column {name!r} has no unit to convert to {target!r}")
            frame[name] = frame[name].to_numpy(dtype=float) * to_si(f"1 {source}", target)
            found[name] = target
    return frame, found


def read_reference_series(path: str | Path, x: str, y: str, units: Mapping[str, str] | None = None) -> ReferenceSeries:
    """Columns ``x`` and ``y`` of a reference file, converted to ``units`` where given."""
    frame, found = read_table(path, {k: v for k, v in (units or {}).items() if k in (x, y)})
    for name in (x, y):
        if name not in frame.columns:
            raise KeyError(f"{path}: no column {name!r} (columns: {', '.join(frame.columns)})")
    return ReferenceSeries(frame[x].to_numpy(dtype=float), frame[y].to_numpy(dtype=float),
                           found[x], found[y], str(path))
