"""`cjoint export STUDY_DIR`: CSV with `name [unit]` headers or JSON records, nothing lost, nothing written outside."""

from __future__ import annotations

import argparse
import csv
import json

import pandas as pd
import pytest
from results_support import run_tiny

from cjoint import load_case
from runner.commands import export
from runner.store import StoreError


def cjoint_export(*argv: str) -> int:
    """`cjoint export ...` through the command module's own parser and handler."""
    parser = argparse.ArgumentParser(prog="cjoint")
    export.register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["export", *map(str, argv)])
    try:
        return int(args.handler(args) or 0)
    except StoreError:  # `cjoint` prints it and exits 1
        return 1


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    return run_tiny(tmp_path_factory.mktemp("export"))


def _header(path):
    with open(path, newline="") as f:
        return next(csv.reader(f))


def test_csv_headers_carry_units_and_values_round_trip(study):
    assert cjoint_export(study) == 0
    out = study / "export"  # the default
    manifest = _header(out / "cases.csv")
    assert manifest[:7] == ["study", "case", "status", "error", "wall_time_s [s]", "cached", "key"]
    for name in ("model.inertia [kg*m^2]", "model.damping [N*m*s/rad]", "initial.theta [rad]",
                 "simulation.t_end [s]", "theta_final [rad]", "omega_final [rad/s]", "model.torque.law"):
        assert name in manifest
    case = _header(out / "cases" / "case-0001.csv")
    assert case[:3] == ["time [s]", "theta [rad]", "omega [rad/s]"]
    assert "energy [J]" in case and "joint_torque [N*m]" in case
    stored = load_case(study, 1)
    back = pd.read_csv(out / "cases" / "case-0001.csv")
    assert list(back.columns) == [f"{c} [{u}]" for c, u in zip(stored.columns, _units(out, "cases", stored.columns))]
    for name, header in zip(stored.columns, back.columns):
        assert back[header].tolist() == stored[name].tolist(), name  # every float exactly
    rows = pd.read_csv(out / "cases.csv")
    assert rows["initial.theta [rad]"].tolist() == [0.1, 0.2]
    assert sorted(p.name for p in (out / "cases").iterdir()) == ["case-0000.csv", "case-0001.csv"]


def _units(out, part, columns):
    units = json.loads((out / "units.json").read_text())[part]
    return [units[c] for c in columns]


def test_json_records_with_units_beside(study, tmp_path):
    out = tmp_path / "json"
    assert cjoint_export(study, "--format", "json", "--out", out) == 0
    records = json.loads((out / "cases.json").read_text())
    assert [r["case"] for r in records] == [0, 1]
    assert records[1]["initial.theta"] == 0.2
    assert records[0]["simulation.step"] is None  # a null, not "None" or NaN
    frame = pd.read_json(out / "cases" / "case-0000.json", orient="records")
    stored = load_case(study, 0)
    assert list(frame.columns) == list(stored.columns)
    pd.testing.assert_series_equal(frame["theta"], stored["theta"], check_exact=False, rtol=1e-15)
    units = json.loads((out / "units.json").read_text())
    assert units["manifest"]["model.inertia"] == "kg*m^2"
    assert units["cases"]["omega"] == "rad/s"


def test_stale_case_files_of_an_earlier_export_go_foreign_files_stay(study, tmp_path):
    out = tmp_path / "again"
    (out / "cases").mkdir(parents=True)
    (out / "cases" / "case-0009.csv").write_text("old\n")
    (out / "cases" / "notes.txt").write_text("mine\n")
    assert cjoint_export(study, "--out", out) == 0
    assert sorted(p.name for p in (out / "cases").iterdir()) == ["case-0000.csv", "case-0001.csv", "notes.txt"]


def test_refuses_to_write_outside_out(study, tmp_path):
    out, elsewhere = tmp_path / "out", tmp_path / "elsewhere"
    out.mkdir()
    elsewhere.mkdir()
    (out / "cases").symlink_to(elsewhere, target_is_directory=True)
    assert cjoint_export(study, "--out", out) == 1
    assert list(elsewhere.iterdir()) == []
    assert cjoint_export(study, "--out", study) == 1  # not into the study folder itself
    assert not (study / "cases.csv").exists()


def test_not_a_study_folder_exits_2(study, tmp_path, capsys):
    assert cjoint_export(study.parent) == 2
    assert "pass one of its study folders" in capsys.readouterr().err
    assert cjoint_export(tmp_path / "missing") == 2


def test_export_is_a_cjoint_command(study, tmp_path):
    """The real entry point (runner.cli.main) knows the command and writes the files."""
    from runner.cli import main

    out = tmp_path / "via-cli"
    assert main(["export", str(study), "--out", str(out)]) == 0
    assert (out / "cases.csv").is_file() and (out / "units.json").is_file()
