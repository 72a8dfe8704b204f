"""Validation reads a plain measured record without pandas, and says what the pandas reader says (issue #14).

`cjoint validate` checks a damping_identification study's record (``runner.study.work.check_angle_record``).
A plain CSV or Parquet record is read there without pandas (``work.read_record``); everything else
by ``identification.read_angle_record`` (pandas), as the kind reads it when it runs. Each record below is
checked both ways — the fast path on, and off (every record through pandas) — and must give the same rows,
the same arrays bit for bit, or the same error message.
"""

from __future__ import annotations

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from hostile_corpus import DATA_FILES
from runner.analysis.identification import read_angle_record
from runner.study import work

T = np.linspace(0.0, 1.9, 20)

CSV: dict[str, str | bytes] = {
    **{k: v for k, v in DATA_FILES.items() if k.endswith(".csv") and k != "rec_250k_rows.csv"},
    "plain.csv": "time,theta\n" + "".join(f"{float(t)!r},{float(np.cos(t))!r}\n" for t in T),
    "plain_units.csv": "# a comment\n# another\ntime [ms], theta [deg]\n" + "".join(f"{1e3 * t:.6g}, {np.cos(t):.17g}\n"
                                                                                  for t in T),
    "plain_crlf_spaces.csv": "time , theta [rad] ,x\r\n" + "".join(f" {t} , {-t:.3e} ,7\r\n" for t in T),
    "plain_ints.csv": "theta,time\n" + "".join(f"{i % 3},{i}\n" for i in range(20)),
    "plain_no_final_newline.csv": "time,theta\n0,1\n0.5,2\n1.5,3",
    "plain_bad_unit.csv": "time [kg],theta\n0,1\n1,2\n2,3\n",
    "plain_unknown_unit.csv": "time,theta [blorp]\n0,1\n1,2\n2,3\n",
    "plain_wrong_dimension.csv": "time,theta [N]\n0,1\n1,2\n2,3\n",
    "plain_unit_tower.csv": "time [s^9^9],theta\n0,1\n1,2\n2,3\n",
    "plain_header_only.csv": "time,theta\n",
    "plain_time_equal.csv": "time,theta\n0,1\n1,2\n1,3\n",
    "overflow.csv": "time,theta\n0,1\n1,1e400\n2,3\n",
    "quoted.csv": 'time,theta\n"0","1"\n"1","2"\n"2","3"\n',
    "blank_lines.csv": "time,theta\n\n0,1\n\n1,2\n2,3\n\n",
    "inline_comment.csv": "time,theta\n0,1 # first\n1,2\n2,3\n",
    "bom.csv": "\ufefftime,theta\n0,1\n1,2\n2,3\n",
    "latin1.csv": "time,theta \xe9\n0,1\n1,2\n2,3\n".encode("latin-1"),
    "ragged_short.csv": "time,theta\n0,1\n1\n2,3\n",
    "ragged_long.csv": "time,theta\n0,1\n1,2,5\n2,3\n",
    "na.csv": "time,theta\n0,1\n1,NA\n2,3\n",
    "hex.csv": "time,theta\n0,0x10\n1,2\n2,3\n",
    "bool.csv": "time,theta\n0,True\n1,False\n2,True\n",
    "underscore.csv": "time,theta\n0,1_0\n1,2\n2,3\n",
    "duplicate.csv": "time,theta,theta\n0,1,5\n1,2,6\n2,3,7\n",
    "long_integer.csv": "time,theta\n0,12345678901234567890123\n1,2\n2,3\n",
    "semicolon.csv": "time;theta\n0;1\n1;2\n2;3\n",
    "tab.csv": "time,\ttheta\n0,\t1\n1,\t2\n2,\t3\n",
    "cr_only.csv": "time,theta\r0,1\r1,2\r2,3\r",
}


def _table(**columns) -> pa.Table:
    return pa.table(columns)


def _with_units(time_unit: str, theta_unit: str) -> pa.Table:
    schema = pa.schema([pa.field("time", pa.float64(), metadata={"unit": time_unit}),
                        pa.field("theta", pa.float32(), metadata={"unit": theta_unit})])
    return pa.table({"time": 1e3 * T, "theta": np.cos(T).astype(np.float32)}, schema=schema)


PARQUET = {
    "p_plain.parquet": _table(time=T, theta=np.cos(T), extra=np.sin(T)),
    "p_units.parquet": _with_units("ms", "deg"),
    "p_bad_unit.parquet": _with_units("kg", ""),
    "p_ints.parquet": _table(time=np.arange(20), theta=np.arange(20, dtype=np.int32)),
    "p_no_theta.parquet": _table(time=T, angle=T),
    "p_nan.parquet": _table(time=T, theta=np.where(T > 1, np.nan, T)),
    "p_null.parquet": _table(time=T, theta=pa.array([None if i == 4 else float(i) for i in range(20)])),
    "p_strings.parquet": _table(time=T, theta=pa.array([str(i) for i in range(20)])),
    "p_backwards.parquet": _table(time=T[::-1].copy(), theta=T),
    "p_two_rows.parquet": _table(time=T[:2], theta=T[:2]),
    "p_huge_int.parquet": _table(time=np.arange(20), theta=np.full(20, 2**62, dtype=np.int64)),
}


@pytest.fixture(scope="module")
def records(tmp_path_factory) -> list[str]:
    folder = tmp_path_factory.mktemp("records")
    paths = []
    for name, content in CSV.items():
        (folder / name).write_bytes(content if isinstance(content, bytes) else content.encode("utf-8"))
        paths.append(str(folder / name))
    for name, table in PARQUET.items():
        pq.write_table(table, folder / name)
        paths.append(str(folder / name))
    (folder / "garbage.parquet").write_bytes(DATA_FILES["rec_garbage.parquet"])
    return [*paths, str(folder / "garbage.parquet")]


def checked(path: str) -> tuple[str, object]:
    """What validation says of the record: its rows, or its error message."""
    work._checked_rows.cache_clear()
    try:
        return "rows", work.check_angle_record(path)
    except ValueError as exc:
        return "error", str(exc)


def read(path: str) -> tuple[str, object]:
    try:
        time, theta = work.read_record(path)
        return "arrays", (time.dtype, time.tobytes(), theta.dtype, theta.tobytes())
    except Exception as exc:  # noqa: BLE001 - compared as they are
        return "raised", f"{type(exc).__name__}: {exc}"


def test_validation_says_the_same_with_and_without_the_fast_path(records, monkeypatch):
    fast = {p: (checked(p), read(p)) for p in records}
    monkeypatch.setattr(work, "_plain_csv", lambda path: None)
    monkeypatch.setattr(work, "_plain_parquet", lambda path: None)
    slow = {p: (checked(p), read(p)) for p in records}
    assert fast == slow
    outcomes = [v[0][0] for v in fast.values()]
    assert outcomes.count("rows") >= 8 and outcomes.count("error") >= 20  # both kinds of outcome are compared


def test_plain_records_take_the_fast_path_and_others_do_not(records):
    by_name = {p.rsplit("/", 1)[1]: p for p in records}
    plain = [n for n in by_name if n.startswith(("plain", "p_plain", "p_units", "p_bad_unit", "p_ints", "p_backwards",
                                                 "p_two_rows"))]
    for name in plain:
        reader = work._plain_csv if name.endswith(".csv") else work._plain_parquet
        assert reader(by_name[name]) is not None, name
    for name in ("quoted.csv", "blank_lines.csv", "inline_comment.csv", "bom.csv", "latin1.csv", "ragged_short.csv",
                 "na.csv", "overflow.csv", "duplicate.csv", "long_integer.csv", "cr_only.csv", "rec_nan.csv", "rec_text.csv",
                 "p_null.parquet", "p_strings.parquet", "p_huge_int.parquet", "garbage.parquet"):
        reader = work._plain_csv if name.endswith(".csv") else work._plain_parquet
        assert reader(by_name[name]) is None, name


def test_the_thesis_record_reads_the_same_without_pandas():
    from conftest import ROOT

    path = str(ROOT / "results" / "reference" / "ch5_1_synthetic_free_vibration.csv")
    assert work._plain_csv(path) is not None
    fast, slow = work.read_record(path), read_angle_record(path)
    assert all(a.tobytes() == b.tobytes() for a, b in zip(fast, slow)) and fast[0].size > 100
