"""The FMI 3.0 C FMU in a host other than FMPy: the ecos CLI (libecos reads FMI 3.0; libcosim
0.10 reads FMI 1.0 and 2.0 only, so it has no FMI 3.0 test). Same checks as the FMI 2.0 FMU in
tests/test_fmu_hosts.py: ecos prints six decimals.

ecos (ecospy 0.7) sets no FMI 3.0 Enumeration from an SSP parameter set (``ssv:Integer`` is
ignored for it, ``ssv:Enumeration`` is an unknown node), so the case here keeps the default
torque law and gravity (both enumerations in FMI 3.0) and varies the Float64 and Int32 ones.
"""

from __future__ import annotations

import numpy as np
import pytest

from fmu_support import built_fmus, run, start_values
from runner.backends.fmu import load_fmu
from test_fmu_hosts import H, N, _check_against, _ecos, ecos_simulate, read_ecos_csv, write_ssp

CASE3 = dict(forcing_amplitude=0.02, forcing_frequency=30.0, initial_angle=0.05, poly_a=2.5, cable_N=3)


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    return built_fmus(tmp_path_factory)


def test_fmi3_c_fmu_in_the_ecos_cli_gives_the_fmpy_trajectory(fmus, tmp_path):
    inst = load_fmu(fmus["c"]).instantiate("reference3")  # FMI 3.0 steps as FMI 2.0 (test_fmu_me_fmi3.py)
    reference = run(inst, start_values(**CASE3), N, H, names=("theta", "omega"))
    inst.free()
    assert np.max(np.abs(reference[:, 0])) > 0.01
    exe = _ecos()
    ssp = write_ssp(tmp_path / "joint_case", fmus["c3"], CASE3)
    proc = ecos_simulate(exe, ssp)
    assert proc.returncode == 0, proc.stderr + proc.stdout
    _check_against(reference, read_ecos_csv(tmp_path / "joint_case.csv"))
