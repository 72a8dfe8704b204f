"""Manifests of the same results written by two versions of the store, made comparable for ``cjoint diff``.

Since issue 16 the manifest keeps list parameters as Arrow lists (``probes``: ``[2.5]``,
with the items' unit) instead of their Python repr (the string ``"[2.5]"``, no unit), gives
an unset optional parameter its declared type instead of Arrow's null type, and expands an
unset optional sub-model (``published: None``) into its fields, all unset. A baseline
written before still holds the same results; these rules say so, column by column:

- a column only on one side whose every value is missing is dropped (unset either way);
- a column whose every value is missing on both sides is compared as missing values,
  whatever each side's type (float64 with nulls against Arrow null);
- a list column against the baseline's string column is compared as the repr of each
  list, and the list's unit is not held against the string's lack of one.

Anything else is left for the comparison to judge (a string that is not the list's repr
still differs). Nothing here relaxes a column that holds a value.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np
import pandas as pd


def _missing(value: object) -> bool:
    return value is None or value is pd.NA or (isinstance(value, float) and np.isnan(value))


def _all_missing(column: pd.Series) -> bool:
    return all(_missing(v) for v in column.tolist())


def _is_list(value: object) -> bool:
    return isinstance(value, (list, tuple, np.ndarray))


def _repr(value: object) -> object:
    return repr(list(np.asarray(value).tolist())) if _is_list(value) else value


def align_encodings(ours: pd.DataFrame, theirs: pd.DataFrame, units_ours: Mapping[str, str],
                    units_theirs: Mapping[str, str]) -> tuple[pd.DataFrame, pd.DataFrame, dict[str, str]]:
    """(results, baseline, results' units) with the encodings of the two store versions made alike."""
    ours, theirs, units = ours.copy(), theirs.copy(), dict(units_ours)
    for name in [c for c in ours.columns if c not in theirs.columns and _all_missing(ours[c])]:
        ours = ours.drop(columns=name)
    for name in [c for c in theirs.columns if c not in ours.columns and _all_missing(theirs[c])]:
        theirs = theirs.drop(columns=name)
    for name in [c for c in theirs.columns if c in ours.columns]:
        mine, base = ours[name], theirs[name]
        if len(mine) == len(base) and _all_missing(mine) and _all_missing(base):
            ours[name] = pd.Series([None] * len(mine), index=mine.index, dtype=object)
            theirs[name] = pd.Series([None] * len(base), index=base.index, dtype=object)
        elif (any(_is_list(v) for v in mine.tolist())
              and all(isinstance(v, str) or _missing(v) for v in base.tolist())):
            ours[name] = pd.Series([_repr(v) for v in mine.tolist()], index=mine.index, dtype=object)
            units[name] = units_theirs.get(name, "")
    return ours, theirs, units
