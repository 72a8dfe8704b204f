"""The study-file schema: common parts shared by every study kind.

Each kind (runner/kinds/) defines its own top-level model by subclassing ``StudyBase``
with a ``kind`` literal and the sections it needs; the full schema is the union of the
registered kinds, discriminated by ``kind``. Models are strict about unknown keys so a
typo in a study file is an error, not a silently ignored setting.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal, Union

from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field, ValidationInfo, field_validator, model_validator

from .limits import DEFAULT_TIME_LIMIT, known_backends, suggest
from .quantities import Q

NAME_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,99}$"


class Strict(BaseModel):
    # allow_inf_nan=False: "nan" or "inf" in a float field is an error, not a value that runs "ok" or hangs
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


# --- torque laws -------------------------------------------------------------------------

class PolynomialTorqueSpec(Strict):
    """tau = a*delta + y*delta^3 (thesis Eq. 2.10)."""

    law: Literal["polynomial"] = "polynomial"
    a: Q("N*m/rad", "linear coefficient")
    y: Q("N*m/rad^3", "cubic coefficient (> 0 hardening, < 0 softening)") = 0.0


class CableTorqueSpec(Strict):
    """Cable mechanism of Li and Bai (2019), model.md section 2.2."""

    law: Literal["cable"]
    N: int = Field(ge=1, description="number of output pulleys wrapped by the cable")
    k: Q("N/m", "spring stiffness", gt=0)
    F0: Q("N", "spring pretension", ge=0)
    l3: Q("m", "link length l3", gt=0) = 0.030
    lam: float = Field(0.45, gt=0, lt=1, description="lambda = l1/l3")
    lam1: float = Field(0.267, gt=0, description="lambda1 = R/l3")


TorqueSpec = Annotated[Union[PolynomialTorqueSpec, CableTorqueSpec], Field(discriminator="law")]


def _yaml_off(value: Any) -> Any:
    """YAML 1.1 reads a bare ``off`` as false: take it as the word the author wrote."""
    return "off" if value is False else value


class GravitySpec(Strict):
    """Pendulum gravity torque m*g*l*sin(theta) (exact), its Taylor cubic, or off."""

    mode: Annotated[Literal["exact", "taylor", "off"], BeforeValidator(_yaml_off)] = "off"
    mass: Q("kg", "pendulum mass", ge=0) = 0.0
    length: Q("m", "pivot to centre of mass", ge=0) = 0.0
    g: Q("m/s^2", "gravitational acceleration", ge=0) = 9.81

    @model_validator(mode="after")
    def _needs_mass(self):
        if self.mode != "off" and (self.mass == 0 or self.length == 0):
            raise ValueError("gravity mode is on but mass or length is 0; give both or set mode: off")
        return self


class JointSpec(Strict):
    """The pendulum on the compliant joint."""

    inertia: Q("kg*m^2", "moment of inertia about the joint axis", gt=0)
    damping: Q("N*m*s/rad", "viscous damping B", ge=0) = 0.0
    torque: TorqueSpec
    gravity: GravitySpec = GravitySpec()


class HarmonicSpec(Strict):
    """T(t) = amplitude*cos(frequency*t + phase) + offset."""

    amplitude: Q("N*m", "amplitude") = 0.0
    frequency: Q("rad/s", "angular frequency", ge=0) = 0.0
    phase: Q("rad", "phase") = 0.0
    offset: Q("N*m", "constant part") = 0.0


class StateSpec(Strict):
    theta: Q("rad", "initial angle") = 0.0
    omega: Q("rad/s", "initial angular velocity") = 0.0


class SimulationSpec(Strict):
    """Time grid and solver. Adaptive methods use rtol/atol; rk4 uses ``step``."""

    t_end: Q("s", "end time", gt=0)
    dt: Q("s", "output interval", gt=0)
    t_start: Q("s", "start time") = 0.0
    method: Literal["dop853", "rk45", "radau", "lsoda", "rk4"] = "dop853"
    rtol: float = Field(1e-10, gt=0, lt=1)
    atol: float = Field(1e-12, gt=0)
    step: Annotated[float, Field(gt=0)] | None = Field(None, description="RK4 / FMU internal step [s]; default dt/10")
    theta_bound: float = Field(1e3, gt=0, description="|theta| beyond this [rad] counts as divergence")
    backend: str = Field("native", description="native, fmu (FMPy on the C FMU) or fmu_py (FMPy on the pythonfmu FMU)")
    time_limit: Annotated[float, Field(gt=0)] | None = Field(
        None, description=f"wall-clock limit per case [s]; past it the case fails (default {DEFAULT_TIME_LIMIT:g} s)")

    @field_validator("backend")
    @classmethod
    def _known_backend(cls, value: str) -> str:
        names = known_backends(value)
        if value not in names:
            raise ValueError(f"unknown backend {value[:40]!r}{suggest(value, names)} (known: {', '.join(names)})")
        return value

    @property
    def case_time_limit(self) -> float:
        """The wall-clock limit a case runs under: the study's, else DEFAULT_TIME_LIMIT."""
        return self.time_limit if self.time_limit is not None else DEFAULT_TIME_LIMIT

    def internal_steps(self) -> float | None:
        """Fixed steps the integration takes (RK4 and the FMU backends step at ``step``, default dt/10);
        None for the adaptive solvers, whose work is bounded by the time limit."""
        if self.method != "rk4" and self.backend == "native":
            return None
        step = self.step if self.step is not None else self.dt / 10.0
        return (self.t_end - self.t_start) / step

    @model_validator(mode="after")
    def _grid(self, info: ValidationInfo):
        if self.t_end <= self.t_start:
            raise ValueError("t_end must be after t_start")
        if self.dt > self.t_end - self.t_start:
            raise ValueError("dt is longer than the simulated span")
        points = (self.t_end - self.t_start) / self.dt
        if points > 5e6:
            raise ValueError(f"{points:.3g} output points (span / dt) is more than 5 million; raise dt")
        # The step cap is checked when a study file is read (the loader passes its limits as context); a
        # case re-validated in a worker was accepted then, possibly under a raised --max-steps.
        max_steps = (info.context or {}).get("max_steps")
        steps = self.internal_steps()
        if max_steps is not None and steps is not None and steps > max_steps:
            raise ValueError(f"{steps:.3g} integration steps (span / step) is more than the limit of {max_steps:.3g}; "
                             "raise step or dt, or the limit with --max-steps")
        return self


# --- sweeps ------------------------------------------------------------------------------

class RangeSpec(Strict):
    """start..stop in num points, linear or logarithmic; start/stop may carry units."""

    start: float | str
    stop: float | str
    num: int = Field(ge=1, le=1_000_000)
    spacing: Literal["linear", "log"] = "linear"


SweepValues = Union[list[Any], RangeSpec]


def _sweep_path(key: str) -> str:
    parts = key.split(".")
    if not all(p.isidentifier() for p in parts):
        raise ValueError(f"{key[:60]!r} is not a dotted parameter path such as model.damping")
    if parts[0] in ("name", "kind", "sweep"):
        raise ValueError(f"{key!r} cannot be swept")
    return key


class SweepSpec(Strict):
    """Vary parameters given by dotted paths (``forcing.frequency``); grid = cartesian product."""

    mode: Literal["grid", "zip"] = "grid"
    # the key is checked by its own validator so that an error names that key (and its line)
    parameters: dict[Annotated[str, AfterValidator(_sweep_path)], SweepValues] = Field(min_length=1)


def _not_reserved(name: str) -> str:
    """A study may not be named like the results folder's own files (``cjoint validate`` says so too)."""
    from ..paths import reserved_name_problem

    problem = reserved_name_problem(name)
    if problem:
        raise ValueError(problem)
    return name


class StudyBase(Strict):
    """Fields every study file has."""

    name: Annotated[str, AfterValidator(_not_reserved)] = Field(
        pattern=NAME_PATTERN, description="folder name of the results: letters, digits, _ . - (not a name the "
                                          "results folder uses itself, such as index.html)")
    kind: str
    title: str = ""
    source: str = Field("", description="where the case comes from, e.g. 'thesis Fig. 4.2'")
    notes: str = ""
    reference: str | None = Field(None, description="reference data file under results/reference/")
    sweep: SweepSpec | None = None
    time_limit: Annotated[float, Field(gt=0)] | None = Field(
        None, description=f"wall-clock limit per case [s], for every kind; past it the case fails "
                          f"(default {DEFAULT_TIME_LIMIT:g} s; a kind with a simulation section may give it there "
                          "as simulation.time_limit instead)")

    @model_validator(mode="after")
    def _one_time_limit(self):
        if self.time_limit is not None and getattr(getattr(self, "simulation", None), "time_limit", None) is not None:
            raise ValueError("time_limit is given both at the top and in simulation; give one")
        return self

    @property
    def case_time_limit(self) -> float:
        """The wall-clock limit a case runs under: ``time_limit``, else ``simulation.time_limit``, else
        DEFAULT_TIME_LIMIT (runner.execution.worker applies it)."""
        if self.time_limit is not None:
            return self.time_limit
        own = getattr(getattr(self, "simulation", None), "time_limit", None)
        return own if own is not None else DEFAULT_TIME_LIMIT
