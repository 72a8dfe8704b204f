"""Every case the thesis reports (model.md section 5, plus the torque-law figures of its
Chapters 2-3) has a study file under studies/thesis/ that names a reference claims file,
and a full run's index gives each of those studies verdicts.

The mapping below is the checklist: a case of model.md section 5 without a study, or a
study without claims, fails here rather than silently dropping out of the report.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from runner.reference.claims_file import REFERENCE_DIR, claims_of_study
from runner.study import load_studies

ROOT = Path(__file__).resolve().parent.parent
THESIS = ROOT / "studies" / "thesis"

# model.md section 5 (and Ch. 2 / 3.4 torque fits) -> the study files that reproduce it
CASES: dict[str, list[str]] = {
    "Fig. 3.2 RK4 vs adaptive": ["fig3_2_rk4_vs_adaptive"],
    "Fig. 3.9 forced Duffing phase portrait": ["fig3_9_phase_portrait"],
    "Fig. 3.10 double-well release 0.56 vs 0.57": ["fig3_10_well_flip"],
    "Fig. 2.5 / 3.6 cable torque and its fit": ["fig2_5_torque_fit_N3_F20"],
    "Fig. 3.7 torque varying N and F0": ["fig3_7a_torque_fit_vary_N", "fig3_7b_torque_fit_vary_F0"],
    "Fig. 3.8 torque varying k": ["fig3_8_torque_fit_vary_k"],
    "Table 4.2 / Fig. 4.1 tau1-tau3 fits": ["table4_2_torque_fit"],
    "Fig. 4.2 linear tau2 free vibration": ["fig4_2_linear_tau2"],
    "Ch. 4 frequency response tau1-tau3": ["ch4_fig4_3_frequency_response"],
    "Ch. 4 with and without gravity": ["ch4_fig4_4a_frequency_response", "ch4_fig4_4b_gravity_only"],
    "Ch. 4 varying T0": ["ch4_fig4_5a_forcing"],
    "Ch. 4 varying B0": ["ch4_fig4_5b_damping"],
    "Ch. 4 varying I": ["ch4_fig4_6_inertia"],
    "Ch. 4 jump for tau1 at T0 = 6.6988": ["ch4_fig4_7_jump_tau1"],
    "Ch. 4 phase portraits omega = 1.5, T0 = 6.7, 6.8, 9.0": ["ch4_fig4_8_10_vary_T0"],
    "Ch. 4 phase portraits T0 = 5.5, omega = 2.1, 1.85": ["ch4_fig4_11_12_vary_omega"],
    "Ch. 5.1 damping identification": ["ch5_1_damping_identification"],
    "Ch. 5.2.1 free release from 0.001 rad": ["ch5_2_1_free_release"],
    "Ch. 5.2.2 base excitation": ["ch5_2_2_base_excitation_t45", "ch5_2_2_base_excitation_t200"],
    "Ch. 5.3 HBM against time integration": ["ch5_3_hbm_vs_rk4"],
    "Ch. 6.3 SEA error dynamics (Fig. 6.3)": ["ch6_3_fig6_3_error_time_series"],
    "Ch. 6.3 SEA frequency response varying I_m": ["ch6_3_fig6_4_frequency_response_vary_Im"],
    "Ch. 6.3 SEA phase plane omega = 90": ["ch6_3_fig6_6_phase_plane"],
    "Table 6.1 N = 3 torque cases": ["table6_1_torque_fit"],
    "Ch. 6.4 SEA vs PEA peak power": ["ch6_4_power_table6_1"],
}
ALL = sorted({name for names in CASES.values() for name in names})
# cases where the thesis states nothing checkable: the study reproduces the figure, and the
# report lists it without claims (a made-up claim would be ours, not the thesis's)
NO_THESIS_CLAIM = {
    "fig3_9_phase_portrait": "Sec. 3.5.1 only says the figure shows the RK4 trajectory from rest, with arrows",
}


@pytest.fixture(scope="module")
def studies():
    return {s.name: s for s in load_studies([THESIS], {})}


@pytest.mark.parametrize("name", ALL)
def test_case_has_a_study_with_reference_claims(studies, name):
    assert name in studies, f"no study file named {name} under studies/thesis/"
    study = studies[name]
    if name in NO_THESIS_CLAIM:
        assert not study.spec.reference, f"{name} has claims now: drop it from NO_THESIS_CLAIM"
        return
    assert study.spec.reference, f"{name} names no reference claims file"
    assert claims_of_study(name, study.spec.reference, REFERENCE_DIR), f"{name}: its claims file has no claims"


@pytest.mark.slow
def test_full_thesis_run_gives_every_case_verdicts(tmp_path):
    """The README's main job end to end: every listed study appears in the index with verdicts."""
    from html_tables import index_studies, index_verdicts

    out = tmp_path / "results"
    run = subprocess.run([sys.executable, "-m", "runner.cli", "run", str(THESIS), "--out", str(out), "-q"],
                         capture_output=True, text=True, cwd=ROOT)
    assert run.returncode in (0, 1), run.stdout + run.stderr  # 1: a case failed; still reported
    rows = index_verdicts(out / "index.html")
    by_study: dict[str, list[str]] = {}
    for row in rows:
        by_study.setdefault(row.study, []).append(row.verdict)
    listed = set(index_studies(out / "index.html"))
    assert set(ALL) <= listed, f"studies missing from the index: {sorted(set(ALL) - listed)}"
    missing = [name for name in ALL if name not in NO_THESIS_CLAIM and not by_study.get(name)]
    assert not missing, f"studies without verdicts in the index: {missing}"
    assert {v for vs in by_study.values() for v in vs} <= {"pass", "fail", "not comparable"}
