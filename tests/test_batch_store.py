"""One Parquet file per batch (issue 14): resume at case granularity across other batch boundaries,
superseded copies found and removed, crash-left duplicates resolved by generation, a damaged batch
found by its digests, and folders of the previous layout (one file per case) read, diffed,
exported, reported and run into."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.dataset as ds
import pyarrow.parquet as pq
import pytest

from cjoint import load, load_case
from runner.cli import main
from runner.execution import chunks as chunking
from runner.paths import ROOT
from runner.store import META_KEY, CaseOutput, StudyStore

SWEEP = """\
name: batches
kind: free_vibration
model:
  inertia: 1.0
  damping: 0.05
  torque: {{law: polynomial, a: 1.0, y: 0.5}}
initial: {{theta: 0.5}}
simulation: {{t_end: 3, dt: 0.01, method: rk4, step: 0.01}}
sweep:
  parameters:
    initial.theta: {thetas}
"""
THETAS = [0.1 * (k + 1) for k in range(12)]


def sweep(thetas: list[float]) -> str:
    return SWEEP.format(thetas=json.dumps([round(t, 6) for t in thetas]))


def run(path: Path, out: Path, workers: int = 1, *extra: str) -> int:
    return main(["run", str(path), "--out", str(out), "-q", "--workers", str(workers), "--no-report", *extra])


def manifest(folder: Path) -> pd.DataFrame:
    return pd.read_parquet(folder / "cases.parquet").set_index("case")


def footers(folder: Path) -> dict[str, list[int]]:
    """file name -> the cases its footer lists."""
    return {p.name: sorted(int(c) for c in json.loads(pq.read_schema(p).metadata[META_KEY])["cases"])
            for p in sorted((folder / "cases").glob("batch-*.parquet"))}


def assert_each_case_once(folder: Path, cases: list[int]) -> None:
    """A settled folder: every case in exactly one file, and one dataset call reads each case once."""
    held = [c for names in footers(folder).values() for c in names]
    assert sorted(held) == cases, "a case is in two files, or missing"
    whole = ds.dataset(folder / "cases").to_table().to_pandas()
    sizes = whole.groupby("case").size()
    assert sorted(sizes.index) == cases
    store = StudyStore(folder.parent, folder.name)
    for case in cases:
        assert sizes[case] == len(store.read_case(case)[0])
        assert store.verified_case_meta(case) is not None


def test_a_rerun_with_other_batches_reuses_the_valid_cases_and_supersedes_the_changed(write_study, tmp_path,
                                                                                        monkeypatch):
    out, path = tmp_path / "res", write_study(sweep(THETAS))
    monkeypatch.setattr(chunking, "GUIDED_SHARE", 1)  # chunks of MAX_CHUNK: a batch is a chunk here
    monkeypatch.setattr(chunking, "MAX_CHUNK", 12)
    assert run(path, out, 1) == 0
    first = footers(out / "batches")
    assert list(first.values()) == [list(range(12))]
    before = {c: load_case(out / "batches", c) for c in range(12)}
    changed = THETAS[:4] + [t + 0.01 for t in THETAS[4:8]] + THETAS[8:]  # cases 4-7 change
    path.write_text(sweep(changed))
    monkeypatch.setattr(chunking, "MAX_CHUNK", 3)  # other batch boundaries this time
    assert run(path, out, 2) == 0
    m = manifest(out / "batches")
    assert m["cached"].tolist() == [True] * 4 + [False] * 4 + [True] * 4
    assert_each_case_once(out / "batches", list(range(12)))
    for case in (0, 1, 2, 3, 8, 9, 10, 11):  # reused: the very content of the first run
        pd.testing.assert_frame_equal(load_case(out / "batches", case), before[case])
    clean = tmp_path / "clean"
    assert run(path, clean, 1) == 0
    for case in range(12):  # and every case what a clean run of the changed study stores
        pd.testing.assert_frame_equal(load_case(out / "batches", case), load_case(clean / "batches", case))
    now = footers(out / "batches")
    survivors = {name: cases for name, cases in now.items() if name in first}
    assert survivors and all(set(cases) <= set(first[name]) - {4, 5, 6, 7} for name, cases in survivors.items())
    assert not [c for name, cases in now.items() if name not in first for c in cases if c not in (4, 5, 6, 7)]


def _outputs(cases: list[int], scale: float) -> list[CaseOutput]:
    t = np.linspace(0.0, 1.0, 21)
    return [CaseOutput(i, {"time": t, "theta": scale * (i + 1) * np.cos(t)}, {"time": "s", "theta": "rad"},
                       {"key": f"k{i}-{scale}", "scalars": {"peak": scale * (i + 1)}}) for i in cases]


def test_a_copy_of_a_newer_generation_wins_until_settled_then_the_old_one_is_gone(tmp_path):
    """What a run killed between writing its batches and settling leaves: two copies of cases 2 and 3."""
    store = StudyStore(tmp_path, "s")
    store.prepare()
    old = store.write_batch(_outputs([0, 1, 2, 3], 1.0), generation=1)
    new = store.write_batch(_outputs([2, 3], 2.0), generation=2)  # no settle: the run died here
    reader = StudyStore(tmp_path, "s")
    assert reader.stored_cases() == [0, 1, 2, 3]
    assert reader.case_meta(2)["key"] == "k2-2.0" and reader.case_meta(1)["key"] == "k1-1.0"
    assert reader.read_case(3, verify=True)[0]["theta"].iloc[0] == pytest.approx(8.0)
    assert len(ds.dataset(store.dir / "cases").to_table()) == 6 * 21  # the raw folder: stale rows still there
    assert reader.verified_metas({2: "k2-2.0"})[2]["stored_in"] == new
    store.prepare()  # the next run settles the folder before it looks for cases to reuse
    assert footers(store.dir) == {old: [0, 1], new: [2, 3]}
    assert StudyStore(tmp_path, "s").verified_metas({2: "k2-1.0", 1: "k1-1.0"}).keys() == {1}
    assert_each_case_once(store.dir, [0, 1, 2, 3])
    assert StudyStore(tmp_path, "s").case_meta(0)["key"] == "k0-1.0"  # nothing valid was deleted


def test_a_failed_case_loses_its_copy_in_a_shared_batch_and_the_others_stay(tmp_path):
    store = StudyStore(tmp_path, "s")
    store.prepare()
    name = store.write_batch(_outputs([0, 1, 2], 1.0), generation=1)
    store.remove_case(1)
    assert footers(store.dir) == {name: [0, 2]}
    assert_each_case_once(store.dir, [0, 2])
    store.remove_case(0)
    store.remove_case(2)
    assert footers(store.dir) == {}  # nothing current left in it: the file is gone


def test_one_damaged_case_in_a_batch_is_found_by_its_digest_and_rerun_alone(write_study, tmp_path, monkeypatch):
    out, path = tmp_path / "res", write_study(sweep(THETAS[:6]))
    monkeypatch.setattr(chunking, "GUIDED_SHARE", 1)
    monkeypatch.setattr(chunking, "MAX_CHUNK", 6)
    assert run(path, out, 1) == 0
    store = StudyStore(out, "batches")
    [file] = {store.case_file(c) for c in range(6)}  # one chunk, one batch
    table = pq.read_table(file)
    theta = table.column("theta").to_numpy().copy()
    start, rows = store.case_meta(4)["rows"]
    theta[start + rows // 2] += 1e-12  # footer, keys and digests intact: only case 4's digest can tell
    pq.write_table(table.set_column(table.schema.get_field_index("theta"), table.schema.field("theta"), [theta]),
                   file)
    assert sorted(StudyStore(out, "batches").verified_metas({c: None for c in range(6)})) == [0, 1, 2, 3, 5]
    assert run(path, out, 1) == 0
    assert manifest(out / "batches")["cached"].tolist() == [True] * 4 + [False, True]
    assert_each_case_once(out / "batches", list(range(6)))
    assert 4 not in footers(out / "batches")[file.name]


def test_byte_flips_in_a_batch_rerun_its_cases_and_the_damaged_file_goes(write_study, tmp_path, monkeypatch):
    from test_store_safety import flip_bytes

    out, path = tmp_path / "res", write_study(sweep(THETAS[:6]))
    monkeypatch.setattr(chunking, "GUIDED_SHARE", 1)
    monkeypatch.setattr(chunking, "MAX_CHUNK", 3)
    assert run(path, out, 1) == 0
    store = StudyStore(out, "batches")
    file = store.case_file(0)
    damaged = footers(out / "batches")[file.name]
    flip_bytes(file, 2000)
    assert run(path, out, 1) == 0
    cached = manifest(out / "batches")["cached"]
    assert [c for c in range(6) if not cached[c]] == damaged
    assert not file.exists()
    assert_each_case_once(out / "batches", list(range(6)))


# -- folders of the previous layout: one file per case -------------------------------------------
LEGACY_STUDY = "ch6_3_fig6_5_frequency_response_vary_tau"  # 3 cases, < 1 s to recompute
# a copy of that study as the committed baseline held it before the batch layout (one file per case), kept
# here so these tests keep their sample after results/baseline is rewritten in the batch layout
LEGACY_DIR = Path(__file__).parent / "data" / "legacy_layout"


@pytest.fixture()
def legacy(tmp_path) -> Path:
    """A copy of a study written by the previous layout (one file per case) as a results folder."""
    source = LEGACY_DIR / LEGACY_STUDY
    assert list((source / "cases").glob("case-*.parquet")), "the old-layout sample is missing"
    shutil.copytree(source, tmp_path / "old" / LEGACY_STUDY)
    return tmp_path / "old"


def test_an_old_layout_folder_is_loaded_exported_and_reported(legacy, tmp_path):
    folder = legacy / LEGACY_STUDY
    cases = load(folder)
    assert cases.attrs["scalars"]  # named from the old files' footers
    store = StudyStore(legacy, LEGACY_STUDY)
    assert store.stored_cases() == sorted(cases["case"])
    for case in store.stored_cases():
        frame = load_case(folder, case)
        pd.testing.assert_frame_equal(frame, pd.read_parquet(folder / "cases" / f"case-{case:04d}.parquet"))
        assert frame.attrs["case"] == case and frame.attrs["units"]
        assert store.verified_case_meta(case) is not None
    assert main(["export", str(folder), "--out", str(tmp_path / "csv")]) == 0
    assert sorted(p.name for p in (tmp_path / "csv" / "cases").iterdir()) == [
        f"case-{c:04d}.csv" for c in store.stored_cases()]
    assert main(["report", str(legacy)]) == 0 and (folder / "report.html").is_file()


def test_diff_compares_the_batch_layout_with_an_old_layout_baseline_both_ways(legacy, tmp_path, capsys):
    new = tmp_path / "new"
    assert main(["run", str(ROOT / "studies" / "thesis" / f"{LEGACY_STUDY}.yaml"), "--out", str(new), "-q",
                 "--workers", "1"]) == 0
    assert list((new / LEGACY_STUDY / "cases").glob("batch-*.parquet"))
    capsys.readouterr()
    assert main(["diff", str(new), str(legacy)]) == 0, capsys.readouterr().out
    assert main(["diff", str(legacy), str(new)]) == 0, capsys.readouterr().out
    # and a real change is still seen across the layouts
    store = StudyStore(new, LEGACY_STUDY)
    frame, units = store.read_case(0)
    column = next(c for c in frame.columns if c != "time" and pd.api.types.is_float_dtype(frame[c]))
    frame[column] *= 1.01
    store.write_case(0, None, {c: frame[c].to_numpy() for c in frame.columns}, units, store.case_meta(0))
    assert main(["diff", str(new), str(legacy)]) == 1


def test_a_run_into_an_old_layout_folder_recomputes_its_cases_into_batches_and_says_so(legacy, capsys):
    folder = legacy / LEGACY_STUDY
    before = {c: load_case(folder, c) for c in StudyStore(legacy, LEGACY_STUDY).stored_cases()}
    capsys.readouterr()
    assert main(["run", str(ROOT / "studies" / "thesis" / f"{LEGACY_STUDY}.yaml"), "--out", str(legacy), "-q",
                 "--workers", "1", "--no-report"]) == 0
    err = capsys.readouterr().err
    assert f"{len(before)} case file(s) of the previous layout" in err and "recomputed into batch files" in err
    assert not list((folder / "cases").glob("case-*.parquet"))  # superseded, then removed
    assert not manifest(folder)["cached"].any()
    assert_each_case_once(folder, sorted(before))
