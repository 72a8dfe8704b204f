"""Every kind's cases run under a wall-clock limit (default 900 s, ``time_limit`` in the study), and a
case that passes it is a failed case with a timeout message, not a hang (issue #12, runaway work)."""

from __future__ import annotations

import re
from pathlib import Path

import pandas as pd
import pytest

from runner.cli import main
from runner.kinds import load_kinds
from runner.study import StudyError, load_study, load_study_text
from runner.study.limits import DEFAULT_TIME_LIMIT, Limits

ROOT = Path(__file__).resolve().parent.parent
THESIS = ROOT / "studies" / "thesis"


def _one_study_per_kind() -> dict[str, Path]:
    found: dict[str, Path] = {}
    for path in sorted(THESIS.glob("*.yaml")):
        m = re.search(r"^kind:\s*(\w+)", path.read_text(), re.M)
        if m:
            found.setdefault(m.group(1), path)
    return found


PER_KIND = _one_study_per_kind()


def test_the_thesis_studies_cover_the_kinds_without_a_limit_before():
    assert {"forced_response", "amplitude_sweep", "basin_map", "frequency_sweep", "backbone", "hbm_vs_time",
            "actuator_power", "damping_identification", "torque_fit", "sea_dynamics"} <= set(PER_KIND)


def test_every_kind_has_the_time_limit_field():
    for name, kind in load_kinds().items():
        assert "time_limit" in kind.Study.model_fields, name


@pytest.mark.parametrize("kind", sorted(PER_KIND))
def test_default_time_limit_applies_and_the_study_can_set_its_own(kind):
    study = load_study(PER_KIND[kind])
    assert {c.case_time_limit for c in study.cases} == {DEFAULT_TIME_LIMIT}
    own = load_study(PER_KIND[kind], overrides={"time_limit": 12.5})
    assert {c.case_time_limit for c in own.cases} == {12.5}


TINY = """\
name: tiny_timeout
kind: forced_response
model:
  inertia: 748.199 kg*mm^2
  torque: {law: polynomial, a: 1373.4157 N*mm/rad}
forcing: {amplitude: 0.1, frequency: 30}
integration: {transient_periods: 20, window_periods: 40, max_period: 4, lyapunov_periods: 0,
              steps_per_period: 32, samples_per_period: 8}
"""


@pytest.mark.parametrize("limit, status", [(1e-4, "failed"), (600, "ok")])
def test_a_case_past_its_time_limit_is_a_failed_case_with_a_timeout_message(tmp_path, limit, status):
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY + f"time_limit: {limit}\n")
    code = main(["run", str(path), "--out", str(tmp_path / "out"), "-q"])
    cases = pd.read_parquet(tmp_path / "out" / "tiny_timeout" / "cases.parquet")
    assert list(cases["status"]) == [status]
    if status == "failed":
        assert code == 1
        assert "exceeded its time limit" in cases["error"][0]
        assert not list((tmp_path / "out" / "tiny_timeout" / "cases").glob("*.parquet"))
    else:
        assert code == 0


@pytest.mark.parametrize("kind", ["backbone", "damping_identification", "hbm_vs_time", "amplitude_sweep"])
def test_thesis_cases_of_other_kinds_past_a_tiny_limit_fail_with_a_timeout_message(tmp_path, kind):
    """The integrators these kinds use check the limit (harmonic balance continuation, the identification's
    simulations, the forced-phase RK4): a limit of 0.1 ms stops every case at its first check."""
    code = main(["run", str(PER_KIND[kind]), "--out", str(tmp_path), "-q", "--set", "time_limit=0.0001"])
    (folder,) = [p for p in tmp_path.iterdir() if p.is_dir()]
    cases = pd.read_parquet(folder / "cases.parquet")
    assert code == 1
    assert set(cases["status"]) == {"failed"}
    assert all("exceeded its time limit" in e for e in cases["error"]), list(cases["error"])


def test_a_simulation_time_limit_still_counts_and_two_are_refused():
    text = """\
name: s
kind: free_vibration
model: {inertia: 1, torque: {law: polynomial, a: 1}}
simulation: {t_end: 1, dt: 0.1, time_limit: 3}
"""
    assert load_study_text(text).cases[0].case_time_limit == 3
    with pytest.raises(StudyError, match="both at the top and in simulation"):
        load_study_text(text + "time_limit: 4\n")


def test_work_cap_names_the_count_and_the_fields_and_can_be_raised(tmp_path, capsys):
    text = TINY.replace("lyapunov_periods: 0", "lyapunov_periods: 100")
    steps = (20 + 40 + 2 * 100) * 32  # transient + window + the variational run (state and tangent)
    with pytest.raises(StudyError, match=rf"about {steps:,} integration steps, more than the limit of {steps - 1:,};"):
        load_study_text(text, limits=Limits(max_steps=steps - 1))
    assert load_study_text(text, limits=Limits(max_steps=steps)).cases
    path = tmp_path / "w.yaml"
    path.write_text(text)
    assert main(["validate", str(path), "--max-steps", "1000"]) == 2
    err = capsys.readouterr().err
    assert f"{path}:7: integration: " in err and "transient_periods" in err and "--max-steps" in err, err


def test_a_swept_case_over_the_cap_names_the_sweep_line():
    text = TINY + "sweep:\n  parameters:\n    integration.transient_periods: [20, 100000000]\n"
    with pytest.raises(StudyError) as info:
        load_study_text(text, path="swept.yaml")
    (problem,) = info.value.problems
    assert problem.line == 11 and "sweep case 1" in problem.message
