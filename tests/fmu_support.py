"""Shared helpers of the tests/test_fmu_*.py files: the FMUs are built once per test session.

A plain module (not conftest.py) so that the FMU tests stay self-contained; the
module-level cache makes the build happen once however many test files ask for it.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from fmu_src.fmu.interface import defaults
from fmu_src.model import BaseExcitation, BaseMotion, CableTorque, Gravity, Harmonic, PendulumJoint, PolynomialTorque

_BUILT: dict[str, Path] = {}

# The thesis pendulum (Table 3.1), B of Ch. 5.1, tau1 of Table 4.2 and the Table 5.2 law, in SI.
INERTIA, DAMPING = 748.199e-6, 22e-3
GRAVITY = Gravity("exact", 0.05138, 0.0932, 9.81)
TAU1 = PolynomialTorque(1.3734157, 1.9261543)
CASES = {
    "free": (PendulumJoint(INERTIA, DAMPING, TAU1, GRAVITY), np.array([0.1, 0.0])),
    "forced": (PendulumJoint(INERTIA, DAMPING, TAU1, GRAVITY, Harmonic(0.02, 30.0)), np.array([0.0, 0.0])),
    "base": (BaseExcitation(INERTIA, DAMPING, PolynomialTorque(6.6000619, 51.3427229), GRAVITY,
                            BaseMotion(0.05, 20.0)), np.array([0.0, 0.0])),
    "cable": (PendulumJoint(INERTIA, DAMPING, CableTorque(1, 2800.0, 20.0), Gravity("taylor", 0.05138, 0.0932, 9.81),
                            Harmonic(0.01, 25.0, 0.3)), np.array([0.3, -1.0])),
}


def built_fmus(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """{"py": ..., "c": FMI 2.0 C FMU, "c3": FMI 3.0 C FMU}, built on first call into a session temporary folder.

    The FMU cache (extractions, default FMUs of the backend) goes to a session folder
    too, unless CJOINT_FMU_CACHE is set: tests write nothing into the home folder.
    """
    if not _BUILT:
        from fmu_src.build import build_fmus

        os.environ.setdefault("CJOINT_FMU_CACHE", str(tmp_path_factory.mktemp("fmu-cache")))

        _BUILT.update(build_fmus(tmp_path_factory.mktemp("fmu")))
    if "c" not in _BUILT:
        pytest.skip("no C compiler: the C FMU was not built")
    return _BUILT


def start_values(**overrides) -> dict:
    """Interface defaults (parameters and inputs) with overrides."""
    return {**defaults(), **overrides}


def run(instance, values: dict, n_steps: int, h: float, names=("theta", "omega", "alpha", "joint_torque",
                                                               "input_power")) -> np.ndarray:
    """Initialise and step an FmuInstance; rows are the grid points 0..n_steps."""
    instance.initialize(values)
    out = [instance.get(names)]
    for k in range(n_steps):
        instance.step(k * h, h)
        out.append(instance.get(names))
    return np.array(out)
