"""The compiled kernels on an empty numba cache (a fresh clone, another CPU, an edited source): what a
process compiles there. Each test runs fresh Python processes on their own empty NUMBA_CACHE_DIR and counts
numba's compile events (``numba.core.event``) or the signatures a function was compiled for.

Why: the main job on an empty cache cost ~23 s more than on a warm one; part of it was the same function
compiled twice (a threaded kernel's case function for an int64 and a uint64 index; a kernel by both pool
workers at once; ``lanes_rhs``'s right-hand side for run-time law and gravity codes)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

pytest.importorskip("numba")

ROOT = Path(__file__).resolve().parent.parent


def start(body: str, cache: Path, *args: str) -> subprocess.Popen:
    """A fresh process running SETUP then ``body`` on the numba cache folder ``cache``."""
    code = textwrap.dedent(SETUP) + textwrap.dedent(body)
    env = {**os.environ, "PYTHONPATH": str(ROOT), "NUMBA_CACHE_DIR": str(cache)}
    return subprocess.Popen([sys.executable, "-c", code, *args], cwd=ROOT, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def finish(proc) -> dict:
    out, err = proc.communicate(timeout=600)
    assert proc.returncode == 0, err
    return json.loads(out.strip().splitlines()[-1])


SETUP = """
    import json, sys, time
    import numpy as np
    from numba.core import event
    from fmu_src.model import Gravity, Harmonic, PendulumJoint, PolynomialTorque, compiled
    from fmu_src.model import compiled_tangent as ct, tangent_kernels as tk

    compiles = []
    class Count(event.Listener):
        def on_start(self, ev):
            pass
        def on_end(self, ev):
            compiles.append(ev.data["dispatcher"].py_func.__qualname__)
    event.register("numba:compile", Count())
    joint = PendulumJoint(1.0, 0.1, PolynomialTorque(1.0, 0.5), Gravity("exact", 0.1, 1.0), Harmonic(0.4, 1.3))
"""


def test_a_threaded_kernel_compiles_its_case_function_once(tmp_path):
    """numba's parallel loop hands its body an unsigned index: the case functions take it as int64, so the
    threaded and the serial kernel share one compiled case function (one signature), with the same numbers."""
    out = finish(start("""
        y0 = np.array([[0.3, -0.2], [0.0, 0.1]])
        grid = [compiled.rk4_grid_batch(joint, np.array([0.0, 12.0]), y0, 1e-4, threads=t) for t in (2, 1)]
        strobe = [ct.stroboscopic(joint, y0, 800, 128, threads=t).points for t in (2, 1)]
        print(json.dumps({"advance": len(compiled._advance_case.signatures),
                          "strobe": len(tk.strobe_case.signatures),
                          "kernels": sorted(k[2] for k in compiled._KERNELS),
                          "same": bool(np.array_equal(*grid) and np.array_equal(*strobe))}))
    """, tmp_path / "numba"))
    assert out == {"advance": 1, "strobe": 1, "kernels": [False, True], "same": True}


def test_lanes_rhs_reuses_the_rk4_kernels_right_hand_side(tmp_path):
    """``lanes_rhs`` compiles per (law, gravity) pair and calls the very ``_rhs`` the RK4 kernels compiled
    (one signature for both; with the codes as run-time integers it compiled a second ``_rhs`` and
    ``joint_torque``). Its values are the model's right-hand side (inertia 1: 1/inertia is exact)."""
    out = finish(start("""
        compiled.rk4_forced_periods(joint, np.zeros(2), 1, 8, threads=1)
        packed = compiled.pack(joint, (3,))
        y = np.array([0.3, -1.2, 2.0, 0.5, 0.0, -0.7])
        got = compiled.lanes_rhs(packed.law, packed.gravity, packed.params, 1.0 / packed.params[:, 0], 0.8, y)
        ref = np.concatenate([joint.rhs(0.8, np.array([y[i], y[3 + i]])) for i in range(3)]).reshape(3, 2).T.ravel()
        print(json.dumps({"rhs": len(compiled._rhs.signatures), "torque": len(compiled.joint_torque.signatures),
                          "error": float(np.max(np.abs(got - ref)))}))
    """, tmp_path / "numba"))
    assert out["rhs"] == 1 and out["torque"] == 1
    assert out["error"] <= 1e-14


def test_two_processes_on_an_empty_cache_compile_a_kernel_once(tmp_path):
    """Two processes (the pool's workers at a study's start) reach the same kernel at the same moment on an
    empty cache: one compiles, the other waits for it and loads from the disk cache; both get the same numbers."""
    code = """
        import pathlib
        here, other = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
        here.touch()
        while not other.exists():  # start the call together
            time.sleep(0.001)
        states = compiled.rk4_grid_batch(joint, np.linspace(0.0, 3.0, 7), np.array([0.3, 0.0]), 0.01, threads=1)
        print(json.dumps({"compiles": [c for c in compiles if c.startswith("_advance_kernel")],
                          "states": states.tolist()}))
    """
    procs = [start(code, tmp_path / "numba", str(tmp_path / a), str(tmp_path / b)) for a, b in (("a", "b"), ("b", "a"))]
    outs = [finish(p) for p in procs]
    assert sorted(len(o["compiles"]) for o in outs) == [0, 1]
    assert outs[0]["states"] == outs[1]["states"]
