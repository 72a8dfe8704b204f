"""The compiled tangent kernels (fmu_src.model.compiled_tangent) against independent references.

- Jacobian of the equation of motion: central differences of the model's own ``rhs``;
  Jacobian of the RK4 map (the monodromy matrix): fourth-order central differences of the
  compiled state flow. Both to 1e-8 of the matrix norm, for each law x gravity mode.
- Monodromy: the numpy variational RK4 of runner.analysis.forced.variational (the same scheme, so to
  rounding) and scipy DOP853 at rtol 1e-12 of the variational system written here from the
  model's torque.stiffness (RK4 at 2048 steps per period, 16384 for the stiffer cable joint).
- Liouville: det X(T) = exp(-B T / I) exactly for the flow (trace of the Jacobian is -B/I);
  RK4 approaches it at fourth order.
- Largest Lyapunov exponent: the numpy Benettin estimate of runner.analysis.lyapunov, step for
  step while rounding differences are still small (chaotic trajectories decorrelate after
  ~60 periods); Ueda's x'' + 0.05 x' + x^3 = 7.5 cos t against the literature (~0.1 1/s) and
  the thesis's tau1 joint at T0 = 26, w = 1.0 positive (in this model tau1's Ch. 4 cases at
  T0 = 9, w = 1.5 and T0 = 5.5, w = 1.85 settle on periodic orbits, as forced_response finds);
  on the period-1 orbit at T0 = 5.5, w = 2.1 (Fig. 4.11) the exponent is below zero and
  equals the Floquet value.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

pytest.importorskip("numba")

from fmu_src.model import (
    CableTorque,
    Gravity,
    Harmonic,
    PendulumJoint,
    PolynomialTorque,
    compiled,
    rk4_step,
)
from fmu_src.model import compiled_tangent as ct
from fmu_src.model import tangent_math as tm

TWO_PI = 2.0 * np.pi
GRAVITY = ("exact", "taylor", "off")
# law: (torque, inertia, damping, gravity mass and length, forcing amplitude and frequency, steps per period)
LAWS = {
    "polynomial": (PolynomialTorque(1.8356, 2.5744), 1.0, 0.1, (0.5, 0.4), 0.8, 1.2, 128),
    "cable": (CableTorque(3, 700.0, 20.0), 0.01, 0.002, (0.05, 0.2), 0.02, 1.2, 1024),
}
TH, OM = np.meshgrid([-0.6, 0.05, 0.5], [-0.4, 0.3], indexing="ij")
STATES = np.array([TH.ravel(), OM.ravel()])  # (2, 6): a grid of states, one case each


def joint(law: str, gravity: str) -> PendulumJoint:
    torque, inertia, damping, (m, length), amp, w, _ = LAWS[law]
    return PendulumJoint(inertia, damping, torque, Gravity(gravity, m, length), Harmonic(amp, w, 0.3, 0.01 * amp))


def tau1(amplitude: float, frequency: float) -> PendulumJoint:
    """Thesis Ch. 4 tau1, normalised Eq. 4.1, gravity ignored (studies/thesis/ch4_fig4_8_10_vary_T0.yaml)."""
    return PendulumJoint(1.0, 0.0295, PolynomialTorque(1.8356288902, 2.5743876963),
                         forcing=Harmonic(amplitude, frequency))


UEDA = PendulumJoint(1.0, 0.05, PolynomialTorque(0.0, 1.0), forcing=Harmonic(7.5, 1.0))
CASES = [(law, g) for law in LAWS for g in GRAVITY]


def stiffness(j: PendulumJoint, th: np.ndarray) -> np.ndarray:
    """tau'(th) + G'(th) from the model: its law's stiffness and the gravity torque's closed-form derivative."""
    g = {"exact": j.gravity.mgl * np.cos(th), "taylor": j.gravity.mgl * (1.0 - 0.5 * th**2), "off": 0.0 * th}
    return j.torque.stiffness(th) + g[j.gravity.mode]


@pytest.mark.parametrize("law, gravity", CASES)
def test_stage_jacobian_equals_central_differences_of_the_model_rhs(law, gravity):
    j = joint(law, gravity)
    w = j.forcing.frequency
    q = tm.coefficients(compiled.pack(j).params, compiled.pack(j).law)[0]
    tau = 0.7
    th, om = STATES
    dth, dom, k = tm.stage(0 if law == "polynomial" else 1, compiled.GRAVITY_CODES[gravity], q, th, om,
                           np.cos(tau), np.sin(tau))
    f = j.rhs(tau / w, STATES) / w  # the model in the forcing phase
    np.testing.assert_allclose(np.stack([dth, dom]), f, rtol=1e-13, atol=1e-13 * np.max(np.abs(f)))
    d = 1e-5
    fd = (j.rhs(tau / w, STATES + [[d], [0]]) - j.rhs(tau / w, STATES - [[d], [0]]))[1] / (2 * d * w)
    np.testing.assert_allclose(-k, fd, rtol=0, atol=1e-8 * np.max(np.abs(fd)))
    fd_om = (j.rhs(tau / w, STATES + [[0], [d]]) - j.rhs(tau / w, STATES - [[0], [d]]))[1] / (2 * d * w)
    np.testing.assert_allclose(-q[tm.Q_B], fd_om, rtol=1e-8)


def central_jacobian(j: PendulumJoint, y: np.ndarray, spp: int, periods: int = 1) -> np.ndarray:
    """d Phi / d y0 of the compiled state flow by fourth-order central differences (2, 2, n)."""
    out = np.empty((2, 2, y.shape[1]))
    for c in range(2):
        d = 1e-4 * max(1.0, float(np.max(np.abs(y[c]))))
        e = np.zeros((2, 1))
        e[c] = d
        flow = {s: ct.stroboscopic(j, y + s * e, periods, spp, threads=1).state for s in (-2, -1, 1, 2)}
        out[:, c] = (8.0 * (flow[1] - flow[-1]) - (flow[2] - flow[-2])) / (12.0 * d)
    return out


@pytest.mark.parametrize("law, gravity", CASES)
def test_monodromy_equals_central_differences_of_the_compiled_flow(law, gravity):
    j, spp = joint(law, gravity), LAWS[law][6]
    mono = ct.monodromy(j, STATES, 1, spp, threads=1)
    fd = central_jacobian(j, STATES, spp)
    scale = np.max(np.abs(fd), axis=(0, 1))
    assert np.all(np.abs(mono.matrix - fd) <= 1e-8 * scale)
    # the same arithmetic advances the state with or without the tangent
    np.testing.assert_array_equal(mono.state, ct.stroboscopic(j, STATES, 1, spp, threads=1).state)


def numpy_monodromy(j: PendulumJoint, y: np.ndarray, periods: int, spp: int) -> np.ndarray:
    """The runner's numpy variational RK4 (forced.variational.monodromy_rhs in the forcing phase), as matrix[r, c]."""
    from runner.analysis.forced.phase_integration import phase_time_rhs
    from runner.analysis.forced.variational import monodromy_rhs

    rhs = phase_time_rhs(monodromy_rhs(j), j.forcing.frequency)
    n = y.shape[1]
    z = np.concatenate([y, np.ones((1, n)), np.zeros((2, n)), np.ones((1, n))])
    h = TWO_PI / spp
    for i in range(periods * spp):
        z = rk4_step(rhs, i * h, z, h)
    return np.stack([z[2:4], z[4:6]], axis=1)  # columns X e1, X e2


@pytest.mark.parametrize("law, gravity", CASES)
def test_monodromy_equals_the_numpy_variational_rk4(law, gravity):
    j = joint(law, gravity)
    spp = 128 if law == "polynomial" else 256  # the numpy cable law is slow; accuracy is not the point here
    mono = ct.monodromy(j, STATES, 2, spp, threads=1)
    ref = numpy_monodromy(j, STATES, 2, spp)
    scale = np.max(np.abs(ref), axis=(0, 1))
    # the same scheme, so rounding only; but the numpy cable stiffness differences its complex-step slope
    # (CableGeometry.jacobian_derivative, ~1e-10 relative), which ~20 oscillations per period amplify
    tol = 1e-11 if law == "polynomial" else 1e-7
    assert np.all(np.abs(mono.matrix - ref) <= tol * scale)


def test_floquet_exponent_equals_the_numpy_one():
    from runner.analysis.lyapunov import floquet_exponent

    j = tau1(5.5, np.array([2.1, 2.1]))
    y0 = ct.stroboscopic(j, np.array([1.8, 0.0]), 300, 128, threads=1).state
    periods = np.array([1, 3])
    want = floquet_exponent(j, y0, periods, 128, kernels=False).exponent
    got = ct.floquet_exponent(j, ct.monodromy(j, y0, periods, 128, threads=1), periods)
    np.testing.assert_allclose(got, want, rtol=1e-9)


def dop853_monodromy(j: PendulumJoint, y: np.ndarray) -> np.ndarray:
    """X(T) of one case by DOP853 (rtol 1e-12) on the variational system built from the model."""
    w = float(j.forcing.frequency)
    b_i = float(j.damping) / float(j.inertia)

    def rhs(t, z):
        th, om, x11, x21, x12, x22 = z
        k = float(stiffness(j, np.array(th))) / float(j.inertia)
        acc = j.rhs(t, np.array([th, om]))[1]
        return [om, acc, x21, -k * x11 - b_i * x21, x22, -k * x12 - b_i * x22]

    sol = solve_ivp(rhs, (0.0, TWO_PI / w), [y[0], y[1], 1.0, 0.0, 0.0, 1.0], method="DOP853", rtol=1e-12,
                    atol=1e-14)
    assert sol.success
    x = sol.y[2:, -1]
    return np.array([[x[0], x[2]], [x[1], x[3]]])


@pytest.mark.parametrize("law, gravity", [("polynomial", "exact"), ("polynomial", "taylor"), ("cable", "exact"),
                                          ("cable", "off")])
def test_monodromy_equals_dop853_of_the_variational_system(law, gravity):
    j = joint(law, gravity)
    y = STATES[:, [0, 4]]
    # RK4's error ~ (h w_n)^4 per unit phase: the cable joint oscillates ~20 times per forcing period
    mono = ct.monodromy(j, y, 1, 2048 if law == "polynomial" else 16384, threads=1)
    for c in range(y.shape[1]):
        ref = dop853_monodromy(j, y[:, c])
        assert np.max(np.abs(mono.matrix[..., c] - ref)) <= 1e-8 * np.max(np.abs(ref))


@pytest.mark.parametrize("law, gravity", CASES)
def test_liouville_determinant_at_fourth_order(law, gravity):
    # steps where the error is past its coarse-step sign change and above rounding (the determinant cancels
    # products ~1e3 times larger, so rounding floors it near 1e-9 at many thousand steps)
    spp = {"polynomial": 512, "cable": 1024}[law]
    j = joint(law, gravity)
    exact = np.exp(-float(j.damping) / float(j.inertia) * TWO_PI / float(j.forcing.frequency))
    err = [np.abs(np.linalg.det(np.moveaxis(ct.monodromy(j, STATES, 1, n, threads=1).matrix, -1, 0)) / exact - 1)
           for n in (spp, 2 * spp)]
    assert np.all(err[1] < 1e-6)
    assert np.all(err[0] / err[1] > 8.0)  # halving the step cuts the error ~16x


def test_lyapunov_equals_numpy_benettin_step_for_step():
    """Ueda, tau1 chaotic (T0 = 26, w = 1) and periodic (T0 = 9, w = 1.5), batched, 20 periods from their
    attractors: rounding differences grow ~exp(0.1 t), from 1e-16 to ~1e-10 here."""
    from runner.analysis.lyapunov import largest_lyapunov

    j = PendulumJoint(1.0, np.array([0.05, 0.0295, 0.0295]), PolynomialTorque(np.array([0.0, 1.8356288902,
                      1.8356288902]), np.array([1.0, 2.5743876963, 2.5743876963])),
                      forcing=Harmonic(np.array([7.5, 26.0, 9.0]), np.array([1.0, 1.0, 1.5])))
    y0 = ct.stroboscopic(j, np.array([[1.0, 0.8, 1.8], [0.0, 0.0, 0.0]]), 100, 128, threads=1).state
    want = largest_lyapunov(j, y0, transient_periods=0, periods=20, steps_per_period=128, kernels=False)
    got = ct.lyapunov(j, y0, 20, 128, threads=1)
    np.testing.assert_allclose(got.running, want.running, rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(got.state, want.final_state, rtol=1e-5)


def test_ueda_and_thesis_chaotic_exponents():
    """2000 periods x 256 steps after 200 transient periods, 8 starts each: Ueda's mean exponent in the
    literature's 0.09-0.12 1/s; tau1 at T0 = 26, w = 1.0 positive and consistent across starts."""
    starts = np.array([np.linspace(0.5, 1.5, 8), np.zeros(8)])
    ueda = ct.lyapunov(UEDA, starts, 2000, 256, transient_periods=200, threads=1)
    assert 0.09 < np.mean(ueda.exponent) < 0.12
    assert np.ptp(ueda.exponent) < 0.02  # finite-time estimates of one attractor agree
    chaos = ct.lyapunov(tau1(26.0, 1.0), starts, 2000, 256, transient_periods=200, threads=1)
    assert np.all(chaos.exponent > 0.02) and np.ptp(chaos.exponent) < 0.3 * np.mean(chaos.exponent)


@pytest.mark.slow
def test_long_chaotic_runs_agree_with_numpy_within_their_statistical_spread():
    """600 periods x 128 steps of the numpy Benettin estimate (~40 s) for Ueda and tau1 at T0 = 26, w = 1.

    After ~60 periods the two runs are different trajectories on one attractor, so their
    exponents are two samples of the finite-time exponent's distribution. Its spread is
    measured here with the kernel over 64 starts (sigma ~0.005 1/s); the numpy estimate
    must lie within 4 sigma of the kernel ensemble's mean.
    """
    from runner.analysis.lyapunov import largest_lyapunov

    both = PendulumJoint(1.0, np.array([0.05, 0.0295]), PolynomialTorque(np.array([0.0, 1.8356288902]),
                         np.array([1.0, 2.5743876963])), forcing=Harmonic(np.array([7.5, 26.0]), 1.0))
    want = largest_lyapunov(both, np.array([1.0, 0.0]), transient_periods=100, periods=600,
                            steps_per_period=128, kernels=False).exponent
    starts = np.array([np.linspace(0.5, 1.5, 64), np.zeros(64)])
    for k, j in enumerate((UEDA, tau1(26.0, 1.0))):
        ensemble = ct.lyapunov(j, starts, 600, 128, transient_periods=100).exponent
        assert abs(want[k] - ensemble.mean()) <= 4.0 * ensemble.std()
        assert want[k] > 0.05


def test_period_one_exponent_is_the_floquet_value():
    j = tau1(5.5, 2.1)
    orbit = ct.stroboscopic(j, np.array([1.8, 0.0]), 300, 128, threads=1).state
    floquet = ct.floquet_exponent(j, ct.monodromy(j, orbit, 1, 128, threads=1), 1)
    run = ct.lyapunov(j, orbit, 1000, 128, threads=1)
    assert run.exponent <= 0.0
    # the running estimate's error is ~ ln(condition of the tangent's rotation) / elapsed time (~3000 s)
    assert run.exponent == pytest.approx(floquet, abs=2e-3)
    assert floquet == pytest.approx(-0.0295 / 2, abs=1e-6)  # complex multipliers: |mu|^2 = det = exp(-B T)


@pytest.mark.parametrize("law", sorted(LAWS))
def test_stroboscopic_points_and_extent_equal_compiled_rk4(law):
    j = joint(law, "exact")
    spp = LAWS[law][6]
    s = ct.stroboscopic(j, STATES, 6, spp, extent_from=2, threads=1)
    ref = compiled.rk4_forced_periods(j, STATES, 6, spp, threads=1)
    np.testing.assert_allclose(s.points, ref[::spp], rtol=0, atol=1e-11)
    window = ref[2 * spp:]
    np.testing.assert_allclose(s.extent, np.max(np.ptp(window, axis=0), axis=0), rtol=1e-11)
    np.testing.assert_allclose(s.low, window.min(axis=0), rtol=0, atol=1e-11)


def test_batch_shapes_threads_and_escaped_lanes(monkeypatch):
    monkeypatch.setattr(compiled, "PARALLEL_MIN_CASE_STEPS", 0)  # threads=2 runs the parallel kernels
    j = tau1(np.array([[5.5, 9.0, 6.7], [6.8, 5.5, 9.0]]), 1.5)
    y0 = np.array([0.8, 0.0])
    serial = ct.lyapunov(j, y0, 8, 64, transient_periods=2, record_every=4, threads=1)
    par = ct.lyapunov(j, y0, 8, 64, transient_periods=2, record_every=4, threads=2)
    assert serial.exponent.shape == (2, 3) and serial.running.shape == (2, 2, 3)
    np.testing.assert_array_equal(par.running, serial.running)
    mono = ct.monodromy(j, y0, np.array([[1, 2, 0], [3, 1, 1]]), 64, threads=2)
    assert mono.matrix.shape == (2, 2, 2, 3)
    np.testing.assert_array_equal(mono.matrix[..., 0, 2], np.eye(2))  # zero periods: the identity
    # a softening law driven hard escapes to infinity: its lane turns NaN, the other goes on
    blown = ct.stroboscopic(replace(UEDA, torque=PolynomialTorque(1.0, np.array([1.0, -5.0])),
                                    forcing=Harmonic(20.0, 1.0)), y0, 4, 64, threads=1)
    assert np.all(np.isfinite(blown.points[:, :, 0])) and np.isnan(blown.extent[1])


def test_kernel_calls_in_blocks_give_the_same_numbers_and_check_between_them(monkeypatch):
    j = tau1(np.array([26.0, 5.5]), 1.0)
    y0 = np.array([0.8, 0.0])
    whole_l = ct.lyapunov(j, y0, 12, 64, record_every=3, threads=1)
    whole_s = ct.stroboscopic(j, y0, 12, 64, extent_from=5, threads=1)
    monkeypatch.setattr(ct, "STEPS_PER_CALL", 2 * 64 * 2)  # two periods of both cases per call
    seen = []
    parts_l = ct.lyapunov(j, y0, 12, 64, record_every=3, threads=1, check=seen.append)
    assert seen == [3, 6, 9, 12]  # blocks rounded up to whole records
    seen.clear()
    parts_s = ct.stroboscopic(j, y0, 12, 64, extent_from=5, threads=1, check=seen.append)
    assert seen == [2, 4, 6, 8, 10, 12]
    np.testing.assert_array_equal(parts_l.running, whole_l.running)
    np.testing.assert_array_equal(parts_s.points, whole_s.points)
    np.testing.assert_array_equal(parts_s.low, whole_s.low)
    np.testing.assert_array_equal(parts_s.high, whole_s.high)

    def stop(done):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        ct.lyapunov(j, y0, 12, 64, threads=1, check=stop)


def test_without_numba_the_entry_points_run_the_same_arithmetic_with_numpy(monkeypatch):
    runs = {}
    for key in ("compiled", "numpy"):
        if key == "numpy":
            monkeypatch.setattr(ct, "numba", None)
        for law in LAWS:
            j, spp = joint(law, "exact"), 64
            runs[key, law] = (ct.monodromy(j, STATES, np.arange(6) % 3, spp).matrix,
                              ct.lyapunov(j, STATES, 3, spp, transient_periods=1).running,
                              ct.stroboscopic(j, STATES, 3, spp, extent_from=1).extent)
    for law in LAWS:
        for got, want in zip(runs["numpy", law], runs["compiled", law]):
            np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-14)


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="frequency"):
        ct.monodromy(tau1(1.0, 0.0), np.zeros(2))
    with pytest.raises(ValueError, match="steps_per_period"):
        ct.stroboscopic(UEDA, np.zeros(2), 1, 0)
    with pytest.raises(ValueError, match="record_every"):
        ct.lyapunov(UEDA, np.zeros(2), 10, record_every=3)
    with pytest.raises(TypeError):
        ct.monodromy(replace(UEDA, torque=object()), np.zeros(2))


def test_a_process_builds_only_the_kernels_of_the_pairs_it_uses():
    """One entry kernel per (kind, law, gravity, serial/parallel), built on first use: a study pays the
    compile (or cache load) of its own pairs only (all pairs at once took minutes on a cold cache)."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    code = ("import numpy as np\n"
            "from fmu_src.model import Gravity, Harmonic, PendulumJoint, PolynomialTorque, compiled\n"
            "from fmu_src.model import compiled_tangent as ct, tangent_kernels as tk\n"
            "j = PendulumJoint(1.0, 0.1, PolynomialTorque(1.0, 1.0), Gravity('taylor', 1.0, 0.1), Harmonic(1.0, 1.0))\n"
            "ct.monodromy(j, np.zeros(2), 1, 4, threads=1)\n"
            "compiled.rk4_forced_periods(j, np.zeros(2), 1, 4, threads=1)\n"
            "print(sorted(tk._KERNELS), sorted(compiled._KERNELS))\n")
    root = Path(__file__).resolve().parent.parent
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=root, check=True,
                         env={**os.environ, "PYTHONPATH": str(root)}).stdout.strip()
    assert out == "[('monodromy', 0, 2, False)] [(0, 2, False)]"


@pytest.mark.parametrize("law, gravity", CASES)
def test_monodromy_map_packed_once_equals_monodromy(law, gravity):
    """The shooting's prepared one-period map: bitwise the numbers of ``monodromy`` on every call, for a batch
    of lanes, an array-valued joint over those lanes and one state of shape (2,)."""
    j = joint(law, gravity)
    spp = LAWS[law][-1]
    advance = ct.monodromy_map(j, STATES.shape[1:], spp)
    for states in (STATES, 0.5 * STATES[:, ::-1]):
        got, ref = advance(states), ct.monodromy(j, states, 1, spp)
        assert np.array_equal(got.state, ref.state) and np.array_equal(got.matrix, ref.matrix)
    varied = replace(j, damping=j.damping * np.linspace(0.5, 2.0, STATES.shape[1]))
    got, ref = ct.monodromy_map(varied, STATES.shape[1:], spp)(STATES), ct.monodromy(varied, STATES, 1, spp)
    assert np.array_equal(got.state, ref.state) and np.array_equal(got.matrix, ref.matrix)
    one = ct.monodromy_map(j, (), spp)(STATES[:, 2])
    ref = ct.monodromy(j, STATES[:, 2], 1, spp)
    assert one.state.shape == ref.state.shape and np.array_equal(one.state, ref.state)
    assert np.array_equal(one.matrix, ref.matrix)
