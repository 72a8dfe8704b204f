# Beyond the thesis, around its Figs. 4.8-4.12: a regime map of tau1 (normalised Eq. 4.1,
# B0 = 0.0295, gravity ignored) over forcing amplitude T0 and frequency w, from the two initial
# states the thesis uses, (0.8, 0) for its w = 1.5 cases and (1.8, 0) for its T0 = 5.5 cases.
# Per grid point: the stroboscopic period, the largest Lyapunov exponent and the amplitude.
# The thesis's five cases are computed exactly where they are (points) and marked on the map.
name: ch4_regime_map_T0_omega
kind: regime_map
title: "tau1 regime map over T0 and w (normalised Ch. 4 form), from (0.8, 0) and (1.8, 0)"
source: thesis Ch. 4.1.3 (cases of Figs. 4.8-4.12); not a thesis figure
reference: thesis_ch4_regime_map.yaml
notes: >
  The integration of ch4_fig4_8_10_vary_T0 and ch4_fig4_11_12_vary_omega (RK4 128 steps per
  forcing period, 300 transient periods, a 64-period window classified for periods up to 16
  repeating to 1e-6 of the attractor size, 300 periods of Benettin's estimate where no period
  is found, the Floquet exponent where one is), so the marked points reproduce those studies.
  13 x 15 points (T0 step 0.5, w step 0.1) from each of the two initial states: the grid is
  sized to the default step cap (about 4.9e7 steps); a finer map needs --max-steps, e.g.
  --set grid.x.num=61 --set grid.y.num=57 --max-steps 1e9 (T0 step 0.1, w step 0.025).
model:
  inertia: 1.0
  damping: 0.0295
  torque: {law: polynomial, a: 1.8356288902, y: 2.5743876963}
  gravity: {mode: off}
forcing: {amplitude: 5.5, frequency: 1.5}
initial:
  theta: [0.8, 1.8]
  omega: [0.0, 0.0]
grid:
  x: {parameter: forcing.amplitude, start: 4.0, stop: 10.0, num: 13}
  y: {parameter: forcing.frequency, start: 1.2, stop: 2.6, num: 15}
integration: {steps_per_period: 128, transient_periods: 300, window_periods: 64, max_period: 16, lyapunov_periods: 300}
points:
  name: [fig4_8, fig4_9, fig4_10, fig4_11, fig4_12]
  x: [6.7, 6.8, 9.0, 5.5, 5.5]
  y: [1.5, 1.5, 1.5, 2.1, 1.85]
  initial: [0, 0, 0, 1, 1]
  label: ["Fig. 4.8 (thesis: period 2)", "Fig. 4.9 (thesis: period 8)", "Fig. 4.10 (thesis: chaos)",
          "Fig. 4.11 (thesis: period 1)", "Fig. 4.12 (thesis: chaos)"]
