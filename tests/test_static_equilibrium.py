"""The free-vibration kind's static equilibrium against independent roots, and the roots a batch shares."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from fmu_src.model import Gravity, PendulumJoint, PolynomialTorque
from runner.kinds import get_kind
from runner.kinds.free_vibration import static_equilibrium


def _record(centre: float, amplitude: float, n: int = 400) -> np.ndarray:
    t = np.linspace(0.0, 20.0, n)
    return centre + amplitude * np.cos(3.0 * t) * np.exp(-0.1 * t)


def test_linear_law_sits_at_zero():
    linear = PendulumJoint(1.3, 0.05, PolynomialTorque(2.0, 0.0))
    assert abs(static_equilibrium(linear, _record(0.0, 0.37))) < 1e-14


@pytest.mark.parametrize("a, y", [(-2.0, 0.5), (-0.3, 4.0)])
def test_double_well_roots_are_the_closed_form(a, y):
    """tau = a th + y th^3 with a < 0: stable wells at +-sqrt(-a / y), the unstable top at 0."""
    joint = PendulumJoint(1.0, 0.1, PolynomialTorque(a, y))
    well = np.sqrt(-a / y)
    record = _record(well, 0.4 * well)  # spans only the right well
    assert static_equilibrium(joint, record) == pytest.approx(well, rel=1e-13)
    assert static_equilibrium(joint, -record) == pytest.approx(-well, rel=1e-13)


def test_gravity_shifted_well_is_scipys_root():
    """-3 th + th^3 + sin th = 0: the right well's root from brentq on a hand-chosen bracket."""
    joint = PendulumJoint(1.0, 0.0, PolynomialTorque(-3.0, 1.0), Gravity("exact", 1.0, 1.0, 1.0))
    root = brentq(lambda th: -3.0 * th + th**3 + np.sin(th), 1.0, 2.5, xtol=1e-15, rtol=1e-15)
    assert static_equilibrium(joint, _record(root + 0.01, 0.3)) == pytest.approx(root, abs=1e-13)


def test_known_roots_give_the_same_level_and_are_found_once():
    joint = PendulumJoint(1.0, 0.1, PolynomialTorque(-2.0, 0.5))
    known: list[float] = [-7.0]  # a root outside every bracket below: it must not be taken
    for amplitude in np.linspace(0.1, 0.8, 25):
        record = _record(2.0, amplitude)
        assert static_equilibrium(joint, record, known) == pytest.approx(static_equilibrium(joint, record), abs=1e-15)
    assert len(known) == 2 and known[1] == pytest.approx(2.0, rel=1e-14)  # the well's root, found once


def test_a_batch_gives_each_case_the_level_it_gets_alone():
    """Cases of a sweep over two models, batched: each case's scalars equal its own run's."""
    kind = get_kind("free_vibration")
    cases = [kind.Study.model_validate({
        "name": "fv", "kind": "free_vibration",
        "model": {"inertia": 1.0, "damping": 0.05, "torque": {"law": "polynomial", "a": a, "y": 0.5}},
        "initial": {"theta": theta}, "simulation": {"t_end": 20, "dt": 0.01, "method": "rk4", "step": 0.01}})
        for a in (1.0, -1.0) for theta in np.linspace(0.9, 1.8, 6)]
    batched = kind.run_batch(cases, None)
    assert all(np.isfinite(r.scalars["period_mean"]) for r in batched)
    for case, result in zip(cases, batched):
        alone = kind.run_case(case, None)
        for name in ("theta_equilibrium", "period_mean", "theta_max_abs"):
            assert result.scalars[name] == pytest.approx(alone.scalars[name], rel=1e-12, abs=1e-15), name
    levels = {round(r.scalars["theta_equilibrium"], 9) for r in batched[6:]}
    assert levels <= {round(np.sqrt(2.0), 9), round(-np.sqrt(2.0), 9)}  # the double well's two stable roots
