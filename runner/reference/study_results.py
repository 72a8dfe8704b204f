"""One stored study as the claims see it: manifest columns by name, units, case selection by ``where``."""

from __future__ import annotations

import difflib
import math
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import pandas as pd

from ..execution.records import MANIFEST_COLUMNS
from ..store import STUDY_COLUMN, StoredStudy, StudyStore
from ..units import UnitError, to_si

WHERE_RTOL = 1e-9  # parameter values in ``where`` match manifest values to this relative tolerance


class StudyResults:
    """Read access to one stored study for the comparisons: manifest, units, parameters, case files."""

    def __init__(self, study_dir: Path) -> None:
        study_dir = Path(study_dir)
        self.store = StudyStore(study_dir.parent, study_dir.name)
        self.stored = StoredStudy.open(self.store)
        self.manifest: pd.DataFrame = self.stored.manifest
        self.units: dict[str, str] = self.store.manifest_units()
        self.meta: dict[str, Any] = self.stored.meta
        self.name: str = self.meta.get("study", study_dir.name)
        self._cases: dict[int, tuple[pd.DataFrame, dict[str, str]]] = {}

    @property
    def dir(self) -> Path:
        return self.store.dir

    def scalar_columns(self) -> list[str]:
        """Derived scalars (from the case files' metadata), in manifest order."""
        names: set[str] = set()
        for case in self.manifest["case"]:
            names.update((self.store.case_meta(int(case)) or {}).get("scalars", {}))
        return [c for c in self.manifest.columns if c in names]

    def parameter_columns(self) -> list[str]:
        scalars = set(self.scalar_columns())
        return [c for c in self.manifest.columns if c not in scalars and c not in MANIFEST_COLUMNS and c != STUDY_COLUMN]

    def label(self, row: Mapping[str, Any]) -> str:
        return f"case {int(row['case'])}" + (f" ({self.stored.label(dict(row))})" if self.meta.get("swept") else "")

    def case(self, index: int) -> tuple[pd.DataFrame, dict[str, str]]:
        if index not in self._cases:
            self._cases[index] = self.store.read_case(index)
        return self._cases[index]

    def column(self, name: str) -> str | None:
        """A manifest column by its full dotted name, or by a unique last part ("frequency")."""
        if name in self.manifest.columns:
            return name
        matches = [c for c in self.manifest.columns if c.endswith("." + name)]
        return matches[0] if len(matches) == 1 else None

    def no_column(self, name: str) -> str:
        """Why ``column(name)`` found nothing, with the likely meant columns."""
        columns = [str(c) for c in self.manifest.columns]
        several = [c for c in columns if c.endswith("." + name)]
        if several:
            return f"{name!r} is ambiguous: {', '.join(several)}"
        close = difflib.get_close_matches(name, columns, n=3, cutoff=0.6)
        return f"no manifest column {name!r}" + (f" (did you mean {', '.join(close)}?)" if close else "")



def select_cases(results: StudyResults, where: Mapping[str, Any]) -> tuple[pd.DataFrame, str]:
    """The manifest rows whose parameters match ``where`` (a value or a list of values per column)."""
    frame = results.manifest
    keep = np.ones(len(frame), dtype=bool)
    for key, wanted in where.items():
        column = results.column(key)
        if column is None:
            return frame.iloc[:0], f"where: {results.no_column(key)}"
        values = wanted if isinstance(wanted, list) else [wanted]
        try:
            hit = np.zeros(len(frame), dtype=bool)
            for value in values:
                hit |= _matches(frame[column], value, results.units.get(column, ""))
        except (UnitError, ValueError, TypeError) as exc:
            return frame.iloc[:0], f"where {key}: {exc}"
        keep &= hit
    if not keep.any():
        shown = ", ".join(f"{k} = {v}" for k, v in where.items())
        return frame.iloc[:0], f"no case of the study has {shown}"
    return frame[keep], ""


def _matches(column: pd.Series, value: Any, unit: str) -> np.ndarray:
    if pd.api.types.is_bool_dtype(column.dtype) or isinstance(value, bool):
        return (column == value).to_numpy(dtype=bool)
    if pd.api.types.is_numeric_dtype(column.dtype):
        target = to_si(value, unit) if isinstance(value, str) and unit else float(value)
        return np.isclose(column.to_numpy(dtype=float), target, rtol=WHERE_RTOL, atol=0.0)
    return (column.astype(str) == str(value)).to_numpy(dtype=bool)


def cell_value(row: pd.Series, column: str) -> Any:
    """A manifest cell, None when missing (None, NaN, NA)."""
    value = row[column]
    return None if value is None or (isinstance(value, float) and math.isnan(value)) or value is pd.NA else value

