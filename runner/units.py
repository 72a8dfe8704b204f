"""Unit strings in study files: "748.199 kg*mm^2" -> 7.48199e-4 (SI), checked against a dimension.

pint is used because it is the well-kept unit library for Python: it parses compound
units ("N*mm*s/rad"), knows radians as dimensionless, and gives precise errors. It is
imported lazily, and only for spellings outside ``KNOWN_FACTORS`` (pint's factors of the usual spellings of the
project's units, checked against pint by a test), so that `cjoint --help` and `validate` do not pay for it.

pint evaluates its input as arithmetic, so ``"9**9**9 kg"`` would compute a number with
hundreds of millions of digits. Before pint sees a string it is split here into a number
and a unit expression of names, ``*``, ``/``, parentheses and small integer powers
(``m^2``, ``s**-1``); anything else is refused. A value must start with its number:
``kg*m^2`` alone is not read as 1 kg*m^2. The result must be a finite number.
"""

from __future__ import annotations

import math
import re
from functools import lru_cache
from typing import Any

MAX_UNIT_CHARS = 64
# a record's column header "name [unit]" (measured CSV/Parquet records and reference data read it alike)
NAME_UNIT_HEADER = re.compile(r"\s*(?P<name>.*?)\s*\[(?P<unit>[^\]]*)\]\s*")
MAX_POWER = 12

_NUMBER = re.compile(r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)(?=[\sA-Za-z_(µμΩ°%]|$)\s*(.*?)\s*$", re.S)
_TOKEN = re.compile(r"\s+|\*\*|\^|\*|/|\(|\)|[A-Za-z_µμΩ°%][A-Za-z0-9_µμΩ°]*|[-+]?\d+(?:\.\d+)?|.", re.S)


_NAME = r"[A-Za-z_µμΩ°%][A-Za-z0-9_µμΩ°]*"


#: The units of study fields (and of measured records' columns) in SI, and the spellings of each written with its
#: length in m, mm or cm, mass in kg or g, angle in rad or deg and time in s or ms (``KNOWN_SPELLINGS``).
KNOWN_TARGETS = ("N", "N*m", "N*m*s/rad", "N*m/rad", "N*m/rad^3", "N/m", "kg", "kg*m^2", "m", "m/s^2", "rad",
                 "rad/s", "s")
KNOWN_SPELLINGS = {"m": ("m", "mm", "cm"), "kg": ("kg", "g"), "s": ("s", "ms"), "rad": ("rad", "deg")}

#: pint's conversion factor of each known spelling to its SI unit, ``Quantity(1.0, unit).to(target).magnitude``:
#: what pint multiplies the number by (``value * factor``), so a value read through this table is the float pint
#: gives. Validating the project's studies then needs no unit registry (pint's import and registry cost ~1 s of
#: `cjoint validate`); anything not listed, and every error, goes through pint as before.
#: tests/test_unit_table.py rebuilds this table from pint and checks every entry bitwise; regenerate it from
#: there when pint changes a definition.
KNOWN_FACTORS: dict[tuple[str, str], float] = {
    ("N", "N"): 1.0,
    ("N*m", "N*m"): 1.0,
    ("N*mm", "N*m"): 0.001,
    ("N*cm", "N*m"): 0.01,
    ("N*m*s/rad", "N*m*s/rad"): 1.0,
    ("N*m*s/deg", "N*m*s/rad"): 57.29577951308232,
    ("N*m*ms/rad", "N*m*s/rad"): 0.001,
    ("N*m*ms/deg", "N*m*s/rad"): 0.057295779513082325,
    ("N*mm*s/rad", "N*m*s/rad"): 0.001,
    ("N*mm*s/deg", "N*m*s/rad"): 0.057295779513082325,
    ("N*mm*ms/rad", "N*m*s/rad"): 1e-06,
    ("N*mm*ms/deg", "N*m*s/rad"): 5.729577951308232e-05,
    ("N*cm*s/rad", "N*m*s/rad"): 0.01,
    ("N*cm*s/deg", "N*m*s/rad"): 0.5729577951308232,
    ("N*cm*ms/rad", "N*m*s/rad"): 1e-05,
    ("N*cm*ms/deg", "N*m*s/rad"): 0.0005729577951308233,
    ("N*m/rad", "N*m/rad"): 1.0,
    ("N*m/deg", "N*m/rad"): 57.29577951308232,
    ("N*mm/rad", "N*m/rad"): 0.001,
    ("N*mm/deg", "N*m/rad"): 0.057295779513082325,
    ("N*cm/rad", "N*m/rad"): 0.01,
    ("N*cm/deg", "N*m/rad"): 0.5729577951308232,
    ("N*m/rad^3", "N*m/rad^3"): 1.0,
    ("N*m/deg^3", "N*m/rad^3"): 188090.94881441942,
    ("N*mm/rad^3", "N*m/rad^3"): 0.001,
    ("N*mm/deg^3", "N*m/rad^3"): 188.09094881441942,
    ("N*cm/rad^3", "N*m/rad^3"): 0.01,
    ("N*cm/deg^3", "N*m/rad^3"): 1880.9094881441943,
    ("N/m", "N/m"): 1.0,
    ("N/mm", "N/m"): 1000.0,
    ("N/cm", "N/m"): 100.0,
    ("kg", "kg"): 1.0,
    ("g", "kg"): 0.001,
    ("kg*m^2", "kg*m^2"): 1.0,
    ("kg*mm^2", "kg*m^2"): 1e-06,
    ("kg*cm^2", "kg*m^2"): 0.0001,
    ("g*m^2", "kg*m^2"): 0.001,
    ("g*mm^2", "kg*m^2"): 1e-09,
    ("g*cm^2", "kg*m^2"): 1.0000000000000001e-07,
    ("m", "m"): 1.0,
    ("mm", "m"): 0.001,
    ("cm", "m"): 0.01,
    ("m/s^2", "m/s^2"): 1.0,
    ("m/ms^2", "m/s^2"): 1000000.0,
    ("mm/s^2", "m/s^2"): 0.001,
    ("mm/ms^2", "m/s^2"): 1000.0,
    ("cm/s^2", "m/s^2"): 0.01,
    ("cm/ms^2", "m/s^2"): 10000.0,
    ("rad", "rad"): 1.0,
    ("deg", "rad"): 0.017453292519943295,
    ("rad/s", "rad/s"): 1.0,
    ("rad/ms", "rad/s"): 1000.0,
    ("deg/s", "rad/s"): 0.017453292519943295,
    ("deg/ms", "rad/s"): 17.453292519943297,
    ("s", "s"): 1.0,
    ("ms", "s"): 0.001,
}


class UnitError(ValueError):
    """A value's unit is unknown or of the wrong dimension."""


@lru_cache(maxsize=1)
def _registry():
    import sys

    # pint imports dask at start-up when it is installed (0.8 s), for Quantities of dask arrays, which the
    # project never makes; hide it while pint loads unless it is loaded already (dask itself stays importable)
    hide_dask = "dask" not in sys.modules
    if hide_dask:
        sys.modules["dask"] = None  # type: ignore[assignment]  # find_spec("dask") is then None
    try:
        import pint
    finally:
        if hide_dask and sys.modules.get("dask", 0) is None:
            del sys.modules["dask"]

    ureg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)
    return ureg


@lru_cache(maxsize=256)
def _dimensionality(unit: str):
    return _registry().parse_units(unit).dimensionality


def _clip(text: str, limit: int = 60) -> str:
    return text if len(text) <= limit else text[: limit - 3] + "..."


def check_unit_expression(unit: str) -> None:
    """Refuse unit text that is not names, * / ( ) and powers of at most MAX_POWER (bounded work for pint)."""
    if len(unit) > MAX_UNIT_CHARS:
        raise UnitError(f"unit of {len(unit)} characters (at most {MAX_UNIT_CHARS})")
    tokens = [t for t in _TOKEN.findall(unit) if not t.isspace()]
    previous = ""
    for token in tokens:
        if re.fullmatch(r"[-+]?\d+(?:\.\d+)?", token):
            if previous in ("^", "**"):
                if not re.fullmatch(r"[-+]?\d+", token) or abs(int(token)) > MAX_POWER:
                    raise UnitError(f"unit power {token!r} in {_clip(unit)!r}: powers are whole numbers up to "
                                    f"{MAX_POWER}")
            elif token != "1":  # "1/s" is a unit; any other number inside a unit is arithmetic
                raise UnitError(f"number {token!r} inside the unit {_clip(unit)!r}: write the number first, "
                                "then the unit")
        elif token in ("^", "**"):  # only a unit name takes a power: no (m^12)^12^... towers
            if not re.fullmatch(_NAME, previous):
                raise UnitError(f"a power must follow a unit name (as in m^2) in {_clip(unit)!r}")
        elif not (token in ("*", "/", "(", ")") or re.fullmatch(_NAME, token)):
            raise UnitError(f"unexpected {token!r} in the unit {_clip(unit)!r}")
        previous = token
    for i in range(len(tokens) - 2):  # a power of a power: m^2^3, m**2**3
        if tokens[i] in ("^", "**") and tokens[i + 2] in ("^", "**"):
            raise UnitError(f"repeated power in the unit {_clip(unit)!r}")


def split_quantity(value: str) -> tuple[float, str]:
    """'748.199 kg*mm^2' -> (748.199, 'kg*mm^2'); the number is required and must be finite."""
    match = _NUMBER.match(value)
    if not match:
        raise UnitError(f"{_clip(value)!r} is not a number followed by a unit (e.g. '1.5 kg*m^2')")
    magnitude = float(match.group(1))
    if not math.isfinite(magnitude):
        raise UnitError(f"{_clip(value)!r} is not a finite number")
    unit = match.group(2)
    check_unit_expression(unit)
    return magnitude, unit


def _quantity(value: str):
    magnitude, unit = split_quantity(value)
    ureg = _registry()
    try:
        units = ureg.parse_units(unit) if unit else ureg.dimensionless
        return ureg.Quantity(magnitude, units)
    except Exception as exc:  # pint raises several types for unparsable text
        raise UnitError(f"cannot read {_clip(value)!r} as a quantity: {_clip(str(exc), 120)}") from None


def _finite(number: Any, value: str) -> float:
    try:
        out = float(number)
    except (TypeError, ValueError, OverflowError):
        raise UnitError(f"{_clip(value)!r} is not a single number") from None
    if not math.isfinite(out):
        raise UnitError(f"{_clip(value)!r} is not a finite number in SI units")
    return out


def to_si(value: Any, unit: str) -> float:
    """Convert a number (already SI) or a "<number> <unit>" string to a float in the SI unit ``unit``.

    ``unit`` names the field's SI unit, e.g. "kg*m^2"; a string value must have the same
    dimension. Radians are dimensionless, so "N*m/rad" accepts "N*mm" too: pint's view.
    """
    if isinstance(value, bool):
        raise UnitError(f"expected a number or a quantity string in {unit}, got {value!r}")
    if isinstance(value, (int, float)):
        try:
            out = float(value)
        except OverflowError:
            raise UnitError("number too large") from None
        if not math.isfinite(out):
            raise UnitError("not a finite number (inf and nan are not allowed)")
        return out
    if not isinstance(value, str):
        raise UnitError(f"expected a number or a quantity string in {unit}, got {type(value).__name__}")
    return _string_to_si(value, unit)


@lru_cache(maxsize=4096)  # a sweep repeats the same strings in every case; pint is slow per call
def _string_to_si(value: str, unit: str) -> float:
    number = _NUMBER.fullmatch(value)
    if number and not number.group(2):  # YAML 1.1 reads "1e-3" as a string: a bare number is SI as it stands
        return _finite(float(value), value)
    magnitude, text = split_quantity(value)
    factor = KNOWN_FACTORS.get((text, unit))
    if factor is not None:  # pint's own factor: the same float without loading pint
        return _finite(magnitude * factor, value)
    q = _quantity(value)
    if not q.dimensionality == _dimensionality(unit):
        raise UnitError(f"{_clip(value)!r} is not a quantity in {unit} (dimension {q.dimensionality} "
                        f"instead of {_dimensionality(unit)})")
    try:
        magnitude = q.to(unit).magnitude
    except (ArithmeticError, ValueError) as exc:  # OverflowError of a huge prefix power, among others
        raise UnitError(f"cannot convert {_clip(value)!r} to {unit}: {type(exc).__name__}") from None
    return _finite(magnitude, value)


def si_unit_of(value: str) -> tuple[float, str]:
    """Split a quantity string into its SI base magnitude and base-unit string (for sweep ranges)."""
    q = _quantity(value)
    try:
        q = q.to_base_units()
    except Exception as exc:
        raise UnitError(f"cannot read {_clip(value)!r} as a quantity: {_clip(str(exc), 120)}") from None
    return _finite(q.magnitude, value), f"{q.units:~C}"
