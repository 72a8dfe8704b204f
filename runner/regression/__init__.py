"""Regression checks: a results folder against accepted results (the baseline).

- ``results_diff``: ``diff_results(RESULTS, BASELINE)``, study by study, case by case, column by column,
  and the claim verdicts (verdicts.json) where both folders have them;
- ``diff_report``: the table ``cjoint diff`` prints, its markdown report, JSON (``--format json``) and JUnit
  XML (``--junit``);
- ``baseline``: ``update_baseline``, which accepts studies into results/baseline/ and lists them for CI.
"""
