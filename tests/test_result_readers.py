"""The Parquet results read by the tools users have: pandas, polars and duckdb.

Each reader must see every column of a fresh run's manifest and case files with the same
values as pyarrow (the writer), and duckdb's SQL over a case file must reproduce the
derived scalar the manifest states. The committed baseline is checked for what issue 16
asks of the files (no null-typed columns, no structures encoded as strings, a name means
one quantity): those checks are expected to fail until the store and kinds are changed.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from results_support import run_tiny

pl = pytest.importorskip("polars")
duckdb = pytest.importorskip("duckdb")

BASELINE = Path(__file__).resolve().parent.parent / "results" / "baseline"


@pytest.fixture(scope="module")
def study(tmp_path_factory) -> Path:
    return run_tiny(tmp_path_factory.mktemp("readers"))


def _files(study: Path) -> list[Path]:
    return [study / "cases.parquet", *sorted((study / "cases").glob("case-*.parquet"))]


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
        (computed,) = con.execute("SELECT max(abs(theta)) FROM read_parquet(?)",
                                  [str(study / "cases" / f"case-{case:04d}.parquet")]).fetchone()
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


@pytest.mark.xfail(strict=True, raises=AssertionError,
                   reason="issue 16: unset optional parameters are stored as Arrow null-typed columns "
                          "(runner/study/flatten.py, runner/store.py write_manifest)")
def test_manifests_have_no_null_typed_columns(study):
    # today: tiny has simulation.step and simulation.time_limit, the sea_dynamics and torque_fit studies more
    assert null_typed_columns([study / "cases.parquet", *_baseline_manifests()]) == {}


@pytest.mark.xfail(strict=True, raises=AssertionError,
                   reason="issue 16: list parameters are stored as repr strings, e.g. frequency_sweep 'probes' "
                          "'[2.5]' (runner/study/flatten.py)")
def test_baseline_manifests_have_no_string_encoded_structures():
    assert string_encoded_structures(_baseline_manifests()) == {}


@pytest.mark.xfail(strict=True, raises=AssertionError,
                   reason="issue 16: 'omega' is the forcing frequency in frequency_sweep case files and the "
                          "angular velocity in every other kind's (runner/kinds/frequency_sweep.py)")
def test_omega_means_angular_velocity_in_every_case_file():
    sweeps = [m for m in _baseline_manifests() if _kind(m) == "frequency_sweep"]
    assert sweeps, "no frequency_sweep study in the baseline"
    offenders = [m.parent.name for m in sweeps
                 if "omega" in pq.read_schema(next((m.parent / "cases").glob("case-*.parquet"))).names]
    assert offenders == []


@pytest.mark.xfail(strict=True, raises=AssertionError,
                   reason="issue 16: the manifests have no 'study' column (runner/run.py _manifest_records)")
def test_every_manifest_names_its_study(study):
    for path in [study / "cases.parquet", *_baseline_manifests()]:
        assert "study" in pq.read_schema(path).names, path.parent.name
