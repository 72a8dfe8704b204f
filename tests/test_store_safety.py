"""The results store against damage and misuse: damaged case files are rerun, never reused; a second
run into a folder waits for the first; symlinks, reserved names and a full disk are refused with
the path named and no half-written file; `cjoint diff` cannot compare a damaged file (exit 2)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from runner.cli import main
from runner.execution import VOLATILE_COLUMNS
from runner.files import LOCK_NAME, TMP_MARK, FolderLock
from runner.store import StudyStore

STUDY = """\
name: store
kind: free_vibration
model:
  inertia: 1.0
  damping: 0.05
  torque: {law: polynomial, a: 1.0, y: 0.5}
initial: {theta: 1.0}
simulation: {t_end: 10, dt: 0.01, method: rk4, step: 0.01}
sweep:
  parameters:
    model.torque.y: [0.0, 0.5, 1.0]
"""


def run(path: Path, out: Path, *extra: str) -> int:
    return main(["run", str(path), "--out", str(out), "-q", "--workers", "1", "--no-report", *extra])


def manifest(folder: Path) -> pd.DataFrame:
    return pd.read_parquet(folder / "cases.parquet").set_index("case")


def temporaries(folder: Path) -> list[Path]:
    return [p for p in folder.rglob(f"*{TMP_MARK}*")]


def flip_bytes(path: Path, count: int, seed: int = 0) -> None:
    """Invert ``count`` bytes between the leading magic and the footer: the file still opens (its footer,
    schema and metadata are intact) but its pages are damaged."""
    data = bytearray(path.read_bytes())
    footer = int.from_bytes(data[-8:-4], "little") + 8
    rng = np.random.default_rng(seed)
    for i in rng.choice(np.arange(4, len(data) - footer), size=min(count, len(data) - footer - 4), replace=False):
        data[i] ^= 0xFF
    path.write_bytes(bytes(data))


def good_digest(table) -> str:
    from runner.files import table_digest

    return table_digest(table)


def test_a_byte_flipped_case_file_is_rerun_not_reused(write_study, tmp_path):
    path, out = write_study(STUDY), tmp_path / "res"
    assert run(path, out) == 0
    store = StudyStore(out, "store")
    good = store.case_table(1)
    flip_bytes(store.case_file(1), 2000)
    assert store.case_meta(1)["key"] == manifest(store.dir).loc[1, "key"]  # the footer still says: reusable
    assert run(path, out) == 0
    m = manifest(store.dir)
    assert m["cached"].tolist() == [True, False, True]
    again = StudyStore(out, "store")
    assert again.case_table(1, verify=True).equals(good) and again.case_meta(1)["digest"] == good_digest(good)


def test_a_case_whose_content_differs_from_its_digest_is_rerun(write_study, tmp_path):
    # a well-formed file, footer and key intact, whose values are not those its digest was taken of
    path, out = write_study(STUDY), tmp_path / "res"
    assert run(path, out) == 0
    store = StudyStore(out, "store")
    file = store.case_file(2)
    table = pq.read_table(file)
    theta = table.column("theta").to_numpy().copy()
    theta[100] += 1e-12
    pq.write_table(table.set_column(table.schema.get_field_index("theta"), table.schema.field("theta"), [theta]),
                   file)
    assert store.case_meta(2)["key"] == manifest(store.dir).loc[2, "key"]
    assert store.verified_case_meta(2) is None and store.verified_case_meta(1) is not None
    assert run(path, out) == 0
    assert manifest(store.dir)["cached"].tolist() == [True, True, False]
    assert StudyStore(out, "store").case_table(2, verify=True).column("theta").to_numpy()[100] != theta[100]
    assert not file.exists()  # the damaged copy is gone, not merely outranked


def test_a_failed_case_loses_its_older_file(write_study, tmp_path, monkeypatch):
    path, out = write_study(STUDY), tmp_path / "res"
    assert run(path, out) == 0
    monkeypatch.setenv("CJOINT_FAULT_INJECT", "raise:store:1")
    assert run(path, out, "--force") == 1
    m = manifest(out / "store")
    assert m.loc[1, "status"] == "failed" and m.loc[[0, 2], "status"].tolist() == ["ok", "ok"]
    assert StudyStore(out, "store").stored_cases() == [0, 2]
    assert len(list((out / "store" / "cases").iterdir())) == 2  # one-case batches here: case 1's file is gone


@pytest.mark.parametrize("link", ["cases", "study"])
def test_a_symlinked_cases_or_study_folder_is_refused(write_study, tmp_path, capsys, link):
    path, out, elsewhere = write_study(STUDY), tmp_path / "res", tmp_path / "elsewhere"
    elsewhere.mkdir()
    if link == "cases":
        (out / "store").mkdir(parents=True)
        (out / "store" / "cases").symlink_to(elsewhere, target_is_directory=True)
    else:
        out.mkdir()
        (out / "store").symlink_to(elsewhere, target_is_directory=True)
    assert run(path, out) == 2
    err = capsys.readouterr().err
    assert "symbolic link" in err or "outside the results folder" in err
    assert f"{path}:1: name:" in err
    assert list(elsewhere.iterdir()) == []


@pytest.mark.parametrize("name", ["index.html", "reference", "baseline", "diff-report.md", "INDEX.HTML"])
def test_a_study_named_like_the_runs_own_files_is_refused(write_study, tmp_path, capsys, name):
    path, out = write_study(STUDY.replace("name: store", f"name: {name}")), tmp_path / "res"
    assert run(path, out) == 2
    err = capsys.readouterr().err
    assert f"{path}:1: name:" in err and "reserved" in err
    assert not out.exists()


def _cli(path: Path, out: Path, log: Path) -> subprocess.Popen:
    env = {k: v for k, v in os.environ.items() if k != "CJOINT_FAULT_INJECT"}
    with open(log, "w") as err:
        return subprocess.Popen([sys.executable, "-m", "runner.cli", "run", str(path), "--out", str(out), "-q",
                                 "--workers", "1", "--no-report"], stdout=subprocess.DEVNULL, stderr=err, env=env)


def test_two_concurrent_runs_into_one_folder_end_consistent(write_study, tmp_path):
    # the test holds the study folder's lock while both runs start, so both must meet it; released,
    # one computes every case and the other, after waiting, reuses them all
    path, out = write_study(STUDY), tmp_path / "res"
    held = FolderLock(out / "store").acquire()
    logs = [tmp_path / "a.err", tmp_path / "b.err"]
    procs = [_cli(path, out, log) for log in logs]
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not all("in use by" in log.read_text() for log in logs):
        assert all(p.poll() is None for p in procs), "a run did not wait for the lock"
        time.sleep(0.1)
    assert all("waiting for it to finish" in log.read_text() for log in logs)
    assert not (out / "store" / "cases").exists()  # nothing written while the folder was held
    held.release()
    assert [p.wait(timeout=300) for p in procs] == [0, 0]
    m = manifest(out / "store")
    assert m["status"].tolist() == ["ok"] * 3 and bool(m["cached"].all())  # the second run reused all
    assert temporaries(out) == []
    clean = tmp_path / "clean"
    assert run(path, clean) == 0
    keep = [c for c in m.columns if c not in VOLATILE_COLUMNS]
    pd.testing.assert_frame_equal(m[keep], manifest(clean / "store")[keep], check_exact=True)
    for i in range(3):
        a, b = StudyStore(out, "store"), StudyStore(clean, "store")
        assert a.case_table(i).equals(b.case_table(i)) and a.case_meta(i)["digest"] == b.case_meta(i)["digest"]


def test_temporary_files_of_living_processes_are_left_alone(tmp_path):
    store = StudyStore(tmp_path, "s")
    store.prepare()
    cases = store.dir / "cases"
    mine = cases / f".case-0000.parquet{TMP_MARK}{os.getpid()}-abcd1234"
    dead = subprocess.Popen(["true"])
    dead.wait()
    gone = cases / f".case-0001.parquet{TMP_MARK}{dead.pid}-abcd1234"
    mine.write_bytes(b"in flight")
    gone.write_bytes(b"left by a killed run")
    store.prepare()
    assert mine.exists() and not gone.exists()


def _mount_tmpfs(folder: Path, size: str) -> bool:
    folder.mkdir()
    return subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(folder)],
                          capture_output=True).returncode == 0


FULL_STUDY = STUDY.replace("t_end: 10", "t_end: 60").replace("[0.0, 0.5, 1.0]", "[0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75]")


def test_a_full_disk_names_the_path_leaves_no_half_file_and_a_resume_completes(write_study, tmp_path, capsys):
    disk = tmp_path / "disk"
    if not _mount_tmpfs(disk, "1m"):
        pytest.skip("cannot mount a tmpfs here (needs root): the full-disk test did not run")
    try:
        path, out = write_study(FULL_STUDY), disk / "res"
        code = run(path, out)
        captured = capsys.readouterr()
        assert code == 1
        folder = out / "store"
        text = captured.err + captured.out
        if (folder / "cases.parquet").exists():
            m = manifest(folder)
            failed = m[m["status"] == "failed"]
            assert len(failed) > 0
            text += "\n".join(failed["error"])
        assert "no space left on the device" in text and str(folder) in text
        assert temporaries(disk) == []
        store = StudyStore(out, "store")
        for case in store.stored_cases():  # every file there is whole
            assert store.verified_case_meta(case) is not None
        subprocess.run(["mount", "-o", "remount,size=64m", str(disk)], check=True)
        assert run(path, out) == 0
        clean = tmp_path / "clean"
        assert run(path, clean) == 0
        keep = [c for c in manifest(clean / "store").columns if c not in VOLATILE_COLUMNS]
        pd.testing.assert_frame_equal(manifest(folder)[keep], manifest(clean / "store")[keep], check_exact=True)
        assert temporaries(disk) == []
    finally:
        subprocess.run(["umount", "-l", str(disk)], capture_output=True)


CLAIMS_STUDY = STUDY.replace("name: store", "name: store\nreference: broken.yaml")


def test_a_claims_file_error_names_the_claims_file_line_and_the_study_file(write_study, tmp_path, capsys):
    reference = tmp_path / "reference"
    reference.mkdir()
    (reference / "broken.yaml").write_text("study: store\nsource: test\nclaims:\n"
                                           "  - {id: a, type: scalar, source: s, quantity: theta_max_abs}\n")
    path = write_study(CLAIMS_STUDY)
    code = main(["run", str(path), "--out", str(tmp_path / "res"), "-q", "--reference", str(reference)])
    err = capsys.readouterr().err
    assert code == 2
    assert f"{reference / 'broken.yaml'}:4: claims.0.value:" in err
    assert f"named by {path}:2" in err
    assert not (tmp_path / "res").exists()


# -- cjoint diff on damaged files ----------------------------------------------------------------


@pytest.fixture()
def two_runs(write_study, tmp_path):
    path = write_study(STUDY)
    assert run(path, tmp_path / "a") == 0
    shutil.copytree(tmp_path / "a", tmp_path / "b")
    assert main(["diff", str(tmp_path / "a"), str(tmp_path / "b")]) == 0
    return tmp_path / "a", tmp_path / "b"


@pytest.mark.parametrize("side", ["results", "baseline"])
@pytest.mark.parametrize("damage", ["truncated", "flipped", "garbage", "manifest"])
def test_diff_cannot_compare_a_damaged_file_and_names_it(two_runs, capsys, side, damage):
    results, baseline = two_runs
    folder = results if side == "results" else baseline
    target = folder / "store" / "cases.parquet" if damage == "manifest" else StudyStore(folder, "store").case_file(1)
    data = target.read_bytes()
    if damage in ("truncated", "manifest"):
        target.write_bytes(data[: len(data) // 2])
    elif damage == "flipped":
        flip_bytes(target, 2000)
    else:
        target.write_bytes(b"not parquet at all")
    capsys.readouterr()
    assert main(["diff", str(results), str(baseline), "--report", str(folder.parent / "d.md")]) == 2
    captured = capsys.readouterr()
    assert "CANNOT COMPARE" in captured.out
    assert f"cannot compare: store" in captured.err and str(target) in captured.err
