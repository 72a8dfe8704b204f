"""Re-runs skip redrawing up-to-date figures and verdicts (runner.freshness), and redraw whatever changed.

A real study through the CLI (Parquet, matplotlib, claims): the second run must leave the
figures and verdicts.json untouched, and each kind of change (code, claims, case data, a
deleted or overwritten output, a failed drawing) must make them be drawn again.
"""

from __future__ import annotations

import shutil

import pyarrow.parquet as pq
import pytest

from runner import freshness
from runner.cli import main
from runner.paths import REFERENCE_DIR, ROOT

STUDY = ROOT / "studies" / "thesis" / "fig2_5_torque_fit_N3_F20.yaml"  # one case, a figure, judged claims


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """One run of the study, with a private copy of the reference folder (copied again for each test)."""
    base = tmp_path_factory.mktemp("freshness")
    reference = base / "reference"
    shutil.copytree(REFERENCE_DIR, reference)
    out = base / "out"
    assert main(["run", str(STUDY), "--out", str(out), "-q", "--workers", "1", "--reference", str(reference)]) == 0
    return base


@pytest.fixture
def study(finished, tmp_path):
    """(results folder, reference folder, study folder) of a finished run, this test's own copy."""
    shutil.copytree(finished, tmp_path, dirs_exist_ok=True)
    return tmp_path / "out", tmp_path / "reference", tmp_path / "out" / STUDY.stem


def _rerun(out, reference) -> None:
    assert main(["run", str(STUDY), "--out", str(out), "-q", "--workers", "1", "--reference", str(reference)]) == 0


def _stamps(folder) -> dict[str, int]:
    """mtime_ns of the drawn outputs: the kind's figures, the claim figures and verdicts.json."""
    files = sorted(folder.glob("plots/*.png")) + [folder / "verdicts.json"]
    assert len(files) >= 3
    return {f.name: f.stat().st_mtime_ns for f in files}


def test_a_cached_rerun_redraws_nothing_but_rewrites_the_report(study):
    out, reference, folder = study
    before, report = _stamps(folder), (folder / "report.html").stat().st_mtime_ns
    _rerun(out, reference)
    assert _stamps(folder) == before
    assert (folder / "report.html").stat().st_mtime_ns > report  # it shows this run's provenance
    assert "cases_reused" in (folder / "report.html").read_text()


def test_a_skipped_report_is_the_report_a_full_redraw_writes(study):
    out, reference, folder = study
    assert main(["report", str(out), "--reference", str(reference)]) == 0
    kept = (folder / "report.html").read_bytes(), (folder / "verdicts.json").read_bytes()
    (folder / freshness.STAMP_NAME).unlink()  # forget every stamp: everything is drawn again
    assert main(["report", str(out), "--reference", str(reference)]) == 0
    assert ((folder / "report.html").read_bytes(), (folder / "verdicts.json").read_bytes()) == kept


def test_a_code_change_redraws_everything(study, monkeypatch):
    out, reference, folder = study
    before = _stamps(folder)
    monkeypatch.setattr(freshness, "code_digest", lambda: "another version of the code")
    _rerun(out, reference)
    assert all(t > before[name] for name, t in _stamps(folder).items())


def test_the_code_digest_covers_every_source_file(tmp_path, monkeypatch):
    (tmp_path / "runner" / "plotting").mkdir(parents=True)
    (tmp_path / "fmu_src").mkdir()
    source = tmp_path / "runner" / "plotting" / "style.py"
    source.write_text("LINE_WIDTH = 1.0\n")
    monkeypatch.setattr(freshness, "ROOT", tmp_path)
    freshness.code_digest.cache_clear()
    try:
        first = freshness.code_digest()
        source.write_text("LINE_WIDTH = 1.5\n")
        freshness.code_digest.cache_clear()
        assert freshness.code_digest() != first
    finally:
        freshness.code_digest.cache_clear()


def test_a_claims_change_rejudges_but_does_not_redraw_the_kinds_figures(study):
    out, reference, folder = study
    before = _stamps(folder)
    claims = reference / "thesis_fig2_5_torque_fit_N3_F20.yaml"
    claims.write_text(claims.read_text() + "\n# edited\n")
    _rerun(out, reference)
    after = _stamps(folder)
    assert after["verdicts.json"] > before["verdicts.json"]
    kind_figures = [n for n in before if n.endswith(".png") and not n.startswith("claim-")]
    assert kind_figures and all(after[n] == before[n] for n in kind_figures)


def test_changed_case_data_redraws(study):
    out, reference, folder = study
    before = _stamps(folder)
    [case] = (folder / "cases").glob("batch-*.parquet")
    table = pq.read_table(case)
    meta = dict(table.schema.metadata)
    meta[b"note"] = b"rewritten"  # any change of the file's bytes counts
    pq.write_table(table.replace_schema_metadata(meta), case)
    assert main(["report", str(out), "--reference", str(reference)]) == 0
    assert _stamps(folder)["verdicts.json"] > before["verdicts.json"]


def test_a_deleted_or_overwritten_output_is_drawn_again(study):
    out, reference, folder = study
    figure = next(p for p in folder.glob("plots/*.png") if not p.name.startswith("claim-"))
    figure.unlink()
    (folder / "verdicts.json").write_text("{}")
    _rerun(out, reference)
    assert figure.stat().st_size > 10_000
    assert '"claims"' in (folder / "verdicts.json").read_text()


def test_a_failed_drawing_leaves_no_stamp(study, monkeypatch):
    out, reference, folder = study
    import runner.plotting

    def broken(kind, stored):
        raise RuntimeError("a plot bug")

    monkeypatch.setattr(freshness, "code_digest", lambda: "code with a plot bug")
    monkeypatch.setattr(runner.plotting, "plot_study", broken)
    _rerun(out, reference)
    assert (folder / "plot_error.json").is_file()
    assert "plots" not in freshness._read(folder)
    monkeypatch.undo()  # the bug fixed, the code as before: drawn again, the error gone
    _rerun(out, reference)
    assert not (folder / "plot_error.json").exists() and "plots" in freshness._read(folder)
