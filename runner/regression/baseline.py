"""Accepting results into the baseline (results/baseline/), which ``cjoint diff`` and CI compare against.

The baseline holds manifests, case data files (batch files, or one file per case in folders of
the previous layout), provenance and verdicts of studies that are
small and fast enough to re-run in CI (``update_baseline``), and ``studies.txt`` listing
their study files, which ``.ci/run`` re-runs. Case files are kept at full resolution: a
downsampled baseline would need interpolation tolerances that hide real changes.
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

from ..paths import BASELINE_DIR, ROOT
from ..reference.verdicts_file import VERDICTS_NAME
from ..store import StudyStore, atomic_write_bytes
from .results_diff import study_names

STUDY_LIST = "studies.txt"
MAX_STUDY_BYTES = 1_000_000
MAX_TOTAL_BYTES = 5_000_000
MAX_STUDY_SECONDS = 30.0  # a study that takes longer is too slow to re-run in CI


@dataclass(frozen=True)
class BaselineEntry:
    """A study of this run offered to the baseline: its study file, how long it ran, how many cases failed."""

    name: str
    study_file: Path
    wall_time_s: float
    failed: int


def folder_bytes(folder: Path) -> int:
    return sum(p.stat().st_size for p in _baseline_files(folder))


def _baseline_files(folder: Path) -> list[Path]:
    """What the baseline keeps of a study: the manifest, the case data files, the provenance and the
    verdicts (no plots, no HTML)."""
    files = [folder / "cases.parquet", folder / "provenance.json", folder / VERDICTS_NAME]
    return [f for f in files if f.exists()] + [Path(p) for p in StudyStore(folder.parent, folder.name).data_files()]


def update_baseline(results: Path, entries: list[BaselineEntry], baseline: Path = BASELINE_DIR) -> list[str]:
    """Copy accepted studies from ``results`` into ``baseline`` and list their study files; returns messages.

    Studies are taken smallest first. A study is accepted when every case succeeded, its files
    fit ``MAX_STUDY_BYTES`` and
    the baseline's total stays under ``MAX_TOTAL_BYTES``, and it ran within
    ``MAX_STUDY_SECONDS`` (CI re-runs it). Others are skipped with the reason.
    """
    baseline = Path(baseline)
    baseline.mkdir(parents=True, exist_ok=True)
    listed = _read_list(baseline)
    messages = []
    # smallest first, so that the size cap keeps as many studies as it can (not the first alphabetically)
    for entry in sorted(entries, key=lambda e: folder_bytes(Path(results) / e.name)):
        source = Path(results) / entry.name
        size = folder_bytes(source)
        others = sum(folder_bytes(p) for n, p in study_names(baseline).items() if n != entry.name)
        why = (f"{entry.failed} cases failed" if entry.failed else
               f"{size / 1e6:.2f} MB exceeds {MAX_STUDY_BYTES / 1e6:.1f} MB" if size > MAX_STUDY_BYTES else
               f"the baseline would exceed {MAX_TOTAL_BYTES / 1e6:.0f} MB" if others + size > MAX_TOTAL_BYTES else
               f"it ran {entry.wall_time_s:.0f} s, more than {MAX_STUDY_SECONDS:.0f} s"
               if entry.wall_time_s > MAX_STUDY_SECONDS else "")
        if why:
            messages.append(f"baseline: {entry.name} not accepted: {why}")
            continue
        target = StudyStore(baseline, entry.name).dir
        if target.exists():
            shutil.rmtree(target)
        (target / "cases").mkdir(parents=True)
        for f in _baseline_files(source):
            shutil.copy2(f, target / f.relative_to(source))
        listed[entry.name] = _relative(entry.study_file)
        messages.append(f"baseline: {entry.name} accepted ({size / 1e3:.0f} kB, {entry.wall_time_s:.1f} s)")
    _write_list(baseline, {n: f for n, f in listed.items() if n in study_names(baseline)})
    return messages


def _relative(path: Path) -> str:
    path = Path(path).resolve()
    return path.relative_to(ROOT).as_posix() if ROOT in path.parents else str(path)


def _read_list(baseline: Path) -> dict[str, str]:
    """studies.txt: ``<study file>  # <study name>`` per line."""
    path = baseline / STUDY_LIST
    out = {}
    if path.exists():
        for line in path.read_text().splitlines():
            file, _, name = line.partition("#")
            if file.strip() and name.strip():
                out[name.strip()] = file.strip()
    return out


def _write_list(baseline: Path, listed: dict[str, str]) -> None:
    lines = ["# study files that .ci/run re-runs and diffs against this folder (cjoint run --update-baseline)"]
    lines += [f"{file}  # {name}" for name, file in sorted(listed.items())]
    atomic_write_bytes(baseline / STUDY_LIST, ("\n".join(lines) + "\n").encode())
