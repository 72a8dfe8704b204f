"""`import cjoint`: load and load_case give pandas DataFrames with units and the study; run takes overrides."""

from __future__ import annotations

import hashlib
import subprocess
import sys
import warnings

import numpy as np
import pytest
from results_support import TINY, closed_form

import cjoint
from runner.study import StudyError


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """One run through cjoint.run with the three ways of giving an override."""
    folder = tmp_path_factory.mktemp("api")
    study = folder / "tiny.yaml"
    study.write_text(TINY)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a failed case would warn
        summary = cjoint.run(study, out=folder / "results", workers=1, progress=False,
                             overrides={"model.damping": "22 N*mm*s/rad"},  # a quantity string, as --set reads it
                             model__inertia="4 kg*m^2", **{"simulation.t_end": 10})
    return study, summary


def test_run_returns_the_summary_and_writes_reports(run):
    study, summary = run
    assert (summary.name, summary.cases, summary.ok, summary.failed) == ("tiny", 2, 2, 0)
    assert summary.folder == study.parent / "results" / "tiny"
    assert (summary.folder / "report.html").is_file()  # report=True by default, as `cjoint run`
    assert (summary.folder.parent / "index.html").is_file()


def test_load_gives_units_parameters_and_provenance(run):
    study, summary = run
    cases = cjoint.load(summary.folder)
    assert cases["case"].tolist() == [0, 1]
    assert cases["status"].tolist() == ["ok", "ok"]
    units = cases.attrs["units"]
    assert units["model.inertia"] == "kg*m^2"
    assert units["model.damping"] == "N*m*s/rad"
    assert units["initial.theta"] == "rad"
    assert units["simulation.t_end"] == "s"
    assert units["theta_final"] == "rad"
    assert units["omega_final"] == "rad/s"
    assert "case" not in units and "status" not in units  # only columns that have a unit
    assert set(units) <= set(cases.columns)
    assert cases.attrs["study"] == "tiny"
    assert cases.attrs["kind"] == "free_vibration"
    assert cases.attrs["title"] == "tiny linear joint"
    assert cases.attrs["swept"] == ["initial.theta"]
    params = cases.attrs["parameters"]
    assert params["model.inertia"] == 4.0  # the overrides, in SI
    assert params["model.damping"] == pytest.approx(0.022, rel=1e-12)
    assert params["simulation.t_end"] == 10.0
    assert params["model.torque.a"] == 1.0
    assert "initial.theta" not in params  # swept: a column, not one value
    assert "theta_final" in cases.attrs["scalars"] and "model.inertia" not in cases.attrs["scalars"]
    prov = cases.attrs["provenance"]
    assert prov["study_file_sha256"] == hashlib.sha256(study.read_bytes()).hexdigest()
    assert prov["overrides"] == {"model.damping": "22 N*mm*s/rad", "model.inertia": "4 kg*m^2",
                                 "simulation.t_end": 10}
    assert cjoint.load(summary).equals(cases)  # the summary itself is accepted


def test_load_case_is_the_solution_with_the_overrides(run):
    _, summary = run
    cases = cjoint.load(summary.folder)
    for case, theta0 in ((0, 0.1), (1, 0.2)):
        series = cjoint.load_case(summary.folder, case)
        assert list(series.columns[:3]) == ["time", "theta", "omega"]
        assert series.attrs["units"]["time"] == "s"
        assert series.attrs["units"]["theta"] == "rad"
        assert series.attrs["units"]["omega"] == "rad/s"
        assert (series.attrs["study"], series.attrs["case"]) == ("tiny", case)
        assert series["time"].iloc[-1] == pytest.approx(10.0)  # simulation.t_end override reached the run
        # I = 4 kg m^2 and c = 0.022 N m s/rad reached the physics: the closed form of the linear joint
        expected = closed_form(series["time"].to_numpy(), theta0, inertia=4.0, damping=0.022, stiffness=1.0)
        np.testing.assert_allclose(series["theta"], expected, rtol=0, atol=1e-8)
        assert series.attrs["scalars"]["theta_final"] == cases.loc[case, "theta_final"]
        assert series.attrs["scalars"]["theta_final"] == pytest.approx(series["theta"].iloc[-1], abs=1e-12)


def test_clear_errors_for_wrong_folders_and_cases(run):
    _, summary = run
    with pytest.raises(FileNotFoundError, match="no case 5 .cases 0..1"):
        cjoint.load_case(summary.folder, 5)
    with pytest.raises(FileNotFoundError, match="results folder: pass one of its study folders"):
        cjoint.load(summary.folder.parent)
    with pytest.raises(FileNotFoundError, match="no such study folder"):
        cjoint.load(summary.folder.parent / "nope")


def test_bad_overrides_stop_before_anything_is_written(tmp_path):
    study = tmp_path / "tiny.yaml"
    study.write_text(TINY)
    with pytest.raises(StudyError, match="model.inertia"):
        cjoint.run(study, out=tmp_path / "out", model__inertia="-1 kg*m^2", progress=False)
    with pytest.raises(StudyError, match="dotted key"):
        cjoint.run(study, out=tmp_path / "out", overrides={"model..damping": 1}, progress=False)
    with pytest.raises(StudyError, match="unknown key"):
        cjoint.run(study, out=tmp_path / "out", model__dampin=0.1, progress=False)
    with pytest.raises(StudyError, match="one study file"):
        cjoint.run(tmp_path, out=tmp_path / "out", progress=False)
    assert not (tmp_path / "out").exists()


def test_import_is_light():
    code = "import sys, cjoint; print(sorted(m for m in ('pandas', 'pyarrow', 'runner.run') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_the_documented_names_and_attrs_exist(run):
    """docs/python-api.md names only functions and attrs keys that exist."""
    import re
    from pathlib import Path

    doc = (Path(__file__).resolve().parent.parent / "docs" / "python-api.md").read_text()
    for name in set(re.findall(r"cjoint\.(\w+)\(", doc)):
        assert callable(getattr(cjoint, name, None)), name
    _, summary = run
    documented = {"manifest": "`cjoint.load(STUDY_DIR)`", "case": "`cjoint.load_case(STUDY_DIR, i)`"}
    frames = {"manifest": cjoint.load(summary), "case": cjoint.load_case(summary, 0)}
    for part, start in documented.items():
        section = doc[doc.index(start):].split("\n- ", 1)[0]
        keys = set(re.findall(r"`(\w+)`", section.split("attrs", 1)[1]))
        assert keys, part
        assert keys <= set(frames[part].attrs), (part, keys - set(frames[part].attrs))


def test_python_dash_m_cjoint_is_the_command():
    out = subprocess.run([sys.executable, "-m", "cjoint", "validate", "--help"], capture_output=True, text=True,
                         check=False)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("usage: cjoint validate")
