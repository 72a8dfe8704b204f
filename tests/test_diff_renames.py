"""`cjoint diff` of results with issue 16's names against a baseline written with the old ones.

A frequency is named ``frequency`` since issue 16 (``omega`` is always an angular velocity),
and basin_map's attractor periods and shares are list columns instead of comma-joined
strings. An old baseline of the same results is the same, and a value that differs still
fails (runner/regression/encodings.py); an angular velocity keeps its name.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runner.cli import main
from runner.regression.encodings import new_name
from runner.store import StudyStore

W = np.linspace(1.0, 3.0, 21)
T = np.linspace(0.0, 2.0, 201)


def _sweep(root: Path, legacy: bool, shift: float = 0.0) -> Path:
    """A frequency_sweep study folder: one table case, the frequency scalars, in old or new names."""
    store = StudyStore(root, "sweep")
    store.prepare()
    amp = 1.0 / np.abs(4.0 - W**2 + 0.3j * W)
    freq = "omega" if legacy else "forcing_frequency"
    store.write_case(0, None, {freq: W + shift, "amplitude": amp}, {freq: "rad/s", "amplitude": "rad"},
                     {"case": 0, "scalars": {}})
    k = int(np.argmax(amp))
    names = ("omega_at_max_up", "probe0_omega") if legacy else ("frequency_at_max_up", "probe0_frequency")
    row = {"case": 0, "status": "ok", "error": "", "wall_time_s": 1.0, "cached": False, "key": "k",
           names[0]: float(W[k]) + shift, names[1]: 2.5, "amplitude_max_up": float(amp[k])}
    store.write_manifest([row], {names[0]: "rad/s", names[1]: "rad/s", "amplitude_max_up": "rad"},
                         {"study": "sweep", "kind": "frequency_sweep"})
    return store.dir


def _basins(root: Path, legacy: bool, shares=(0.6, 0.4)) -> Path:
    store = StudyStore(root, "basins")
    store.prepare()
    store.write_case(0, None, {"theta0": np.array([-1.0, 1.0]), "omega0": np.array([0.0, 0.0]),
                               "label": np.array([0, 1])}, {"theta0": "rad", "omega0": "rad/s"},
                     {"case": 0, "scalars": {}})
    periods = [1, 3]
    lists = ({"attractor_periods": ",".join(map(str, periods)),
              "attractor_shares": ",".join(f"{s:.4f}" for s in shares)} if legacy else
             {"attractor_periods": periods, "attractor_shares": list(shares)})
    row = {"case": 0, "status": "ok", "error": "", "wall_time_s": 1.0, "cached": False, "key": "k",
           "attractors": 2, **lists, "attractor0_omega": 0.25}
    store.write_manifest([row], {}, {"study": "basins", "kind": "basin_map"})
    return store.dir


def _diff(tmp_path: Path, results: Path, baseline: Path) -> int:
    return main(["diff", str(results), str(baseline), "--report", str(tmp_path / f"{baseline.name}.md")])


def test_old_names_are_read_as_the_new_ones():
    assert new_name("omega") == "forcing_frequency" and new_name("omega_forcing") == "forcing_frequency"
    assert new_name("omega_at_max_down") == "frequency_at_max_down"
    assert new_name("probe12_omega") == "probe12_frequency"
    assert new_name("rdiff_omega_at_max_up") == "rdiff_frequency_at_max_up"  # backend_comparison's columns
    assert new_name("omega_exact") == "frequency_exact"  # backbone
    for velocity in ("omega0", "strobe_omega", "attractor0_omega", "omega_final", "omega_motor", "initial.omega"):
        assert new_name(velocity) is None


def test_the_same_sweep_in_the_old_names_is_the_same(tmp_path, capsys):
    _sweep(tmp_path / "res", legacy=False)
    _sweep(tmp_path / "base", legacy=True)
    assert _diff(tmp_path, tmp_path / "res", tmp_path / "base") == 0
    assert "0 differences" in capsys.readouterr().out


def test_a_changed_frequency_in_the_old_names_still_fails(tmp_path, capsys):
    _sweep(tmp_path / "res", legacy=False)
    _sweep(tmp_path / "moved", legacy=True, shift=1e-3)
    assert _diff(tmp_path, tmp_path / "res", tmp_path / "moved") == 1
    out = capsys.readouterr().out
    assert "forcing_frequency" in out or "frequency_at_max_up" in out


def test_the_same_basins_with_comma_joined_lists_are_the_same(tmp_path, capsys):
    _basins(tmp_path / "res", legacy=False, shares=(7 / 12, 5 / 12))  # full precision against 4 decimals
    _basins(tmp_path / "base", legacy=True, shares=(7 / 12, 5 / 12))
    assert _diff(tmp_path, tmp_path / "res", tmp_path / "base") == 0
    assert "0 differences" in capsys.readouterr().out


@pytest.mark.parametrize("shares", [(0.5, 0.5), (0.6002, 0.3998)])
def test_different_basin_shares_still_fail(tmp_path, shares):
    _basins(tmp_path / "res", legacy=False)
    _basins(tmp_path / "base", legacy=True, shares=shares)
    assert _diff(tmp_path, tmp_path / "res", tmp_path / "base") == 1

