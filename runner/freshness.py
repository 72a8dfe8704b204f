"""Whether a study's figures and claim verdicts are up to date, so that a re-run need not redraw them.

A fully cached re-run of the thesis studies spent almost all of its time in matplotlib,
redrawing figures of results that had not changed. Each of these outputs is now recorded
with a digest of everything it is drawn from, and is redrawn unless that digest is unchanged
and every file it wrote is still there. The digest covers

- the code: every .py, .c and .h file of the ``runner`` and ``fmu_src`` packages (any change
  of code redraws; no guessing which modules a figure happens to read), and the versions of
  the libraries that draw and judge;
- the study's data: the manifest without the columns a reuse rewrites (``VOLATILE``), with
  its metadata (units, title, sweep), units.json, and the bytes of every case file;
- for verdicts also every file of the reference folder (claims files and reference data).

The files an output wrote are recorded with their SHA-256 too: one changed or missing since
(overwritten by a failed report, deleted by hand) makes the output stale.

What is cheap is always rewritten: the manifest, provenance.json, report.html (it shows
the run's provenance and wall times) and the index. The stamps are kept in the study
folder (``STAMP_NAME``); an entry is removed before its output is redrawn and written only
after it succeeded, so a failed or interrupted drawing never leaves a stamp that hides it.
"""

from __future__ import annotations

import hashlib
import json
from functools import lru_cache
from pathlib import Path
from typing import Any, Callable

from .files import atomic_write_bytes
from .paths import ROOT

STAMP_NAME = "outputs.json"
VOLATILE = ("wall_time_s", "cached")  # manifest columns that change when a case is reused, not its result
CODE_ROOTS = ("runner", "fmu_src")
CODE_SUFFIXES = (".py", ".c", ".h")
LIBRARIES = ("matplotlib", "numpy", "pandas", "pyarrow", "scipy", "pint")


@lru_cache(maxsize=1)
def code_digest() -> str:
    """SHA-256 over the project's code and the versions of the libraries that draw and judge."""
    from importlib import metadata

    h = hashlib.sha256()
    for folder in CODE_ROOTS:
        for path in sorted(p for p in (ROOT / folder).rglob("*") if p.suffix in CODE_SUFFIXES):
            h.update(path.relative_to(ROOT).as_posix().encode() + b"\0")
            h.update(path.read_bytes())
    for name in LIBRARIES:
        try:
            h.update(f"{name}={metadata.version(name)}\0".encode())
        except metadata.PackageNotFoundError:
            h.update(f"{name} absent\0".encode())
    return h.hexdigest()


def _update_with_files(h: "hashlib._Hash", files: list[Path], base: Path) -> None:
    for path in files:
        h.update(path.relative_to(base).as_posix().encode() + b"\0")
        h.update(hashlib.sha256(path.read_bytes()).digest())


def study_data_digest(folder: Path) -> str:
    """SHA-256 of what a study's outputs are drawn from: the manifest (less ``VOLATILE``), units.json, case files."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    folder = Path(folder)
    table = pq.read_table(folder / "cases.parquet")
    table = table.drop_columns([c for c in VOLATILE if c in table.column_names])
    sink = pa.BufferOutputStream()
    with pa.ipc.new_stream(sink, table.schema) as writer:  # schema metadata (units, title, sweep) included
        writer.write_table(table)
    h = hashlib.sha256(sink.getvalue().to_pybytes())
    extra = [folder / "units.json"] if (folder / "units.json").is_file() else []
    _update_with_files(h, extra + sorted((folder / "cases").glob("*.parquet")), folder)  # batch and old-layout files
    return h.hexdigest()


def reference_digest(reference_dir: Path) -> str:
    """SHA-256 of every file under the reference folder (claims files and the data they compare with)."""
    h = hashlib.sha256(b"reference\0")  # the files' names and contents, not where the folder is
    if Path(reference_dir).is_dir():
        _update_with_files(h, sorted(p for p in Path(reference_dir).rglob("*") if p.is_file()), Path(reference_dir))
    return h.hexdigest()


def inputs_digest(folder: Path, *parts: str) -> str:
    """The digest an output of ``folder`` is recorded with: code, study data and any further ``parts``."""
    h = hashlib.sha256(code_digest().encode())
    h.update(study_data_digest(folder).encode())
    for part in parts:
        h.update(b"\0" + part.encode())
    return h.hexdigest()


def _read(folder: Path) -> dict[str, Any]:
    try:
        data = json.loads((Path(folder) / STAMP_NAME).read_text())
        return data if isinstance(data, dict) else {}
    except (OSError, ValueError):
        return {}


def _write(folder: Path, data: dict[str, Any]) -> None:
    atomic_write_bytes(Path(folder) / STAMP_NAME, json.dumps(data, indent=1, sort_keys=True).encode())


def _sha(path: Path) -> str | None:
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError:
        return None


def fresh(folder: Path, output: str, digest: str) -> dict[str, Any] | None:
    """The recorded entry of ``output`` when it was drawn from ``digest`` and its files are all there as written
    (same SHA-256: a file overwritten since, say by a failed report, makes the output stale), else None."""
    entry = _read(folder).get(output)
    if not isinstance(entry, dict) or entry.get("digest") != digest:
        return None
    files = entry.get("files")
    if not isinstance(files, dict) or not all(isinstance(f, str) and _sha(Path(folder) / f) == sha
                                              for f, sha in files.items()):
        return None
    return entry


def forget(folder: Path, output: str) -> None:
    """Remove the stamp of ``output`` (before redrawing it: a failure must leave no stamp behind)."""
    data = _read(folder)
    if data.pop(output, None) is not None:
        _write(folder, data)


def record(folder: Path, output: str, digest: str, files: list[Path], **extra: Any) -> None:
    """Stamp ``output`` as drawn from ``digest`` into ``files`` (paths inside ``folder``)."""
    folder = Path(folder)
    data = _read(folder)
    base = folder.resolve()
    names = [Path(f).resolve().relative_to(base).as_posix() for f in files]
    data[output] = {"digest": digest, "files": {name: _sha(folder / name) for name in names}, **extra}
    _write(folder, data)


def redraw_if_stale(folder: Path, output: str, digest: str, draw: Callable[[], list[Path]]) -> list[Path]:
    """The files of ``output``: those recorded when it is fresh, else ``draw()``'s (then stamped)."""
    folder = Path(folder)
    entry = fresh(folder, output, digest)
    if entry is not None:
        return [folder / f for f in entry["files"]]
    forget(folder, output)
    files = draw()
    record(folder, output, digest, files)
    return files


def plot_if_stale(kind: str, store) -> list[Path]:
    """``plot_study`` for a study folder, skipped when its figures are up to date (``redraw_if_stale``)."""
    from .plotting import plot_study
    from .store import StoredStudy

    return redraw_if_stale(store.dir, "plots", inputs_digest(store.dir, "plots", kind),
                           lambda: plot_study(kind, StoredStudy.open(store)))
