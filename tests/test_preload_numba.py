"""The forkserver's preload readies numba's CPU target (``compiled.ready_target``) so that pool workers
do not each pay it: it must start no thread (forked children must not inherit any), and a child forked
after it must run the compiled kernels with the same numbers as the parent."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

pytest.importorskip("numba")

SCRIPT = textwrap.dedent("""
    import multiprocessing as mp, os
    import numpy as np
    from fmu_src.model import compiled, PendulumJoint, Harmonic, PolynomialTorque, Gravity
    ready = compiled.ready_target
    compiled.ready_target = lambda: None  # the forkserver's imports without it ...
    from runner.kinds import _preload
    before = len(os.listdir("/proc/self/task"))
    ready()  # ... and then it
    after = len(os.listdir("/proc/self/task"))
    joint = PendulumJoint(1.0, 0.1, PolynomialTorque(1.0, 0.5), Gravity("exact", 0.1, 1.0), Harmonic(0.4, 1.3))
    def run(queue=None):
        out = compiled.rk4_grid_batch(joint, np.linspace(0.0, 5.0, 51), np.array([0.3, 0.0]), 0.01, threads=1)
        if queue is not None:
            queue.put(out.tobytes())
        return out.tobytes()
    queue = mp.get_context("fork").SimpleQueue()
    child = mp.get_context("fork").Process(target=run, args=(queue,))
    child.start(); child.join(60)
    print(before, after, child.exitcode, queue.get() == run())
""")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="counts threads in /proc")
def test_preload_starts_no_thread_and_forked_children_run_kernels():
    out = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    before, after, exitcode, same = out.stdout.split()
    assert before == after
    assert exitcode == "0" and same == "True"


def test_the_forkserver_preload_readies_the_target():
    script = ("from runner.kinds import _preload\n"
              "from numba.core.registry import cpu_target\n"
              "import time; t = time.perf_counter(); cpu_target.target_context.refresh()\n"
              "print(time.perf_counter() - t < 0.05)")  # a second refresh is a no-op
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["True"]
