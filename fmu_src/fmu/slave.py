"""The pythonfmu slave of the joint FMU (``CompliantJointPy`` subclasses ``JointSlave``).

Its variables are registered from ``interface.VARIABLES`` (so value references equal
the interface's), its physics is ``JointOnPlate`` on the model core. Parameters are
checked at initialisation: a bad one is logged with its reason and the call fails
(pythonfmu 0.7 reports every Python exception as fmi2Fatal, the FMU's guard binary the
recoverable ones as fmi2Error), which the host sees instead of a crash or a NaN trajectory. The FMU state (parameters, inputs, time, the two states)
round-trips through JSON, whose float repr is exact, so a rollback replays bit-exactly.

Every method that pythonfmu's C++ calls is wrapped by ``_fails_safely``: pythonfmu 0.7
(PySlaveInstance::handle_py_exception -> cleanPyObject) drops its references to the slave,
its log queue and its class when a call raises, without forgetting them, and drops them
again at fmi2Reset / fmi2FreeInstance: a double release that corrupts the host's heap
(it crashed the test process in a later garbage collection). The wrapper logs the
reason, then hands pythonfmu the three references it is about to drop, so that the
later release is the real one and reset and free work after an error.

Also for pythonfmu 0.7's binary: ``_guard_exit_order`` stops the use-after-free that its
library commits at process exit (see there), which aborted about one host process in 200.
The reason of every recoverable error is logged with the category ``RECOVERABLE``, so that
a guard binary in front of pythonfmu's (``fmu_src/fmu/pyfmu_guard.c``) can report fmi2Error
instead of pythonfmu's fmi2Fatal.
"""

from __future__ import annotations

import ctypes
import functools
import math
import os
import sys
from pathlib import Path
from typing import Any, Callable

import numpy as np
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real
from pythonfmu.enums import Fmi2Initial, Fmi2Status

from ..model.errors import ModelParameterError
from .interface import VARIABLES, defaults
from .joint import JointOnPlate, PlateInputs

_PY_TYPES = {"Real": Real, "Integer": Integer}


#: The resources folders' sys.path entries that this process keeps (resources -> the kept string).
_KEPT_PATHS: dict[str, str] = {}

#: sys.getrefcount of a string that pythonfmu 0.7 has just inserted into sys.path, read through
#: one local name: the list, pythonfmu's leaked reference, the local name, getrefcount's argument.
_FRESH_INSERT_REFS = 4


def _adopt_path_entry(resources: str | None) -> None:
    """Give back the reference pythonfmu 0.7 leaks with each sys.path insertion, keep one entry.

    pythonfmu 0.7's PySlaveInstance constructor inserts the resources folder at the front of
    sys.path on every fmi2Instantiate with ``PyList_Insert(path, 0, PyUnicode_FromString(...))``,
    never releases the new string and never removes it, then constructs this slave. So when
    ``sys.path[0]`` is that folder, carries exactly that one extra reference and is not the entry
    we keep, it was inserted just now: release the leaked reference (Py_DecRef) and drop the
    entry if an earlier one exists. Any other count (a pythonfmu that fixed the leak, a Python
    whose counts differ, fmi2Reset, which re-runs this constructor without inserting) leaves
    the reference alone: leaking a string is safe, releasing one twice is not.
    """
    if not resources or not sys.path or sys.path[0] != resources:
        return
    fresh = sys.path[0]
    if fresh is _KEPT_PATHS.get(resources) or sys.getrefcount(fresh) != _FRESH_INSERT_REFS:
        return
    ctypes.pythonapi.Py_DecRef(ctypes.py_object(fresh))
    if resources in sys.path[1:]:
        del sys.path[0]  # an earlier instance's entry stays; ``fresh`` dies with this frame
    else:
        _KEPT_PATHS[resources] = fresh


#: The pythonfmu libraries (by real path) whose exit order this process has fixed.
_EXIT_GUARDED: dict[str, ctypes.CDLL] = {}


def _guard_exit_order(resources: str | None) -> None:
    """Make pythonfmu 0.7's library release its interpreter state before its static destructors run.

    The library keeps its interpreter state in a static ``std::shared_ptr<PyState> pyState``
    and also resets it (``pyState = nullptr``) in an ``__attribute__((destructor))`` function.
    At process exit the C++ static destructors (``__cxa_atexit``, run by ``exit``) destroy the
    shared pointer first; the ELF destructor, run later by ``_dl_fini``, then assigns to the
    destroyed pointer and decrements the use count inside the control block already freed
    (valgrind: "Invalid read of size 4 in finalizePythonInterpreter ... inside a block of
    size 128 free'd"). That write into the heap aborts a small fraction of host processes
    ("free(): invalid pointer", SIGABRT), whatever the host. The library is never unloaded
    (its GNU_UNIQUE symbols make it RTLD_NODELETE), so the order is that of every exit.

    The remedy keeps the library's own shutdown and only reorders it: register the library's
    exported ``finalizePythonInterpreter`` with ``__cxa_atexit`` *after* the library has
    registered its static destructors, so that it runs before them (exit handlers run last
    in, first out) and leaves an empty pointer for both later steps. In a Python host the
    interpreter has finalised by then and the library's worker thread has long exited; in a
    C/C++ host the call is the library's usual finalisation (its worker thread runs
    Py_Finalize), only earlier. Linux only: on Windows DllMain runs before the CRT's static
    destructors, in the right order. Any surprise (no such library loaded, no such symbol)
    leaves things as they are.
    """
    if not sys.platform.startswith("linux") or not resources:
        return
    binaries = Path(resources).parent / "binaries" / "linux64"
    try:
        candidates = sorted(binaries.glob("*.so"))
    except OSError:
        return
    for path in candidates:
        real = os.path.realpath(path)
        if real in _EXIT_GUARDED:
            continue
        try:  # only a library already loaded; RTLD_NODELETE: it can never be unloaded under the handler
            lib = ctypes.CDLL(real, mode=os.RTLD_NOLOAD | os.RTLD_NODELETE | os.RTLD_LAZY)
            finalize = ctypes.cast(lib.finalizePythonInterpreter, ctypes.c_void_p)
            cxa_atexit = ctypes.CDLL(None).__cxa_atexit
        except (OSError, AttributeError):
            continue
        cxa_atexit.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]
        cxa_atexit.restype = ctypes.c_int
        if cxa_atexit(finalize, None, None) == 0:
            _EXIT_GUARDED[real] = lib


#: Log category of the reason of an error that leaves the instance usable (reset, or a stored
#: state, recovers it): a guard binary in front of pythonfmu's maps its fmi2Fatal to fmi2Error.
RECOVERABLE = "logStatusError"

#: The methods of the slave that pythonfmu 0.7's C++ calls on the instance.
_FMI_METHODS = ("setup_experiment", "enter_initialization_mode", "exit_initialization_mode", "do_step",
                "terminate", "get_real", "get_integer", "get_boolean", "get_string", "set_real", "set_integer",
                "set_boolean", "set_string", "_get_fmu_state", "_set_fmu_state")


def _fails_safely(method: Callable) -> Callable:
    """Log an escaping exception and keep pythonfmu's references valid (see the module docstring)."""

    @functools.wraps(method)
    def guarded(self: "JointSlave", *args: Any) -> Any:
        try:
            return method(self, *args)
        except Exception as exc:
            reason = f"invalid parameter: {exc}" if isinstance(exc, ModelParameterError) else \
                f"{method.__name__}: {exc}"
            self.log(reason, Fmi2Status.error, RECOVERABLE)
            for obj in (self, self.log_queue, type(self)):  # what cleanPyObject is about to release
                ctypes.pythonapi.Py_IncRef(ctypes.py_object(obj))
            raise

    return guarded


class JointSlave(Fmi2Slave):
    """Pendulum on a compliant joint with a movable input plate (FMI 2.0 co-simulation)."""

    author = "compliant-joint"
    description = "Pendulum on a compliant joint (pythonfmu, model core inside); inputs zero-order held"

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        _adopt_path_entry(self.resources)
        _guard_exit_order(self.resources)
        self._discarded: float | None = None  # the start time of a discarded step
        self._values: dict[str, float | int] = dict(defaults())
        self._time = 0.0
        self._state = np.array([self._values["initial_angle"], self._values["initial_velocity"]], dtype=float)
        self._model: JointOnPlate | None = None
        self._cached: dict[str, float] | None = None
        for var in VARIABLES:
            self._register(var)

    # -- registration -------------------------------------------------------------
    def _register(self, var) -> None:
        causality = getattr(Fmi2Causality, var.causality)
        variability = getattr(Fmi2Variability, var.variability)
        cls = _PY_TYPES[var.type]
        if var.causality == "output":
            self.register_variable(cls(var.name, causality=causality, variability=variability,
                                       description=var.description, getter=lambda n=var.name: self._output(n),
                                       setter=None))
            return
        initial = Fmi2Initial.exact if var.causality == "parameter" else None
        self.register_variable(cls(var.name, causality=causality, variability=variability, initial=initial,
                                   description=var.description, getter=lambda n=var.name: self._values[n],
                                   setter=lambda value, n=var.name: self._set(n, value)))

    def _set(self, name: str, value: float | int) -> None:
        if self._model is not None and name not in ("external_torque", "input_angle", "input_velocity"):
            raise ValueError(f"{name} is a fixed parameter and cannot be set after initialisation")
        self._values[name] = value
        self._cached = None

    # -- FMI calls ------------------------------------------------------------------
    def setup_experiment(self, start_time: float, stop_time: float | None, tolerance: float | None) -> None:
        self._time = float(start_time)

    def exit_initialization_mode(self) -> None:
        self._model = JointOnPlate.from_values(self._values)  # ModelParameterError names the parameter
        self._state = np.array([self._values["initial_angle"], self._values["initial_velocity"]], dtype=float)
        self._cached, self._discarded = None, None

    def do_step(self, current_time: float, step_size: float) -> bool:
        """One communication step from the FMU's own time; False (fmi2Discard) if the state blows up.

        Refused (an error, the state untouched): before initialisation, a step size that is not
        a positive finite number, a communication point that is not the FMU's time, and any step
        after a discarded one until fmi2SetFMUstate or fmi2Reset (the FMU does not carry on from
        the state before the failed step as if it had been taken).
        """
        model = self._model
        if model is None:
            raise RuntimeError("fmi2DoStep before a successful initialisation")
        if self._discarded is not None:
            raise RuntimeError(f"fmi2DoStep after the step from t = {self._discarded!r} s was discarded: "
                               "restore a state (fmi2SetFMUstate) or reset the FMU (fmi2Reset)")
        if not (math.isfinite(step_size) and step_size > 0.0):
            raise ValueError(f"communicationStepSize must be > 0 s, got {step_size!r}")
        if not math.isclose(current_time, self._time, rel_tol=1e-12, abs_tol=1e-12):
            raise ValueError(f"currentCommunicationPoint {current_time!r} s is not the FMU's time {self._time!r} s")
        y = model.advance(current_time, self._state, current_time + step_size, self._inputs())
        if not np.all(np.isfinite(y)):
            self._discarded = current_time
            self.log(f"state became non-finite in the step from t = {current_time!r} s: step discarded, "
                     "the FMU stays at that time", Fmi2Status.discard)
            return False
        self._state, self._time, self._cached = y, current_time + step_size, None
        return True

    # -- outputs ------------------------------------------------------------------
    def _inputs(self) -> PlateInputs:
        v = self._values
        return PlateInputs(v["external_torque"], v["input_angle"], v["input_velocity"])

    def _require_model(self) -> JointOnPlate:
        if self._model is None:  # before initialisation: evaluate with the current start values
            return JointOnPlate.from_values(self._values)
        return self._model

    def _output(self, name: str) -> float:
        if self._cached is None:
            if self._model is None:
                self._state = np.array([self._values["initial_angle"], self._values["initial_velocity"]], dtype=float)
            try:
                self._cached = self._require_model().outputs(self._time, self._state, self._inputs())
            except ModelParameterError:
                return float("nan")  # outputs asked for before a valid initialisation
        return self._cached[name]

    # -- FMU state: exact round trip --------------------------------------------------
    def _get_fmu_state(self) -> dict[str, Any]:
        return {"values": dict(self._values), "time": self._time, "state": [float(s) for s in self._state],
                "initialized": self._model is not None, "discarded": self._discarded}

    @staticmethod
    def _fmu_state_from_bytes(state: bytes) -> dict[str, Any]:
        """Never raises (pythonfmu calls it on the class, where _fails_safely cannot help):
        a bad blob becomes a marker that _set_fmu_state rejects with the reason."""
        try:
            return Fmi2Slave._fmu_state_from_bytes(state)
        except ValueError as exc:  # json.JSONDecodeError and UnicodeDecodeError are ValueErrors
            return {"invalid": f"not a serialised state of this FMU ({exc})"}

    def _set_fmu_state(self, state: dict[str, Any]) -> None:
        if "invalid" in state:
            raise ValueError(state["invalid"])
        self._values = dict(state["values"])
        self._time = float(state["time"])
        self._state = np.array(state["state"], dtype=float)
        self._model = JointOnPlate.from_values(self._values) if state["initialized"] else None
        self._cached, self._discarded = None, state.get("discarded")


for _name in _FMI_METHODS:
    setattr(JointSlave, _name, _fails_safely(getattr(JointSlave, _name)))
