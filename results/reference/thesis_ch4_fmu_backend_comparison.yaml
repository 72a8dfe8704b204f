title: The C FMU computes the thesis's Ch. 4 sweep and forced cases as the native integrator does
study: ch4_fmu_backend_comparison
source: "docs/fmu.md (the FMU runs the model core's RK4 at the native steps per forcing period); thesis Ch. 4 for the cases"
claims:
  - id: fmu_equals_native
    type: scalar
    source: docs/fmu.md, issue "every time-domain kind on every backend"
    where: {}
    quantity: max_rel_diff
    value: 0.0
    unit: "1"
    atol: 1.0e-6
    note: "largest relative difference over every scalar and series of the three targets; same RK4, so rounding only away from folds"
  - id: fmu_labels_equal_native
    type: qualitative
    source: docs/fmu.md
    quote: "period labels, jump and bend verdicts are the same on both backends"
    where: {}
    quantity: labels_agree
    expected: true
