"""Export a stored study as CSV (headers ``name [unit]``) or JSON records, for tools that do not read Parquet.

Layout under the export folder (default ``<study>/export/``):

    cases.csv                 the manifest, one row per case
    cases/case-0000.csv       each stored case (one file per case, whatever the results' layout)
    units.json                column -> unit of the manifest and of the case files

JSON writes the same files as ``.json`` lists of records (``pandas.read_json(f, orient="records")``)
with plain column names; the units are in units.json for both formats. Every file is written
to a temporary name and renamed, and every path is checked to stay inside the export folder.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from .frames import case_frames, manifest_frame, study_store, study_units
from .store import StoreError, atomic_write_bytes

FORMATS = ("csv", "json")
EXPORT_DIR = "export"


@dataclass
class Exported:
    """What ``export_study`` wrote."""

    folder: Path
    files: list[Path] = field(default_factory=list)


def header(name: str, unit: str | None) -> str:
    """A CSV column header: ``theta [rad]``; a column without a unit keeps its bare name."""
    return f"{name} [{unit}]" if unit else name


def export_study(study_dir: Path, fmt: str = "csv", out: Path | None = None) -> Exported:
    """Write the manifest and every stored case of ``study_dir`` as ``fmt`` files under ``out``."""
    if fmt not in FORMATS:
        raise ValueError(f"unknown export format {fmt!r}: choose one of {', '.join(FORMATS)}")
    store = study_store(study_dir)
    out = Path(out) if out is not None else store.dir / EXPORT_DIR
    if out.resolve() == store.dir.resolve():
        raise StoreError(f"cannot export into the study folder {out} itself: choose a subfolder or another folder")
    if out.exists() and not out.is_dir():
        raise StoreError(f"cannot export into {out}: it is a file")
    (out / "cases").mkdir(parents=True, exist_ok=True)
    done = Exported(out)
    manifest = manifest_frame(store.dir)
    units = study_units(store.dir)
    done.files.append(_write(manifest, out, Path(f"cases.{fmt}"), fmt))
    keep = set()
    for frame in case_frames(store, store.stored_cases()):
        case = frame.attrs["case"]
        name = Path("cases") / f"case-{case:04d}.{fmt}"
        keep.add(name.name)
        done.files.append(_write(frame, out, name, fmt))
    for stale in (out / "cases").glob(f"case-[0-9][0-9][0-9][0-9].{fmt}"):  # of an earlier export with more cases
        if stale.name not in keep:
            stale.unlink()
    done.files.append(_inside(out, out / "units.json"))
    atomic_write_bytes(done.files[-1], (json.dumps(units, indent=2, sort_keys=True) + "\n").encode())
    return done


def _write(frame: pd.DataFrame, out: Path, relative: Path, fmt: str) -> Path:
    path = _inside(out, out / relative)
    if fmt == "csv":
        units = frame.attrs.get("units", {})
        lists = [c for c in frame.columns if frame[c].map(lambda v: getattr(v, "ndim", 0) == 1).any()]
        frame = frame.assign(**{c: frame[c].map(_json_list) for c in lists})  # "[0.948, 0.052]", every digit
        table = frame.rename(columns={c: header(c, units.get(c)) for c in frame.columns})
        data = table.to_csv(index=False, lineterminator="\n").encode()
    else:
        data = json.dumps(_records(frame), allow_nan=False).encode()
    atomic_write_bytes(path, data)
    return path


def _records(frame: pd.DataFrame) -> list[dict]:
    """Rows as dicts of plain Python values; NaN becomes null (JSON has no NaN)."""
    rows = frame.astype(object).where(frame.notna(), None).to_dict(orient="records")
    return [{k: (None if isinstance(v, float) and math.isnan(v) else _plain(v)) for k, v in row.items()}
            for row in rows]


def _json_list(value):
    """A list column's cell as JSON ("[3, 1]"), which csv readers leave as text and json.loads reads back
    exactly (numpy's own text of an array rounds to 8 digits)."""
    return json.dumps(_plain(value)) if getattr(value, "ndim", 0) == 1 else value


def _plain(value):
    """numpy scalars -> Python scalars, arrays (list columns such as ``probes``) -> lists."""
    if hasattr(value, "tolist") and getattr(value, "ndim", 0):
        return value.tolist()
    return value.item() if hasattr(value, "item") else value


def _inside(root: Path, path: Path) -> Path:
    root_r, path_r = root.resolve(), path.resolve()
    if root_r not in path_r.parents:
        raise StoreError(f"refusing to write {path} outside the export folder {root}")
    return path
