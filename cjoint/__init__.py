"""compliant-joint from Python: read stored results as DataFrames with units, run studies.

    import cjoint

    summary = cjoint.run("studies/thesis/fig4_2_linear_tau2.yaml", out="results", model__damping=0.01)
    cases = cjoint.load(summary.folder)          # the manifest: one row per case
    cases.attrs["units"]["model.damping"]        # 'N*m*s/rad'
    cases.attrs["parameters"]["model.inertia"]   # 1.0 (fixed parameters of the study)
    series = cjoint.load_case(summary.folder, 0) # time, theta, omega, ... of case 0
    series.plot(x="time", y="theta", ylabel=series.attrs["units"]["theta"])

Everything is SI; a column's unit is in ``attrs["units"]`` (pandas drops Parquet field
metadata on read, so the unit is put back there). ``import cjoint`` is cheap: pandas,
pyarrow and the runner are imported when a function is first called.
"""

from __future__ import annotations

from .results import load, load_case
from .running import run

__all__ = ["load", "load_case", "run"]
