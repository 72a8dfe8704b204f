"""Everything checked before a run starts, shared by `cjoint run` and `cjoint.run`.

A run either starts with every study valid, every kind able to use the backend asked for,
every output folder writable and every claims file readable, or it writes nothing: the
same promise from the command line and from Python, so both call this one function.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Iterable


def load_checked_studies(targets: Iterable[Path], overrides: dict[str, Any], backend: str | None,
                         reference_dir: Path, out: Path | str, local_copy: Path | None = None) -> list:
    """Load and validate the study files, then check backends, output folders and claims files.

    ``out`` is a results folder or an object store URL; ``local_copy`` the local folder a URL
    run copies its results into for plots and reports.

    Raises ``StudyError`` (or the kinds' ``UnsupportedBackend``) on the first problem found.
    """
    from .kinds import check_backends
    from .reference.claims_file import claims_of_study
    from .study import load_studies

    studies = load_studies(list(targets), overrides)
    check_backends(studies, backend)  # every kind runs on the backend asked for
    check_outputs(studies, out)
    if local_copy is not None:  # a URL run's local copy: checked like a results folder
        check_outputs(studies, Path(local_copy))
    for study in studies:  # a broken claims file stops the run before anything is written, like a broken study
        if study.spec.reference:
            claims_of_study(study.name, study.spec.reference, reference_dir,
                            named_by=_where(*_key_line(study, "reference")))
    return studies


def check_outputs(studies, out: Path | str) -> None:
    """Every study's folder can be written: its name is not reserved, no symlink is in the way (exit 2 first).

    ``out`` is a local folder or an object store URL (``runner.locations.out_location``); for a URL,
    the store must answer (credentials, endpoint, bucket) before anything runs."""
    from .locations import OutLocationError, is_url, out_location
    from .store import StoreError, open_store
    from .study import StudyError
    from .study.problems import Problem

    try:
        out = out_location(out) if isinstance(out, str) else Path(out)
    except OutLocationError as exc:
        raise StudyError([Problem("--out", None, "", str(exc))]) from None
    if is_url(out):
        problem = _unreachable(out)
        if problem:
            raise StudyError([Problem("--out", None, "", problem)])
    problems = []
    for study in studies:
        try:
            open_store(out, study.name).check_layout()
        except StoreError as exc:
            problems.append(Problem(*_key_line(study, "name"), "name", str(exc)))
    if problems:
        raise StudyError(problems)


def _unreachable(url: str) -> str | None:
    """Why the object store of ``url`` cannot be listed (no credentials, no endpoint, no bucket), or None."""
    from .locations import IN_PROCESS, protocol_of
    from .object_store import url_filesystem

    if protocol_of(url) in IN_PROCESS:
        return None
    try:
        fs, path = url_filesystem(url)
        fs.ls(path.split("/", 1)[0])
    except FileNotFoundError:
        return f"{url}: the bucket does not exist (create it first; cjoint does not create buckets)"
    except Exception as exc:  # noqa: BLE001 - credentials, network, permissions: said, not raised
        return f"{url}: the object store does not answer: {type(exc).__name__}: {exc}"
    return None


def _key_line(study, key: str) -> tuple[str, int | None]:
    """The file and line of a top-level key of a study file (``--set`` when the command line set it)."""
    from .reference.claims_file import line_of_key

    if key in (study.overrides or {}):
        return "--set", None
    return str(study.path), line_of_key(study.path, key)


def _where(file: str, line: int | None) -> str:
    return f"{file}:{line}" if line else file
