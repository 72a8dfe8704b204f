"""The table of pint's factors (``runner.units.KNOWN_FACTORS``) gives exactly what pint gives (issue #14 "Speed").

`cjoint validate` converts the usual spellings of the project's units through that table instead of building
pint's registry (~1 s). The table is only a cache of pint: rebuilt here from pint by the rule its comment states,
it must have the same entries and the same floats, and a value read through it must equal pint's bit for bit.
"""

from __future__ import annotations

import itertools
import re

import pytest

from runner import units
from runner.units import KNOWN_FACTORS, KNOWN_SPELLINGS, KNOWN_TARGETS, UnitError, to_si

pint = pytest.importorskip("pint")
UREG = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)  # as runner.units builds it

MAGNITUDES = (0.0, -0.0, 1.0, 748.199, 748.1990, -15835.2616, 1373.4157, 0.554, 93.20, 1e-300, 1.7e308, 3e-12,
              123456789.123456789, -2.5e7, 0.1, 0.3, 2.0 / 3.0)


def spellings(target: str) -> list[str]:
    """Every spelling of ``target`` with each base unit replaced by one of its KNOWN_SPELLINGS."""
    parts = re.split(r"([A-Za-z]+)", target)
    slots = [i for i, part in enumerate(parts) if part in KNOWN_SPELLINGS]
    out = []
    for choice in itertools.product(*(KNOWN_SPELLINGS[parts[i]] for i in slots)):
        spelled = list(parts)
        for i, name in zip(slots, choice):
            spelled[i] = name
        out.append("".join(spelled))
    return out


def pint_si(magnitude: float, unit: str, target: str) -> float:
    return UREG.Quantity(magnitude, UREG.parse_units(unit)).to(target).magnitude


def test_the_table_is_pints_factors_by_its_rule():
    rebuilt = {(s, t): pint_si(1.0, s, t) for t in KNOWN_TARGETS for s in spellings(t)}
    assert set(KNOWN_FACTORS) == set(rebuilt)
    wrong = {k: (v, rebuilt[k]) for k, v in KNOWN_FACTORS.items() if v.hex() != float(rebuilt[k]).hex()}
    assert wrong == {}
    for unit, target in KNOWN_FACTORS:  # every spelling is of its target's dimension in pint
        assert UREG.parse_units(unit).dimensionality == UREG.parse_units(target).dimensionality


def outcome(value: str, target: str) -> str:
    """to_si's float (as hex) or its error message."""
    units._string_to_si.cache_clear()
    try:
        return to_si(value, target).hex()
    except UnitError as exc:
        return f"UnitError: {exc}"


@pytest.mark.parametrize("key", sorted(KNOWN_FACTORS))
def test_a_value_through_the_table_is_what_pint_gives(key, monkeypatch):
    """The same float, or the same error (an overflow to inf), with the table as without it."""
    unit, target = key
    values = [f"{m!r} {unit}" for m in MAGNITUDES] + [f"{m!r}  {unit} " for m in MAGNITUDES[:3]]
    fast = [outcome(v, target) for v in values]
    monkeypatch.setattr(units, "KNOWN_FACTORS", {})
    assert fast == [outcome(v, target) for v in values]
    assert fast[3] == float(pint_si(748.199, unit, target)).hex()


def test_the_thesis_spellings_are_in_the_table():
    """What studies/thesis and its measured record write: validating them needs no registry."""
    for key in [("kg*mm^2", "kg*m^2"), ("N*mm/rad", "N*m/rad"), ("N*mm/rad^3", "N*m/rad^3"), ("N*mm*s/rad", "N*m*s/rad"),
                ("N/mm", "N/m"), ("mm", "m"), ("N*mm", "N*m"), ("kg", "kg"), ("rad", "rad"), ("rad/s", "rad/s"),
                ("s", "s"), ("N", "N")]:
        assert key in KNOWN_FACTORS


def test_other_spellings_and_every_error_still_go_through_pint():
    units._string_to_si.cache_clear()
    assert to_si("2 kN*m/rad", "N*m/rad") == pint_si(2.0, "kN*m/rad", "N*m/rad") == 2000.0
    assert to_si("748.199 kilogram*millimeter**2", "kg*m^2") == pint_si(748.199, "kilogram*millimeter**2", "kg*m^2")
    with pytest.raises(UnitError, match=r"'22 blorps' as a quantity: 'blorps' is not defined in the unit registry"):
        to_si("22 blorps", "N*m*s/rad")
    with pytest.raises(UnitError, match=r"not a quantity in N\*m\*s/rad \(dimension \[mass\] \* \[length\] \*\* 2 / "
                                        r"\[time\] \*\* 2 instead of"):
        to_si("22 N*mm", "N*m*s/rad")  # a known spelling, of another target: pint's dimension message
    with pytest.raises(UnitError, match="is not a finite number in SI units"):
        to_si("1e308 N/mm", "N/m")  # through the table: overflows as pint's product does
    with pytest.raises(UnitError, match="unexpected"):
        to_si("1 N*mm;", "N*m")  # the expression check comes before the table
