"""Figures of a study, drawn from its stored results (never from live objects of a run).

The plotting layer sits above the study kinds: a kind computes cases, a plot function here
reads the finished study folder (``runner.store.StoredStudy``) and writes PNG files. Keeping
figures out of the kinds keeps them out of the code checksum in every case key
(``runner.provenance.code_checksum``), so restyling a plot reruns no case.

One module per figure family; each registers its functions by kind name with ``@plots``.
A kind without a plot function draws nothing.
"""

from __future__ import annotations

import importlib
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Callable

if TYPE_CHECKING:
    from ..store import StoredStudy

PlotFunction = Callable[["StoredStudy"], list[Path]]
FAMILIES = ("time_series", "forced", "harmonic_balance", "actuators", "comparison", "regime_map")
PLOTS: dict[str, PlotFunction] = {}


def plots(kind: str) -> Callable[[PlotFunction], PlotFunction]:
    """Register ``fn`` as the figure function of study kind ``kind`` (one per kind)."""

    def register(fn: PlotFunction) -> PlotFunction:
        if kind in PLOTS:
            raise ValueError(f"kind {kind!r} already has a plot function ({PLOTS[kind].__name__})")
        PLOTS[kind] = fn
        return fn

    return register


@lru_cache(maxsize=1)
def load_plots() -> dict[str, PlotFunction]:
    """Import every figure family once, so that each registers its functions."""
    for family in FAMILIES:
        importlib.import_module(f"{__name__}.{family}")
    return PLOTS


def plot_study(kind: str, stored: StoredStudy) -> list[Path]:
    """Draw the figures of a finished study of ``kind``; returns the files written."""
    fn = load_plots().get(kind)
    return fn(stored) if fn is not None else []
