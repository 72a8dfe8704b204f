"""Comparisons with tolerances: results against references, and results against a baseline.

Pure functions over numpy arrays and pandas frames that return small result objects;
every result carries a ``Verdict`` ("pass", "fail", "not comparable") and a one-line
``reason``. The reference claims (``runner.reference``) and ``cjoint diff``
(``runner.regression``) are built on these; nothing here reads files, draws or prints.

Trajectories (``trajectory.py``), the method of csv-compare and LBNL's funnel/pyfunnel:

    tol = TubeTolerance(xtol=0.01, atol=1e-4, rtol=1e-3, relative_to="range")
    r = compare_trajectory(x_ref, y_ref, x, y, tol)
    r.verdict, r.worst_deviation, r.worst_x, r.fraction_outside
    r.x, r.lower, r.upper, r.y           # the tube on the result's grid, for plots
    tube(x_ref, y_ref, tol)              # the tube on the reference grid (or ``at=``)

Derived scalars (``scalar.py``), assert_allclose semantics:

    compare_scalar(actual, expected, ScalarTolerance(atol=0, rtol=1e-7))
    # |actual - expected| <= atol + rtol * |expected|; NaN or None -> not comparable

Qualitative claims (``vocabulary.py``; the vocabulary is in its docstring):

    compare_claim("period-2", Evidence(period=2, max_period=16))
    compare_claim("PEA > SEA", Evidence(values={"PEA": 3.1, "SEA": 1.2}))
    compare_claim("peak power falls from softening to hardening", Evidence(sequence=[...]))

Tables, for ``cjoint diff RESULTS BASELINE`` (``frames.py``):

    d = compare_frames(result_frame, baseline_frame, x="time",
                       tolerances=FrameTolerances(series=..., scalar=..., per_column={...}),
                       ignore=["wall_time_s"], result_units=ru, baseline_units=bu)
    d.verdict, d.columns["theta"].trajectory, d.summary()

Reading reference files and judging a study's claims files against its stored results
live in ``runner.reference`` (``reference_data.py``, ``evaluate.py``).
"""

from .frames import ColumnComparison, FrameComparison, FrameTolerances, compare_frames
from .scalar import ScalarComparison, ScalarTolerance, allclose_cells, compare_scalar
from .trajectory import TrajectoryComparison, Tube, TubeTolerance, compare_trajectory, tube
from .verdict import Verdict, combine
from .vocabulary import ClaimComparison, ClaimError, ClaimKind, Evidence, WordClaim, compare_claim, parse_claim

__all__ = [
    "ClaimComparison", "ClaimError", "ClaimKind", "ColumnComparison", "Evidence", "FrameComparison",
    "FrameTolerances", "ScalarComparison", "ScalarTolerance", "TrajectoryComparison", "Tube",
    "TubeTolerance", "Verdict", "WordClaim", "allclose_cells", "combine", "compare_claim", "compare_frames",
    "compare_scalar", "compare_trajectory", "parse_claim", "tube",
]
