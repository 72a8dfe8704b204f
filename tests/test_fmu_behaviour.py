"""FMI behaviour of both FMUs: state rollback, independence, reset, parameter errors, memory."""

from __future__ import annotations

import ctypes
import gc
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

from fmu_support import built_fmus, run, start_values
from runner.backends.fmu import FMI_ERROR, FmuCallError, load_fmu

H = 1e-3
FORCED = dict(forcing_amplitude=0.02, forcing_frequency=30.0, torque_law=1, initial_angle=0.2)


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    return built_fmus(tmp_path_factory)


def _steps(inst, t0, n):
    out = []
    for k in range(n):
        inst.step(t0 + k * H, H)
        out.append(inst.get(["theta", "omega", "alpha", "joint_torque"]))
    return out


@pytest.mark.parametrize("kind", ["c", "py"])
def test_state_rollback_and_serialisation_replay_bit_exactly(fmus, kind):
    fmu = load_fmu(fmus[kind])
    inst = fmu.instantiate("rollback")
    run(inst, start_values(**FORCED), 50, H)
    slave = inst.slave
    state = slave.getFMUstate()
    blob = slave.serializeFMUstate(state)
    first = _steps(inst, 50 * H, 50)
    slave.setFMUstate(state)
    assert _steps(inst, 50 * H, 50) == first  # get/set: bit-exact replay
    restored = slave.deSerializeFMUstate(blob)
    slave.setFMUstate(restored)
    assert _steps(inst, 50 * H, 50) == first  # serialise/deserialise: bit-exact replay
    # a serialised state also restores into a fresh instance
    other = fmu.instantiate("restored")
    fresh = other.slave.deSerializeFMUstate(blob)
    other.slave.setFMUstate(fresh)
    assert _steps(other, 50 * H, 50) == first
    for s, owner in ((state, slave), (restored, slave), (fresh, other.slave)):
        owner.freeFMUstate(s)
    inst.free()
    other.free()
    assert first[-1] != first[0]  # the replayed steps did move


@pytest.mark.parametrize("kind", ["c", "py"])
def test_two_instances_in_one_process_are_independent(fmus, kind):
    fmu = load_fmu(fmus[kind])
    va, vb = start_values(**FORCED), start_values(initial_angle=-0.3, damping=0.05)
    solo_a = run(fmu.instantiate("solo-a"), va, 100, H)
    solo_b = run(fmu.instantiate("solo-b"), vb, 100, H)
    a, b = fmu.instantiate("a"), fmu.instantiate("b")
    a.initialize(va)
    b.initialize(vb)
    got_a, got_b = [a.get(["theta", "omega"])], [b.get(["theta", "omega"])]
    for k in range(100):  # interleaved
        a.step(k * H, H)
        b.step(k * H, H)
        got_a.append(a.get(["theta", "omega"]))
        got_b.append(b.get(["theta", "omega"]))
    assert np.array_equal(np.array(got_a), solo_a[:, :2])
    assert np.array_equal(np.array(got_b), solo_b[:, :2])
    assert not np.array_equal(solo_a, solo_b)
    a.free()
    b.free()


@pytest.mark.parametrize("kind", ["c", "py"])
def test_reset_returns_to_the_start_values(fmus, kind):
    fmu = load_fmu(fmus[kind])
    reference = run(fmu.instantiate("fresh"), start_values(), 100, H)
    inst = fmu.instantiate("reused")
    run(inst, start_values(**FORCED, inertia=1e-3), 100, H)
    inst.reset()
    assert inst.get(["inertia"]) == [start_values()["inertia"]]  # start values are back
    again = run(inst, {}, 100, H)  # nothing set: the defaults after reset
    assert np.array_equal(again, reference)
    inst.free()


BAD = [({"inertia": -1.0}, "inertia must be > 0"),
       ({"damping": float("nan")}, "damping must be >= 0"),
       ({"torque_law": 7}, "torque_law must be one of"),
       ({"gravity_mode": -1}, "gravity_mode must be one of"),
       ({"torque_law": 1, "cable_lambda": 1.5}, "torque.lam must be in (0, 1)"),
       ({"internal_step": 0.0}, "internal_step must be > 0")]
# The C FMUs name the FMU variable and its declared range (the model description's min/max).
BAD_C = [({"inertia": -1.0}, "inertia must be > 0 kg.m2, got -1"),
         ({"damping": float("nan")}, "damping must be a finite number, got nan"),
         ({"torque_law": 7}, "torque_law must be one of 0 polynomial, 1 cable, got 7"),
         ({"gravity_mode": -1}, "gravity_mode must be one of 0 off, 1 exact, 2 taylor, got -1"),
         ({"torque_law": 1, "cable_lambda": 1.5}, "cable_lambda must be in (0, 1), got 1.5"),
         ({"internal_step": 0.0}, "internal_step must be >= 1e-09 s, got 0")]


@pytest.mark.parametrize("bad, reason", BAD_C)
def test_c_fmu_rejects_bad_parameters_with_fmi2error_and_a_reason(fmus, bad, reason):
    inst = load_fmu(fmus["c"]).instantiate("bad")
    with pytest.raises(FmuCallError) as info:
        inst.initialize(start_values(**bad))
    assert info.value.function == "exitInitializationMode" and info.value.status == FMI_ERROR
    assert any(reason in m for m in info.value.messages), info.value.messages
    with pytest.raises(FmuCallError):  # stepping a failed instance is refused, not a crash
        inst.step(0.0, H)
    inst.reset()  # and the instance is usable again
    assert run(inst, start_values(), 10, H).shape == (11, 5)
    inst.free()


@pytest.mark.parametrize("bad, reason", BAD[:3])
def test_pythonfmu_fmu_rejects_bad_parameters_with_a_reason(fmus, bad, reason):
    """pythonfmu 0.7 turns any Python exception into fmi2Fatal; the FMU's guard binary reports the
    slave's recoverable errors as fmi2Error (the reset below recovers): see docs/fmu.md."""
    inst = load_fmu(fmus["py"]).instantiate("bad")
    with pytest.raises(FmuCallError) as info:
        inst.initialize(start_values(**bad))
    assert info.value.function == "exitInitializationMode" and info.value.status == FMI_ERROR
    assert any(reason in m for m in info.value.messages), info.value.messages
    with pytest.raises(FmuCallError) as step:  # stepping a failed instance is refused, not a crash
        inst.step(0.0, H)
    assert any("before a successful initialisation" in m for m in step.value.messages), step.value.messages
    inst.reset()  # pythonfmu's reset makes a new slave object: usable again
    assert run(inst, start_values(), 10, H).shape == (11, 5)
    inst.free()


def test_pythonfmu_fmu_survives_errors_then_free_and_garbage_collection(fmus):
    """After a failed call, freeing without reset must not release pythonfmu's references twice
    (it did before slave._fails_safely: the heap was corrupted and a later gc.collect crashed)."""
    fmu = load_fmu(fmus["py"])
    for k in range(20):
        inst = fmu.instantiate(f"err-{k}")
        with pytest.raises(FmuCallError):
            inst.initialize(start_values(inertia=-1.0))
        with pytest.raises(FmuCallError):
            inst.step(0.0, H)
        inst.free()
        gc.collect()
    fine = fmu.instantiate("after")
    assert run(fine, start_values(), 10, H).shape == (11, 5)
    fine.free()


def test_pythonfmu_fmu_refuses_a_corrupt_serialised_state_with_a_reason(fmus):
    inst = load_fmu(fmus["py"]).instantiate("corrupt")
    run(inst, start_values(), 5, H)
    state = inst.slave.deSerializeFMUstate(b"not json")  # never raises in the class method
    with pytest.raises(FmuCallError) as info:
        inst._call("setFMUstate", state)
    assert any("not a serialised state" in m for m in info.value.messages), info.value.messages
    inst.free()


@pytest.mark.parametrize("kind", ["c", "py"])
def test_log_messages_reach_the_instance_that_logged_them(fmus, kind):
    """FMPy's logger proxy keeps one Python logger per process; FmuInstance tells instances apart."""
    fmu = load_fmu(fmus[kind])
    failing, quiet = fmu.instantiate("failing"), fmu.instantiate("quiet")  # the newest is not the one that logs
    with pytest.raises(FmuCallError) as info:
        failing.initialize(start_values(inertia=-1.0))
    assert any("inertia must be > 0" in m for m in info.value.messages)
    assert any("inertia must be > 0" in m for _, _, m in failing.messages)
    assert quiet.messages == []
    failing.free()
    quiet.free()


@pytest.mark.parametrize("kind", ["c", "py"])
def test_outputs_in_initialization_mode_come_from_the_start_values(fmus, kind):
    """A master resolving its connections (libcosim) reads outputs in initialization mode."""
    inst = load_fmu(fmus[kind]).instantiate("init-outputs")
    values = start_values(**FORCED, input_angle=0.05, input_velocity=-0.3)
    inst.set_values(values)
    inst._call("setupExperiment", None, 0.0)
    inst._call("enterInitializationMode")
    during = inst.get(["theta", "omega", "alpha", "joint_torque", "input_power"])
    inst._call("exitInitializationMode")
    after = inst.get(["theta", "omega", "alpha", "joint_torque", "input_power"])
    assert during == after and during[0] == FORCED["initial_angle"] and during[4] != 0.0
    inst.free()


def test_c_fmu_refuses_a_fixed_parameter_after_initialisation(fmus):
    inst = load_fmu(fmus["c"]).instantiate("fixed")
    inst.initialize(start_values())
    with pytest.raises(FmuCallError) as info:
        inst.set_values({"inertia": 1.0})
    assert info.value.status == FMI_ERROR and "fixed parameter" in info.value.messages[-1]
    inst.set_values({"external_torque": 0.1})  # inputs stay settable
    inst.free()


def _rss_kib() -> int:
    with open("/proc/self/status") as f:
        return next(int(line.split()[1]) for line in f if line.startswith("VmRSS:"))


def _cycle_growth(fmu_path, cycles: int, warm_up: int = 2000) -> tuple[int, int]:
    """(RSS growth in KiB, growth of Python's allocated blocks) over ``cycles``
    fmi2Instantiate/fmi2FreeInstance pairs after ``warm_up`` pairs, with the C heap trimmed so
    that freed memory is not counted. An object leaked per instance adds >= 1 block per cycle.

    The warm-up is long because the pythonfmu FMU's RSS takes one step of ~0.5 MiB within its
    first ~1,000 cycles (the interpreter's allocator touching a fresh arena; malloc's bytes in
    use and Python's block count stay flat) and is flat after it: a leak grows every window.
    """
    libc = ctypes.CDLL("libc.so.6")
    fmu = load_fmu(fmu_path)
    inst = fmu.instantiate("cycles")
    inst.free()
    slave = inst.slave

    def cycle(n):
        for _ in range(n):
            slave.instantiate(callbacks=inst._callbacks)
            slave.fmi2FreeInstance(slave.component)
        gc.collect()
        libc.malloc_trim(0)

    cycle(warm_up)  # allocator pools and interpreter caches settle
    rss, blocks = _rss_kib(), sys.getallocatedblocks()
    cycle(cycles)
    return _rss_kib() - rss, sys.getallocatedblocks() - blocks


# one leaked C instance is ~0.4 KiB (1000 cycles -> ~400 KiB); the bound catches that
GROWTH_BOUND_KIB = 128


# an object leaked per instance adds 1000 blocks over 1000 cycles (pythonfmu 0.7 unpatched: ~14,000)
BLOCK_BOUND = 500


@pytest.mark.parametrize("kind", ["c", "py"])
def test_instantiate_free_cycles_do_not_grow_memory(fmus, kind):
    growth, blocks = _cycle_growth(fmus[kind], 1000)
    assert growth < GROWTH_BOUND_KIB, f"RSS grew by {growth} KiB over 1000 instantiate/free cycles"
    assert blocks < BLOCK_BOUND, f"{blocks} more Python blocks after 1000 instantiate/free cycles"


def test_pythonfmu_fmu_cycles_leave_no_slave_class_or_path_of_ours_behind(fmus):
    """What the FMU controls: 1,000 cycles leave no slave instance, no new class, one sys.path entry."""
    fmu = load_fmu(fmus["py"])
    inst = fmu.instantiate("probe")
    slave_module = sys.modules[zipfile.ZipFile(fmus["py"]).read("resources/slavemodule.txt").decode().strip()]
    base = slave_module.CompliantJointPy.__mro__[1]  # the vendored JointSlave
    resources = str(Path(fmu.unzip_dir) / "resources")
    inst.free()
    gc.collect()
    classes_before = len(base.__subclasses__())
    alive_before = sum(isinstance(o, base) for o in gc.get_objects())  # other tests' unfreed instances
    for _ in range(1000):
        inst.slave.instantiate(callbacks=inst._callbacks)
        inst.slave.fmi2FreeInstance(inst.slave.component)
    gc.collect()
    assert sum(isinstance(o, base) for o in gc.get_objects()) == alive_before
    assert len(base.__subclasses__()) == classes_before == 1
    assert sys.path.count(resources) == 1
