"""The case key covers exactly the code that computes a case: a plot edit reruns nothing, a kind edit reruns all.

The checksum is taken over a copy of the source tree (``provenance.ROOT`` pointed at it), so the
test edits files there and never in the repository; the cases themselves run for real through
``cjoint run`` and are reused or rerun by the key they get.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pandas as pd
import pytest

from runner import provenance
from runner.cli import main

ROOT = Path(__file__).resolve().parents[1]

STUDY = """\
name: scope
kind: free_vibration
model:
  inertia: 1.0
  damping: 0.1
  torque: {law: polynomial, a: 1.0, y: 0.5}
initial: {theta: 0.2}
simulation: {t_end: 2, dt: 0.05}
sweep:
  mode: grid
  parameters:
    model.damping: [0.0, 0.1, 0.2]
"""


@pytest.fixture
def tree(tmp_path, monkeypatch):
    """A copy of the hashed source tree and the plotting layer, with the checksum taken over it."""
    copy = tmp_path / "tree"
    for folder in ("runner", "fmu_src"):
        shutil.copytree(ROOT / folder, copy / folder, ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(provenance, "ROOT", copy)
    provenance.code_checksum.cache_clear()
    yield copy
    provenance.code_checksum.cache_clear()  # the next test hashes the real tree again


def touch(path) -> None:
    """Edit a source file without changing what it does."""
    path.write_text(path.read_text() + "\n# edited by test_case_key_scope\n")
    provenance.code_checksum.cache_clear()


def run_and_read(study, out) -> pd.DataFrame:
    assert main(["run", str(study), "--out", str(out), "-q", "--workers", "1", "--no-report"]) == 0
    return pd.read_parquet(out / "scope" / "cases.parquet")


def test_plot_edit_reuses_every_case_and_kind_or_analysis_edit_reruns_them(tree, write_study, tmp_path):
    study, out = write_study(STUDY), tmp_path / "res"
    first = run_and_read(study, out)
    assert len(first) == 3 and not first["cached"].any()

    for plotting in ("runner/plotting/time_series.py", "runner/plotting/common.py"):
        touch(tree / plotting)
    after_plot = run_and_read(study, out)
    assert after_plot["cached"].all(), "a plotting-only edit reran cases"
    assert list(after_plot["key"]) == list(first["key"])
    assert (out / "scope" / "plots" / "free_vibration.png").is_file()  # the figure is still drawn

    touch(tree / "runner/kinds/free_vibration.py")  # the control: code that computes the cases
    after_kind = run_and_read(study, out)
    assert not after_kind["cached"].any()
    assert set(after_kind["key"]).isdisjoint(first["key"])

    touch(tree / "runner/analysis/forced/phase_integration.py")
    after_analysis = run_and_read(study, out)
    assert not after_analysis["cached"].any()
    assert set(after_analysis["key"]).isdisjoint(after_kind["key"])


def test_checksum_covers_case_code_and_not_plotting_or_reports(tree):
    base = provenance.code_checksum()
    for outside in ("runner/plotting/forced.py", "runner/report/figures.py", "runner/compare/scalar.py"):
        touch(tree / outside)
        assert provenance.code_checksum() == base, outside
    for inside in ("fmu_src/model/stiffness.py", "fmu_src/fmu/joint.py", "runner/backends/native.py",
                   "runner/kinds/basin_map.py", "runner/analysis/basins.py"):
        touch(tree / inside)
        changed = provenance.code_checksum()
        assert changed != base, inside
        base = changed


def test_kinds_and_analysis_draw_nothing():
    """Figures live in runner.plotting: no module that computes cases imports matplotlib or the plotting layer."""
    drawing = re.compile(r"^\s*(from|import)\s+[\w.]*(matplotlib|plotting)", re.M)
    for folder in provenance.CASE_CODE:
        for path in (ROOT / folder).rglob("*.py"):
            assert not drawing.search(path.read_text()), path
