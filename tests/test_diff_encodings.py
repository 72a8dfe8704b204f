"""`cjoint diff` of results written by the current store against a baseline written before issue 16.

The baseline kept list parameters as repr strings ("[2.5]"), unset optional values as Arrow
null-typed columns and an unset sub-model as one null column; the same results are the same,
and a value that differs still fails (runner/regression/encodings.py).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from runner.cli import main
from runner.store import StudyStore

T = np.linspace(0.0, 2.0, 201)


def _study(root: Path, legacy: bool, probes=(2.5,), step=None) -> Path:
    store = StudyStore(root, "sweep")
    store.prepare()
    theta = 0.1 * np.cos(3 * T)
    store.write_case(0, T, {"theta": theta}, {"theta": "rad"}, {"case": 0, "scalars": {}})
    row = {"case": 0, "status": "ok", "error": "", "wall_time_s": 1.0, "cached": False, "key": "k",
           "model.damping": 0.02, "simulation.step": step, "theta_max_abs": 0.1}
    units = {"model.damping": "N*m*s/rad", "theta_max_abs": "rad"}
    if legacy:
        row |= {"probes": repr(list(probes)), "published": None}
        store.write_manifest([row], units, {"study": "sweep", "kind": "frequency_sweep"})
        # what the old writer did: no study column (the current store adds it, so take it out again)
        table = pq.read_table(store.manifest_path)
        pq.write_table(table.drop_columns(["study"]), store.manifest_path)
    else:
        row |= {"probes": list(probes), "published.a": None, "published.y": None}
        store.write_manifest([row], {**units, "probes": "rad/s", "published.a": "N*m/rad"},
                             {"study": "sweep", "kind": "frequency_sweep"},
                             types={"simulation.step": pa.float64(), "published.a": pa.float64(),
                                    "published.y": pa.float64(), "probes": pa.list_(pa.float64())})
    return store.dir


def test_the_new_encodings_written_are_what_the_readers_need(tmp_path):
    schema = pq.read_schema(_study(tmp_path / "res", legacy=False) / "cases.parquet")
    assert schema.names[0] == "study"
    assert schema.field("probes").type == pa.list_(pa.float64())
    assert schema.field("simulation.step").type == pa.float64()
    legacy = pq.read_schema(_study(tmp_path / "base", legacy=True) / "cases.parquet")
    assert pa.types.is_null(legacy.field("simulation.step").type) and legacy.field("probes").type == pa.string()


def test_same_results_in_the_old_encodings_are_the_same(tmp_path, capsys):
    _study(tmp_path / "res", legacy=False)
    _study(tmp_path / "base", legacy=True)
    assert main(["diff", str(tmp_path / "res"), str(tmp_path / "base"), "--report", str(tmp_path / "r.md")]) == 0
    assert "0 differences" in capsys.readouterr().out


def test_a_different_list_or_a_value_set_on_one_side_still_fails(tmp_path):
    _study(tmp_path / "res", legacy=False)
    _study(tmp_path / "base1", legacy=True, probes=(3.0,))
    assert main(["diff", str(tmp_path / "res"), str(tmp_path / "base1"), "--report", str(tmp_path / "r1.md")]) == 1
    _study(tmp_path / "base2", legacy=True, step=0.01)  # the baseline set a value the results leave unset
    assert main(["diff", str(tmp_path / "res"), str(tmp_path / "base2"), "--report", str(tmp_path / "r2.md")]) != 0
