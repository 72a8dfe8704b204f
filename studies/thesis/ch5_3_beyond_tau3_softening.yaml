# Beyond thesis Ch. 5.3, softening: tau3 of Table 4.2 in the normalised Ch. 4 form (I = 1,
# B0 = 0.0295, T0 = 0.6699, gravity off). Its one-term curve has one fold inside the well,
# at w = 3.170 rad/s; below it the resonant branch leaves the well (barrier sqrt(a/-y) =
# 4.05 rad). Integrated from rest and from the largest one-term solution: where that start
# lies beyond the barrier's basin the case escapes and fails, which the manifest records.
name: ch5_3_beyond_tau3_softening
kind: hbm_vs_time
title: "Beyond Ch. 5.3: one-term and 11-harmonic balance against integration, tau3 (softening)"
source: thesis Ch. 5.3 and Ch. 4 (Table 4.2, T0 = 0.6699, B0 = 0.0295)
reference: thesis_ch5_3_beyond.yaml
model:
  inertia: 1.0
  damping: 0.0295
  torque: {law: polynomial, a: 11.19755987, y: -0.6817813175}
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
    forcing.frequency: [2.5, 3.0, 3.6, 4.5]
    start: [given, one_term_state]
