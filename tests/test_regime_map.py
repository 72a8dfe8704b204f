"""The regime_map kind against forced_response (its reference), physics, and hostile study files.

Reference: forced_response at the same point, initial state and integration settings, one case
at a time. It advances the state with the compiled RK4 of ``fmu_src.model.compiled`` and its
exponent with the numpy variational RK4 of ``runner.analysis.lyapunov`` (Floquet when the case is
periodic, Benettin otherwise); the map uses the compiled tangent kernels for both. Same scheme,
different arithmetic (a cosine table, precomputed reciprocals), so:

- period, response word, settled_at_period: equal;
- stroboscopic point: to 1e-10 rad (rounding over ~46,000 steps of a contracting flow);
- exponent: to 1e-12 1/s absolute (measured <= 1e-15: on a periodic or non-chaotic orbit rounding
  does not grow; on a chaotic one it would, after ~60 periods, and only statistical agreement
  could be asked; this model shows no chaotic point at the thesis's settings);
- amplitude: the map's is the half peak-to-peak over the RK4 steps, forced_response's refines
  each extreme by a parabola; so the map's is not above it and below it by less than the
  sampling error of a peak, (2 pi / steps_per_period)^2 / 8 of the amplitude (3e-4 at 128 steps)
  plus that again for the higher harmonics: 1e-3 relative asked.

Physics: the two Floquet exponents of a periodic orbit sum to -B/I (Liouville), so the largest
is never below -B/(2I), and equals it when the multipliers are a complex pair (most period-1
orbits here): checked on every periodic lane.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

pytest.importorskip("numba")

from cjoint import load_case
from runner.cli import main
from runner.kinds import get_kind
from runner.study import StudyError, load_study, load_study_text
from runner.study.work import estimate

ROOT = Path(__file__).resolve().parent.parent
THESIS_MAP = ROOT / "studies" / "thesis" / "ch4_regime_map_T0_omega.yaml"
TAU1 = "model: {inertia: 1.0, damping: 0.0295, torque: {law: polynomial, a: 1.8356288902, y: 2.5743876963}}\n"
SETTINGS = ("integration: {steps_per_period: 128, transient_periods: 300, window_periods: 64, max_period: 16, "
            "lyapunov_periods: 40}\n")
MAP = ("name: rmap\nkind: regime_map\n" + TAU1 + "forcing: {amplitude: 5.5, frequency: 1.5}\n"
       "initial: {theta: [0.8, 1.8], omega: [0.0, 0.0]}\n"
       "grid:\n  x: {parameter: forcing.amplitude, start: 4.0, stop: 9.0, num: 2}\n"
       "  y: {parameter: forcing.frequency, start: 2.0, stop: 2.6, num: 2}\n" + SETTINGS +
       "points: {name: [at_grid, off_grid], x: [9.0, 6.7], y: [2.6, 1.5], initial: [1, 0]}\n")


def forced_response(a: float, w: float, th: float, om: float) -> dict:
    """The scalars of one forced_response case at the map's settings."""
    text = (f"name: one\nkind: forced_response\n{TAU1}forcing: {{amplitude: {float(a)!r}, frequency: {float(w)!r}}}\n"
            f"initial: {{theta: {float(th)!r}, omega: {float(om)!r}}}\n{SETTINGS}")
    return get_kind("forced_response").run_case(load_study_text(text).cases[0]).scalars


@pytest.fixture(scope="module")
def small_map():
    case = load_study_text(MAP).cases[0]
    result = get_kind("regime_map").run_case(case)
    return case, pd.DataFrame(result.trajectory.columns), result.scalars


def _same(map_values: dict, ref: dict, amplitude_rtol: float = 1e-3) -> None:
    assert map_values["response"] == ref["response"]
    mp, rp = map_values["period"], ref["period"]
    assert (np.isnan(mp) and rp is None) or mp == rp
    ms, rs = map_values["settled_at_period"], ref["settled_at_period"]
    assert (np.isnan(ms) and rs is None) or ms == rs
    assert abs(map_values["lyapunov_exponent"] - ref["lyapunov_exponent"]) <= 1e-12
    assert map_values["lyapunov_converged"] == ref["lyapunov_converged"]
    assert map_values["chaotic"] == ref["chaotic"]
    assert map_values["amplitude"] <= ref["amplitude"] + 1e-10
    assert map_values["amplitude"] >= ref["amplitude"] * (1 - amplitude_rtol)


def test_every_lane_reproduces_forced_response_at_its_point(small_map):
    _, table, _ = small_map
    methods = set()
    for _, row in table.iterrows():
        ref = forced_response(row["forcing.amplitude"], row["forcing.frequency"], row["theta0"], row["omega0"])
        _same(row, ref)
        assert abs(row["strobe_theta"] - ref["strobe_theta"]) <= 1e-10
        assert abs(row["strobe_omega"] - ref["strobe_omega"]) <= 1e-10
        assert row["lyapunov_method"] == ref["lyapunov_method"]
        methods.add(row["lyapunov_method"])
    assert methods == {"floquet", "benettin"}  # both exponent paths were compared, and several periods
    assert table["period"].nunique(dropna=True) >= 2 and table["period"].isna().any()


def test_named_points_are_lanes_like_the_grid_ones(small_map):
    _, table, s = small_map
    row = table[(table["forcing.amplitude"] == 9.0) & (table["forcing.frequency"] == 2.6) & (table["initial"] == 1)]
    assert len(row) == 1
    row = row.iloc[0]
    assert (s["at_grid_x"], s["at_grid_y"], s["at_grid_initial"]) == (9.0, 2.6, 1)
    for col in ("response", "lyapunov_exponent", "amplitude", "lyapunov_method"):
        assert s[f"at_grid_{col}"] == row[col]  # the same arithmetic per lane: bit for bit
    ref = forced_response(6.7, 1.5, 0.8, 0.0)
    _same({k.removeprefix("off_grid_"): v for k, v in s.items() if k.startswith("off_grid_")}, ref)


def test_largest_floquet_exponent_is_never_below_half_the_damping_rate(small_map):
    case, table, _ = small_map
    half = -case.model.damping / (2 * case.model.inertia)
    floquet = table[table["lyapunov_method"] == "floquet"]
    assert len(floquet) >= 3
    assert np.all(floquet["lyapunov_exponent"] >= half - 1e-6)
    # complex multipliers: exactly -B/2I up to the RK4 error (the period-1 lanes here have them)
    assert np.any(np.abs(floquet["lyapunov_exponent"] - half) <= 1e-5)


def test_thesis_map_points_reproduce_the_thesis_forced_response_studies():
    """The five marked Ch. 4 cases of the thesis map against the cases of ch4_fig4_8_10 and ch4_fig4_11_12."""
    study = load_study(THESIS_MAP, overrides={"grid.x.num": 2, "grid.y.num": 2})
    result = get_kind("regime_map").run_case(study.cases[0])
    s = result.scalars
    refs = {}
    for name in ("ch4_fig4_8_10_vary_T0", "ch4_fig4_11_12_vary_omega"):
        ref_study = load_study(ROOT / "studies" / "thesis" / f"{name}.yaml")
        for case in ref_study.cases:
            assert case.integration.model_dump(exclude={"samples_per_period"}) == \
                study.cases[0].integration.model_dump(exclude={"samples_per_period"})
            scalars = get_kind("forced_response").run_case(case).scalars
            refs[(case.forcing.amplitude, case.forcing.frequency, case.initial.theta)] = scalars
    initial = study.cases[0].initial.theta
    for name in study.cases[0].point_names():
        key = (s[f"{name}_x"], s[f"{name}_y"], initial[s[f"{name}_initial"]])
        _same({k.removeprefix(f"{name}_"): v for k, v in s.items() if k.startswith(f"{name}_")}, refs[key])
    assert len(refs) == 5


def test_cli_run_writes_the_table_manifest_and_figure(tmp_path):
    study = tmp_path / "rmap.yaml"
    study.write_text(MAP.replace("lyapunov_periods: 40", "lyapunov_periods: 20"))
    assert main(["run", str(study), "--out", str(tmp_path / "out"), "-q"]) == 0
    folder = tmp_path / "out" / "rmap"
    table = load_case(folder, 0)
    assert len(table) == 2 * 2 * 2
    assert {"forcing.amplitude", "forcing.frequency", "period", "lyapunov_exponent", "chaotic", "amplitude"} <= set(
        table.columns)
    manifest = pd.read_parquet(folder / "cases.parquet")
    assert manifest["share_periodic"].iloc[0] == pytest.approx(table["period"].notna().mean())
    assert manifest["at_grid_response"].iloc[0] in set(table["response"])
    png = folder / "plots" / "regime_map_case-0000.png"
    assert png.stat().st_size > 10_000
    assert not (folder / "plot_error.json").exists()


def test_work_estimate_counts_every_lane_and_the_thesis_map_fits_the_default_cap():
    case = load_study_text(MAP).cases[0]
    lanes = 2 * 2 * 2 + 2
    assert estimate(case).steps == lanes * (300 + 64 + max(2 * 40, 3 * 16)) * 128
    load_study(THESIS_MAP)  # validates under the default limits


# --------------------------------------------------------------------------- hostile and invalid files

def _problems(text: str) -> str:
    with pytest.raises(StudyError) as info:
        load_study_text(text)
    return str(info.value)


@pytest.mark.parametrize("old, new, words", [
    ("parameter: forcing.amplitude", "parameter: forcing.amplitud", ["names no parameter", "forcing.amplitude"]),
    ("parameter: forcing.amplitude", "parameter: model.torque.law", ["is not a number"]),
    ("parameter: forcing.amplitude", "parameter: integration.steps_per_period", ["model.* or forcing.*"]),
    ("parameter: forcing.amplitude", "parameter: forcing.frequency", ["both vary"]),
    ("parameter: forcing.amplitude", "parameter: 'forcing..x'", ["not a dotted parameter path"]),
    ("start: 4.0, stop: 9.0", "start: abc, stop: 9.0", ["grid.x"]),
    ("start: 4.0, stop: 9.0", "start: [1, 2], stop: 9.0", ["start"]),
    ("start: 4.0, stop: 9.0", "start: .nan, stop: 9.0", ["start"]),
    ("start: 2.0, stop: 2.6", "start: 0.0, stop: 2.6", ["forcing.frequency must be > 0"]),
    ("start: 2.0, stop: 2.6", "start: 2 kg, stop: 2.6", ["grid.y"]),
    ("num: 2}\n  y", "num: 1001}\n  y", ["less than or equal to 1000"]),
    ("num: 2}\n  y", "num: 1}\n  y", ["greater than or equal to 2"]),
    ("theta: [0.8, 1.8]", "theta: [0.8, 1.8, 2.0]", ["one omega per theta"]),
    ("initial: [1, 0]", "initial: [2, 0]", ["initial index 2"]),
    ("x: [9.0, 6.7]", "x: [9.0]", ["points.x has 1 values"]),
    ("name: [at_grid, off_grid]", "name: [at_grid, at_grid]", ["repeats"]),
    ("x: [9.0, 6.7]", "x: [9.0, -1 rad]", ["point 'off_grid'"]),
])
def test_invalid_grids_give_clear_errors(old, new, words):
    assert old in MAP
    message = _problems(MAP.replace(old, new))
    for word in words:
        assert word in message, message
    assert "Traceback" not in message


def test_damping_range_through_zero_is_refused_by_the_model_constraint():
    text = MAP.replace("parameter: forcing.amplitude, start: 4.0, stop: 9.0",
                       "parameter: model.damping, start: -0.01, stop: 0.05")
    assert "greater than or equal to 0" in _problems(text)


def test_too_large_a_grid_is_refused_by_the_work_cap_naming_the_grid():
    text = MAP.replace("num: 2}\n  y", "num: 1000}\n  y").replace("num: 2}\nintegration", "num: 1000}\nintegration")
    message = _problems(text)
    assert "integration steps, more than the limit" in message and "grid.x.num" in message


def test_cjoint_validate_reports_a_bad_path_with_exit_2(tmp_path, capsys):
    study = tmp_path / "bad.yaml"
    study.write_text(MAP.replace("parameter: forcing.amplitude", "parameter: forcing.amplitud"))
    assert main(["validate", str(study)]) == 2
    err = capsys.readouterr().err
    assert "forcing.amplitude" in err and "Traceback" not in err


def test_units_on_an_axis_are_converted_to_si():
    text = MAP.replace("start: 2.0, stop: 2.6", "start: 2.0 rad/s, stop: 156 rad/min")
    xs, ys = load_study_text(text).cases[0].axes()
    assert ys == pytest.approx([2.0, 2.6])


def test_a_failed_point_claim_is_explained_from_that_points_own_numbers():
    from runner.reference.qualitative import found_in_data

    row = {"max_period": 16, "transient_periods": 300, "fig4_12_response": "period-3", "fig4_12_period": 3.0,
           "fig4_12_settled_at_period": 277.0, "fig4_12_lyapunov_exponent": -0.01475,
           "fig4_12_lyapunov_converged": True, "fig4_8_period": 1.0}
    reason = found_in_data("chaos", "period-3", row, "fig4_12_response")
    assert "repeat with period 3 after 277 forcing periods" in reason
    assert "-0.0147 1/s (converged)" in reason and "no period up to" not in reason


def test_escaping_lanes_are_marked_and_a_model_parameter_axis_works():
    """A softening joint (y < 0) escapes over its barrier under strong forcing; weakly forced it stays on
    a period-1 orbit whose multipliers are a complex pair, so its exponent is -B/(2I) for each B of the axis."""
    text = ("name: esc\nkind: regime_map\n"
            "model: {inertia: 1.0, damping: 0.1, torque: {law: polynomial, a: 1.0, y: -1.0}}\n"
            "forcing: {amplitude: 0.1, frequency: 1.2}\n"
            "grid:\n  x: {parameter: forcing.amplitude, start: 0.05, stop: 2.0, num: 4}\n"
            "  y: {parameter: model.damping, start: 0.1, stop: 0.3, num: 2}\n"
            "integration: {steps_per_period: 64, transient_periods: 50, window_periods: 33, max_period: 8, "
            "lyapunov_periods: 20}\n")
    result = get_kind("regime_map").run_case(load_study_text(text).cases[0])
    table = pd.DataFrame(result.trajectory.columns)
    weak = table[table["forcing.amplitude"] == 0.05]
    strong = table[table["forcing.amplitude"] == 2.0]
    assert not weak["escaped"].any() and strong["escaped"].all()
    assert list(weak["response"]) == ["period-1", "period-1"]
    # to the RK4 error of the multipliers at 64 steps per period (measured 1.6e-6 relative)
    np.testing.assert_allclose(weak["lyapunov_exponent"], -weak["model.damping"] / 2, rtol=1e-5)
    assert strong["period"].isna().all() and strong["lyapunov_exponent"].isna().all()
    assert set(strong["response"]) == {"escaped"} and not strong["chaotic"].any()
    assert result.scalars["share_escaped"] == pytest.approx(table["escaped"].mean())


def test_a_chaotic_lane_agrees_with_forced_response_to_the_estimates_own_spread():
    """Ueda's x'' + 0.05 x' + x^3 = 7.5 cos t (chaotic, largest exponent ~0.1 1/s in the literature).

    Rounding differences between the two implementations grow at the exponent's rate, so after ~60
    periods the two runs are different trajectories on the same attractor: their finite-time
    exponents agree only to their statistical error, judged here by the estimates' own spreads."""
    model = "model: {inertia: 1.0, damping: 0.05, torque: {law: polynomial, a: 0.0, y: 1.0}}\n"
    settings = ("integration: {steps_per_period: 128, transient_periods: 200, window_periods: 64, max_period: 16, "
                "lyapunov_periods: 300}\n")
    ref = get_kind("forced_response").run_case(load_study_text(
        "name: u\nkind: forced_response\n" + model + "forcing: {amplitude: 7.5, frequency: 1.0}\n"
        "initial: {theta: 1.0, omega: 0.0}\n" + settings).cases[0]).scalars
    s = get_kind("regime_map").run_case(load_study_text(
        "name: m\nkind: regime_map\n" + model + "forcing: {amplitude: 7.5, frequency: 1.0}\n"
        "initial: {theta: [1.0], omega: [0.0]}\n"
        "grid:\n  x: {parameter: forcing.amplitude, start: 7.0, stop: 8.0, num: 2}\n"
        "  y: {parameter: forcing.frequency, start: 1.0, stop: 1.1, num: 2}\n" + settings +
        "points: {name: [ueda], x: [7.5], y: [1.0]}\n").cases[0]).scalars
    assert ref["response"] == s["ueda_response"] == "chaotic"
    assert s["ueda_lyapunov_method"] == ref["lyapunov_method"] == "benettin"
    assert ref["lyapunov_converged"] and s["ueda_lyapunov_converged"]
    tolerance = 3 * (ref["lyapunov_spread"] + s["ueda_lyapunov_spread"])  # measured: 0.002 against 0.024
    assert abs(s["ueda_lyapunov_exponent"] - ref["lyapunov_exponent"]) <= tolerance
    assert 0.05 < s["ueda_lyapunov_exponent"] < 0.2
