"""Draw every figure of a filled main-job folder in this process and print the drawing time as JSON.

    PYTHONPATH=<source tree> python benchmarks/draw_every_figure.py FOLDER

Used by ``bench_plotting.py --main-job`` for both the earlier commit and this one, so it imports only what
both have: each study's kind figures (``plot_study``) and its report's claim figures (``series_overlay``,
``scalar_overview``; the claims are judged first, untimed). It imports nothing from this folder, so the
``runner`` it draws with is the one PYTHONPATH names. Matplotlib's import and font cache are paid before
the clock starts. Printed: the wall seconds of the kind and of the claim figures, and the CPU seconds in all
and per study (in a main job the drawers compete with the cases for CPU, so CPU is what a figure costs).
"""

from __future__ import annotations

import io
import json
import sys
import time
from pathlib import Path


def main(folder: Path) -> dict:
    from runner.plotting import load_plots, plot_study
    from runner.plotting.common import pyplot
    from runner.reference.claims_file import REFERENCE_DIR, claims_of_study
    from runner.reference.evaluate import evaluate_claims
    from runner.reference.study_results import StudyResults
    from runner.report.figures import scalar_overview, series_overlay
    from runner.store import StoredStudy, StudyStore

    plt = pyplot()
    load_plots()
    warm = plt.figure()
    warm.savefig(io.BytesIO(), format="png")
    plt.close(warm)
    kind_s = claims_s = 0.0
    figures = 0
    per_study: dict[str, float] = {}
    studies = sorted(p.name for p in folder.iterdir() if (p / "cases.parquet").is_file())
    for name in studies:
        stored = StoredStudy.open(StudyStore(folder, name))
        start, cpu = time.perf_counter(), time.process_time()
        figures += len(plot_study(stored.meta.get("kind", ""), stored))
        kind_s += time.perf_counter() - start
        per_study[name] = time.process_time() - cpu
        results = StudyResults(folder / name)
        reference = results.meta.get("reference")
        if not reference:
            continue
        claims = evaluate_claims(results, claims_of_study(results.name, reference, REFERENCE_DIR), REFERENCE_DIR)
        start, cpu = time.perf_counter(), time.process_time()
        for r in claims:
            if r.claim.type == "series":
                figures += series_overlay(r, results.store.plot_path(f"claim-{r.claim.id}.png")) is not None
        figures += scalar_overview(claims, results.store.plot_path("claim-scalars.png")) is not None
        claims_s += time.perf_counter() - start
        per_study[f"{name} (claims)"] = time.process_time() - cpu
    return {"studies": len(studies), "figures": figures, "kind_s": kind_s, "claims_s": claims_s,
            "total_s": kind_s + claims_s, "cpu_s": sum(per_study.values()), "per_study_cpu_s": per_study}


if __name__ == "__main__":
    print(json.dumps(main(Path(sys.argv[1]))))
