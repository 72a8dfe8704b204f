"""JUnit XML, the test-report format every CI system renders (GitHub, GitLab, Jenkins, Azure).

``cjoint diff --junit`` and ``cjoint report --junit`` write one: a testcase per compared
case or claim, ``classname`` the study, so a CI page groups them by study. The layout is
the one pytest's ``--junitxml`` writes (``testsuites`` > ``testsuite`` > ``testcase`` with
``failure``, ``error`` or ``skipped``), written with the standard library's ElementTree,
which escapes every text.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

Outcome = Literal["pass", "failure", "error", "skipped"]
_NOT_XML = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ufffe\uffff]")  # characters XML 1.0 cannot hold


@dataclass(frozen=True)
class Case:
    """One testcase: ``outcome`` "failure" for a proven difference, "error" for what could not be compared."""

    classname: str  # the study
    name: str  # the claim, or "case 3", "manifest"
    outcome: Outcome = "pass"
    message: str = ""  # one line: the worst deviation with its unit, or the reason
    detail: str = ""  # the element's text: more lines of explanation


def junit_xml(suite: str, cases: list[Case]) -> bytes:
    """The XML document of one test suite named ``suite``."""
    counts = {o: sum(c.outcome == o for c in cases) for o in ("failure", "error", "skipped")}
    root = ET.Element("testsuites", name=suite, tests=str(len(cases)), failures=str(counts["failure"]),
                      errors=str(counts["error"]), skipped=str(counts["skipped"]))
    node = ET.SubElement(root, "testsuite", name=suite, tests=str(len(cases)), failures=str(counts["failure"]),
                         errors=str(counts["error"]), skipped=str(counts["skipped"]), time="0")
    for case in cases:
        element = ET.SubElement(node, "testcase", classname=_clean(case.classname), name=_clean(case.name), time="0")
        if case.outcome != "pass":
            child = ET.SubElement(element, case.outcome, message=_clean(case.message))
            child.text = _clean(case.detail or case.message)
    ET.indent(root)
    return ET.tostring(root, encoding="utf-8", xml_declaration=True) + b"\n"


def write_junit(path: Path, suite: str, cases: list[Case]) -> Path:
    """Write the JUnit XML file (atomically: a CI job never reads half a file)."""
    from .store import atomic_write_bytes

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_bytes(path, junit_xml(suite, cases))
    return path


def _clean(text: str) -> str:
    return _NOT_XML.sub("?", str(text))
