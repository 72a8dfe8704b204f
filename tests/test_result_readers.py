"""The Parquet results read by the tools users have: pandas, polars and duckdb.

Each reader must see every column of a fresh run's manifest and case files with the same
values as pyarrow (the writer), and duckdb's SQL over a case file must reproduce the
derived scalar the manifest states. The committed baseline is checked for what issue 16
asks of the files (no null-typed columns, no structures encoded as strings, a name means
one quantity): the store writes typed, unencoded columns, and the committed baseline, refreshed
since, holds them too; an older baseline with the older encodings and names still diffs
(runner/regression/encodings.py, tests/test_diff_renames.py). basin_map's list scalars are read
by all three readers, the CSV export and the report.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from results_support import run_basins, run_tiny

pl = pytest.importorskip("polars")
duckdb = pytest.importorskip("duckdb")

BASELINE = Path(__file__).resolve().parent.parent / "results" / "baseline"


@pytest.fixture(scope="module")
def study(tmp_path_factory) -> Path:
    return run_tiny(tmp_path_factory.mktemp("readers"))


def _files(study: Path) -> list[Path]:
    return [study / "cases.parquet", *sorted((study / "cases").glob("*.parquet"))]


def _same(a, b, name: str) -> None:
    """Equal column values, whatever each reader calls a missing value."""
    a, b = pd.Series(list(a), dtype=object), pd.Series(list(b), dtype=object)
    assert len(a) == len(b), name
    for x, y in zip(a, b):
        if x is None or (isinstance(x, float) and np.isnan(x)):
            assert y is None or (isinstance(y, float) and np.isnan(y)), f"{name}: {x!r} != {y!r}"
        else:
            assert x == y, f"{name}: {x!r} != {y!r}"


def test_pandas_reads_every_column(study):
    for path in _files(study):
        table = pq.read_table(path)
        frame = pd.read_parquet(path)
        assert list(frame.columns) == table.column_names
        for name in table.column_names:
            _same(frame[name], table.column(name).to_pylist(), f"{path.name}:{name}")


def test_polars_reads_every_column(study):
    for path in _files(study):
        table = pq.read_table(path)
        frame = pl.read_parquet(path)
        assert frame.columns == table.column_names
        for name in table.column_names:
            _same(frame[name].to_list(), table.column(name).to_pylist(), f"{path.name}:{name}")
    manifest = pl.read_parquet(study / "cases.parquet")
    assert manifest.filter(pl.col("status") == "ok").height == 2
    assert manifest["model.inertia"].dtype == pl.Float64


def test_duckdb_reads_every_column_and_recomputes_a_scalar(study):
    con = duckdb.connect()
    for path in _files(study):
        table = pq.read_table(path)
        rel = con.execute("SELECT * FROM read_parquet(?)", [str(path)])
        names = [d[0] for d in rel.description]
        rows = rel.fetchall()
        assert names == table.column_names
        for i, name in enumerate(names):
            _same([r[i] for r in rows], table.column(name).to_pylist(), f"{path.name}:{name}")
    # SQL over a case file gives the manifest's derived scalar for that case
    manifest = str(study / "cases.parquet")
    for case in (0, 1):
        (stated,) = con.execute('SELECT theta_max_abs FROM read_parquet(?) WHERE "case" = ?', [manifest, case]).fetchone()
        (computed,) = con.execute('SELECT max(abs(theta)) FROM read_parquet(?) WHERE "case" = ?',
                                  [str(study / "cases" / "*.parquet"), case]).fetchone()
        assert computed == pytest.approx(stated, rel=1e-12)
    (inertia,) = con.execute('SELECT DISTINCT "model.inertia" FROM read_parquet(?)', [manifest]).fetchone()
    assert inertia == 1.0


def _baseline_manifests() -> list[Path]:
    return sorted(BASELINE.glob("*/cases.parquet"))


def _kind(path: Path) -> str:
    return json.loads(pq.read_schema(path).metadata[b"cjoint"])["kind"]


def null_typed_columns(paths) -> dict[str, list[str]]:
    """study -> its columns of Arrow type null (polars: Null, duckdb: "NULL"; no reader can tell their type)."""
    out = {}
    for path in paths:
        names = [f.name for f in pq.read_schema(path) if pa.types.is_null(f.type)]
        if names:
            out[path.parent.name] = names
    return out


def string_encoded_structures(paths) -> dict[str, list[str]]:
    """study -> its string columns holding Python reprs of lists or dicts ("[2.5]")."""
    out = {}
    for path in paths:
        table = pq.read_table(path)
        names = [f.name for f in table.schema if pa.types.is_string(f.type)
                 and any(str(v).lstrip()[:1] in "[{(" for v in table.column(f.name).to_pylist() if v)]
        if names:
            out[path.parent.name] = names
    return out


def _baseline_study_files() -> list[Path]:
    listed = (BASELINE / "studies.txt").read_text().splitlines()
    return [BASELINE.parent.parent / line.split("#")[0].strip() for line in listed if line.split("#")[0].strip()]


@pytest.fixture(scope="module")
def written(tmp_path_factory) -> list[Path]:
    """The manifest of every baseline study as the store writes it now, from its study file (cases not run:
    the parameter columns are the ones in question; the fresh run of ``study`` adds real scalars)."""
    from runner.execution import CaseRecord
    from runner.run import build_tasks
    from runner.store import StudyStore
    from runner.study import load_study
    from runner.study.flatten import column_types

    root = tmp_path_factory.mktemp("written")
    paths = []
    for file in _baseline_study_files():
        study = load_study(file)
        _, params, units = build_tasks(study, root, None)
        store = StudyStore(root, study.name)
        store.prepare()
        rows = [CaseRecord(i).manifest_row(p) for i, p in enumerate(params)]
        paths.append(store.write_manifest(rows, units, {"study": study.name, "kind": study.kind},
                                          types=column_types(study.cases)))
    return paths


def test_manifests_have_no_null_typed_columns(study, written):
    # before issue 16: tiny had simulation.step and simulation.time_limit null-typed, sea_dynamics and torque_fit more
    assert len(written) == len(_baseline_study_files()) > 20
    assert null_typed_columns([study / "cases.parquet", *written]) == {}
    schema = pq.read_schema(study / "cases.parquet")
    assert schema.field("simulation.step").type == pa.float64()
    assert pl.read_parquet(study / "cases.parquet")["simulation.step"].dtype == pl.Float64


def test_manifests_have_no_string_encoded_structures(written):
    assert string_encoded_structures(written) == {}
    jump = next(p for p in written if p.parent.name == "ch4_fig4_7_jump_tau1")
    field = pq.read_schema(jump).field("probes")
    assert field.type == pa.list_(pa.float64()) and field.metadata[b"unit"] == b"rad/s"
    assert pl.read_parquet(jump)["probes"].to_list() == [[2.5]]
    con = duckdb.connect()
    assert con.execute("SELECT probes[1] FROM read_parquet(?)", [str(jump)]).fetchone() == (2.5,)


def test_the_committed_baseline_has_the_new_encodings():
    """The baseline was refreshed after issue 16: typed, unencoded columns (an older baseline still diffs:
    runner/regression/encodings.py, tested in tests/test_diff.py)."""
    assert null_typed_columns(_baseline_manifests()) == {}
    assert string_encoded_structures(_baseline_manifests()) == {}


def _case_schemas(manifest: Path) -> list[pa.Schema]:
    return [pq.read_schema(p) for p in sorted((manifest.parent / "cases").glob("*.parquet"))]


def test_omega_means_angular_velocity_in_every_case_file():
    """``omega`` is the angular velocity theta' wherever it is a column (beside the angle ``theta`` it is the
    derivative of); the frequency of a sweep or a frequency response is ``forcing_frequency``."""
    manifests = _baseline_manifests()
    kinds = {_kind(m) for m in manifests}
    assert {"frequency_sweep", "sea_dynamics", "backbone", "free_vibration", "amplitude_sweep"} <= kinds
    for m in manifests:
        for schema in _case_schemas(m):
            if "omega" in schema.names:
                assert "theta" in schema.names, m.parent.name
                assert schema.field("omega").metadata[b"unit"] == b"rad/s"
            if _kind(m) == "frequency_sweep":
                assert "forcing_frequency" in schema.names and "omega" not in schema.names, m.parent.name
                assert schema.field("forcing_frequency").metadata[b"unit"] == b"rad/s"
            assert not [n for n in schema.names if n.startswith("omega_") and n != "omega_motor"], m.parent.name
        names = pq.read_schema(m).names
        assert not [n for n in names if n.startswith("omega_at_max") or (n.startswith("probe") and
                                                                          n.endswith("_omega"))], m.parent.name
    jump = BASELINE / "ch4_fig4_7_jump_tau1" / "cases.parquet"
    row = pl.read_parquet(jump).row(0, named=True)
    assert row["probe0_frequency"] == pytest.approx(2.5, abs=0.05)  # the grid frequency nearest probes[0] = 2.5
    assert row["frequency_at_max_up"] >= row["frequency_at_max_down"] > 0  # hardening: up climbs the branch


@pytest.fixture(scope="module")
def basins(tmp_path_factory) -> Path:
    return run_basins(tmp_path_factory.mktemp("basins"))


def test_basin_map_lists_are_list_columns_every_reader_reads(basins):
    """attractor_periods / attractor_shares: list<int64> / list<double>, one item per attractor label."""
    manifest, case = basins / "cases.parquet", str(basins / "cases" / "*.parquet")  # one case: one batch
    schema = pq.read_schema(manifest)
    assert schema.field("attractor_periods").type == pa.list_(pa.int64())
    assert schema.field("attractor_shares").type == pa.list_(pa.float64())
    assert string_encoded_structures([manifest]) == {}
    table = pq.read_table(manifest)
    periods = table.column("attractor_periods").to_pylist()[0]
    shares = table.column("attractor_shares").to_pylist()[0]
    assert len(periods) == len(shares) == table.column("attractors").to_pylist()[0] >= 2
    frame = pd.read_parquet(manifest)
    assert list(frame.loc[0, "attractor_periods"]) == periods and list(frame.loc[0, "attractor_shares"]) == shares
    polars = pl.read_parquet(manifest)
    assert polars["attractor_periods"].dtype == pl.List(pl.Int64)
    assert polars["attractor_shares"].dtype == pl.List(pl.Float64)
    assert polars["attractor_shares"].to_list() == [shares]
    con = duckdb.connect()
    assert con.execute("SELECT attractor_periods, attractor_shares FROM read_parquet(?)",
                       [str(manifest)]).fetchone() == (periods, shares)
    # each share is the fraction of the case file's grid labelled with that attractor (SQL over both files)
    for k, share in enumerate(shares):
        (counted,) = con.execute("SELECT avg(CASE WHEN label = ? THEN 1.0 ELSE 0.0 END) FROM read_parquet(?)",
                                 [k, case]).fetchone()
        (listed,) = con.execute(f"SELECT attractor_shares[{k + 1}] FROM read_parquet(?)", [str(manifest)]).fetchone()
        assert listed == share and counted == pytest.approx(share, rel=1e-12)


def test_every_manifest_names_its_study(study, written):
    for path in [study / "cases.parquet", *written]:
        names = pq.read_schema(path).names
        assert names[0] == "study", path.parent.name
        assert set(pq.read_table(path).column("study").to_pylist()) == {path.parent.name}


def test_units_json_beside_every_manifest(study):
    units = json.loads((study / "units.json").read_text())
    assert units["manifest"]["model.inertia"] == "kg*m^2" and units["manifest"]["theta_max_abs"] == "rad"
    assert {k: units["cases"][k] for k in ("time", "theta", "omega", "energy")} == {
        "time": "s", "theta": "rad", "omega": "rad/s", "energy": "J"}
    for path in _files(study):  # every unit of every file's field metadata, and no other
        stated = units["manifest"] if path.name == "cases.parquet" else units["cases"]
        schema = pq.read_schema(path)
        metadata = {f.name: f.metadata[b"unit"].decode() for f in schema if f.metadata and b"unit" in f.metadata}
        assert {k: v for k, v in stated.items() if k in schema.names} == metadata


def test_basin_map_lists_survive_the_csv_export(basins, tmp_path):
    """In CSV a list cell is JSON text ("[1, 1]") with every digit, which json.loads reads back exactly."""
    from runner.export import export_study

    export_study(basins, "csv", tmp_path / "csv")
    row = pd.read_csv(tmp_path / "csv" / "cases.csv").iloc[0]
    table = pq.read_table(basins / "cases.parquet")
    for name in ("attractor_periods", "attractor_shares"):
        assert json.loads(row[name]) == table.column(name).to_pylist()[0], name


def test_the_report_shows_a_list_cell_item_by_item(basins):
    from runner.report.html import number
    from runner.report.study_report import write_study_report

    shares = pq.read_table(basins / "cases.parquet").column("attractor_shares").to_pylist()[0]
    assert number(np.array(shares)) == ", ".join(f"{s:.4g}" for s in shares)
    write_study_report(basins)
    assert f"<td>{number(np.array(shares))}</td>" in (basins / "report.html").read_text()


ALL_ESCAPE = """\
name: escapes
kind: basin_map
model: {inertia: 1.0, damping: 0.1, torque: {law: polynomial, a: 1.0, y: -1.0}}
forcing: {amplitude: 5.0, frequency: 1.0}
grid:
  theta: {start: -0.5, stop: 0.5, num: 2}
  omega: {start: -0.1, stop: 0.1, num: 2}
integration: {steps_per_period: 32, transient_periods: 10, window_periods: 9, max_period: 4}
"""


def test_a_basin_map_without_attractors_still_types_its_list_columns(tmp_path):
    # a softening joint (wells at |theta| < 1) forced far past its escape: every start leaves, no attractor, so
    # both lists are empty in every row; the columns must still say what they hold
    from runner.cli import main

    study = tmp_path / "escapes.yaml"
    study.write_text(ALL_ESCAPE)
    assert main(["run", str(study), "--out", str(tmp_path / "out"), "-q", "--workers", "1", "--no-report"]) == 0
    table = pq.read_table(tmp_path / "out" / "escapes" / "cases.parquet")
    row = table.to_pylist()[0]
    assert row["attractors"] == 0 and row["escaped_share"] == 1.0
    assert row["attractor_periods"] == [] and row["attractor_shares"] == []
    assert table.schema.field("attractor_periods").type == pa.list_(pa.int64())
    assert table.schema.field("attractor_shares").type == pa.list_(pa.float64())
