# Thesis Ch. 4 through the C FMU: the Fig. 4.7 frequency sweep (tau1, T0 = 6.6988, swept up and
# down with the state carried) and the Figs. 4.11-4.12 forced cases (T0 = 5.5 from (1.8, 0),
# w = 2.1 period 1 and w = 1.85), each run on the native batched RK4 and on CompliantJoint.fmu,
# and the largest difference per quantity reported.
name: ch4_fmu_backend_comparison
kind: backend_comparison
title: "Ch. 4 on the C FMU: Fig. 4.7 sweep and Figs. 4.11-4.12 cases against native"
source: thesis Ch. 4.1.2-4.1.3, Figs. 4.7, 4.11, 4.12
reference: thesis_ch4_fmu_backend_comparison.yaml
notes: >
  The targets are the thesis studies ch4_fig4_7_jump_tau1 and ch4_fig4_11_12_vary_omega with two
  changes that make the comparison one of backends, not of settling: the sweep settles to 1e-6
  without Newton shooting (an FMU gives no tangent dynamics, so it settles by integration only), and the
  forced cases' exponents on the FMU are Floquet exponents from central differences of its period map
  (both cases are periodic on RK4 at 128 steps per period: w = 1.85 is period 3, not chaos).
  The FMU's internal step is the native T / steps_per_period, so both run the same RK4.
backends: [native, fmu]
targets:
  - kind: frequency_sweep
    model:
      inertia: 1.0
      damping: 0.0295
      torque: {law: polynomial, a: 1.8356288902, y: 2.5743876963}
      gravity: {mode: off}
    forcing: {amplitude: 6.6988}
    frequencies: {start: 0.5, stop: 6.0, num: 23}
    probes: [2.5]
    integration: {steps_per_period: 48, settle_periods: 300, initial_settle_periods: 400, settle_tol: 1.0e-6,
                  check_every: 3, measure_periods: 3, shoot: false}
  - kind: forced_response
    model: &fig4_11
      inertia: 1.0
      damping: 0.0295
      torque: {law: polynomial, a: 1.8356288902, y: 2.5743876963}
      gravity: {mode: off}
    forcing: {amplitude: 5.5, frequency: 2.1}
    initial: {theta: 1.8, omega: 0.0}
    integration: {steps_per_period: 128, transient_periods: 300, window_periods: 64, max_period: 16,
                  lyapunov_periods: 300}
  - kind: forced_response
    model: *fig4_11
    forcing: {amplitude: 5.5, frequency: 1.85}
    initial: {theta: 1.8, omega: 0.0}
    integration: {steps_per_period: 128, transient_periods: 300, window_periods: 64, max_period: 16,
                  lyapunov_periods: 300}
