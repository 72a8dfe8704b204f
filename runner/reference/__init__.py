"""Reference data and claims: what the sources (the thesis, a user, Adams) say, and the verdicts on it.

- ``claims_file``: claims files under results/reference/ (pydantic models, safe YAML), ``claims_of_study``;
- ``reference_data``: reading reference tables and curves (CSV, Parquet) with units;
- ``evaluate``: the verdict on each claim from a study's stored results (``evaluate_claims``), built on
  ``study_results`` (selection by ``where``), ``judges`` and ``qualitative`` (one judge per claim type)
  and ``claim_results`` (the result objects);
- the pure comparisons they use are in ``runner.compare``.

Nothing is imported here, so that ``cjoint validate`` can read claims files without pandas.
"""
