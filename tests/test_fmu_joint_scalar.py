"""The pythonfmu FMU's plain-float RK4 (JointOnPlate.advance) against the model core's array RK4
(rk4_advance of JointOnPlate.rhs), which it replaces for speed: same steps, same numbers."""

from __future__ import annotations

import numpy as np
import pytest

from fmu_src.fmu.interface import defaults
from fmu_src.fmu.joint import JointOnPlate, PlateInputs
from fmu_src.model import rk4_advance


@pytest.mark.parametrize("law", [0, 1])
@pytest.mark.parametrize("gravity", [0, 1, 2])
@pytest.mark.parametrize("base", [0.0, 0.05])
def test_scalar_advance_equals_the_array_rk4(law, gravity, base):
    values = {**defaults(), "torque_law": law, "gravity_mode": gravity, "forcing_amplitude": 0.1,
              "forcing_frequency": 30.0, "forcing_phase": 0.3, "base_amplitude": base, "base_frequency": 20.0,
              "internal_step": 3e-4}
    joint = JointOnPlate.from_values(values)
    u = PlateInputs(torque=0.01, angle=0.02, velocity=-0.1)
    y_scalar = y_array = np.array([0.3, -1.0])
    for k in range(40):  # 40 communication steps of 1 ms, 4 internal steps each (the last one shorter span)
        t0, t1 = k * 1e-3, (k + 1) * 1e-3
        y_scalar = joint.advance(t0, y_scalar, t1, u)
        y_array = rk4_advance(lambda t, s: joint.rhs(t, s, u), t0, y_array, t1, joint.internal_step)
    assert np.max(np.abs(y_array)) > 0.1  # a state that moved, not a trivial zero
    # bitwise where numpy's sin/cos/pow are libm's; 1e-14 allows numpy's own SIMD versions (1 ulp) elsewhere
    np.testing.assert_allclose(y_scalar, y_array, rtol=1e-14, atol=1e-16)


def test_zero_span_returns_the_state_copied():
    joint = JointOnPlate.from_values(defaults())
    y = np.array([0.1, 0.2])
    out = joint.advance(1.0, y, 1.0, PlateInputs())
    assert out is not y and np.array_equal(out, y)


def test_a_blow_up_ends_in_a_non_finite_state_not_an_exception():
    """Plain floats raise where numpy gives inf (x**3 overflow, math.sin(inf)); the slave discards the step
    on a non-finite state, so advance must return one."""
    values = {**defaults(), "gravity_mode": 1, "poly_y": 1e300, "internal_step": 1e-3}
    joint = JointOnPlate.from_values(values)
    y = joint.advance(0.0, np.array([1e5, 0.0]), 0.01, PlateInputs())
    assert not np.all(np.isfinite(y))
    with np.errstate(all="ignore"):
        y_array = rk4_advance(lambda t, s: joint.rhs(t, s, PlateInputs()), 0.0, np.array([1e5, 0.0]), 0.01, 1e-3)
    assert not np.all(np.isfinite(y_array))  # the array path blows up too: the same verdict
