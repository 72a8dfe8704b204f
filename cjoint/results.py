"""Read a stored study as pandas DataFrames whose ``attrs`` carry units and the study's description."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any, Union

if TYPE_CHECKING:  # pandas is imported on first call, not on `import cjoint`
    import pandas as pd

StudyDir = Union[str, "os.PathLike[str]", Any]  # a path, or what cjoint.run returned (has .folder)


def _folder(study_dir: StudyDir) -> os.PathLike[str] | str:
    return getattr(study_dir, "folder", study_dir)


def load(study_dir: StudyDir) -> pd.DataFrame:
    """The manifest of a finished study: one row per case (status, error, parameters, derived scalars).

    ``attrs``: ``units`` (column -> SI unit, for the columns that have one), ``study`` (name),
    ``kind``, ``title``, ``source``, ``reference``, ``swept`` (the swept parameter columns),
    ``parameters`` (column -> value of the parameters equal in every case), ``scalars``
    (the derived result columns) and ``provenance`` (provenance.json: commit, versions, times).

        >>> cases = cjoint.load("results/ch4_fig4_5b_damping")            # doctest: +SKIP
        >>> cases[["model.damping", "amplitude_max"]]                       # doctest: +SKIP
        >>> cases.attrs["units"]["amplitude_max"]                           # doctest: +SKIP
        'rad'

    Raises FileNotFoundError when the folder is not a study folder (no cases.parquet).
    """
    from runner.frames import manifest_frame

    return manifest_frame(_folder(study_dir))


def load_case(study_dir: StudyDir, case: int) -> pd.DataFrame:
    """One case's stored columns (a time series with ``time`` first, or a kind's table).

    ``case`` is the manifest's ``case`` number. ``attrs``: ``units``, ``study``, ``case``,
    ``kind``, ``scalars`` (the case's derived scalars, also in the manifest row) and
    ``scalar_units``.

        >>> series = cjoint.load_case("results/fig4_2_linear_tau2", 0)    # doctest: +SKIP
        >>> series.attrs["units"]["omega"]                                  # doctest: +SKIP
        'rad/s'

    Reads the case's rows of the batch file that holds it (or its own file in a folder of the
    previous layout). Raises FileNotFoundError naming the case's status and error when it is not
    stored (a failed case) or the study has no such case.
    """
    from runner.frames import case_frame

    return case_frame(_folder(study_dir), case)
