"""Project folders and CLI defaults, in a module that imports nothing heavy.

The command modules read these while building ``cjoint --help``; keeping them here (not
in the pandas/pydantic modules that use them) keeps start-up fast.
"""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
REFERENCE_DIR = ROOT / "results" / "reference"  # committed reference data (claims, series)
BASELINE_DIR = ROOT / "results" / "baseline"  # committed accepted results, diffed in CI

# `cjoint diff` defaults: numbers of one code on two machines agree far better than this
DIFF_ATOL = 1e-9
DIFF_RTOL = 1e-6
DIFF_XTOL = 0.0

LOCK_NAME = ".cjoint.lock"  # in a study folder while a run writes it (runner.files.FolderLock)
#: names a study folder may not take: the results folder's own files (``cjoint run`` writes index.html,
#: ``cjoint diff`` diff-report.md) and the project's committed folders under results/
RESERVED_NAMES = ("index.html", "diff-report.md", "reference", "baseline", LOCK_NAME)


def reserved_name_problem(name: str) -> str | None:
    """Why ``name`` cannot be a study folder (it would overwrite or be taken for the run's own files), or None."""
    if name.lower() in RESERVED_NAMES:
        return (f"study name {name!r} is reserved: the results folder holds a file or folder of that name "
                f"(reserved: {', '.join(RESERVED_NAMES[:4])}); choose another name")
    return None
