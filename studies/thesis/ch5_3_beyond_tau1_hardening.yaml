# Beyond thesis Ch. 5.3: the one-term balance, which the thesis uses for all its Ch. 4
# frequency responses, against integration where the response is strongly nonlinear: the
# hardening joint tau1 of Table 4.2 in the normalised Ch. 4 form (I = 1, a0 = a/I, y0 = y/I,
# I = 748.199, B0 = 0.0295, T0 = 0.6699, gravity off; model.md section 1). One-term folds at
# w = 1.907 and 5.700 rad/s (11-harmonic: 1.908, 5.717): w = 2.5 and 4.0 are bistable. Each
# frequency is integrated from rest and from the resonant one-term solution, so both stable
# branches appear where there are two.
name: ch5_3_beyond_tau1_hardening
kind: hbm_vs_time
title: "Beyond Ch. 5.3: one-term and 11-harmonic balance against integration, tau1 (hardening)"
source: thesis Ch. 5.3 and Ch. 4 (Table 4.2, T0 = 0.6699, B0 = 0.0295)
reference: thesis_ch5_3_beyond.yaml
model:
  inertia: 1.0
  damping: 0.0295
  torque: {law: polynomial, a: 1.83562889, y: 2.574387696}
  gravity: {mode: off}
forcing: {amplitude: 0.6699, frequency: 1.0}
harmonics: 11
# The reference is the compiled RK4 (4 steps per sample, h = 2 pi / 512 in phase): its error,
# measured per case by step halving on the closed orbit, is recorded as integration_error
# (at most ~1e-6 rad, against the claims' 0.01 and 0.008 rad); DOP853 gave the same numbers
# to that error (the scalars within 4e-8 rad) at 6-13 times the cost (tests/test_hbm_vs_time_rk4.py, BENCHMARKS.md).
integration: {method: rk4, substeps: 4, steps_per_period: 128, settle_tol: 1.0e-7}
sweep:
  parameters:
    forcing.frequency: [1.0, 2.5, 4.0, 6.5]
    start: [given, one_term_state]
