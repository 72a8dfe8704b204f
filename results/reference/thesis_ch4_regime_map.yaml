title: Thesis claims about the regimes of tau1 at its Ch. 4 cases, judged at the regime map's named points
study: ch4_regime_map_T0_omega
source: "E. N. Paul, Dynamic Analysis of Compliant Joint for Assistive Exoskeleton, MSc thesis, Aalborg University, 2020"
# The thesis states regimes only at these five cases (Ch. 4.1.3); it draws no map. The same
# statements are judged on the forced_response studies ch4_fig4_8_10_vary_T0 and
# ch4_fig4_11_12_vary_omega; here the map's own lanes at the same points and settings judge them.
claims:
  - id: period2_at_6_7
    type: qualitative
    source: thesis Ch. 4.1.3 text, Fig. 4.8
    quote: "When T0 = 6.7 (Fig. 4.8), a 2 period response is observed (see time series Fig. 4.8B)."
    quantity: fig4_8_response
    expected: period-2
  - id: period8_at_6_8
    type: qualitative
    source: thesis Ch. 4.1.3 text, Fig. 4.9 caption
    quote: "This changes to an 8 periodic response when T0 is increased to 6.8 (Fig .4.10)"
    quantity: fig4_9_response
    expected: period-8
    note: "the text cites Fig. 4.10 for T0 = 6.8 and Fig. 4.9 for T0 = 9.0; the captions have them the other way round"
  - id: chaos_at_9_0
    type: qualitative
    source: thesis Ch. 4.1.3 text, Fig. 4.10 caption
    quote: "and becomes chaotic at T0 = 9.0 (Fig. 4.9)"
    quantity: fig4_10_response
    expected: chaos
    note: "the thesis judges chaos from the phase plane only and lists Lyapunov exponents as future work"
  - id: period1_at_2_1
    type: qualitative
    source: thesis Ch. 4.1.3 text, Fig. 4.11
    quote: "When omega = 2.1 (Fig. 4.11), a 1 periodic response is observed."
    quantity: fig4_11_response
    expected: period-1
  - id: chaos_at_1_85
    type: qualitative
    source: thesis Ch. 4.1.3 text, Fig. 4.12
    quote: "Chaos occurs when omega is reduced to 1.85 as shown in Fig. 4.12."
    quantity: fig4_12_response
    expected: chaos
    note: "the thesis judges chaos from the phase plane only"
