"""Small multi-study runs for the tests of the run loop (one pool per run, drawing beside computing)."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

# four cheap free-vibration cases (a sweep of the cubic coefficient); {name} is the study's name
STUDY = """\
name: {name}
kind: free_vibration
model:
  inertia: 1.0
  damping: 0.05
  torque: {{law: polynomial, a: 1.0, y: 0.5}}
initial: {{theta: 1.0}}
simulation: {{t_end: 5, dt: 0.02}}
sweep:
  parameters:
    model.torque.y: [0.5, 1.0, 1.5, 2.0]
"""


ONE_CASE = "    model.torque.y: [0.5, 1.0, 1.5, 2.0]\n"  # write_studies(cases=...): this line's sweep is cut


def write_studies(tmp_path: Path, *names: str, cases: dict[str, int] | None = None) -> Path:
    """A folder ``tmp_path/studies`` with one ``STUDY`` file per name (``cases``: name -> 1..4 cases)."""
    folder = tmp_path / "studies"
    folder.mkdir()
    values = ["0.5", "1.0", "1.5", "2.0"]
    for name in names:
        text = STUDY.format(name=name)
        count = (cases or {}).get(name, 4)
        text = text.replace(ONE_CASE, f"    model.torque.y: [{', '.join(values[:count])}]\n")
        (folder / f"{name}.yaml").write_text(text)
    return folder


def assert_same_results(together: Path, alone: Path, names: list[str]) -> None:
    """The studies ``names`` of two results folders hold the same cases (columns, units, key and content
    digest per case; batch file names differ), the same manifests less their volatile columns and, where
    they were written, the same verdicts."""
    import json

    import pandas as pd

    from runner.execution import VOLATILE_COLUMNS
    from runner.store import StudyStore

    def manifest(study: Path) -> pd.DataFrame:
        m = pd.read_parquet(study / "cases.parquet")
        return m[[c for c in m.columns if c not in VOLATILE_COLUMNS]]

    for name in names:
        stores = StudyStore(together, name), StudyStore(alone, name)
        cases = stores[0].stored_cases()
        assert cases and cases == stores[1].stored_cases(), name
        for case in cases:
            (frame_a, units_a), (frame_b, units_b) = (s.read_case(case, verify=True) for s in stores)
            pd.testing.assert_frame_equal(frame_a, frame_b, check_exact=True)
            assert units_a == units_b
            meta_a, meta_b = (s.case_meta(case) for s in stores)
            assert {k: meta_a[k] for k in ("key", "digest")} == {k: meta_b[k] for k in ("key", "digest")}
        pd.testing.assert_frame_equal(manifest(together / name), manifest(alone / name), check_exact=True)
        verdicts = [together / name / "verdicts.json", alone / name / "verdicts.json"]
        assert verdicts[0].exists() == verdicts[1].exists()
        if verdicts[0].exists():
            first, second = (json.loads(v.read_text()) for v in verdicts)
            assert first == second and first["claims"]


def group_alive(pgid: int) -> bool:
    """Whether any process of the process group ``pgid`` is still there."""
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


def launch_run(args: list[str], env: dict[str, str], log: Path) -> subprocess.Popen:
    """`cjoint run ARGS` in its own process group (stdout piped, stderr into ``log``), not waited for."""
    with open(log, "w") as err:
        return subprocess.Popen([sys.executable, "-m", "runner.cli", "run", *args], start_new_session=True,
                                env={**os.environ, **env}, stdout=subprocess.PIPE, stderr=err, text=True)


def wait_until(condition, what: str, timeout: float = 120.0) -> None:
    """Poll ``condition`` every 50 ms; fail the test naming ``what`` after ``timeout`` seconds."""
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        time.sleep(0.05)
