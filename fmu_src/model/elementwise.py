"""Elementary functions that keep one case of plain floats on plain floats.

Why: scipy's adaptive solvers call a right-hand side with one state, two or four numbers, some
10^5 times per case. Through numpy every number became a 0-d array and every operation a ufunc
call (~1 us each), and ``np.stack`` of the result cost ~8 us: ~40 us per call against ~3 us on
floats. The model's functions take either; these helpers pick ``math`` for a float (a
``np.float64`` is one) and numpy for anything else. The arithmetic is the same IEEE operation in
the same order either way, and numpy's float64 sin/cos/sqrt agree with the C library's here
(tests/test_model_floats.py checks the right-hand sides on floats against those on arrays).
"""

from __future__ import annotations

import math

import numpy as np


def as_number(x):
    """x itself when it is a float, else ``np.asarray(x)`` (what the array path always did)."""
    return x if isinstance(x, float) else np.asarray(x)


def sin(x):
    """math.sin for a finite float; numpy otherwise, so a blown-up state gives NaN as the array path
    does rather than math's ValueError (a slave discards a step on a non-finite state)."""
    return math.sin(x) if isinstance(x, float) and math.isfinite(x) else np.sin(x)


def cos(x):
    """math.cos for a finite float; numpy otherwise (NaN for an infinite angle, as ``sin``)."""
    return math.cos(x) if isinstance(x, float) and math.isfinite(x) else np.cos(x)


def zeros_like(x):
    """0.0 for a float, else ``np.zeros_like(x, dtype=float)``."""
    return 0.0 if isinstance(x, float) else np.zeros_like(x, dtype=float)


def all_floats(*values) -> bool:
    """Every value a float: the parameters of a model object that may take the closures below."""
    for v in values:
        if not isinstance(v, float):
            return False
    return True


def on_floats(obj, name: str):
    """``obj.<name>_on_floats()`` where the object offers it, else the method ``obj.<name>`` itself.

    Why: an adaptive solver calls a right-hand side ~10^5 times per case; through the model objects each
    call re-reads every parameter, asks ``as_number`` of each argument and recomputes derived numbers
    (m g l), about half of a ~4 us float call. A ``*_on_floats`` closure holds its parameters as floats,
    read once, and does the same operations in the same order (so the same numbers); it exists only where
    every parameter is a float (else the method, which takes floats too)."""
    make = getattr(obj, f"{name}_on_floats", None)
    return make() if make is not None else getattr(obj, name)


def state(*parts) -> np.ndarray:
    """The derivative vector: ``np.stack(parts)``; for plain numbers one ``np.array`` (same values)."""
    for p in parts:  # a plain loop: all() over a generator cost a tenth of a float rhs call
        if not isinstance(p, float):
            return np.stack(parts)
    return np.array(parts)
