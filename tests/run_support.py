"""Small multi-study runs for the tests of the run loop (one pool per run, drawing beside computing)."""

from __future__ import annotations

import os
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


def write_studies(tmp_path: Path, *names: str) -> Path:
    """A folder ``tmp_path/studies`` with one ``STUDY`` file per name."""
    folder = tmp_path / "studies"
    folder.mkdir()
    for name in names:
        (folder / f"{name}.yaml").write_text(STUDY.format(name=name))
    return folder


def group_alive(pgid: int) -> bool:
    """Whether any process of the process group ``pgid`` is still there."""
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True
