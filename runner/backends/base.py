"""What a backend is: one case (a model-core system and an initial state) in, a time series out.

A backend knows nothing about sweeps, files or studies. Backends register by name so
that the runner picks one from a study file or ``--backend`` without an if-chain.
"""

from __future__ import annotations

import contextlib
import contextvars
import time
from dataclasses import dataclass, field
from typing import Callable, Literal, Protocol

import numpy as np

from fmu_src.model import System

Method = Literal["dop853", "rk45", "radau", "lsoda", "rk4"]


@dataclass(frozen=True)
class TimeGrid:
    """Uniform output grid from t_start to t_end every dt (t_end included when it lands on the grid)."""

    t_end: float
    dt: float
    t_start: float = 0.0

    def __post_init__(self) -> None:
        if not (self.dt > 0 and self.t_end > self.t_start):
            raise ValueError(f"need dt > 0 and t_end > t_start, got {self}")

    def points(self) -> np.ndarray:
        n = int(np.floor((self.t_end - self.t_start) / self.dt + 1e-9))
        return self.t_start + self.dt * np.arange(n + 1)


@dataclass(frozen=True)
class SolverOptions:
    """How to integrate: an adaptive scipy method with tolerances, or fixed-step RK4.

    ``step`` is the RK4 step (and the internal step of an FMU); ``None`` means dt/10.
    ``theta_bound`` stops a case whose |theta| exceeds it (divergence), NaN always does.
    """

    method: Method = "dop853"
    rtol: float = 1e-10
    atol: float = 1e-12
    step: float | None = None
    theta_bound: float = 1e3

    def rk4_step(self, grid: TimeGrid) -> float:
        return self.step if self.step is not None else grid.dt / 10.0


@dataclass
class Trajectory:
    """A case's series in SI: columns by name with their unit strings.

    ``time`` is None for results that are not time series (a torque curve against
    deflection, a frequency response): then the columns stand alone.
    """

    time: np.ndarray | None
    columns: dict[str, np.ndarray]
    units: dict[str, str] = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.time if name == "time" else self.columns[name]


class DivergenceError(RuntimeError):
    """The state became non-finite or left the stated bound."""


class CaseTimeout(RuntimeError):
    """A case ran past its wall-clock limit (checked cooperatively by the integrators)."""


_deadline: contextvars.ContextVar[float | None] = contextvars.ContextVar("cjoint_deadline", default=None)


@contextlib.contextmanager
def time_limit(seconds: float | None):
    """Within this block, integrators raise CaseTimeout once ``seconds`` of wall time have passed.

    Cooperative (checked between steps), so it works in worker threads too (Dask), where
    signals cannot interrupt a computation.
    """
    token = _deadline.set(None if seconds is None else time.monotonic() + seconds)
    try:
        yield
    finally:
        _deadline.reset(token)


def check_deadline(t: float, what: str = "simulated t", unit: str = "s") -> None:
    """Raise CaseTimeout past the deadline of ``time_limit``; ``t`` (a ``what`` in ``unit``) says where."""
    deadline = _deadline.get()
    if deadline is not None and time.monotonic() > deadline:
        raise CaseTimeout(f"case exceeded its time limit (stopped at {what} = {t:.6g} {unit})")


class Backend(Protocol):
    name: str

    def simulate(self, system: System, initial: np.ndarray, grid: TimeGrid,
                 options: SolverOptions) -> Trajectory: ...


BACKENDS: dict[str, Callable[[], Backend]] = {}


def register_backend(name: str) -> Callable:
    """Class decorator: make a backend available under ``name``."""

    def deco(cls):
        cls.name = name
        BACKENDS[name] = cls
        return cls

    return deco


def get_backend(name: str, **kwargs) -> Backend:
    import importlib

    if name not in BACKENDS:
        try:  # backends live in runner.backends.<name>; import on first use keeps start-up fast
            importlib.import_module(f"runner.backends.{name}")
        except ModuleNotFoundError:
            pass
    if name not in BACKENDS:
        raise KeyError(f"unknown backend {name!r}; known: {sorted(BACKENDS)}")
    return BACKENDS[name](**kwargs)


def trajectory_from_states(system: System, t: np.ndarray, states: np.ndarray) -> Trajectory:
    """Build a Trajectory from states of shape (n_state, n_time) plus the system's outputs."""
    cols = {name: states[i] for i, name in enumerate(system.state_names)}
    units = {name: unit for name, unit in zip(system.state_names, system.state_units)}
    units["time"] = "s"
    for name, (values, unit) in system.outputs(t, states).items():
        cols[name] = np.asarray(values, dtype=float)
        units[name] = unit
    return Trajectory(time=t, columns=cols, units=units)


def check_finite(t: float, y: np.ndarray, bound: float) -> None:
    """Raise DivergenceError when the state is non-finite or |theta| exceeds ``bound`` (and check the deadline)."""
    check_deadline(t)
    if not np.all(np.isfinite(y)):
        raise DivergenceError(f"state became non-finite at t = {t:.6g} s")
    if np.any(np.abs(y[0]) > bound):
        raise DivergenceError(f"|theta| exceeded the bound {bound:g} rad at t = {t:.6g} s")
