"""The ``fmu`` backend: PendulumJoint, BaseExcitation and SeriesElastic cases through the joint FMU with FMPy.

The FMU is the C one by default (``fmu="c"``), the pythonfmu one with ``fmu="py"`` (the
``fmu_py`` backend), or any path to an .fmu of the same interface. The default FMUs are
built into a cache folder on first use (``cache_root()``: $CJOINT_FMU_CACHE or
~/.cache/compliant-joint/fmu, never the source tree). Each FMU is extracted once into
that cache (keyed by its checksum, shared by all workers), loaded and instantiated once
per worker process (module-level caches); between cases the instance is reset with
fmi2Reset, not re-instantiated. A SeriesElastic case runs as two coupled instances
(``couple_series_elastic``).

The communication step is the grid's dt, the FMU's internal RK4 step is
``options.step`` (default dt/10); ``options.method`` and the tolerances do not apply.
Columns: the states theta, omega and the FMU's alpha; the derived columns that the
native backend writes come from the system's own ``outputs`` evaluated on the FMU's
states, so a column name means the same in both backends. The FMU's own joint-side
outputs are added as ``fmu_joint_torque`` (tau(theta - theta_b) + B (theta' - theta_b'))
and ``fmu_input_power`` (that times theta_b').
"""

from __future__ import annotations

import hashlib
import itertools
import os
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Mapping

import numpy as np

from fmu_src.model import (BaseExcitation, CableTorque, Gravity, PendulumJoint, PolynomialTorque, SeriesElastic,
                           System)

from .base import (DivergenceError, SolverOptions, TimeGrid, Trajectory, register_backend,
                   trajectory_from_states)

FMU_FILES = {"c": "CompliantJoint.fmu", "py": "CompliantJointPy.fmu"}
OUTPUT_NAMES = ("theta", "omega", "alpha", "joint_torque", "input_power")
FMI_ERROR, FMI_FATAL = 3, 4


class FmuCallError(RuntimeError):
    """An FMI call returned an error status; carries the status and the FMU's log messages."""

    def __init__(self, function: str, status: int, messages: list[str]):
        self.function, self.status, self.messages = function, status, list(messages)
        detail = "; ".join(messages) if messages else "no message logged"
        super().__init__(f"{function} failed with status {status}: {detail}")


# ---- locating and building the FMUs ---------------------------------------------------
def cache_root() -> Path:
    """$CJOINT_FMU_CACHE, else ~/.cache/compliant-joint/fmu: built FMUs and their extractions."""
    return Path(os.environ.get("CJOINT_FMU_CACHE", Path.home() / ".cache" / "compliant-joint" / "fmu"))


def cache_dir() -> Path:
    """Where the default FMUs are built: a folder of the cache per version and source hash."""
    from fmu_src.build import package_version, source_hash

    return cache_root() / f"{package_version()}-{source_hash()[:12]}"


def _publish(final: Path, fill) -> None:
    """Make ``final`` by filling a fresh sibling folder and renaming it: atomic, so concurrent
    workers never see a half-made folder; the loser of a race discards its copy."""
    final.parent.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=f".{final.name}-", dir=final.parent))
    try:
        fill(stage)
        try:
            stage.rename(final)
        except OSError:
            pass  # another worker got there first
    finally:
        shutil.rmtree(stage, ignore_errors=True)


def default_fmu(kind: str) -> Path:
    """Path of the built default FMU ``kind`` ("c" or "py"), building both if missing (race-safe)."""
    from fmu_src.build import build_fmus

    final = cache_dir()
    if not (final / FMU_FILES[kind]).exists():
        _publish(final, build_fmus)
    path = final / FMU_FILES[kind]
    if not path.exists():
        raise FileNotFoundError(f"{path} was not built (is there a C compiler? see `cjoint fmu build`)")
    return path


def resolve_fmu(fmu: str | os.PathLike) -> Path:
    return default_fmu(str(fmu)) if str(fmu) in FMU_FILES else Path(fmu).resolve()


# ---- loaded FMUs and instances (module-level cache: once per worker process) ----------
_CHECKSUMS: dict[tuple[str, int, int], str] = {}
_LOADED: dict[tuple[str, str], "LoadedFmu"] = {}
_SHARED_INSTANCE: dict[tuple[str, str, str], "FmuInstance"] = {}


def checksum(path: Path) -> str:
    """SHA-256 of the FMU file, memoised on (path, mtime, size)."""
    st = path.stat()
    key = (str(path), st.st_mtime_ns, st.st_size)
    if key not in _CHECKSUMS:
        _CHECKSUMS[key] = hashlib.sha256(path.read_bytes()).hexdigest()
    return _CHECKSUMS[key]


def fmu_identity(path: Path) -> dict[str, str]:
    """What names an FMU a result came from: its file name, SHA-256, FMI version, model identifier and
    GUID (instantiation token), and the tool that generated it, read from its model description."""
    from fmpy import read_model_description

    md = read_model_description(str(path))
    unit = md.coSimulation or md.modelExchange
    return {"file": Path(path).name, "sha256": checksum(Path(path)), "fmi_version": md.fmiVersion,
            "model_identifier": unit.modelIdentifier if unit is not None else "", "guid": md.guid or "",
            "generation_tool": md.generationTool or ""}


@dataclass
class LoadedFmu:
    """An extracted FMU with its model description and value references."""

    path: Path
    checksum: str
    unzip_dir: str
    description: object
    vrs: dict[str, int] = field(default_factory=dict)
    types: dict[str, str] = field(default_factory=dict)

    def instantiate(self, name: str = "joint", logging_on: bool = True) -> "FmuInstance":
        return FmuInstance(self, name, logging_on)


def extracted(path: Path, fmu_checksum: str) -> Path:
    """The FMU unzipped into the cache, keyed by its checksum: extracted once per machine and
    shared read-only by every worker process (no per-process temporary copy to clean up)."""
    from fmpy import extract

    final = cache_root() / "extracted" / fmu_checksum[:24]
    if not (final / "modelDescription.xml").exists():
        _publish(final, lambda stage: extract(str(path), stage))
    return final


def load_fmu(path: str | os.PathLike) -> LoadedFmu:
    """Read an FMU and find its extraction once per process; later calls return the cached one."""
    from fmpy import read_model_description

    path = Path(path).resolve()
    key = (str(path), checksum(path))
    if key not in _LOADED:
        md = read_model_description(str(path))
        _LOADED[key] = LoadedFmu(path, key[1], str(extracted(path, key[1])), md,
                                 {v.name: v.valueReference for v in md.modelVariables},
                                 {v.name: v.type for v in md.modelVariables})
    return _LOADED[key]


# FMPy's addLoggerProxy (which formats the FMU's variadic message in C) keeps ONE Python logger,
# the last one given, for all instances of the process. So every instance registers the same
# module-level logger and is told apart by its componentEnvironment, an id into _MESSAGE_SINKS;
# a per-instance Python logger would receive every instance's messages in the newest instance.
_MESSAGE_SINKS: dict[int, list[tuple[int, str, str]]] = {}
_NEXT_ENVIRONMENT = itertools.count(1)
_LOGGER: list = []  # the one ctypes logger, made on first use and kept alive for the process


def _dispatch_log(env, name, status, category, message) -> None:
    sink = _MESSAGE_SINKS.get(env or 0)
    if sink is not None:
        sink.append((int(status), (category or b"").decode(errors="replace"),
                     (message or b"").decode(errors="replace")))


class FmuInstance:
    """One FMU instance driven through FMPy, with its own log messages captured in ``messages``.

    ``logging_on`` (fmi2Instantiate's loggingOn) is on by default because pythonfmu 0.7
    forwards no message at all with it off, not even the reason of an fmi2Error/fmi2Fatal
    (its PyLogger drops everything unless debug logging is enabled). The C FMU reports
    errors either way and logs nothing at fmi2OK, so the default costs nothing there.
    """

    def __init__(self, fmu: LoadedFmu, name: str, logging_on: bool = True):
        from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                               fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
        from fmpy import calloc, free
        from ctypes import byref

        if not _LOGGER:
            _LOGGER.append(fmi2CallbackLoggerTYPE(_dispatch_log))
        self.fmu = fmu
        self.messages: list[tuple[int, str, str]] = []  # (status, category, message)
        self._environment = next(_NEXT_ENVIRONMENT)
        _MESSAGE_SINKS[self._environment] = self.messages
        cb = fmi2CallbackFunctions()
        cb.logger = _LOGGER[0]
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        cb.componentEnvironment = self._environment
        try:
            from fmpy.logging import addLoggerProxy  # formats the variadic message in C

            addLoggerProxy(byref(cb))
        except Exception:  # pragma: no cover - fmpy without its logging helper
            pass
        self._callbacks = cb  # keep alive as long as the instance
        md = fmu.description
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=fmu.unzip_dir,
                               modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.slave.instantiate(callbacks=cb, loggingOn=logging_on)
        self._alive = True

    def _call(self, function: str, *args):
        from fmpy.fmi1 import FMICallException

        start = len(self.messages)
        try:
            return getattr(self.slave, function)(*args)
        except FMICallException as exc:
            raise FmuCallError(function, exc.status, [m for _, _, m in self.messages[start:]]) from None

    def set_values(self, values: Mapping[str, float | int]) -> None:
        reals = [(self.fmu.vrs[n], float(v)) for n, v in values.items() if self.fmu.types[n] == "Real"]
        ints = [(self.fmu.vrs[n], int(v)) for n, v in values.items() if self.fmu.types[n] == "Integer"]
        unknown = [n for n in values if self.fmu.types[n] not in ("Real", "Integer")]
        if unknown:
            raise KeyError(f"not a Real or Integer variable: {unknown}")
        if reals:
            self._call("setReal", [r[0] for r in reals], [r[1] for r in reals])
        if ints:
            self._call("setInteger", [i[0] for i in ints], [i[1] for i in ints])

    def initialize(self, values: Mapping[str, float | int], start_time: float = 0.0) -> None:
        """Set parameters (and start inputs), then setup and run the initialisation mode."""
        self.set_values(values)
        self._call("setupExperiment", None, start_time)
        self._call("enterInitializationMode")
        self._call("exitInitializationMode")

    def get(self, names: tuple[str, ...] | list[str]) -> list[float]:
        return self._call("getReal", [self.fmu.vrs[n] for n in names])

    def step(self, t: float, h: float) -> None:
        self._call("doStep", t, h)

    def stepper(self, names: tuple[str, ...]) -> Callable[[float, float], list[float]]:
        """``(t, h) -> values of names after fmi2DoStep(t, h)``: the step-and-read of a stepping loop with the
        FMI functions bound once. Why: through FMPy's wrappers each step and read builds its ctypes arrays
        and passes two Python layers (~20 us of a ~30 us step of the C FMU); the calls and their arguments
        are the same, so are the numbers. A status above fmi2Warning raises FmuCallError as ``_call`` does."""
        if getattr(self.slave, "fmiCallLogger", None) is not None:  # FMPy's call log asked for: its wrappers
            def logged(t: float, h: float) -> list[float]:
                self.step(t, h)
                return self.get(names)
            return logged
        from fmpy.fmi2 import fmi2Real, fmi2True, fmi2ValueReference

        do_step, get_real = self.slave._functions["fmi2DoStep"], self.slave._functions["fmi2GetReal"]
        slave, messages, n = self.slave, self.messages, len(names)
        refs, value = (fmi2ValueReference * n)(*[self.fmu.vrs[k] for k in names]), (fmi2Real * n)()

        def step(t: float, h: float) -> list[float]:
            start = len(messages)
            status = do_step(slave.component, t, h, fmi2True)
            if status > 1:
                raise FmuCallError("doStep", status, [m for _, _, m in messages[start:]])
            status = get_real(slave.component, refs, n, value)
            if status > 1:
                raise FmuCallError("getReal", status, [m for _, _, m in messages[start:]])
            return value[:]

        return step

    def reset(self) -> None:
        self.messages.clear()
        self._call("reset")

    def get_state(self, previous=None):
        """A snapshot of the whole instance (fmi2GetFMUstate); ``previous`` (one of this instance's) is freed."""
        state = self._call("getFMUstate")
        if previous is not None:
            self.free_state(previous)
        return state

    def set_state(self, state) -> None:
        self._call("setFMUstate", state)

    def free_state(self, state) -> None:
        self._call("freeFMUstate", state)

    def free(self) -> None:
        """fmi2FreeInstance without unloading the library (FMPy's freeInstance also dlcloses)."""
        if self._alive:
            self.slave.fmi2FreeInstance(self.slave.component)
            self._alive = False
            _MESSAGE_SINKS.pop(self._environment, None)


def shared_instance(path: Path, role: str = "case") -> FmuInstance:
    """The worker's instance of an FMU for ``role`` (a case, or one side of a coupled SEA),
    reset and ready for the next case."""
    fmu = load_fmu(path)
    key = (str(fmu.path), fmu.checksum, role)
    inst = _SHARED_INSTANCE.get(key)
    if inst is not None:
        try:
            inst.reset()
            return inst
        except FmuCallError:
            inst.free()
    _SHARED_INSTANCE[key] = inst = fmu.instantiate(f"cjoint-{role}")
    return inst


# ---- system -> FMU values -------------------------------------------------------------
def _scalar(value, name: str) -> float:
    arr = np.asarray(value, dtype=float)
    if arr.ndim != 0:
        raise ValueError(f"the fmu backend runs one case at a time; {name} is an array of shape {arr.shape}")
    return float(arr)


def system_values(system: System, initial: np.ndarray, internal_step: float) -> dict[str, float | int]:
    """FMU parameter and input values that make the joint FMU equal to ``system``."""
    from fmu_src.fmu.interface import GRAVITY_MODE_CODES, TORQUE_LAW_CODES

    if not isinstance(system, (PendulumJoint, BaseExcitation)):
        raise ValueError(f"one joint FMU is a PendulumJoint or a BaseExcitation, not {type(system).__name__}"
                         " (a SeriesElastic case is two coupled instances: see couple_series_elastic)")
    y0 = np.asarray(initial, dtype=float)
    if y0.shape != (2,):
        raise ValueError(f"initial state must be (theta, omega), got shape {y0.shape}")
    law, grav = system.torque, system.gravity
    values: dict[str, float | int] = {
        "inertia": _scalar(system.inertia, "inertia"), "damping": _scalar(system.damping, "damping"),
        "gravity_mode": GRAVITY_MODE_CODES[grav.mode], "mass": _scalar(grav.mass, "gravity.mass"),
        "length": _scalar(grav.length, "gravity.length"), "g": _scalar(grav.g, "gravity.g"),
        "initial_angle": float(y0[0]), "initial_velocity": float(y0[1]), "internal_step": float(internal_step),
        "external_torque": 0.0, "input_angle": 0.0, "input_velocity": 0.0,
    }
    if isinstance(law, PolynomialTorque):
        values.update(torque_law=TORQUE_LAW_CODES["polynomial"], poly_a=_scalar(law.a, "torque.a"),
                      poly_y=_scalar(law.y, "torque.y"))
    elif isinstance(law, CableTorque):
        n = _scalar(law.N, "torque.N")
        geo = law.geometry
        values.update(torque_law=TORQUE_LAW_CODES["cable"], cable_N=int(n), cable_k=_scalar(law.k, "torque.k"),
                      cable_F0=_scalar(law.F0, "torque.F0"), cable_l3=_scalar(geo.l3, "torque.l3"),
                      cable_lambda=_scalar(geo.lam, "torque.lam"), cable_lambda1=_scalar(geo.lam1, "torque.lam1"))
    else:
        raise ValueError(f"the joint FMU has the polynomial and cable laws, not {type(law).__name__}")
    if isinstance(system, PendulumJoint):
        f = system.forcing
        values.update(forcing_amplitude=_scalar(f.amplitude, "forcing.amplitude"),
                      forcing_frequency=_scalar(f.frequency, "forcing.frequency"),
                      forcing_phase=_scalar(f.phase, "forcing.phase"),
                      external_torque=_scalar(f.offset, "forcing.offset"),  # a constant: exact under the hold
                      base_amplitude=0.0, base_frequency=0.0)
    else:
        values.update(forcing_amplitude=0.0, forcing_frequency=0.0, forcing_phase=0.0,
                      base_amplitude=_scalar(system.base.amplitude, "base.amplitude"),
                      base_frequency=_scalar(system.base.frequency, "base.frequency"))
    return values


def _step(step: Callable[[float, float], list[float]], t: float, h: float) -> list[float]:
    """``step(t, h)`` (an instance's ``stepper``); a state that the FMU reports non-finite is a divergence of
    the case, not an FMU fault."""
    try:
        return step(t, h)
    except FmuCallError as exc:
        if exc.function == "doStep" and any("non-finite" in m for m in exc.messages):
            raise DivergenceError(f"state became non-finite in the step from t = {t:.6g} s") from None
        raise


def run_fmu(instance: FmuInstance, values: Mapping[str, float | int], t: np.ndarray,
            theta_bound: float = np.inf) -> np.ndarray:
    """Initialise ``instance`` with ``values`` and step it over the grid t; outputs of shape (5, len(t))."""
    out = np.empty((len(OUTPUT_NAMES), len(t)))
    instance.initialize(values, float(t[0]))
    out[:, 0] = instance.get(OUTPUT_NAMES)
    step = instance.stepper(OUTPUT_NAMES)
    for k in range(1, len(t)):
        out[:, k] = _step(step, float(t[k - 1]), float(t[k] - t[k - 1]))
        if not np.all(np.isfinite(out[:2, k])):
            raise DivergenceError(f"state became non-finite at t = {t[k]:.6g} s")
        if abs(out[0, k]) > theta_bound:
            raise DivergenceError(f"|theta| exceeded the bound {theta_bound:g} rad at t = {t[k]:.6g} s")
    return out


def series_elastic_values(system: SeriesElastic, initial: np.ndarray,
                          internal_step: float) -> tuple[dict[str, float | int], dict[str, float | int]]:
    """FMU values of the two joint-FMU instances that make up the SEA: (motor side, pendulum side).

    The motor side is the joint FMU with the motor as its body: inertia I_m, the joint law
    and damping B, no gravity, driven by its internal harmonic T_m (offset as a constant
    external torque); its input plate is the pendulum. Its ``joint_torque`` output,
    tau(th_m - th_p) + B (th_m' - th_p'), is exactly the model core's SEA coupling torque.
    The pendulum side is the joint FMU reduced to a free inertia I_p with gravity (no joint
    law, no damping) whose ``external_torque`` input receives that torque.
    """
    y0 = np.asarray(initial, dtype=float)
    if y0.shape != (4,):
        raise ValueError(f"initial SEA state must be (theta, omega, theta_motor, omega_motor), got shape {y0.shape}")
    motor = system_values(PendulumJoint(system.motor_inertia, system.damping, system.torque, Gravity("off"),
                                        system.motor_torque), y0[2:], internal_step)
    pendulum = system_values(PendulumJoint(system.inertia, 0.0, PolynomialTorque(0.0, 0.0), system.gravity),
                             y0[:2], internal_step)
    return motor, pendulum


def couple_series_elastic(motor: FmuInstance, pendulum: FmuInstance, system: SeriesElastic,
                          initial: np.ndarray, t: np.ndarray, internal_step: float,
                          theta_bound: float = np.inf) -> np.ndarray:
    """The SEA (model core ``SeriesElastic``) as a co-simulation of two joint-FMU instances.

    A fixed-step master on the grid ``t`` (see ``series_elastic_values`` for the two
    instances). At each communication point the pendulum's angle and velocity go to the
    motor side's input plate, the motor side's joint torque (a direct feedthrough of those
    inputs) goes to the pendulum's external torque, then both step. The stiff part, the
    light motor on the joint (I_m / B is 25 us for the thesis's Ch. 6 motor), is integrated
    inside the motor-side FMU by its internal RK4 step (which must resolve it), while
    only the slow pendulum crosses the coupling. Inputs are held over a communication step,
    so the coupling error is first order in the step. Returns states of shape (4, len(t)):
    theta, omega, theta_motor, omega_motor.
    """
    motor_values, pendulum_values = series_elastic_values(system, initial, internal_step)
    states = np.empty((4, len(t)))
    motor.initialize(motor_values, float(t[0]))
    pendulum.initialize(pendulum_values, float(t[0]))
    for k in range(len(t)):
        th_p, om_p = pendulum.get(("theta", "omega"))
        motor.set_values({"input_angle": th_p, "input_velocity": om_p})
        th_m, om_m, torque = motor.get(("theta", "omega", "joint_torque"))
        states[:, k] = th_p, om_p, th_m, om_m
        if not np.all(np.isfinite(states[:, k])) or abs(th_p) > theta_bound:
            raise DivergenceError(f"the coupled SEA diverged at t = {t[k]:.6g} s")
        if k == len(t) - 1:
            break
        pendulum.set_values({"external_torque": torque})
        h = float(t[k + 1] - t[k])
        motor.set_values({"input_angle": th_p + 0.5 * h * om_p})  # over the step: the plate at mid-step
        _step(motor.step, float(t[k]), h)
        _step(pendulum.step, float(t[k]), h)
    return states


@register_backend("fmu")
class FmuBackend:
    """Time-domain cases through a joint FMU under FMPy (see the module docstring)."""

    name = "fmu"

    def __init__(self, fmu: str = "c"):
        self.fmu = fmu
        self._path: Path | None = None

    @property
    def path(self) -> Path:
        if self._path is None:
            self._path = resolve_fmu(self.fmu)
        return self._path

    def checksum(self) -> str:
        """SHA-256 of the FMU file, for provenance and resume keys."""
        return checksum(self.path)

    def identity(self) -> dict[str, str]:
        """Which FMU this backend runs, for provenance.json (``fmu_identity``)."""
        return fmu_identity(self.path)

    def simulate(self, system: System, initial: np.ndarray, grid: TimeGrid,
                 options: SolverOptions) -> Trajectory:
        t = grid.points()
        if isinstance(system, SeriesElastic):
            try:
                states = couple_series_elastic(shared_instance(self.path, "sea-motor"),
                                               shared_instance(self.path, "sea-pendulum"), system, initial, t,
                                               options.rk4_step(grid), options.theta_bound)
            except DivergenceError as exc:
                ratio = _scalar(system.motor_inertia, "motor_inertia") / max(_scalar(system.damping, "damping"), 1e-300)
                raise DivergenceError(f"{exc}; the FMU's RK4 step {options.rk4_step(grid):.3g} s must resolve the "
                                      f"motor, I_m / B = {ratio:.3g} s (set simulation.step)") from None
            return trajectory_from_states(system, t, states)
        values = system_values(system, initial, options.rk4_step(grid))
        out = run_fmu(shared_instance(self.path), values, t, options.theta_bound)
        traj = trajectory_from_states(system, t, out[:2])
        traj.columns["alpha"] = out[2]
        traj.columns["fmu_joint_torque"], traj.units["fmu_joint_torque"] = out[3], "N*m"
        traj.columns["fmu_input_power"], traj.units["fmu_input_power"] = out[4], "W"
        return traj
