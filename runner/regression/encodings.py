"""Manifests of the same results written by two versions of the store, made comparable for ``cjoint diff``.

Since issue 16 the manifest keeps list parameters as Arrow lists (``probes``: ``[2.5]``,
with the items' unit) instead of their Python repr (the string ``"[2.5]"``, no unit), gives
an unset optional parameter its declared type instead of Arrow's null type, and expands an
unset optional sub-model (``published: None``) into its fields, all unset. A baseline
written before still holds the same results; these rules say so, column by column:

- a column only on one side whose every value is missing is dropped (unset either way);
- a column whose every value is missing on both sides is compared as missing values,
  whatever each side's type (float64 with nulls against Arrow null);
- a list column against the baseline's string column is compared as the baseline wrote
  it: the repr of each list (``probes``: ``"[2.5]"``) or its items joined by commas with the
  baseline's decimals (basin_map's ``attractor_periods`` ``"1,3"`` and ``attractor_shares``
  ``"0.5000,0.5000"``, 4 decimals: the old files hold no more), and the list's unit is not
  held against the string's lack of one.

Issue 16 also gave each quantity one name: ``omega`` is an angular velocity, a frequency
is called ``frequency``. ``align_names`` reads a baseline's old names (``omega`` for the
swept frequency, ``omega_at_max_up``, ``probe0_omega``, the backbone's ``omega_exact``, ...;
``RENAMED``) as the new ones, in manifests and case files, where the results hold the new
name and not the old one, so a column of angular velocity is never taken for a frequency.

Anything else is left for the comparison to judge (a string that is not the list's
encoding still differs). Nothing here relaxes a column that holds a value.
"""

from __future__ import annotations

import re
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


def _decimals(strings: list[str]) -> int | None:
    """Decimals of the baseline's comma-joined numbers ("0.5000,0.2500": 4; "1,3": None, integers)."""
    items = [item for s in strings for item in s.split(",") if item.strip()]
    places = {len(item.split(".", 1)[1]) if "." in item else 0 for item in items}
    return max(places) if places and max(places) > 0 else None


def _joined(value: object, decimals: int | None) -> object:
    if not _is_list(value):
        return value
    items = np.asarray(value).tolist()
    return ",".join(str(v) if decimals is None else f"{v:.{decimals}f}" for v in items)


def _as_baseline_wrote(mine: pd.Series, base: pd.Series) -> pd.Series:
    """A list column encoded as the baseline's strings are: reprs ("[2.5]") or comma-joined items ("1,3")."""
    strings = [v for v in base.tolist() if isinstance(v, str)]
    if any(s.lstrip().startswith("[") for s in strings) or not strings:
        return pd.Series([_repr(v) for v in mine.tolist()], index=mine.index, dtype=object)
    decimals = _decimals(strings)
    return pd.Series([_joined(v, decimals) for v in mine.tolist()], index=mine.index, dtype=object)


#: new name -> the name results written before issue 16 gave the same quantity ({k}: a probe's index)
RENAMED = {
    "forcing_frequency": ("omega", "omega_forcing"),  # frequency_sweep and sea_dynamics tables; hbm_vs_time
    "frequency_at_max_up": ("omega_at_max_up",),
    "frequency_at_max_down": ("omega_at_max_down",),
    "probe{k}_frequency": ("probe{k}_omega",),
    "peak_frequency_hbm1": ("peak_omega_hbm1",),
    "frequency_linear": ("omega_linear",),  # backbone
    "frequency_one_term": ("omega_one_term",),
    "frequency_hbm": ("omega_hbm",),
    "frequency_exact": ("omega_exact",),
    "frequency_exact_at_max": ("omega_exact_at_max",),
    "frequency_one_term_at_max": ("omega_one_term_at_max",),
    "frequency_hbm_at_max": ("omega_hbm_at_max",),
}
DERIVED_PREFIXES = ("", "diff_", "rdiff_", "series_")  # backend_comparison names its columns after the quantity's


def _pattern(name: str) -> str:
    return re.escape(name).replace(re.escape("{k}"), r"(?P<k>\d+)")


_OLD = [(re.compile(p + _pattern(old) + "$"), p + new) for p in DERIVED_PREFIXES
        for new, olds in RENAMED.items() for old in olds]


def new_name(old: str) -> str | None:
    """The name issue 16 gave the quantity a baseline column calls ``old`` (None: not renamed)."""
    for pattern, new in _OLD:
        match = pattern.match(old)
        if match:
            return new.replace("{k}", match.groupdict().get("k") or "")
    return None


def align_names(ours: pd.DataFrame, theirs: pd.DataFrame,
                units_theirs: Mapping[str, str]) -> tuple[pd.DataFrame, dict[str, str]]:
    """(baseline, its units) with its columns under the results' names where only the name changed.

    A baseline column is renamed only when the results hold its new name and not its old one
    (an ``omega`` beside ``time`` stays the angular velocity, and so does one the results still have)."""
    renames = {}
    for name in theirs.columns:
        new = new_name(str(name))
        if new and new in ours.columns and name not in ours.columns and new not in theirs.columns:
            renames[name] = new
    units = {renames.get(k, k): v for k, v in units_theirs.items()}
    return theirs.rename(columns=renames), units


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
            ours[name] = _as_baseline_wrote(mine, base)
            units[name] = units_theirs.get(name, "")
    return ours, theirs, units
