"""Small helpers for the words reports and command lines print: counts with the right plural, units.

One place, so that "1 claim", "2 claims" and a dimensionless unit read the same on every page.
"""

from __future__ import annotations

IRREGULAR = {"study": "studies", "was": "were", "difference": "differences"}


def plural(noun: str, n: int) -> str:
    """``noun`` for one, its plural otherwise ("case", "cases"; "study", "studies")."""
    if n == 1:
        return noun
    head, _, last = noun.rpartition(" ")
    word = IRREGULAR.get(last, last + "s")
    return f"{head} {word}" if head else word


def counted(n: int, noun: str) -> str:
    """"1 claim", "3 claims", "0 studies"."""
    return f"{n} {plural(noun, n)}"


def unit_suffix(unit: str) -> str:
    """The unit to print after a number: nothing for a dimensionless "1" or no unit ("= 0", not "= 0 1")."""
    unit = (unit or "").strip()
    return "" if unit in ("", "1") else f" {unit}"


def with_unit(text: str, unit: str, dimensionless: str = "") -> str:
    """A number (as text) with its unit; ``dimensionless`` is printed for the unit "1" (e.g. "(dimensionless)")."""
    unit = (unit or "").strip()
    if unit == "1" and dimensionless:
        return f"{text} {dimensionless}"
    return f"{text}{unit_suffix(unit)}"
