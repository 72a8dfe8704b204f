"""Figures read a bounded number of case files (issue 14): a sample of at most MAX_PLOTTED_CASES cases per
overlaid figure, at most MAX_CASE_FIGURES per-case figures, and the figure says when it shows a sample.

Real studies through the CLI (real Parquet, real matplotlib); the reads are counted on the store's reader."""

from __future__ import annotations

import shutil

import pytest

from runner.cli import main
from runner.plotting import common, plot_study
from runner.store import StoredStudy, StudyStore

FREE_VIBRATION = """\
name: many
kind: free_vibration
title: "free vibration from 200 starts"
model:
  inertia: 1.0
  damping: 0.1
  torque: {law: polynomial, a: 1.0, y: 0.5}
  gravity: {mode: off}
initial: {theta: 0.1, omega: 0}
simulation: {t_end: 1, dt: 0.01}
sweep:
  parameters:
    initial.theta: {start: 0.01, stop: 1.0, num: 200}
"""

FORCED = """\
name: forced
kind: forced_response
title: "forced response at 8 frequencies"
model:
  inertia: 1.0
  damping: 1.0
  torque: {law: polynomial, a: 1.0, y: 0.5}
  gravity: {mode: off}
forcing: {amplitude: 0.1, frequency: 2.5}
initial: {theta: 0.0, omega: 0.0}
integration: {steps_per_period: 32, samples_per_period: 8, transient_periods: 4, window_periods: 5, max_period: 2,
              lyapunov_periods: 4}
sweep:
  parameters:
    forcing.frequency: {start: 1.0, stop: 3.0, num: 8}
"""


def _run(tmp_path_factory, text: str, name: str) -> StudyStore:
    base = tmp_path_factory.mktemp(name)
    (base / f"{name}.yaml").write_text(text)
    assert main(["run", str(base / f"{name}.yaml"), "--out", str(base / "out"), "-q", "--workers", "1"]) == 0
    return StudyStore(base / "out", name)


@pytest.fixture(scope="module")
def many(tmp_path_factory) -> StudyStore:
    return _run(tmp_path_factory, FREE_VIBRATION, "many")


@pytest.fixture(scope="module")
def forced_run(tmp_path_factory) -> tuple[StudyStore, list[str]]:
    """The study and the figures its run drew (8 cases, within the cap: one each)."""
    store = _run(tmp_path_factory, FORCED, "forced")
    return store, sorted(p.name for p in store.plots_dir.glob("*.png") if not p.name.startswith("claim-"))


@pytest.fixture
def forced(forced_run) -> StudyStore:
    return forced_run[0]


@pytest.fixture
def titles(monkeypatch) -> list[str]:
    """The titles of the figures saved (every figure is saved through ``files.save_figure_atomically``)."""
    from runner import files

    seen: list[str] = []
    original = files.save_figure_atomically

    def capture(fig, *args, **kwargs):
        seen.append(fig._suptitle.get_text() if fig._suptitle else fig.axes[0].get_title())
        return original(fig, *args, **kwargs)

    monkeypatch.setattr(files, "save_figure_atomically", capture)
    return seen


@pytest.fixture
def reads(monkeypatch) -> list[int]:
    """The case numbers read through the store (every read of a case goes through ``case_tables``)."""
    seen: list[int] = []
    original = StudyStore.case_tables

    def counted(self, indices, verify=False):
        for index, table in original(self, indices, verify):
            seen.append(index)
            yield index, table

    monkeypatch.setattr(StudyStore, "case_tables", counted)
    return seen


def test_a_200_case_sweep_reads_a_sample_of_case_files(many, reads):
    stored = StoredStudy.open(many)
    assert (stored.manifest["status"] == "ok").sum() == 200
    paths = plot_study("free_vibration", stored)
    assert [p.name for p in paths] == ["free_vibration.png"] and paths[0].is_file()
    assert len(reads) == common.MAX_PLOTTED_CASES == 12  # (200 reads before the sample)
    assert len(set(reads)) == len(reads)  # each sampled case read once


def test_the_sample_spans_the_sweep_and_the_figure_says_so(many, monkeypatch):
    """The drawn figure's legend has the first and the last start (0.01 and 1 rad) and its title the sample."""
    from runner import files

    seen = {}
    original = files.save_figure_atomically

    def capture(fig, *args, **kwargs):
        seen["title"] = fig._suptitle.get_text()
        seen["labels"] = fig.axes[0].get_legend_handles_labels()[1]
        return original(fig, *args, **kwargs)

    monkeypatch.setattr(files, "save_figure_atomically", capture)
    stored = StoredStudy.open(many)
    plot_study("free_vibration", stored)
    assert f"{common.MAX_PLOTTED_CASES} of 200 cases" in seen["title"]
    assert seen["labels"][0] == "theta=0.01" and seen["labels"][-1] == "theta=1"
    assert len(seen["labels"]) == common.MAX_PLOTTED_CASES


def test_per_case_figures_are_capped_and_say_how_many_have_one(forced, reads, titles, monkeypatch):
    """8 cases with a cap of 3: 3 PNGs (first and last case among them) and a summary of every case from the
    manifest, 3 case files read, the cap in each title, and a per-case figure of an earlier run that is not
    drawn now removed."""
    monkeypatch.setattr(common, "MAX_CASE_FIGURES", 3)
    plots = forced.plots_dir
    for old in plots.glob("*.png"):
        old.unlink()
    shutil.copy(forced.case_file(0), plots / "forced_response_case-0005.png")  # left over: not a drawn case
    paths = plot_study("forced_response", StoredStudy.open(forced))
    assert sorted(p.name for p in plots.glob("*.png")) == sorted(p.name for p in paths)
    names = sorted(p.name for p in paths if p.name != "forced_response_case-summary.png")
    assert len(names) == 3 and len(paths) == 4  # and the summary of every case, from the manifest
    assert "forced_response_case-0000.png" in names and "forced_response_case-0007.png" in names
    assert sorted(reads) == sorted(int(n[-8:-4]) for n in names)
    assert len(titles) == 4 and all("3 of 8 cases have a figure" in t for t in titles[:3])
    assert "every case" in titles[3]


def test_a_study_within_the_cap_has_a_figure_of_every_case(forced_run):
    assert forced_run[1] == [f"forced_response_case-{k:04d}.png" for k in range(8)]


@pytest.mark.parametrize("n, limit", [(1, 12), (12, 12), (13, 12), (200, 12), (10_000, 12), (10_000, 16), (37, 5)])
def test_spread_keeps_the_ends_within_the_limit(n, limit):
    picked = common.spread(n, limit)
    assert picked == sorted(set(picked)) and len(picked) == min(n, limit)
    assert picked[0] == 0 and picked[-1] == n - 1
    gaps = [b - a for a, b in zip(picked, picked[1:])]
    assert not gaps or max(gaps) - min(gaps) <= 1  # evenly spread


def test_spread_always_takes_the_included_positions():
    picked = common.spread(1000, 12, include=[3, 500, 998])
    assert {0, 3, 500, 998, 999} <= set(picked) and len(picked) <= 12


def test_figures_from_the_manifest_read_no_case_file(many, reads):
    """``per_case_figures(frames=False)`` (the backend comparison's bar charts) hands the manifest rows alone."""
    handed = []
    paths = common.per_case_figures(StoredStudy.open(many), "rows_only_case-",
                                    lambda row, frame, units, path, note: handed.append((row["case"], frame)),
                                    frames=False)
    assert paths == [] and reads == []
    assert len(handed) == common.MAX_CASE_FIGURES and all(frame is None for _, frame in handed)
    assert handed[0][0] == 0 and handed[-1][0] == 199


def test_a_capped_sample_draws_the_largest_and_smallest_amplitude(forced, monkeypatch):
    """8 forced-response cases, 4 figures: the cases of the largest and smallest amplitude (and of the largest
    and smallest exponent, the family's summary scalars) are drawn, whatever the even spread picks."""
    monkeypatch.setattr(common, "MAX_CASE_FIGURES", 4)
    stored = StoredStudy.open(forced)
    rows = stored.ok_rows()
    amplitude = [r["amplitude"] for r in rows]
    wanted = {int(rows[amplitude.index(max(amplitude))]["case"]), int(rows[amplitude.index(min(amplitude))]["case"])}
    sample = common.sample_cases(stored, 3, extremes=("amplitude",))
    drawn = {int(r["case"]) for r in sample.rows}
    assert wanted <= drawn and sample.extremes == ("amplitude",) and "largest and smallest amplitude" in sample.note()
    paths = plot_study("forced_response", stored)
    figures = {int(p.name[-8:-4]) for p in paths if p.name[-8:-4].isdigit()}
    exponent = [r["lyapunov_exponent"] for r in rows]
    wanted |= {int(rows[exponent.index(max(exponent))]["case"]), int(rows[exponent.index(min(exponent))]["case"])}
    assert wanted <= figures


def test_a_sample_within_the_limit_is_every_case_without_a_note(forced):
    sample = common.sample_cases(StoredStudy.open(forced), 12)
    assert len(sample.rows) == sample.total == 8 and sample.note() == "" and sample.extremes == ()


def test_spread_keeps_its_limit_when_more_positions_must_be_drawn():
    assert common.spread(100, 3, include=[50, 7, 50, 90, 20]) == [7, 50, 90]


def test_extreme_positions_skip_columns_without_a_number():
    rows = [{"a": 1.0, "b": None}, {"a": float("nan"), "b": "x"}, {"a": -2.0, "b": None}, {"a": 5.0, "b": None}]
    assert common.extreme_positions(rows, ["a", "b", "a"]) == ([3, 2], ("a",))
