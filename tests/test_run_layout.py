"""`cjoint run` end to end: the Parquet layout, units, manifest, provenance, sweeps, resume."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pyarrow.dataset as ds
import pyarrow.parquet as pq
import pytest

from cjoint import load_case
from runner.cli import main
from runner.store import StudyStore

STUDY = """\
name: layout
kind: free_vibration
model:
  inertia: 1.0
  damping: 0.1
  torque: {law: polynomial, a: 1.0, y: 0.5}
initial: {theta: 0.2}
simulation: {t_end: 5, dt: 0.05}
"""

SWEEP = STUDY + """\
sweep:
  mode: grid
  parameters:
    model.damping: [0.0, 0.2]
    model.torque.y: {start: 0 N*m/rad^3, stop: 1 N*m/rad^3, num: 3}
"""


def run(args, capsys=None):
    return main(["run", *map(str, args), "-q", "--workers", "1"])


def test_layout_units_manifest_and_provenance(write_study, tmp_path):
    out = tmp_path / "res"
    assert run([write_study(STUDY), "--out", out]) == 0
    folder = out / "layout"
    [case] = (folder / "cases").glob("batch-*.parquet")  # one case: a one-case batch
    frame = pd.read_parquet(case)
    assert list(frame.columns[:3]) == ["time", "theta", "omega"] and frame.columns[-1] == "case"
    assert frame["time"].iloc[-1] == pytest.approx(5.0) and set(frame["case"]) == {0}
    schema = pq.read_schema(case)
    assert schema.field("time").metadata[b"unit"] == b"s"
    assert schema.field("theta").metadata[b"unit"] == b"rad"
    assert schema.field("omega").metadata[b"unit"] == b"rad/s"
    manifest = pq.read_table(folder / "cases.parquet")
    mframe = manifest.to_pandas()
    for column in ("case", "status", "error", "wall_time_s", "model.inertia", "model.torque.a", "simulation.method"):
        assert column in mframe.columns
    assert mframe["status"].tolist() == ["ok"]
    assert manifest.schema.field("model.inertia").metadata[b"unit"] == b"kg*m^2"
    prov = json.loads((folder / "provenance.json").read_text())
    for key in ("study_file_sha256", "git_commit", "packages", "started", "finished", "code_checksum"):
        assert key in prov
    assert prov["packages"]["numpy"] == np.__version__
    assert (folder / "plots" / "free_vibration.png").stat().st_size > 10_000
    assert not list(folder.rglob(".*.tmp-*"))


def test_grid_sweep_with_unit_range(write_study, tmp_path):
    out = tmp_path / "res"
    assert run([write_study(SWEEP), "--out", out]) == 0
    manifest = pd.read_parquet(out / "layout" / "cases.parquet")
    assert len(manifest) == 6
    assert sorted(set(manifest["model.damping"])) == [0.0, 0.2]
    assert sorted(set(manifest["model.torque.y"])) == pytest.approx([0.0, 0.5, 1.0])
    assert StudyStore(out, "layout").stored_cases() == list(range(6))
    files = list((out / "layout" / "cases").glob("batch-*.parquet"))  # a file per batch (guided chunks: 2+1+1+1+1)
    assert 1 <= len(files) < 6 and not list((out / "layout" / "cases").glob("case-*.parquet"))
    whole = ds.dataset(out / "layout" / "cases").to_table()  # the whole study in one call
    assert sorted(set(whole.column("case").to_pylist())) == list(range(6))


def test_zip_sweep_and_set_override(write_study, tmp_path):
    text = STUDY + "sweep:\n  mode: zip\n  parameters:\n    model.damping: [0.1, 0.2]\n    initial.theta: [0.1, 0.3]\n"
    out = tmp_path / "res"
    assert run([write_study(text), "--out", out, "--set", "model.inertia=2 kg*m^2", "--set", "simulation.t_end=2"]) == 0
    manifest = pd.read_parquet(out / "layout" / "cases.parquet")
    assert manifest[["model.damping", "initial.theta"]].values.tolist() == [[0.1, 0.1], [0.2, 0.3]]
    assert set(manifest["model.inertia"]) == {2.0}
    assert load_case(out / "layout", 0)["time"].iloc[-1] == pytest.approx(2.0)


def test_rerun_reuses_matching_cases_and_reruns_changed_ones(write_study, tmp_path, capsys):
    out = tmp_path / "res"
    path = write_study(SWEEP)
    assert run([path, "--out", out]) == 0
    store = StudyStore(out, "layout")
    before = {c: (store.case_meta(c)["digest"], load_case(out / "layout", c)) for c in range(6)}
    capsys.readouterr()
    assert run([path, "--out", out]) == 0
    assert "6 reused" in capsys.readouterr().out
    path.write_text(SWEEP.replace("[0.0, 0.2]", "[0.0, 0.3]"))
    assert run([path, "--out", out]) == 0
    assert "3 reused" in capsys.readouterr().out
    manifest = pd.read_parquet(out / "layout" / "cases.parquet")
    unchanged = manifest.loc[manifest["model.damping"] == 0.0, "case"]
    assert len(unchanged) == 3
    store = StudyStore(out, "layout")
    for c in unchanged:  # reused: the same content, still in the first run's batch (rewritten without the others)
        assert store.case_meta(int(c))["digest"] == before[int(c)][0]
        pd.testing.assert_frame_equal(load_case(out / "layout", int(c)), before[int(c)][1])
    whole = ds.dataset(out / "layout" / "cases").to_table().to_pandas()  # each case once, the new ones current
    assert whole.groupby("case").size().tolist() == [len(before[0][1])] * 6
    changed = manifest.loc[manifest["model.damping"] == 0.3, "case"]
    for c in changed:
        assert not load_case(out / "layout", int(c)).equals(before[int(c)][1])
    assert run([path, "--out", out, "--force"]) == 0
    assert "reused" not in capsys.readouterr().out


def test_failed_case_is_recorded_and_exit_code_is_nonzero(write_study, tmp_path, capsys):
    # y = -50 with theta0 = 1: the softening cubic throws the state to infinity (divergence)
    text = STUDY + "sweep:\n  parameters:\n    model.torque.y: [0.5, -50.0]\n"
    text = text.replace("theta: 0.2", "theta: 1.0").replace("t_end: 5", "t_end: 20")
    out = tmp_path / "res"
    assert run([write_study(text), "--out", out]) == 1
    manifest = pd.read_parquet(out / "layout" / "cases.parquet").set_index("case")
    assert manifest.loc[0, "status"] == "ok"
    assert manifest.loc[1, "status"] == "failed"
    assert "bound" in manifest.loc[1, "error"] or "non-finite" in manifest.loc[1, "error"]


def test_parallel_workers_give_identical_results(write_study, tmp_path):
    path = write_study(SWEEP)
    assert main(["run", str(path), "--out", str(tmp_path / "serial"), "-q", "--workers", "1"]) == 0
    assert main(["run", str(path), "--out", str(tmp_path / "pool"), "-q", "--workers", "2"]) == 0
    for case in range(6):
        a = load_case(tmp_path / "serial" / "layout", case)
        b = load_case(tmp_path / "pool" / "layout", case)
        pd.testing.assert_frame_equal(a, b)


def test_console_script_runs_and_help_works(write_study, tmp_path):
    out = tmp_path / "res"
    done = subprocess.run([sys.executable, "-m", "runner.cli", "run", str(write_study(STUDY)), "--out", str(out), "-q"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "layout: 1/1 cases ok" in done.stdout
    for command in ("run", "validate", "schema"):
        helped = subprocess.run([sys.executable, "-m", "runner.cli", command, "--help"], capture_output=True, text=True)
        assert helped.returncode == 0 and "usage:" in helped.stdout


def test_manifest_fixed_columns_are_the_committed_format():
    """CaseRecord's fixed columns are the ones (and the order) every committed baseline manifest starts with,
    after the ``study`` column the store puts first."""
    from pathlib import Path

    from runner.execution.records import MANIFEST_COLUMNS, VOLATILE_COLUMNS

    fixed = ["case", "status", "error", "wall_time_s", "cached", "key", "backend"]
    assert list(MANIFEST_COLUMNS) == fixed
    assert set(VOLATILE_COLUMNS) == {"wall_time_s", "cached", "key"}
    manifests = sorted((Path(__file__).resolve().parent.parent / "results" / "baseline").glob("*/cases.parquet"))
    assert manifests
    for path in manifests:
        assert pq.read_schema(path).names[:len(fixed) + 1] == ["study", *fixed], path
