"""`cjoint schema`, `validate` and `--help` load only what they use (issue #14 "Speed").

The integrators (numba's kernels, scipy.integrate), the plots, FMPy and Dask cost seconds to
import and are needed only where a case runs or a figure is drawn; a kind module imports them
inside its compute functions. Each command runs in a fresh interpreter that writes, at exit,
the names in its ``sys.modules`` (``-X importtime`` would miss modules loaded by importlib).
"""

from __future__ import annotations

import json
import re
import subprocess
import sys

import pytest
from conftest import ROOT

HEAVY = ("numba", "scipy.integrate", "matplotlib", "fmpy", "dask")
# what reading results costs (`import pandas, pyarrow.parquet`) and pint's unit registry: validation needs neither
# (the usual unit spellings have pint's factors in runner.units.KNOWN_FACTORS; a plain record is read without pandas)
READERS = ("pandas", "pyarrow", "pint")
# `python -m runner.cli ARGS` that records sys.modules when the command has finished (atexit runs after sys.exit)
PROBE = """
import atexit, json, runpy, sys
record, args = sys.argv[1], sys.argv[2:]
atexit.register(lambda: open(record, "w").write(json.dumps(sorted(sys.modules))))
sys.argv = ["cjoint", *args]
runpy.run_module("runner.cli", run_name="__main__")
"""


@pytest.fixture
def run_cli(tmp_path):
    def run(*args: str) -> tuple[str, set[str]]:
        """stdout of the command run from the project root, and the modules loaded by its end."""
        record = tmp_path / "modules.json"
        out = subprocess.run([sys.executable, "-c", PROBE, str(record), *args], cwd=ROOT,
                             capture_output=True, text=True, check=False, timeout=300)
        assert out.returncode == 0, out.stderr[-3000:]
        return out.stdout, set(json.loads(record.read_text()))

    return run


def heavy_in(modules: set[str], heavy: tuple[str, ...] = HEAVY) -> list[str]:
    return sorted(m for m in modules if any(m == h or m.startswith(h + ".") for h in heavy))


def test_schema_leaves_the_integrators_and_readers_unloaded(run_cli):
    stdout, modules = run_cli("schema")
    assert {"pydantic", "runner.kinds.forced_response", "runner.kinds.regime_map"} <= modules  # the log is read
    assert '"cjoint study file"' in stdout
    assert heavy_in(modules, HEAVY + READERS) == []


def test_validate_of_every_kind_leaves_the_integrators_and_readers_unloaded(run_cli):
    """The thesis studies name every kind, so each kind's schema and validators run here."""
    from runner.kinds import load_kinds

    stdout, modules = run_cli("validate", "studies/thesis")
    validated = set(re.findall(r"^ok: \S+ \((\w+),", stdout, flags=re.M))
    assert validated == set(load_kinds())
    assert "ch5_1_damping_identification.yaml (damping_identification" in stdout  # its measured record was read
    assert heavy_in(modules, HEAVY + READERS) == []


@pytest.mark.parametrize("args", [["--help"], ["run", "--help"]])
def test_help_loads_neither_the_schemas_nor_the_integrators(run_cli, args):
    stdout, modules = run_cli(*args)
    assert stdout.startswith("usage: cjoint")
    assert heavy_in(modules) == [] and "pydantic" not in modules


def test_a_cached_run_leaves_the_integrators_and_plots_unloaded(run_cli, tmp_path):
    """A re-run whose case and figures are current reads results; it computes and draws nothing."""
    study, out = "studies/thesis/fig2_5_torque_fit_N3_F20.yaml", str(tmp_path / "results")
    run_cli("run", study, "--out", out, "-q")  # computes the case and draws its figures
    stdout, modules = run_cli("run", study, "--out", out)
    assert "1 reused" in stdout
    assert heavy_in(modules) == []


def test_the_figure_families_leave_the_integrators_unloaded():
    """Drawing reads stored results: importing every figure family loads no integrator (scipy.integrate
    alone costs ~0.6 s in each process that draws, e.g. a small sweep's main process)."""
    probe = ("import json, sys; from runner.plotting import load_plots; load_plots(); "
             "print(json.dumps(sorted(sys.modules)))")
    out = subprocess.run([sys.executable, "-c", probe], cwd=ROOT, capture_output=True, text=True, check=True,
                         timeout=300)
    modules = set(json.loads(out.stdout))
    assert "runner.plotting.harmonic_balance" in modules
    assert heavy_in(modules, ("numba", "scipy.integrate", "fmpy", "dask")) == []
