"""Everything checked before a run starts, shared by `cjoint run` and `cjoint.run`.

A run either starts with every study valid, every kind able to use the backend asked for
and every claims file readable, or it writes nothing: the same promise from the command
line and from Python, so both call this one function.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Iterable


def load_checked_studies(targets: Iterable[Path], overrides: dict[str, Any], backend: str | None,
                         reference_dir: Path) -> list:
    """Load and validate the study files, then check backends and claims files; raises on the first problem."""
    from .kinds import check_backends
    from .reference.claims_file import claims_of_study
    from .study import load_studies

    studies = load_studies(list(targets), overrides)
    check_backends(studies, backend)
    for study in studies:
        if study.spec.reference:
            claims_of_study(study.name, study.spec.reference, reference_dir)
    return studies
