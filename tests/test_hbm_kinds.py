"""Backbones (runner.analysis.mhbm free oscillation) and the backbone / hbm_vs_time study kinds.

References: elliptic-integral periods of the pure cubic and of the pendulum, the one-term closed
form, and for the hbm_vs_time kind the linear oscillator's exact solution.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy.special import ellipk

from cjoint import load_case
from fmu_src.model import CableTorque, Gravity, PendulumJoint, PolynomialTorque
from runner.analysis import hbm, mhbm
from runner.cli import main
from runner.kinds import get_kind
from runner.study import load_study_text

I_THESIS = 748.199
TAU1 = PendulumJoint(inertia=1.0, torque=PolynomialTorque(1373.4157 / I_THESIS, 1926.1543 / I_THESIS))
TAU3 = PendulumJoint(inertia=1.0, torque=PolynomialTorque(8378.0031 / I_THESIS, -510.1081 / I_THESIS))
TAU3_BARRIER = np.sqrt(TAU3.torque.a / -TAU3.torque.y)


# --------------------------------------------------------------------------- exact free frequency

def test_energy_integral_reproduces_the_elliptic_periods():
    # x'' + x^3 = 0: w = pi A / (2 K(1/2)); pendulum x'' + sin x = 0: w = pi / (2 K(sin^2(A/2)))
    cubic = PendulumJoint(inertia=1.0, torque=PolynomialTorque(0.0, 1.0))
    amps = np.array([0.1, 1.0, 2.5])
    np.testing.assert_allclose(mhbm.free_frequency(cubic, amps), np.pi * amps / (2 * ellipk(0.5)), rtol=1e-12)
    pendulum = PendulumJoint(inertia=1.0, torque=PolynomialTorque(0.0, 0.0), gravity=Gravity("exact", 1.0, 1.0, 1.0))
    amps = np.array([0.5, 1.5, 2.5, 3.0])  # 3.0 rad: 0.95 of the way to the inverted position
    np.testing.assert_allclose(mhbm.free_frequency(pendulum, amps), np.pi / (2 * ellipk(np.sin(amps / 2) ** 2)),
                               rtol=1e-11)
    linear = PendulumJoint(inertia=2.0, torque=PolynomialTorque(3.0, 0.0))
    np.testing.assert_allclose(mhbm.free_frequency(linear, [0.2, 2.0]), np.sqrt(1.5), rtol=1e-12)
    assert np.isnan(mhbm.free_frequency(TAU3, [1.01 * TAU3_BARRIER])[0])  # beyond the barrier: no return


# --------------------------------------------------------------------------- harmonic-balance backbones

@pytest.mark.parametrize("joint, top", [(TAU1, 3.0), (TAU3, 0.95 * TAU3_BARRIER)], ids=["hardening", "softening"])
def test_one_harmonic_backbone_is_the_closed_form(joint, top):
    peaks = np.linspace(0.05, top, 40)
    branch = mhbm.backbone_branch(joint, peaks, harmonics=1)
    co = hbm.DuffingCoefficients(joint.torque.a, joint.torque.y, 0.0, 0.0)
    np.testing.assert_allclose(branch.omega, hbm.backbone(co, peaks), rtol=1e-12)
    np.testing.assert_allclose(branch.amplitude, peaks, rtol=1e-12)


@pytest.mark.parametrize("joint, top, expected_at_h13", [
    (TAU1, 3.0, 1e-9),
    (TAU3, 0.9 * TAU3_BARRIER, 1e-6),  # near the separatrix the harmonics decay slowly
], ids=["hardening", "softening"])
def test_multi_harmonic_backbone_converges_to_the_energy_integral(joint, top, expected_at_h13):
    peaks = np.linspace(0.05, top, 30)
    exact = mhbm.free_frequency(joint, peaks)
    errors = [np.max(np.abs(mhbm.backbone_branch(joint, peaks, h).omega / exact - 1)) for h in (1, 5, 9, 13)]
    assert errors[-1] < expected_at_h13
    assert all(a > 10 * b for a, b in zip(errors, errors[1:]))  # geometric convergence in H
    # the one-term error is percent-sized: 1.8 % for tau1 at 3 rad, 5.9 % for tau3 at 0.9 of its barrier
    assert 0.005 < errors[0] < 0.1


def test_backbone_of_the_cable_law_with_exact_gravity():
    # AFT takes any law: the cable torque of model.md 2.2 with the Table 3.1 pendulum
    joint = PendulumJoint(inertia=748.199e-6, torque=CableTorque(1, 2800.0, 20.0),
                          gravity=Gravity("exact", 0.05138, 0.0932))
    peaks = np.linspace(0.05, 0.9, 12)
    exact = mhbm.free_frequency(joint, peaks)
    branch = mhbm.backbone_branch(joint, peaks, harmonics=9)
    np.testing.assert_allclose(branch.omega, exact, rtol=1e-7)
    k0 = (joint.torque.stiffness(0.0) + joint.gravity.mgl) / joint.inertia
    assert mhbm.free_frequency(joint, [1e-4])[0] == pytest.approx(np.sqrt(k0), rel=1e-7)


# --------------------------------------------------------------------------- study kinds

BACKBONE_STUDY = """\
name: bb
kind: backbone
model:
  inertia: 1.0
  torque: {law: polynomial, a: 1.83562889, y: 2.574387696}
amplitude: {max: 2.0, num: 12}
harmonics: 11
sweep:
  mode: zip
  parameters:
    model.torque.a: [1.83562889, 11.19755987]
    model.torque.y: [2.574387696, -0.6817813175]
"""

LINEAR_AT_PEAK = """\
name: lin
kind: hbm_vs_time
model:
  inertia: 1.0
  damping: 0.4
  torque: {law: polynomial, a: 4.0, y: 0.0}
forcing: {amplitude: 0.3}
frequency_at: peak
start: one_term_amplitude
harmonics: 3
integration: {steps_per_period: 128, settle_tol: 1.0e-9, measure_periods: 3}
"""


def test_backbone_kind_classifies_and_matches_the_energy_integral():
    kind = get_kind("backbone")
    for case, expected in zip(load_study_text(BACKBONE_STUDY).cases, ("hardening", "softening")):
        res = kind.run_case(case)
        table = res.trajectory.columns
        assert res.trajectory.time is None
        assert res.scalars["character"] == expected
        assert res.scalars["hbm_rel_error_max"] < 1e-7
        np.testing.assert_allclose(table["frequency_hbm"], table["frequency_exact"], rtol=1e-7)
        joint = PendulumJoint(inertia=1.0, torque=PolynomialTorque(case.model.torque.a, case.model.torque.y))
        np.testing.assert_allclose(table["frequency_exact"], mhbm.free_frequency(joint, table["peak"]), rtol=1e-14)


def test_hbm_vs_time_on_a_linear_oscillator_against_its_exact_solution():
    """For y = 0 the one-term balance is exact; the integration from (A, 0) is the steady
    response plus a known decaying free oscillation, which fixes the thesis-style error too."""
    case = load_study_text(LINEAR_AT_PEAK).cases[0]
    res = get_kind("hbm_vs_time").run_case(case)
    s = res.scalars
    c, b0, t0 = 4.0, 0.4, 0.3
    w = np.sqrt(c - b0**2 / 2)
    amp = t0 / np.hypot(c - w**2, b0 * w)
    phi = np.arctan2(b0 * w, c - w**2)
    assert s["forcing_frequency"] == pytest.approx(w, rel=1e-13)
    assert s["amplitude_hbm1"] == pytest.approx(amp, rel=1e-12)
    assert s["phase_hbm1"] == pytest.approx(phi, abs=1e-12)
    assert s["settled"] and s["transient_periods"] > 0
    # after the transient, everything agrees to the settle tolerance and the integration's accuracy
    for key in ("amplitude_time", "amplitude_hbm"):
        assert s[key] == pytest.approx(amp, rel=1e-7)
    assert s["phase_time"] == pytest.approx(phi, abs=1e-7)
    assert abs(s["rel_diff_hbm1"]) < 1e-7 and s["max_error_hbm1"] < 1e-7 * amp
    assert s["stable_hbm"]
    # exact solution from theta = A, theta' = 0 (the thesis's start), compared with A cos(w t)
    wd = np.sqrt(c - b0**2 / 4)
    c1 = amp - amp * np.cos(phi)
    c2 = (0.5 * b0 * c1 - amp * w * np.sin(phi)) / wd
    t = np.linspace(0, 5 * 2 * np.pi / w, 5 * 128 + 1)
    x = amp * np.cos(w * t - phi) + np.exp(-0.5 * b0 * t) * (c1 * np.cos(wd * t) + c2 * np.sin(wd * t))
    assert s["thesis_style_max_error"] == pytest.approx(np.max(np.abs(x - amp * np.cos(w * t))), rel=1e-7)
    theta = res.trajectory.columns["theta"]
    assert theta[0] == pytest.approx(amp, rel=1e-14) and res.trajectory.time[0] == 0.0


def test_hbm_vs_time_picks_the_branch_the_integration_is_on(tmp_path):
    """tau1 (normalised Ch. 4, B0 = 0.15) at w = 2.2, where three one-term solutions exist: from rest the
    integration stays on the small branch, from the resonant one-term state on the large one;
    the reported one-term solution follows. Run through the CLI (Parquet, manifest, PNGs),
    in process (one worker), together with a small backbone study."""
    study = tmp_path / "bistable.yaml"
    study.write_text("""\
name: bistable
kind: hbm_vs_time
model:
  inertia: 1.0
  damping: 0.15
  torque: {law: polynomial, a: 1.83562889, y: 2.574387696}
forcing: {amplitude: 0.6699, frequency: 2.2}
harmonics: 9
integration: {rtol: 1.0e-9, atol: 1.0e-11, steps_per_period: 64, settle_tol: 1.0e-5, measure_periods: 2}
sweep:
  parameters:
    start: [given, one_term_state]
""")
    backbone = tmp_path / "bb.yaml"
    backbone.write_text(BACKBONE_STUDY)
    out = tmp_path / "results"
    assert main(["run", str(study), str(backbone), "--out", str(out), "-q", "--workers", "1"]) == 0
    assert (out / "bb" / "plots" / "backbone.png").stat().st_size > 10_000
    table = load_case(out / "bb", 0)
    assert list(table.columns[:3]) == ["peak", "amplitude_hbm", "first_harmonic_hbm"] and len(table) == 12
    manifest = pd.read_parquet(out / "bistable" / "cases.parquet").set_index("start")
    assert (out / "bistable" / "plots" / "hbm_vs_time.png").stat().st_size > 10_000
    co = hbm.DuffingCoefficients(1.83562889, 2.574387696, 0.15, 0.6699)
    small, _, large = hbm.amplitudes(co, 2.2)
    assert manifest.loc["given", "amplitude_hbm1"] == pytest.approx(small, rel=1e-12)
    assert manifest.loc["one_term_state", "amplitude_hbm1"] == pytest.approx(large, rel=1e-12)
    assert (manifest["n_solutions_hbm1"] == 3).all() and manifest["stable_hbm"].all()
    assert (manifest["rel_diff_hbm"].abs() < 1e-4).all()  # settled to 1e-5 of the range only
    # the one-term error is small on the small branch and about 2 % on the large one
    assert abs(manifest.loc["given", "rel_diff_hbm1"]) < 1e-3
    assert 0.005 < abs(manifest.loc["one_term_state", "rel_diff_hbm1"]) < 0.05


def _dop853_amplitude(theta0: float, omega0: float, c=1.83562889, y=2.574387696, b=0.15, t0=0.6699, w=2.2):
    """Half peak-to-peak of x'' + b x' + c x + y x^3 = t0 cos(w t) after 200 periods from (theta0, omega0):
    the equation written out here and integrated by scipy's DOP853, independent of the kinds' code."""
    from scipy.integrate import solve_ivp

    period = 2 * np.pi / w
    sol = solve_ivp(lambda t, s: [s[1], t0 * np.cos(w * t) - b * s[1] - c * s[0] - y * s[0] ** 3],
                    (0.0, 200 * period), [theta0, omega0], method="DOP853", rtol=1e-11, atol=1e-12,
                    dense_output=True)
    x = sol.sol(np.linspace(198 * period, 200 * period, 8001))[0]
    return 0.5 * (x.max() - x.min())


def test_hbm_vs_time_branches_against_an_independent_dop853_integration():
    """The bistable case of the test above, each branch's amplitude against DOP853: from rest (the small
    branch) and from the large one-term root's state (its cubic in A^2 solved here with numpy.roots)."""
    text = """\
name: bistable
kind: hbm_vs_time
model: {inertia: 1.0, damping: 0.15, torque: {law: polynomial, a: 1.83562889, y: 2.574387696}}
forcing: {amplitude: 0.6699, frequency: 2.2}
harmonics: 9
integration: {rtol: 1.0e-9, atol: 1.0e-11, steps_per_period: 64, settle_tol: 1.0e-7, measure_periods: 2}
sweep:
  parameters:
    start: [given, one_term_state]
"""
    c, y, b, t0, w = 1.83562889, 2.574387696, 0.15, 0.6699, 2.2
    # ((c - w^2 + 3/4 y A^2)^2 + (b w)^2) A^2 = t0^2, a cubic in u = A^2
    d = c - w * w
    roots = np.roots([(0.75 * y) ** 2, 1.5 * y * d, d * d + (b * w) ** 2, -t0 * t0])
    u = np.sort(roots[np.abs(roots.imag) < 1e-12].real)
    large = np.sqrt(u[-1])
    phi = np.arctan2(b * w, d + 0.75 * y * large**2)
    expected = {"given": _dop853_amplitude(0.0, 0.0),
                "one_term_state": _dop853_amplitude(large * np.cos(phi), large * w * np.sin(phi))}
    assert expected["one_term_state"] > 2 * expected["given"]  # two distinct branches
    kind = get_kind("hbm_vs_time")
    for case in load_study_text(text).cases:
        s = kind.run_case(case).scalars
        assert s["amplitude_time"] == pytest.approx(expected[case.start], rel=1e-5)
        assert s["amplitude_hbm"] == pytest.approx(expected[case.start], rel=1e-5)
