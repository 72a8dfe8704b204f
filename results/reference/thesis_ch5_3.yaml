title: Thesis claims about the harmonic balance against Runge-Kutta (Ch. 5.3, Figs. 5.7-5.8)
study: ch5_3_hbm_vs_rk4
source: "E. N. Paul, Dynamic Analysis of Compliant Joint for Assistive Exoskeleton, MSc thesis, Aalborg University, 2020"
claims:
  - id: peak_amplitude
    type: scalar
    source: thesis Ch. 5.3, text on Fig. 5.7
    quote: "the value of the maximum amplitude and corresponding frequency is extracted (that is A = 0.08699 and omega = 9.5600)"
    quantity: peak_amplitude_hbm1
    value: 0.08699
    unit: rad
    rtol: 0.05
    note: >
      The thesis's stiffness (Table 5.1 analytic, a = 4984676.07666, y = 0.3891) has no stated
      or consistent units; this study uses the Table 5.2 polynomial of the same joint with the
      Table 3.1 pendulum, B = 22 N*mm*s/rad and a 500 N*mm drive. Whatever the stiffness,
      the one-term peak is A = T / (B sqrt(w^2 + B0^2/4)) (runner.analysis.hbm.peak_response):
      with T/B = 500/22 = 22.7 1/s and w = 9.56 rad/s that is 1.30 rad with B0 = B/I in SI, or
      2.38 rad with the thesis's mm-normalised B0 = 0.0294 1/s, not 0.08699. A search over unit
      readings (Tables 5.1 analytic and Adams, 5.2; a, y, I, B, T and g*l in mm or SI; T0 or
      T0^2 on the right) found no combination within 20 % of both numbers. rtol 0.05 allows for
      reading the peak off a plotted curve.
  - id: peak_frequency
    type: scalar
    source: thesis Ch. 5.3, text on Fig. 5.7
    quote: "(that is A = 0.08699 and omega = 9.5600)"
    quantity: peak_frequency_hbm1
    value: 9.56
    unit: rad/s
    rtol: 0.05
    note: "as above; the thesis does not state the unit of omega (rad/s assumed)."
  - id: max_error_0_008
    type: scalar
    source: thesis Ch. 5.3, text on Fig. 5.8, and abstract
    quote: "The figure shows a good correlation between both methods as the maximum error is at approx. 0.008."
    quantity: thesis_style_max_error
    value: 0.008
    unit: rad
    rtol: 0.5
    note: >
      The thesis compares A cos(w t) (the phase lag phi of the balance dropped) with an
      integration started at theta = A, theta' = 0, i.e. during the transient, over a window it
      does not state (5 periods here). thesis_style_max_error is that comparison. The
      steady-state difference of the one-term solution A cos(w t - phi) is max_error_hbm1.
      "approx. 0.008" is given rtol 0.5.
  - id: one_term_sufficient
    type: scalar
    source: thesis Ch. 7 (conclusion)
    quote: "It also showed that the one-term approximation used in obtaining the frequency response of the system was sufficient."
    quantity: rel_diff_hbm1
    value: 0.0
    unit: "1"
    atol: 0.01
    note: "read as the one-term amplitude within 1 % of the integrated steady state (half peak-to-peak)."
  - id: steady_error_below_0_008
    type: scalar
    source: thesis abstract
    quote: "HBM and Runge-Kutta were compared and the results matched closely with an error between +-0.008 rad"
    quantity: max_error_hbm1
    value: 0.0
    unit: rad
    atol: 0.008
    note: "the one-term time response A cos(w t - phi) against the integration over the measured steady periods."
