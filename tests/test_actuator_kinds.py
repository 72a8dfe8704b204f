"""Study kinds of issue 5 end to end through `cjoint run` (Parquet read back): torque_fit,
base_excitation, sea_dynamics, actuator_power, damping_identification.

References are independent of the code under test: exact derivatives of the prescribed
motion, the closed-form linear oscillator, the inversion of a cubic, the equations written out
here and integrated by scipy's DOP853 at rtol 1e-11 (the SEA's two forms, the free pendulum's
record for the identification, with a noise model of its own), and the cable law of model.md 2.2
written out here and fitted by numpy's least squares.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.integrate import trapezoid

from cjoint import load_case
from runner.analysis.cable_fit import THESIS_CASES
from runner.reference.claims_file import REFERENCE_DIR, load_claims
from runner.cli import main
from runner.kinds import study_adapter
from runner.study import StudyError, load_study_text

# Thesis Ch. 6 in SI (model.md 3): pendulum, motor, damping, Table 3.1 gravity, tau1 of Table 6.1.
I_P, I_M, B = 746.4011e-6, 0.554e-6, 22e-3
MASS, LENGTH, G = 0.05138, 93.2e-3, 9.81
A1, Y1 = 5.8949685, 19.5842465


def run_study(write_study, tmp_path, text: str, name: str) -> tuple[pd.DataFrame, Path]:
    out = tmp_path / "res"
    main(["run", str(write_study(text, f"{name}.yaml")), "--out", str(out), "-q", "--workers", "1"])
    folder = out / name
    return pd.read_parquet(folder / "cases.parquet"), folder


def case_frame(folder: Path, index: int = 0) -> pd.DataFrame:
    return load_case(folder, index)


# --------------------------------------------------------------------------- actuator_power

POWER = f"""\
name: power
kind: actuator_power
actuator:
  motor_inertia: {I_M}
  inertia: {I_P}
  damping: {B}
  torque: {{law: polynomial, a: {A1}, y: {Y1}}}
  gravity: {{mode: exact, mass: {MASS}, length: {LENGTH}, g: {G}}}
motion: {{amplitude: 0.45, frequency: 1.8}}
analysis: {{cycles: 2, settle_cycles: 1, samples_per_cycle: 2000}}
"""


@pytest.fixture(scope="module")
def power_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("power")
    path = tmp / "power.yaml"
    path.write_text(POWER)
    main(["run", str(path), "--out", str(tmp / "res"), "-q", "--workers", "1"])
    folder = tmp / "res" / "power"
    return pd.read_parquet(folder / "cases.parquet").iloc[0], case_frame(folder)


def test_pea_motor_torque_is_the_exact_inverse_dynamics(power_run):
    row, frame = power_run
    t = frame["time"].to_numpy()
    w = 1.8
    th, om, acc = 0.45 * np.sin(w * t), 0.45 * w * np.cos(w * t), -0.45 * w**2 * np.sin(w * t)
    exact = (I_P + I_M) * acc + B * om + A1 * th + Y1 * th**3 + MASS * G * LENGTH * np.sin(th)
    np.testing.assert_allclose(frame["pea_motor_torque"], exact, rtol=0, atol=1e-10 * np.max(np.abs(exact)))
    np.testing.assert_allclose(frame["pea_power"], exact * om, rtol=0, atol=1e-10 * np.max(np.abs(exact * om)))


def test_sea_series_satisfy_both_lines_of_eq_6_2(power_run):
    # The stored theta_m, omega_m and T_m obey the motor and pendulum equations; derivatives
    # of the stored series by central differences (4th order) are accurate to ~1e-9 here.
    row, frame = power_run
    t = frame["time"].to_numpy()
    h = t[1] - t[0]
    thp, omp = frame["theta_p"].to_numpy(), frame["omega_p"].to_numpy()
    thm, omm = frame["sea_theta_m"].to_numpy(), frame["sea_omega_m"].to_numpy()
    e, de = thm - thp, omm - omp
    tau = A1 * e + Y1 * e**3
    accp = -0.45 * 1.8**2 * np.sin(1.8 * t)
    pendulum = I_P * accp + MASS * G * LENGTH * np.sin(thp) - tau - B * de
    scale = np.max(np.abs(I_P * accp))
    window = t >= row["sea_window_start"]
    assert np.max(np.abs(pendulum[window])) < 1e-8 * scale
    accm = (-omm[4:] + 8 * omm[3:-1] - 8 * omm[1:-3] + omm[:-4]) / (12 * h)
    motor = I_M * accm + B * de[2:-2] + tau[2:-2] - frame["sea_motor_torque"].to_numpy()[2:-2]
    assert np.max(np.abs(motor[window[2:-2]])) < 1e-6 * np.max(np.abs(frame["sea_motor_torque"]))


def test_energy_balance_over_whole_cycles_from_stored_series(power_run):
    # Independent of the kind's own statistics: trapezoid integrals of the stored series.
    row, frame = power_run
    t = frame["time"].to_numpy()
    window = t >= row["sea_window_start"] - 1e-12
    tw = t[window]
    for prefix, rel_speed in (("pea", frame["omega_p"]), ("sea", frame["sea_omega_m"] - frame["omega_p"])):
        net = trapezoid(frame[f"{prefix}_power"].to_numpy()[window], tw)
        dissipated = trapezoid(B * rel_speed.to_numpy()[window] ** 2, tw)
        assert net == pytest.approx(dissipated, rel=1e-6), prefix
        assert row[f"{prefix}_energy_balance_rel"] < 1e-6
        assert row[f"{prefix}_net_work"] * row["analysis.cycles"] == pytest.approx(net, rel=1e-9)
    # PEA: net work per cycle is the damping loss pi B A^2 W exactly.
    assert row["pea_net_work"] == pytest.approx(np.pi * B * 0.45**2 * 1.8, rel=1e-9)


def test_peak_powers_against_independent_estimates(power_run):
    # PEA: max |T_exact * omega|. SEA: the motor follows the pendulum within 3.3e-3 rad, so
    # T_m ~ (I_p + I_m) thp'' + G(thp) (the joint carries the pendulum's load) within a few %.
    row, frame = power_run
    t = np.linspace(0, 2 * np.pi / 1.8, 20001)
    th, om, acc = 0.45 * np.sin(1.8 * t), 0.81 * np.cos(1.8 * t), -1.458 * np.sin(1.8 * t)
    gravity = MASS * G * LENGTH * np.sin(th)
    pea = np.max(np.abs(((I_P + I_M) * acc + B * om + A1 * th + Y1 * th**3 + gravity) * om))
    sea = np.max(np.abs(((I_P + I_M) * acc + gravity) * om))
    # the kind samples 2000 points per cycle: a sampled maximum is low by <~ (2 pi / 2000)^2 / 2 = 5e-6
    assert row["pea_peak_power"] == pytest.approx(pea, rel=1e-5)
    assert row["sea_peak_power"] == pytest.approx(sea, rel=0.05)
    assert row["sea_max_abs_error"] < 0.01


def test_undamped_sea_inverts_and_non_invertible_law_fails_clearly(write_study, tmp_path):
    text = POWER.replace(f"damping: {B}", "damping: 0") + """\
sweep:
  mode: zip
  parameters:
    actuator.torque.a: [5.8949685, 0.05]
    actuator.torque.y: [19.5842465, -5.0]
"""
    manifest, folder = run_study(write_study, tmp_path, text.replace("name: power", "name: power_b0"), "power_b0")
    ok, bad = manifest.iloc[0], manifest.iloc[1]
    assert ok["status"] == "ok" and ok["pea_net_work"] == pytest.approx(0.0, abs=1e-12)
    assert bad["status"] == "failed"
    assert "ModelParameterError" in bad["error"] and "does not reach" in bad["error"]  # peak tau 1.9e-3 N*m
    frame = case_frame(folder)
    # B = 0: the pendulum line is algebraic, tau(e) = I_p thp'' + G(thp), at every sample
    e = frame["sea_error"].to_numpy()
    t = frame["time"].to_numpy()
    rhs = I_P * (-0.45 * 1.8**2 * np.sin(1.8 * t)) + MASS * G * LENGTH * np.sin(frame["theta_p"].to_numpy())
    np.testing.assert_allclose(A1 * e + Y1 * e**3, rhs, rtol=0, atol=1e-13)


def test_thesis_power_claims_are_recorded_in_the_reference_data():
    claims = {c.id: c for c in load_claims(REFERENCE_DIR / "thesis_ch6_4_power_table6_1.yaml").claims}
    trend = claims["pea_peak_power_rises_as_stiffness_softens"]
    assert (trend.type, trend.quantity, trend.along, trend.expected) == ("trend", "pea_peak_power", "actuator.torque.y",
                                                                         "decreasing")
    assert "peak power increases as stiffness softens" in trend.quote
    order = claims["pea_needs_more_peak_power_than_sea_tau1"]
    assert (order.greater, order.smaller) == ("pea_peak_power", "sea_peak_power")


# --------------------------------------------------------------------------- torque_fit

FIT = """\
name: fit
kind: torque_fit
torque: {law: cable, N: 1, k: 2.8 N/mm, F0: 20 N}
fit: {half_range: 0.9 rad, points: 1001}
published: {a: 1373.4157 N*mm/rad, y: 1926.1543 N*mm/rad^3}
sweep:
  parameters:
    torque.F0: [20, 150]
"""


def test_torque_fit_reports_r2_and_turns_from_hardening_to_softening(write_study, tmp_path):
    manifest, folder = run_study(write_study, tmp_path, FIT, "fit")
    low, high = manifest.iloc[0], manifest.iloc[1]
    assert (low["behaviour"], high["behaviour"]) == ("hardening", "softening")  # thesis Fig. 3.7B
    assert low["fit_y"] > 0 > high["fit_y"]
    assert 20 < low["F0_sign_change"] < 150 and low["F0_sign_change"] == pytest.approx(high["F0_sign_change"])
    for _, row in manifest.iterrows():
        frame = case_frame(folder, int(row["case"]))
        tau, fit = frame["torque"].to_numpy(), frame["fit_torque"].to_numpy()
        r2 = 1 - np.sum((tau - fit) ** 2) / np.sum((tau - tau.mean()) ** 2)
        assert row["r2"] == pytest.approx(r2, rel=1e-12) and 0.99 < r2 < 1
        d = frame["delta"].to_numpy()
        np.testing.assert_allclose(fit, row["fit_a"] * d + row["fit_y"] * d**3, rtol=0, atol=1e-13)
        # stiffness column is d tau / d delta (against a 2nd-order difference of the torque column)
        np.testing.assert_allclose(frame["stiffness"][1:-1], np.gradient(tau, d)[1:-1], rtol=1e-4)
    assert low["a_rel_diff"] == pytest.approx((low["fit_a"] - 1.3734157) / 1.3734157, rel=1e-12)
    # the law of model.md 2.2 written out here, fitted by numpy's least squares on the study's 1001 points
    d = np.linspace(-0.9, 0.9, 1001)
    for row in (low, high):
        tau = cable_torque(d, N=1, k=2800.0, F0=float(row["torque.F0"]))
        (a, y), *_ = np.linalg.lstsq(np.column_stack([d, d**3]), tau, rcond=None)
        assert row["fit_a"] == pytest.approx(a, rel=1e-7) and row["fit_y"] == pytest.approx(y, rel=1e-6)
    # T = N^2 k dl J1 + N F0 J1 is affine in F0, and so is the fitted cubic: its zero from the two fits
    f_lo, f_hi = float(low["torque.F0"]), float(high["torque.F0"])
    zero = f_lo - low["fit_y"] * (f_hi - f_lo) / (high["fit_y"] - low["fit_y"])
    assert low["F0_sign_change"] == pytest.approx(zero, rel=1e-6)


def cable_torque(theta: np.ndarray, N: int, k: float, F0: float, l3: float = 0.030, lam: float = 0.45,
                 lam1: float = 0.267) -> np.ndarray:
    """One cable branch's torque T = N^2 k (l - l(0)) l' + N F0 l' [N m] from the geometry of model.md 2.2
    (SI lengths), l' by a 4th-order central difference of l (step 1e-4 rad: error ~1e-13 relative)."""
    l1, R = lam * l3, lam1 * l3
    a = 4 * R

    def length(th):
        l2sq = l1**2 + l3**2 - 2 * l1 * l3 * np.cos(th)
        s = l1 * np.sin(th)
        lm, lp = np.sqrt(4 * l2sq - 4 * a * s + a * a), np.sqrt(4 * l2sq + 4 * a * s + a * a)
        beta = np.arccos((a - 2 * s) / lm) - np.arccos(a / lm) + np.pi / 2
        gamma = np.arccos((a + 2 * s) / lp) - np.arccos(a / lp) + np.pi / 2
        return a * (beta + gamma) / 2 + np.sqrt(l2sq - a * s) + np.sqrt(l2sq + a * s)

    h = 1e-4
    slope = (length(theta - 2 * h) - 8 * length(theta - h) + 8 * length(theta + h) - length(theta + 2 * h)) / (12 * h)
    return N**2 * k * (length(theta) - length(0.0)) * slope + N * F0 * slope


def test_fit_at_the_sign_change_pretension_has_no_cubic(write_study, tmp_path):
    manifest, _ = run_study(write_study, tmp_path, FIT, "fit")
    f0 = manifest.iloc[0]["F0_sign_change"]
    text = FIT.replace("torque.F0: [20, 150]", f"torque.F0: [{float(f0)!r}]").replace("name: fit", "name: fit0")
    at_zero, _ = run_study(write_study, tmp_path, text, "fit0")
    assert abs(at_zero.iloc[0]["fit_y"]) < 1e-9 * manifest.iloc[0]["fit_y"]


@pytest.mark.parametrize("claims_file, table", [("thesis_table4_2_torque_fit.yaml", "Table 4.2"),
                                                ("thesis_table6_1_torque_fit.yaml", "Table 6.1")])
def test_table_claims_hold_the_published_a_and_y(claims_file, table):
    claims = {(c.quantity, c.where.get("torque.F0")): c for c in load_claims(REFERENCE_DIR / claims_file).claims}
    cases = [c for c in THESIS_CASES if c.source.startswith(table)]
    assert cases
    for case in cases:
        assert claims[("fit_a", case.F0)].value == pytest.approx(case.a, rel=1e-12)
        assert claims[("fit_y", case.F0)].value == pytest.approx(case.y, rel=1e-12, abs=1e-12)


# --------------------------------------------------------------------------- base_excitation

def test_base_excitation_matches_closed_form_linear_response(write_study, tmp_path):
    # Linear joint, no gravity: d = thp - thb obeys I d'' + B d' + a d = I X w^2 sin(w t),
    # d(0) = 0, d'(0) = -X w. Closed form: particular + damped homogeneous solution.
    I, Bd, a, X, w = 1.0, 0.4, 9.0, 3.0, 0.3
    text = f"""\
name: base
kind: base_excitation
model: {{inertia: {I}, damping: {Bd}, torque: {{law: polynomial, a: {a}, y: 0}}, gravity: {{mode: "off"}}}}
base: {{amplitude: {X}, frequency: {w}}}
simulation: {{t_end: 30, dt: 0.01, rtol: 1.0e-11, atol: 1.0e-13}}
"""
    manifest, folder = run_study(write_study, tmp_path, text, "base")
    frame = case_frame(folder)
    t = frame["time"].to_numpy()
    amp = I * X * w**2 / (a - I * w**2 + 1j * Bd * w)  # d_p = Im(amp e^{iwt})
    dp0, dp1 = np.imag(amp), np.imag(1j * w * amp)
    sigma, wd = Bd / (2 * I), np.sqrt(a / I - (Bd / (2 * I)) ** 2)
    c1 = -dp0
    c2 = (-X * w - dp1 + sigma * c1) / wd
    exact = np.imag(amp * np.exp(1j * w * t)) + np.exp(-sigma * t) * (c1 * np.cos(wd * t) + c2 * np.sin(wd * t))
    np.testing.assert_allclose(frame["theta_rel"], exact, rtol=0, atol=1e-8)
    np.testing.assert_allclose(frame["theta_base"], X * np.sin(w * t), rtol=0, atol=1e-14)
    np.testing.assert_allclose(frame["theta"], frame["theta_base"] + frame["theta_rel"], rtol=0, atol=1e-14)
    row = manifest.iloc[0]
    assert row["theta_rel_max_first_period"] > row["theta_rel_max_last_period"]


# --------------------------------------------------------------------------- sea_dynamics

SEA = """\
name: {name}
kind: sea_dynamics
form: {form}
actuator:
  motor_inertia: 0.554
  inertia: 746.4011
  damping: 22.0
  torque: {{law: polynomial, a: 1373.4157, y: 1926.1543}}
  gravity: {{mode: "off"}}
motor_torque: {{type: {drive}, amplitude: 2000.0, frequency: 1.8}}
initial: {{error: 0.01, error_rate: 0.0}}
simulation: {{t_end: 1.5, dt: 0.005, rtol: 1.0e-11, atol: 1.0e-13}}
"""


def test_two_inertia_error_obeys_the_error_equation(write_study, tmp_path):
    fields = dict(drive="harmonic")
    _, two = run_study(write_study, tmp_path, SEA.format(name="two", form="two_inertia", **fields), "two")
    _, err = run_study(write_study, tmp_path, SEA.format(name="err", form="error_equation", **fields), "err")
    a, b = case_frame(two), case_frame(err)
    np.testing.assert_allclose(a["error"], b["error"], rtol=0, atol=1e-8)
    np.testing.assert_allclose(a["error_rate"], b["error_rate"], rtol=0, atol=1e-5 * np.max(np.abs(b["error_rate"])))
    # both against Eq. 6.2 written out here (motor and pendulum lines, e = theta_m - theta_p) and DOP853
    from scipy.integrate import solve_ivp

    im, ip, bd, k1, k3, tm, w = 0.554, 746.4011, 22.0, 1373.4157, 1926.1543, 2000.0, 1.8

    def rhs(t, s):
        thp, omp, thm, omm = s
        e, de = thm - thp, omm - omp
        tau = k1 * e + k3 * e**3 + bd * de
        return [omp, tau / ip, omm, (tm * np.cos(w * t) - tau) / im]

    t = b["time"].to_numpy()
    sol = solve_ivp(rhs, (0.0, t[-1]), [0.0, 0.0, 0.01, 0.0], method="DOP853", rtol=1e-11, atol=1e-13, t_eval=t)
    error, rate = sol.y[2] - sol.y[0], sol.y[3] - sol.y[1]
    for frame in (a, b):
        np.testing.assert_allclose(frame["error"], error, rtol=0, atol=1e-8)
        np.testing.assert_allclose(frame["error_rate"], rate, rtol=0, atol=1e-5 * np.max(np.abs(rate)))


def test_constant_motor_torque_settles_at_the_static_error(write_study, tmp_path):
    manifest, _ = run_study(write_study, tmp_path, SEA.format(name="const", form="error_equation", drive="constant"),
                            "const")
    row = manifest.iloc[0]
    # (I_m + I_p) tau(e) = I_p T_m: the real root of 1926.1543 e^3 + 1373.4157 e - T
    target = 2000.0 * 746.4011 / (746.4011 + 0.554)
    roots = np.roots([1926.1543, 0.0, 1373.4157, -target])
    static = float(roots[np.abs(roots.imag) < 1e-12].real[0])
    assert row["error_static"] == pytest.approx(static, rel=1e-12)
    assert row["error_final"] == pytest.approx(static, rel=1e-8)


def test_linear_frequency_response_is_the_exact_linear_amplitude(write_study, tmp_path):
    text = SEA.format(name="fr", form="error_equation", drive="harmonic").replace(
        "y: 1926.1543", "y: 0.0") + \
        "analysis: frequency_response\n" \
        "frequency_response: {start: 10, stop: 100, num: 91, integrate: true, integrate_points: 4}\n"
    manifest, folder = run_study(write_study, tmp_path, text, "fr")
    frame = case_frame(folder)
    im, ip = 0.554, 746.4011
    i_eff, force = im * ip / (im + ip), 2000.0 * ip / (im + ip)
    w = frame["forcing_frequency"].to_numpy()
    exact = force / np.sqrt((1373.4157 - i_eff * w**2) ** 2 + (22.0 * w) ** 2)
    np.testing.assert_allclose(frame["amplitude_1"], exact, rtol=1e-10)
    swept = frame["amplitude_sweep_up"].to_numpy()
    on = np.isfinite(swept)
    assert on.sum() == 4
    np.testing.assert_allclose(swept[on], exact[on], rtol=2e-3)  # RK4, 48 steps per period
    assert not manifest.iloc[0]["has_jump"]


def test_error_equation_with_gravity_is_a_study_error():
    text = SEA.format(name="g", form="error_equation", drive="zero").replace(
        'gravity: {mode: "off"}', "gravity: {mode: exact, mass: 0.05, length: 0.09}")
    with pytest.raises(StudyError, match="neglects gravity"):
        load_study_text(text)


# --------------------------------------------------------------------------- damping_identification

I_ID, B_ID, A_ID, Y_ID = 748.199e-6, 22e-3, 6.6000619, 51.3427229
MGL_ID = 0.05138 * 9.81 * 93.2e-3


def free_record(t: np.ndarray, theta0: float, rng: np.random.Generator) -> np.ndarray:
    """The free pendulum I th'' + B th' + a th + y th^3 + m g l sin th = 0 from rest, written out here and integrated
    by DOP853, read by a sensor with Gaussian noise (1e-3 rad) and a 2e-4 rad quantiser: not the fit's own model."""
    from scipy.integrate import solve_ivp

    def rhs(_, s):
        return [s[1], -(B_ID * s[1] + A_ID * s[0] + Y_ID * s[0] ** 3 + MGL_ID * np.sin(s[0])) / I_ID]

    clean = solve_ivp(rhs, (t[0], t[-1]), [theta0, 0.0], method="DOP853", rtol=1e-11, atol=1e-13, t_eval=t).y[0]
    return np.round((clean + 1e-3 * rng.standard_normal(t.size)) / 2e-4) * 2e-4


def test_identification_recovers_b_a_y_within_its_intervals_read_only(write_study, tmp_path):
    t = np.linspace(0.0, 0.5, 801)
    noisy = free_record(t, 0.3, np.random.default_rng(7))
    data = tmp_path / "record.csv"
    rows = "".join(f"{float(a) * 1e3!r},{float(b)!r}\n" for a, b in zip(t, noisy))
    data.write_text("# synthetic\ntime [ms],theta [rad]\n" + rows)
    os.chmod(data, 0o444)  # the kind must only read its input
    before = (hashlib.sha256(data.read_bytes()).hexdigest(), data.stat().st_mtime_ns)
    text = f"""\
name: ident
kind: damping_identification
data: {data}
model:
  inertia: {I_ID}
  torque: {{law: polynomial, a: {1.3 * A_ID}, y: {0.5 * Y_ID}}}
  gravity: {{mode: exact, mass: 0.05138, length: 0.0932}}
fit: {{parameters: B_a_y}}
"""
    manifest, folder = run_study(write_study, tmp_path, text, "ident")
    row = manifest.iloc[0]
    assert row["status"] == "ok", row["error"]
    for name, true in (("B", B_ID), ("a", A_ID), ("y", Y_ID), ("theta0", 0.3)):
        assert row[f"{name}_ci_low"] < true < row[f"{name}_ci_high"], name
    assert row["residual_std"] == pytest.approx(1e-3, rel=0.15)
    frame = case_frame(folder)
    np.testing.assert_allclose(frame["time"], t, rtol=0, atol=1e-12)  # ms converted to s
    assert (hashlib.sha256(data.read_bytes()).hexdigest(), data.stat().st_mtime_ns) == before
    assert row["data_sha256"] == before[0]
    assert list((folder / "plots").glob("*.png"))


def test_identification_data_path_is_resolved_against_the_study_folder(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "rec.csv").write_text("time,theta\n0,0.1\n1,0.0\n2,-0.1\n")  # 3 rows: the fewest a record may have
    raw = {"name": "x", "kind": "damping_identification", "data": "rec.csv",
           "model": {"inertia": 1.0, "torque": {"law": "polynomial", "a": 1.0}}}
    spec = study_adapter().validate_python(raw, context={"study_dir": str(tmp_path / "sub")})
    assert Path(spec.data) == (tmp_path / "sub" / "rec.csv").resolve()
    with pytest.raises(Exception, match="does not exist"):
        study_adapter().validate_python(dict(raw, data="missing.csv"), context={"study_dir": str(tmp_path)})


def test_sea_error_extremes_at_2_ms_output_against_an_independent_dense_dop853():
    """Eq. 6.6 written out here and integrated by scipy's DOP853 with dense output: the start overshoot's
    peak located by a bounded scalar search on the dense solution (not from the stored samples); the
    refined error_max and error_min within 1e-5 of it."""
    from scipy.integrate import solve_ivp
    from scipy.optimize import minimize_scalar

    from runner.kinds import get_kind
    from runner.study import load_study_text

    text = SEA.format(name="peak", form="error_equation", drive="harmonic").replace("dt: 0.005", "dt: 0.002")
    case = load_study_text(text).cases[0]
    res = get_kind("sea_dynamics").run_case(case)
    im, ip, b, a, y, tm, w = 0.554, 746.4011, 22.0, 1373.4157, 1926.1543, 2000.0, 1.8

    def rhs(t, s):
        e, ed = s
        return [ed, (ip * tm * np.cos(w * t) - b * (im + ip) * ed - (im + ip) * (a * e + y * e**3)) / (im * ip)]

    sol = solve_ivp(rhs, (0.0, 1.5), [0.01, 0.0], method="DOP853", rtol=1e-12, atol=1e-14, dense_output=True)
    for sign, name in ((1.0, "error_max"), (-1.0, "error_min")):
        fine = np.linspace(0.0, 1.5, 150001)
        k = int(np.argmax(sign * sol.sol(fine)[0]))
        lo, hi = fine[max(k - 1, 0)], fine[min(k + 1, fine.size - 1)]
        best = minimize_scalar(lambda t: -sign * sol.sol(t)[0], bounds=(lo, hi), method="bounded",
                               options={"xatol": 1e-12})
        exact = float(sol.sol(best.x)[0]) if lo < best.x < hi else float(sol.sol(fine[k])[0])
        sampled = float(sign * np.max(sign * res.trajectory.columns["error"]))
        assert abs(res.scalars[name] - exact) <= 1e-5 * abs(exact), name
        assert sign * res.scalars[name] >= sign * sampled  # never less extreme than the largest sample
