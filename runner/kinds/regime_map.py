"""Regime map: the stroboscopic period, the largest Lyapunov exponent and the amplitude over a 2-D grid
of any two model or forcing parameters (e.g. forcing amplitude T0 against forcing frequency w).

Why a kind of its own: a map of where a forced joint is period-1, period-p or chaotic needs
thousands of forced_response cases; run as cases, each pays its own batch, classification and
file. Here every grid point (times every initial state) is one lane of the compiled batched
kernels of ``fmu_src.model.compiled_tangent``: one RK4 pass through the transient and the
window gives the stroboscopic points and the attractor's extent; the period is read as
forced_response reads it (``poincare.stroboscopic_period`` relative to the attractor size);
periodic lanes get the exponent from their Floquet multipliers (monodromy over their period),
the others Benettin's running estimate over ``lyapunov_periods``, judged converged as
``runner.analysis.lyapunov.largest_lyapunov`` judges it. A single forced_response case at the
same point and settings (its own choice of Floquet or Benettin is per case too) gives the
same period and, to rounding, the same exponent (tests/test_regime_map.py).

Named ``points`` (the thesis's Ch. 4 cases) are extra lanes, computed exactly where they are,
whatever the grid; their results are manifest scalars (``<name>_response`` ...), which a
claims file can judge, and the figure marks them.

Case file: one row per grid point and initial state; manifest: shares of each regime and
the named points' results. ``integration`` is forced_response's block, so that "the same
settings" is literally the same; its ``samples_per_period`` is unused (no time series here).
The amplitude is half the peak-to-peak of theta over the window's RK4 steps (the kernel's
bounds), not refined between steps as forced_response's is: lower by at most the sampling
error of a peak, ~(2 pi / steps_per_period)^2 / 8 of it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Annotated, Any, Literal

import numpy as np
from pydantic import AfterValidator, Field, ValidationError, ValidationInfo, field_validator, model_validator

from fmu_src.model import PendulumJoint

from ..backends.base import Trajectory
from ..study.expand import range_values
from ..study.limits import suggest
from ..study.quantities import Q
from ..study.schema import HarmonicSpec, JointSpec, RangeSpec, Strict, StudyBase
from . import NATIVE, CaseResult, Kind, Scalars, check_backend, register_kind
from ._build import pendulum
from .forced_response import ForcedIntegrationSpec

if TYPE_CHECKING:  # numba's kernels load where a map runs: validate and schema skip them
    from ._regime_lanes import LaneResults

MAX_AXIS = 1000  # points per axis; the grid's work (runner.study.work) is capped as well
MAX_INITIAL = 16
MAX_POINTS = 64
LANE_ROOTS = ("model", "forcing")  # what a grid axis may vary: the parameters of each lane's joint


class LaneSpec(Strict):
    """What varies over the grid: one lane's joint and forcing (validated like forced_response's)."""

    model: JointSpec
    forcing: HarmonicSpec

    @model_validator(mode="after")
    def _periodic_forcing(self):
        if self.forcing.frequency <= 0:
            raise ValueError("forcing.frequency must be > 0 at every grid point")
        return self


def _axis_path(path: str) -> str:
    parts = path.split(".")
    if not all(p.isidentifier() for p in parts) or len(parts) < 2:
        raise ValueError(f"{path[:60]!r} is not a dotted parameter path such as forcing.amplitude")
    if parts[0] not in LANE_ROOTS:
        raise ValueError(f"{path!r}: a regime map varies model.* or forcing.* parameters, not {parts[0]!r}")
    return path


class AxisSpec(RangeSpec):
    """One grid axis: a dotted parameter path (as a sweep names it) and its range (units allowed)."""

    parameter: Annotated[str, AfterValidator(_axis_path)]
    num: int = Field(ge=2, le=MAX_AXIS)


class RegimeGridSpec(Strict):
    """x and y axes; the figure puts x across and y up."""

    x: AxisSpec
    y: AxisSpec


class InitialStates(Strict):
    """One or more initial states (theta[i], omega[i]); each grid point runs from every one."""

    theta: list[Q("rad", "initial angles")] = Field(default_factory=lambda: [0.0], min_length=1,
                                                      max_length=MAX_INITIAL)
    omega: list[Q("rad/s", "initial angular velocities")] = Field(default_factory=lambda: [0.0], min_length=1,
                                                                    max_length=MAX_INITIAL)

    @model_validator(mode="after")
    def _same_length(self):
        if len(self.theta) != len(self.omega):
            raise ValueError(f"initial.theta has {len(self.theta)} values, initial.omega {len(self.omega)}; "
                             "give one omega per theta")
        return self

    def states(self) -> np.ndarray:
        return np.array([self.theta, self.omega], dtype=float)


class PointsSpec(Strict):
    """Named points computed besides the grid and marked on the figure (e.g. the thesis's cases)."""

    name: list[Annotated[str, Field(pattern=r"^[A-Za-z][A-Za-z0-9_]{0,39}$")]] = Field(max_length=MAX_POINTS)
    x: list[float | str] = Field(description="values of grid.x.parameter (units allowed)")
    y: list[float | str] = Field(description="values of grid.y.parameter (units allowed)")
    initial: list[Annotated[int, Field(ge=0)]] | None = Field(None, description="index into the initial states "
                                                                                "(default 0 for every point)")
    label: list[str] | None = Field(None, description="text beside each point on the figure")

    @model_validator(mode="after")
    def _same_length(self):
        n = len(self.name)
        for field in ("x", "y", "initial", "label"):
            values = getattr(self, field)
            if values is not None and len(values) != n:
                raise ValueError(f"points.{field} has {len(values)} values for {n} names")
        if len(set(self.name)) != n:
            raise ValueError("points.name repeats a name")
        return self

    def initial_index(self) -> list[int]:
        return list(self.initial) if self.initial is not None else [0] * len(self.name)


class RegimeMapStudy(StudyBase):
    """A forced joint over a grid of two of its parameters, from each of ``initial``."""

    kind: Literal["regime_map"]
    model: JointSpec
    forcing: HarmonicSpec
    initial: InitialStates = InitialStates()
    grid: RegimeGridSpec
    integration: ForcedIntegrationSpec = ForcedIntegrationSpec()
    points: PointsSpec | None = None

    @field_validator("grid")
    @classmethod
    def _grid_values(cls, grid: RegimeGridSpec, info: ValidationInfo) -> RegimeGridSpec:
        if grid.x.parameter == grid.y.parameter:
            raise ValueError(f"grid.x and grid.y both vary {grid.x.parameter!r}; give two different parameters")
        base = _lane_data(info)
        if base is not None:
            grid_axes(grid, base)  # raises ValueError naming the axis and value
        return grid

    @field_validator("points")
    @classmethod
    def _points_values(cls, points: PointsSpec | None, info: ValidationInfo) -> PointsSpec | None:
        base, grid, initial = _lane_data(info), info.data.get("grid"), info.data.get("initial")
        if points is None or base is None or grid is None or initial is None:
            return points
        for n, k in zip(points.name, points.initial_index()):
            if k >= len(initial.theta):
                raise ValueError(f"point {n!r}: initial index {k}, but there are {len(initial.theta)} initial states")
        xs, ys = point_values(grid, base, points)  # in SI from here on
        return points.model_copy(update={"x": [float(v) for v in xs], "y": [float(v) for v in ys]})

    def lane_base(self) -> dict[str, Any]:
        return {"model": self.model.model_dump(), "forcing": self.forcing.model_dump()}

    def axes(self) -> tuple[np.ndarray, np.ndarray]:
        """The x and y values in SI."""
        return grid_axes(self.grid, self.lane_base())

    def point_names(self) -> list[str]:
        return [] if self.points is None else list(self.points.name)


def _lane_data(info: ValidationInfo) -> dict[str, Any] | None:
    model, forcing = info.data.get("model"), info.data.get("forcing")
    if model is None or forcing is None:
        return None  # their own errors are reported
    return {"model": model.model_dump(), "forcing": forcing.model_dump()}


# --------------------------------------------------------------------------- parameter paths

def _leaf(data: dict[str, Any], path: str) -> Any:
    node: Any = data
    for part in path.split("."):
        if not isinstance(node, dict) or part not in node:
            raise KeyError(path)
        node = node[part]
    return node


def _numeric_paths(data: Any, prefix: str = "") -> list[str]:
    if isinstance(data, dict):
        return [p for k, v in data.items() for p in _numeric_paths(v, f"{prefix}{k}.")]
    return [prefix[:-1]] if isinstance(data, (int, float)) and not isinstance(data, bool) else []


def _check_path(path: str, base: dict[str, Any], which: str) -> None:
    try:
        value = _leaf(base, path)
    except KeyError:
        raise ValueError(f"grid.{which}.parameter {path!r} names no parameter of this model and forcing"
                         f"{suggest(path, _numeric_paths(base))}") from None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"grid.{which}.parameter {path!r} is not a number ({value!r}); a regime map varies "
                         "numeric parameters")


def _set(data: dict[str, Any], path: str, value: Any) -> dict[str, Any]:
    """A copy of the nested dict with ``path`` set (only the dicts along the path are copied)."""
    head, _, rest = path.partition(".")
    out = dict(data)
    out[head] = _set(data[head], rest, value) if rest else value
    return out


def _validated(base: dict[str, Any], values: dict[str, Any], what: str) -> LaneSpec:
    data = base
    for path, value in values.items():
        data = _set(data, path, value)
    try:
        return LaneSpec.model_validate(data)
    except ValidationError as exc:
        err = exc.errors(include_url=False)[0]
        where = ".".join(str(p) for p in err["loc"] if not str(p).startswith("function-"))
        message = str(err["msg"]).removeprefix("Value error, ")
        raise ValueError(f"{what}: {where + ': ' if where else ''}{message}") from None


def _raw_values(axis: AxisSpec, which: str) -> list[Any]:
    try:
        return range_values(axis)
    except ValueError as exc:
        raise ValueError(f"grid.{which}: {exc}") from None


def _axis_si(axis: AxisSpec, raw: list[Any], other: AxisSpec, other_raw: list[Any], base: dict[str, Any],
             which: str) -> np.ndarray:
    """The axis's values in SI, each validated in a lane with the other axis at its start and its stop."""
    out = np.empty(len(raw))
    for k, value in enumerate(raw):
        for end in (other_raw[0], other_raw[-1]):
            lane = _validated(base, {axis.parameter: value, other.parameter: end},
                              f"grid point {axis.parameter} = {value!r}, {other.parameter} = {end!r}")
        out[k] = _leaf(lane.model_dump(), axis.parameter)
    return out


def grid_axes(grid: RegimeGridSpec, base: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    """(x, y) in SI. Every value is checked in a lane (the model's own constraints, forcing > 0) with the
    other axis at its start and its stop: the schema's constraints bound one field at a time (intervals,
    a non-zero mass with gravity on), so that covers every grid point without validating each."""
    _check_path(grid.x.parameter, base, "x")
    _check_path(grid.y.parameter, base, "y")
    rx, ry = _raw_values(grid.x, "x"), _raw_values(grid.y, "y")
    return _axis_si(grid.x, rx, grid.y, ry, base, "x"), _axis_si(grid.y, ry, grid.x, rx, base, "y")


def point_values(grid: RegimeGridSpec, base: dict[str, Any], points: PointsSpec) -> tuple[np.ndarray, np.ndarray]:
    """The named points' (x, y) in SI, each validated as a lane."""
    xs, ys = np.empty(len(points.name)), np.empty(len(points.name))
    for k, (n, x, y) in enumerate(zip(points.name, points.x, points.y)):
        lane = _validated(base, {grid.x.parameter: x, grid.y.parameter: y}, f"point {n!r}").model_dump()
        xs[k], ys[k] = _leaf(lane, grid.x.parameter), _leaf(lane, grid.y.parameter)
    return xs, ys


def _with_value(spec: Any, parts: list[str], value: Any) -> Any:
    """A copy of a validated spec with one leaf replaced, unvalidated: the lanes' arrays go into the model."""
    if not parts:
        return value
    return spec.model_copy(update={parts[0]: _with_value(getattr(spec, parts[0]), parts[1:], value)})


def lane_joint(lane: LaneSpec, paths: tuple[str, str], values: tuple[np.ndarray, np.ndarray]) -> PendulumJoint:
    """One joint whose parameters at ``paths`` are arrays over lanes (the model core checks every value)."""
    for path, v in zip(paths, values):
        lane = _with_value(lane, path.split("."), np.asarray(v, dtype=float))
    return pendulum(lane.model, lane.forcing)


# --------------------------------------------------------------------------- the kind

@dataclass(frozen=True)
class Lanes:
    """The flat lanes of a map: grid points (initial-major, then y, then x), then the named points."""

    x: np.ndarray
    y: np.ndarray
    y0: np.ndarray  # (2, n)
    initial: np.ndarray  # index of the initial state per lane
    n_grid: int


def map_lanes(case: RegimeMapStudy) -> Lanes:
    xs, ys = case.axes()
    states = case.initial.states()
    k = states.shape[1]
    gx, gy = np.meshgrid(xs, ys)  # (ny, nx): rows along y
    x, y = np.tile(gx.ravel(), k), np.tile(gy.ravel(), k)
    initial = np.repeat(np.arange(k), gx.size)
    if case.points is not None:  # their x, y are in SI since validation (_points_values)
        x, y = np.concatenate([x, np.asarray(case.points.x, float)]), np.concatenate([y, np.asarray(case.points.y, float)])
        initial = np.concatenate([initial, case.points.initial_index()]).astype(int)
    return Lanes(x, y, states[:, initial], initial, k * gx.size)


@register_kind
class RegimeMapKind(Kind):
    name = "regime_map"
    Study = RegimeMapStudy
    backends = NATIVE  # the compiled tangent kernels of the model core

    def run_case(self, case: RegimeMapStudy, backend: str | None = None) -> CaseResult:
        from ._regime_lanes import classify_lanes

        check_backend(self, backend)
        lanes = map_lanes(case)
        base = LaneSpec.model_validate(case.lane_base())
        paths = (case.grid.x.parameter, case.grid.y.parameter)
        result = classify_lanes(lambda idx: lane_joint(base, paths, (lanes.x[idx], lanes.y[idx])), lanes.y0,
                                case.integration)
        return CaseResult.of(self._table(case, lanes, result), self._scalars(case, lanes, result))

    @staticmethod
    def _table(case: RegimeMapStudy, lanes: Lanes, r: LaneResults) -> Trajectory:
        from ._regime_lanes import response_labels

        g = slice(0, lanes.n_grid)
        px, py = case.grid.x.parameter, case.grid.y.parameter
        units = axis_units(case)
        table = {
            "initial": lanes.initial[g], "theta0": lanes.y0[0, g], "omega0": lanes.y0[1, g],
            px: lanes.x[g], py: lanes.y[g],
            "period": r.period[g], "period_mismatch": r.mismatch[g], "settled_at_period": r.settled_at[g],
            "response": np.array(response_labels(r), dtype=object)[g],
            "lyapunov_exponent": r.exponent[g], "lyapunov_spread": r.spread[g],
            "lyapunov_converged": r.converged[g], "lyapunov_method": r.method[g].astype(str),
            "chaotic": r.chaotic[g], "escaped": r.escaped[g], "amplitude": r.amplitude[g],
            "strobe_theta": r.strobe[0, g], "strobe_omega": r.strobe[1, g],
        }
        col_units = {"theta0": "rad", "omega0": "rad/s", "lyapunov_exponent": "1/s", "lyapunov_spread": "1/s",
                     "amplitude": "rad", "strobe_theta": "rad", "strobe_omega": "rad/s"}
        for p in (px, py):
            if units.get(p):
                col_units[p] = units[p]
        return Trajectory(None, table, col_units)

    @staticmethod
    def _scalars(case: RegimeMapStudy, lanes: Lanes, r: LaneResults) -> Scalars:
        from ._regime_lanes import response_labels

        g = slice(0, lanes.n_grid)
        period, chaotic, escaped = r.period[g], r.chaotic[g], r.escaped[g]
        s = Scalars()
        s.put("grid_points", lanes.n_grid, "1")
        s.put("max_period", case.integration.max_period, "1")
        s.put("transient_periods", case.integration.transient_periods, "1")
        s.put("share_period_1", float(np.mean(period == 1)), "1")
        s.put("share_periodic", float(np.mean(np.isfinite(period))), "1")
        s.put("share_chaotic", float(np.mean(chaotic)), "1")
        s.put("share_not_periodic", float(np.mean(~np.isfinite(period) & ~escaped)), "1")
        s.put("share_escaped", float(np.mean(escaped)), "1")
        s.put("periods_found", ",".join(str(int(p)) for p in np.unique(period[np.isfinite(period)])))
        settled = r.settled_at[g][np.isfinite(r.settled_at[g])]
        s.put("transient_sufficient_share", float(np.mean(settled <= case.integration.transient_periods))
              if settled.size else float("nan"), "1")
        s.put("largest_exponent", float(np.nanmax(r.exponent[g])) if np.isfinite(r.exponent[g]).any()
              else float("nan"), "1/s")
        labels = response_labels(r)
        for k, name in enumerate(case.point_names()):
            lane = lanes.n_grid + k
            s.put(f"{name}_x", float(lanes.x[lane]))
            s.put(f"{name}_y", float(lanes.y[lane]))
            s.put(f"{name}_initial", int(lanes.initial[lane]))
            s.put(f"{name}_response", labels[lane])
            s.put(f"{name}_period", float(r.period[lane]), "1")
            s.put(f"{name}_settled_at_period", float(r.settled_at[lane]), "1")
            s.put(f"{name}_lyapunov_exponent", float(r.exponent[lane]), "1/s")
            s.put(f"{name}_lyapunov_spread", float(r.spread[lane]), "1/s")
            s.put(f"{name}_lyapunov_converged", bool(r.converged[lane]))
            s.put(f"{name}_lyapunov_method", str(r.method[lane]))
            s.put(f"{name}_chaotic", bool(r.chaotic[lane]))
            s.put(f"{name}_amplitude", float(r.amplitude[lane]), "rad")
        return s


def axis_units(case: RegimeMapStudy) -> dict[str, str]:
    """SI unit of every lane parameter by dotted path (for the axis columns)."""
    from ..study.flatten import flatten

    return flatten(LaneSpec.model_validate(case.lane_base()))[1]
