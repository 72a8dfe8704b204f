"""`cjoint diff RESULTS BASELINE` on constructed result folders (real Parquet via runner.store): exit 0, 1, 2.

And `update_baseline`, which accepts small, fast, successful studies and lists their files.
"""

from __future__ import annotations

import json
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from runner.cli import main
from runner.regression import baseline as bl
from runner.store import StudyStore

T = np.linspace(0.0, 5.0, 501)


def write_study(root: Path, name: str = "demo", *, amplitude: float = 0.1, damping: float = 0.02,
                wall: float = 0.5, cases: int = 2, kind: str = "free_vibration") -> Path:
    store = StudyStore(root, name)
    store.prepare()
    rows = []
    for i in range(cases):
        theta = amplitude * (i + 1) * np.exp(-damping * T) * np.cos(3 * T)
        store.write_case(i, T, {"theta": theta, "omega": np.gradient(theta, T)}, {"theta": "rad", "omega": "rad/s"},
                         {"case": i, "scalars": {"theta_max_abs": 0}})
        rows.append({"case": i, "status": "ok", "error": "", "wall_time_s": wall * (i + 1), "cached": False,
                     "key": f"{name}-{i}-{wall}", "model.damping": damping, "simulation.method": "rk4",
                     "theta_max_abs": float(np.max(np.abs(theta)))})
    store.write_manifest(rows, {"model.damping": "N*m*s/rad", "theta_max_abs": "rad", "wall_time_s": "s"},
                         {"study": name, "kind": kind, "swept": []})
    return store.dir


def diff(results: Path, baseline: Path, *extra: str) -> int:
    return main(["diff", str(results), str(baseline), *extra])


@pytest.fixture()
def base(tmp_path):
    root = tmp_path / "baseline"
    write_study(root, "demo")
    write_study(root, "other", amplitude=0.3)
    return root


def test_same_results_exit_0_even_when_timings_and_keys_differ(tmp_path, base, capsys):
    res = tmp_path / "res"
    write_study(res, "demo", wall=7.0)  # other wall times and case keys: not compared
    write_study(res, "other", amplitude=0.3)
    (res / "index.html").write_text("<p>not a study</p>")  # reports beside the studies are ignored
    report = tmp_path / "elsewhere" / "diff.md"
    assert diff(res, base, "--report", str(report)) == 0
    out = capsys.readouterr().out
    assert out.startswith("same: 2 studies, 4 cases")
    assert report.read_text().count("| pass |") == 2
    assert not (res / "diff-report.md").exists()  # nothing is written into the folder checked unless asked
    assert diff(res, base) == 0
    assert sorted(p.name for p in res.iterdir()) == ["demo", "index.html", "other"]


def test_change_within_tolerance_is_the_same_and_beyond_is_a_regression(tmp_path, base, capsys):
    small, large = tmp_path / "small", tmp_path / "large"
    for root, amplitude in ((small, 0.1 * (1 + 1e-8)), (large, 0.1 * (1 + 1e-3))):
        write_study(root, "demo", amplitude=amplitude)
        write_study(root, "other", amplitude=0.3)
    assert diff(small, base) == 0
    capsys.readouterr()
    report = tmp_path / "diff.md"
    assert diff(large, base, "--report", str(report)) == 1
    out = capsys.readouterr().out
    assert "REGRESSION" in out and "theta_max_abs" in out and "case 1" in out
    text = report.read_text()
    assert "| demo | case 0 | theta | fail |" in text and "| other |" in text
    # a looser tolerance accepts the same change
    assert diff(large, base, "--rtol", "1e-2") == 0


def test_a_changed_category_or_status_is_a_regression(tmp_path, base):
    res = tmp_path / "res"
    shutil.copytree(base, res)
    store = StudyStore(res, "demo")
    frame = store.read_manifest()
    frame.loc[1, "status"] = "failed"
    frame.loc[1, "error"] = "RuntimeError: diverged"
    store.write_manifest(frame.to_dict("records"), store.manifest_units(), store.manifest_meta())
    assert diff(res, base) == 1


@pytest.mark.parametrize("situation", ["missing case", "missing study", "other kind",
                                       "missing folder", "new column", "missing case file"])
def test_what_cannot_be_compared_exits_2(tmp_path, base, situation, capsys):
    res = tmp_path / "res"
    write_study(res, "demo", cases=1 if situation == "missing case" else 2,
                kind="forced" if situation == "other kind" else "free_vibration")
    if situation != "missing study":
        write_study(res, "other", amplitude=0.3)
    if situation == "missing folder":
        res = tmp_path / "nothing-here"
    if situation == "new column":
        store = StudyStore(res, "demo")
        frame = store.read_manifest()
        frame["omega_final"] = 0.0
        store.write_manifest(frame.to_dict("records"), store.manifest_units(), store.manifest_meta())
    if situation == "missing case file":
        StudyStore(res, "demo").case_file(1).unlink()
    assert diff(res, base) == 2
    assert "CANNOT COMPARE" in capsys.readouterr().out


def test_bad_tolerances_are_refused(tmp_path, base):
    assert diff(base, base, "--atol", "0", "--rtol", "0") == 2
    assert diff(base, base, "--xtol", "-1") == 2


def test_update_baseline_accepts_small_fast_studies_and_lists_them(tmp_path, monkeypatch):
    res, target = tmp_path / "res", tmp_path / "baseline"
    write_study(res, "demo")
    write_study(res, "slow")
    write_study(res, "broken")
    (res / "demo" / "report.html").write_text("report")  # not copied: the baseline keeps results only
    entries = [bl.BaselineEntry("demo", tmp_path / "demo.yaml", 1.0, 0),
               bl.BaselineEntry("slow", tmp_path / "slow.yaml", bl.MAX_STUDY_SECONDS + 1, 0),
               bl.BaselineEntry("broken", tmp_path / "broken.yaml", 1.0, failed=1)]
    messages = bl.update_baseline(res, entries, target)
    assert [m.split(":")[1].split()[0] for m in messages] == ["demo", "slow", "broken"]
    assert "accepted" in messages[0] and "not accepted" in messages[1] and "failed" in messages[2]
    assert sorted(p.name for p in target.iterdir()) == ["demo", "studies.txt"]
    assert not (target / "demo" / "report.html").exists()
    assert StudyStore(target, "demo").stored_cases() == [0, 1]
    assert sorted(p.name for p in (target / "demo" / "cases").iterdir()) == sorted(
        p.name for p in (res / "demo" / "cases").iterdir())
    listed = [line for line in (target / "studies.txt").read_text().splitlines() if not line.startswith("#")]
    assert listed == [f"{(tmp_path / 'demo.yaml').resolve()}  # demo"]
    assert diff(res / "demo", target / "demo") == 2  # study folders are not results roots
    # the accepted copy diffs clean against its source, and a size limit refuses a study
    only = tmp_path / "only"
    shutil.copytree(res / "demo", only / "demo")
    assert diff(only, target) == 0
    monkeypatch.setattr(bl, "MAX_STUDY_BYTES", 1000)
    messages = bl.update_baseline(res, [bl.BaselineEntry("demo", tmp_path / "demo.yaml", 1.0, 0)], target)
    assert "exceeds" in messages[0]
    assert pq.read_table(target / "demo" / "cases.parquet").num_rows == 2  # the accepted copy stays


def test_the_committed_baseline_is_small():
    root = bl.BASELINE_DIR
    if not root.exists():
        pytest.skip("no committed baseline yet")
    total = sum(p.stat().st_size for p in root.rglob("*") if p.is_file())
    assert total < bl.MAX_TOTAL_BYTES + 100_000
    listed = bl._read_list(root)
    assert set(listed) == set(bl.study_names(root))  # every study folder is re-run by .ci/run, and only those
    for file in listed.values():
        assert (bl.ROOT / file).is_file(), file


def test_run_update_baseline_accepts_a_fresh_run_and_refuses_overrides(tmp_path, capsys):
    study = tmp_path / "tiny.yaml"
    study.write_text("name: tiny\nkind: free_vibration\nmodel: {inertia: 1.0, damping: 0.1, torque: {law: polynomial, "
                     "a: 4.0, y: 0.0}, gravity: {mode: 'off'}}\ninitial: {theta: 0.1}\nsimulation: {t_end: 2, dt: 0.01}\n")
    target, out = tmp_path / "baseline", tmp_path / "res"
    common = ["--out", str(out), "--baseline", str(target), "-q", "--workers", "1"]  # the baseline keeps verdicts
    assert main(["run", str(study), "--update-baseline", "--set", "model.damping=0.2", *common]) == 2
    assert not out.exists() and not target.exists()
    assert main(["run", str(study), "--update-baseline", *common]) == 0
    assert "baseline: tiny accepted" in capsys.readouterr().out
    assert StudyStore(target, "tiny").stored_cases() == [0]
    assert diff(out, target) == 0
    assert main(["run", str(study), "--set", "model.damping=0.2", "--out", str(tmp_path / "changed"), "-q",
                 "--workers", "1", "--no-report"]) == 0
    assert diff(tmp_path / "changed", target) == 1  # a changed parameter changes the numbers: a regression


def _rewrite_case(root: Path, name: str, case: int, edit) -> None:
    store = StudyStore(root, name)
    frame, units = store.read_case(case)
    frame = edit(frame)
    store.write_case(case, None, {c: frame[c].to_numpy() for c in frame.columns}, units, store.case_meta(case))


@pytest.mark.parametrize("edit, code", [
    (lambda f: f.assign(theta=np.where(f.index == 7, np.nan, f.theta)), 0),  # NaN at the same sample: the same
    (lambda f: f.assign(theta=np.where(f.index == 8, np.nan, f.theta)), 1),  # NaN moved: a value appeared
    (lambda f: f.iloc[:-50], 1),  # a shorter run: its span changed
])
def test_series_nan_and_span_changes(tmp_path, base, edit, code):
    res = tmp_path / "res"
    shutil.copytree(base, res)
    _rewrite_case(base, "demo", 0, lambda f: f.assign(theta=np.where(f.index == 7, np.nan, f.theta)))
    _rewrite_case(res, "demo", 0, edit)
    assert diff(res, base) == code


def test_a_longer_run_is_a_regression_though_its_common_part_agrees(tmp_path, base):
    res = tmp_path / "res"
    shutil.copytree(base, res)

    def longer(f: pd.DataFrame) -> pd.DataFrame:  # 50 more samples after the baseline's end
        tail = f.iloc[1:51].assign(time=f.time.iloc[-1] + f.time.iloc[1:51].to_numpy())
        return pd.concat([f, tail], ignore_index=True)

    _rewrite_case(res, "demo", 1, longer)
    assert diff(res, base) == 1


def test_a_study_the_baseline_does_not_hold_is_new_not_a_failure_unless_strict(tmp_path, base, capsys):
    res = tmp_path / "res"
    shutil.copytree(base, res)
    write_study(res, "brand_new", amplitude=0.7)  # e.g. a thesis study too slow for the CI baseline
    assert diff(res, base) == 0
    out = capsys.readouterr().out
    assert out.startswith("same: 2 studies") and "1 new study not in the baseline, not compared" in out
    assert diff(res, base, "--strict") == 2
    assert "brand_new has no baseline" in capsys.readouterr().out
    shutil.rmtree(res / "demo")  # a study the baseline holds must be there, new studies or not
    assert diff(res, base) == 2


def _large_change(tmp_path: Path) -> Path:
    res = tmp_path / "large"
    write_study(res, "demo", amplitude=0.1 * (1 + 1e-3))
    write_study(res, "other", amplitude=0.3)
    return res


def _expected_worst_omega() -> float:
    """The worst deviation of the regression of ``_large_change``, from the construction of ``write_study``:
    omega of case 1 scaled by 1 + 1e-3, outside a tube of half-height rtol 1e-6 times the baseline's range."""
    theta = 0.2 * np.exp(-0.02 * T) * np.cos(3 * T)
    omega = np.gradient(theta, T)
    return float(np.max(np.abs(1e-3 * omega)) - 1e-6 * np.ptp(omega))


def test_json_output_parses_and_names_the_worst_deviation_with_its_unit(tmp_path, base, capsys):
    capsys.readouterr()
    assert diff(_large_change(tmp_path), base, "--format", "json") == 1
    data = json.loads(capsys.readouterr().out, parse_constant=lambda c: pytest.fail(f"{c} is not JSON"))
    assert (data["exit_code"], data["verdict"]) == (1, "regression")
    worst = data["worst"]
    assert (worst["study"], worst["where"], worst["column"], worst["unit"]) == ("demo", "case 1", "omega", "rad/s")
    assert worst["worst"] == pytest.approx(_expected_worst_omega(), rel=1e-9)
    assert {s["study"]: s["verdict"] for s in data["studies"]} == {"demo": "fail", "other": "pass"}
    assert any(r["column"] == "theta_max_abs" and r["unit"] == "rad" for r in data["differences"])
    # the text summary prints the same worst deviation, with its unit
    assert diff(_large_change(tmp_path), base) == 1
    assert f"worst deviation {_expected_worst_omega():.3g} rad/s (demo case 1, omega" in capsys.readouterr().out


def _junit(path: Path) -> list[dict]:
    root = ET.parse(path).getroot()
    assert root.tag == "testsuites" and root[0].tag == "testsuite"
    out = []
    for case in root.iter("testcase"):
        outcome = [child for child in case if child.tag in ("failure", "error", "skipped")]
        out.append({"classname": case.get("classname"), "name": case.get("name"),
                    "outcome": outcome[0].tag if outcome else "pass",
                    "message": outcome[0].get("message") if outcome else ""})
    assert int(root.get("tests")) == len(out)
    assert int(root.get("failures")) == sum(c["outcome"] == "failure" for c in out)
    return out


def test_junit_names_every_study_and_case_and_fails_with_the_worst_deviation(tmp_path, base):
    res = _large_change(tmp_path)
    write_study(res, "brand_new")
    xml = tmp_path / "ci" / "diff.xml"
    assert diff(res, base, "--junit", str(xml)) == 1
    cases = _junit(xml)
    assert {c["classname"] for c in cases} == {"demo", "other", "brand_new"}
    assert {(c["classname"], c["name"]) for c in cases if c["classname"] != "brand_new"} == {
        (s, w) for s in ("demo", "other") for w in ("manifest", "case 0", "case 1")}
    by = {(c["classname"], c["name"]): c for c in cases}
    assert by[("brand_new", "study")]["outcome"] == "skipped"
    assert all(by[("other", w)]["outcome"] == "pass" for w in ("manifest", "case 0", "case 1"))
    failed = by[("demo", "case 1")]
    assert failed["outcome"] == "failure"
    assert f"worst deviation {_expected_worst_omega():.3g} rad/s" in failed["message"]
    # theta_max_abs of case 1 (row 1): 0.2 (1 + 1e-3) against 0.2, |a - b| in rad
    assert "worst deviation 0.0002 rad (demo manifest, theta_max_abs in row 1)" in by[("demo", "manifest")]["message"]
    assert diff(res, base, "--junit", str(xml), "--strict") == 2
    assert {c["outcome"] for c in _junit(xml) if c["classname"] == "brand_new"} == {"error"}
