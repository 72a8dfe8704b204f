"""Call checks of both C FMUs (FMI 2.0 and 3.0), as the Reference FMUs make them, through FMPy.

Each refusal must return Error (not crash, not hang) with a logged reason; after a refused
doStep the instance goes on from where it was.
"""

from __future__ import annotations

import time
import zipfile

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException

from fmu_src.fmu.interface import BY_NAME, defaults
from fmu_support import built_fmus

H = 1e-3
ERROR = 3


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    return built_fmus(tmp_path_factory)


class Instance:
    """One C-FMU instance (FMI 2.0 or 3.0) under FMPy, with its log messages in ``messages``."""

    def __init__(self, fmu_path, version: int, tmp_path, logging_on: bool = True, guid: str | None = None,
                 messages: list | None = None):
        from fmpy.fmi3 import FMU3Slave

        self.version, self.messages = version, [] if messages is None else messages
        md = read_model_description(str(fmu_path))
        unzip = extract(str(fmu_path), str(tmp_path / f"fmu{version}-{id(self)}"))
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.type = {v.name: v.type for v in md.modelVariables}
        common = dict(guid=guid or md.guid, unzipDirectory=unzip, modelIdentifier=md.coSimulation.modelIdentifier,
                      instanceName="conformity")
        if version == 2:  # the runner's instance: one FMPy logger proxy per process, told apart per instance
            from runner.backends.fmu import load_fmu

            fi = load_fmu(fmu_path).instantiate("conformity", logging_on=logging_on)
            self.messages, self.slave = fi.messages, fi.slave
            if messages is not None:
                self.messages = messages
                fi.messages.clear()
            if guid is not None:  # instantiate again under another GUID
                fi.slave.fmi2FreeInstance(fi.slave.component)  # keeps the message sink
                fi.slave.guid = guid
                try:
                    fi.slave.instantiate(callbacks=fi._callbacks, loggingOn=logging_on)
                finally:
                    messages.extend(fi.messages)
        else:
            def log3(env, status, category, message):
                self.messages.append((int(status), category.decode(), message.decode()))

            self.slave = FMU3Slave(**common)
            self.slave.instantiate(loggingOn=logging_on, logMessage=log3)

    def set(self, **values):
        for name, value in values.items():
            kind = self.type[name]
            if kind in ("Real", "Float64"):
                (self.slave.setReal if self.version == 2 else self.slave.setFloat64)([self.vr[name]], [float(value)])
            elif self.version == 2:
                self.slave.setInteger([self.vr[name]], [int(value)])
            else:
                (self.slave.setInt64 if kind == "Enumeration" else self.slave.setInt32)([self.vr[name]], [int(value)])

    def initialize(self, stop_time=None, **values):
        self.set(**values)
        if self.version == 2:
            self.slave.setupExperiment(startTime=0.0, stopTime=stop_time)
            self.slave.enterInitializationMode()
        else:
            self.slave.enterInitializationMode(startTime=0.0, stopTime=stop_time)
        self.slave.exitInitializationMode()

    def step(self, t, h):
        self.slave.doStep(t, h)

    def theta(self) -> float:
        get = self.slave.getReal if self.version == 2 else self.slave.getFloat64
        return get([self.vr["theta"]])[0]

    def errors(self) -> list[str]:
        return [m for s, _, m in self.messages if s == ERROR]

    def free(self):
        self.slave.freeInstance()


def _refused(call, inst: Instance, reason: str) -> None:
    start = len(inst.messages)
    with pytest.raises(FMICallException) as info:
        call()
    assert info.value.status == ERROR
    assert any(reason in m for _, _, m in inst.messages[start:]), inst.messages[start:]


VERSIONS = [("c", 2), ("c3", 3)]


@pytest.mark.parametrize("kind, version", VERSIONS)
def test_do_step_refuses_a_communication_point_that_is_not_the_fmu_time(fmus, tmp_path, kind, version):
    inst = Instance(fmus[kind], version, tmp_path)
    inst.initialize()
    inst.step(0.0, H)
    theta = inst.theta()
    _refused(lambda: inst.step(0.0, H), inst, "is not the FMU's time")  # a repeated step
    _refused(lambda: inst.step(5 * H, H), inst, "is not the FMU's time")  # a skipped interval
    assert inst.theta() == theta  # nothing moved
    inst.step(H, H)  # the right time still works
    assert inst.theta() != theta
    inst.free()


@pytest.mark.parametrize("kind, version", VERSIONS)
@pytest.mark.parametrize("h", [0.0, -1e-3, float("nan")])
def test_do_step_refuses_a_non_positive_step(fmus, tmp_path, kind, version, h):
    inst = Instance(fmus[kind], version, tmp_path)
    inst.initialize()
    _refused(lambda: inst.step(0.0, h), inst, "communication step size must be > 0")
    inst.step(0.0, H)
    inst.free()


@pytest.mark.parametrize("kind, version", VERSIONS)
def test_do_step_refuses_to_step_past_the_stop_time(fmus, tmp_path, kind, version):
    inst = Instance(fmus[kind], version, tmp_path)
    inst.initialize(stop_time=10 * H)
    for k in range(10):  # up to the stop time (its rounding included) is fine
        inst.step(k * H, H)
    _refused(lambda: inst.step(10 * H, H), inst, "goes past the stop time")
    inst.free()


@pytest.mark.parametrize("kind, version", VERSIONS)
def test_a_tiny_internal_step_is_refused_within_a_second(fmus, tmp_path, kind, version):
    """internal_step = 1e-300 used to make one doStep run for ever (the host hung)."""
    inst = Instance(fmus[kind], version, tmp_path)
    t0 = time.perf_counter()
    _refused(lambda: inst.initialize(internal_step=1e-300), inst, "internal_step must be >= 1e-09 s, got 1e-300")
    assert time.perf_counter() - t0 < 1.0
    inst.free()
    # the smallest allowed internal step with a long communication step: refused at the step, at once
    inst = Instance(fmus[kind], version, tmp_path)
    inst.initialize(internal_step=1e-9)
    t0 = time.perf_counter()
    _refused(lambda: inst.step(0.0, 1.0), inst, "RK4 steps of internal_step")
    assert time.perf_counter() - t0 < 1.0
    inst.step(0.0, 1e-6)  # 1,000 RK4 steps: fine
    inst.free()


INFINITE = [("cable_lambda", float("inf")), ("inertia", float("-inf")), ("poly_a", float("nan")),
            ("forcing_phase", float("inf")), ("initial_angle", float("nan"))]


@pytest.mark.parametrize("kind, version", VERSIONS)
@pytest.mark.parametrize("name, value", INFINITE)
def test_non_finite_parameters_are_refused_naming_the_fmu_variable(fmus, tmp_path, kind, version, name, value):
    inst = Instance(fmus[kind], version, tmp_path)
    _refused(lambda: inst.initialize(**{name: value}), inst, f"invalid parameter: {name} must be a finite number")
    inst.free()


@pytest.mark.parametrize("kind, version", VERSIONS)
def test_out_of_range_parameters_name_the_fmu_variable_and_its_range(fmus, tmp_path, kind, version):
    inst = Instance(fmus[kind], version, tmp_path)
    _refused(lambda: inst.initialize(torque_law=1, cable_lambda=1.0), inst, "cable_lambda must be in (0, 1), got 1")
    inst.free()


@pytest.mark.parametrize("kind, version", VERSIONS)
def test_log_categories_are_honoured(fmus, tmp_path, kind, version):
    inst = Instance(fmus[kind], version, tmp_path, logging_on=True)
    inst.initialize()
    assert [c for s, c, _ in inst.messages] == ["logInfo"]  # loggingOn: the initialisation summary
    quiet = Instance(fmus[kind], version, tmp_path, logging_on=False)
    quiet.initialize()
    assert quiet.messages == []  # loggingOn off: no information message
    # errors are logged by default; switching the category off silences them, the status stays
    _refused(lambda: quiet.step(1.0, H), quiet, "is not the FMU's time")
    quiet.slave.setDebugLogging(False, ["logStatusError"])
    n = len(quiet.messages)
    with pytest.raises(FMICallException) as info:
        quiet.step(1.0, H)
    assert info.value.status == ERROR and len(quiet.messages) == n
    _refused(lambda: inst.slave.setDebugLogging(True, ["logNoSuchCategory"]), inst, "unknown log category")
    inst.slave.setDebugLogging(False, ["logAll"])  # everything off
    n = len(inst.messages)
    with pytest.raises(FMICallException):
        inst.step(1.0, H)
    assert len(inst.messages) == n
    inst.free()
    quiet.free()


def _tokens(fmu_path) -> tuple[str, str]:
    """(the model description's GUID / instantiationToken, the one compiled into the sources)."""
    with zipfile.ZipFile(fmu_path) as zf:
        root = zf.read("modelDescription.xml").decode()
        header = zf.read("sources/cj_interface.h").decode()
    md = read_model_description(str(fmu_path))
    compiled = header.split('#define CJ_GUID "')[1].split('"')[0]
    assert md.guid in root
    return md.guid, compiled


def test_the_guid_is_the_compiled_one_and_changes_with_the_physics(fmus, monkeypatch, tmp_path):
    from fmu_src.build import common
    from fmu_src.build.c_fmu import c_model_description

    for kind in ("c", "c3"):
        declared, compiled = _tokens(fmus[kind])
        assert declared == compiled
    assert _tokens(fmus["c"])[0] != _tokens(fmus["c3"])[0]
    before = {v: read_guid(c_model_description(fmi_version=v)) for v in (2, 3)}
    changed = tmp_path / "c"
    changed.mkdir()
    for path in common.C_DIR.iterdir():
        changed.joinpath(path.name).write_bytes(path.read_bytes())
    model = changed / "cj_model.c"
    model.write_text(model.read_text().replace("return p->mgl * sin(th);", "return 1.0001 * p->mgl * sin(th);"))
    monkeypatch.setattr(common, "C_DIR", changed)
    after = {v: read_guid(c_model_description(fmi_version=v)) for v in (2, 3)}
    assert all(after[v] != before[v] for v in (2, 3))


def read_guid(xml: bytes) -> str:
    import xml.etree.ElementTree as ET

    root = ET.fromstring(xml)
    return root.get("guid") or root.get("instantiationToken")


@pytest.mark.parametrize("kind, version", VERSIONS)
def test_a_wrong_guid_is_refused_with_a_reason(fmus, tmp_path, kind, version):
    messages: list = []
    with pytest.raises(Exception, match="Failed to instantiate"):
        Instance(fmus[kind], version, tmp_path, guid="{00000000-0000-0000-0000-000000000000}", messages=messages)
    assert any("does not match this binary's" in m for _, _, m in messages), messages


def test_defaults_validate(fmus, tmp_path):
    """The interface's start values pass the FMUs' own checks (both versions, both interfaces)."""
    for kind, version in VERSIONS:
        inst = Instance(fmus[kind], version, tmp_path)
        inst.initialize()
        assert inst.theta() == defaults()["initial_angle"] == BY_NAME["initial_angle"].start
        inst.free()


def test_fmi3_state_rollback_serialisation_and_reset_replay_bit_exactly(fmus, tmp_path):
    """The FMI 3.0 wrapper's FMU state functions (the FMI 2.0 ones: tests/test_fmu_behaviour.py)."""
    inst = Instance(fmus["c3"], 3, tmp_path)
    inst.initialize(torque_law=1, forcing_amplitude=0.02, forcing_frequency=30.0)
    for k in range(20):
        inst.step(k * H, H)
    state = inst.slave.getFMUState()
    blob = inst.slave.serializeFMUState(state)

    def steps():
        out = []
        for k in range(20, 40):
            inst.step(k * H, H)
            out.append(inst.theta())
        return out

    first = steps()
    inst.slave.setFMUState(state)
    assert steps() == first
    inst.slave.setFMUState(inst.slave.deserializeFMUState(blob))
    assert steps() == first and first[0] != first[-1]
    inst.slave.freeFMUState(state)
    inst.slave.reset()  # start values back: the default case from t = 0
    inst.initialize()
    assert inst.theta() == defaults()["initial_angle"]
    inst.free()


@pytest.mark.parametrize("kind, version", VERSIONS)
def test_null_arrays_are_refused_not_dereferenced(fmus, tmp_path, kind, version):
    inst = Instance(fmus[kind], version, tmp_path)
    inst.initialize()
    if version == 2:
        call = lambda: inst.slave.fmi2GetReal(inst.slave.component, None, 1, None)  # noqa: E731
        raw = inst.slave.dll.fmi2GetContinuousStates  # a co-simulation slave of FMPy has no ME wrapper

        def states():
            import ctypes

            status = raw(ctypes.c_void_p(inst.slave.component), None, ctypes.c_size_t(2))
            if status != 0:
                raise FMICallException("fmi2GetContinuousStates", status)
    else:
        call = lambda: inst.slave.fmi3GetFloat64(inst.slave.component, None, 1, None, 1)  # noqa: E731
        states = lambda: inst.slave.fmi3GetContinuousStates(inst.slave.component, None, 2)  # noqa: E731
    _refused(call, inst, "null value-reference or value array")
    _refused(states, inst, "null array for the continuous states")
    inst.step(0.0, H)  # still alive
    inst.free()
