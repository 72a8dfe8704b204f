"""What `--out` names: a local folder, or an object store URL (``s3://``, ``gs://``, ``memory://``...).

``out_location`` turns the text of ``--out`` into a local ``Path`` or a URL string that the
store opens through fsspec (``runner.object_store``). Anything URL-like that is not supported
is refused: ``Path("s3://bucket/x")`` would otherwise be the local folder ``s3:/bucket/x``,
and results meant for a bucket would silently land on the client's disk. ``file://`` is a local
folder (and gets the local store's guarantees: flock, temporary names, symlink checks).

Imports nothing heavy: `cjoint run --help` builds its parser from here.
"""

from __future__ import annotations

import re
from importlib.util import find_spec
from pathlib import Path

#: URL protocol -> (the fsspec implementation's module, the pip package that provides it)
SUPPORTED = {
    "s3": ("s3fs", "s3fs"), "s3a": ("s3fs", "s3fs"),
    "gs": ("gcsfs", "gcsfs"), "gcs": ("gcsfs", "gcsfs"),
    "az": ("adlfs", "adlfs"), "abfs": ("adlfs", "adlfs"),
    "memory": ("fsspec", "fsspec"),
}
#: protocols whose stores are one process's memory: only a run whose cases run in this process sees them
IN_PROCESS = {"memory"}
_SCHEME = re.compile(r"^([A-Za-z][A-Za-z0-9+.-]+):(//)?")  # two letters at least: "C:" is a Windows drive


class OutLocationError(ValueError):
    """`--out` names a location this runner cannot write (unsupported URL, missing package)."""


def protocol_of(text: str) -> str | None:
    """The URL protocol of ``text`` (lower case), or None for a plain path."""
    match = _SCHEME.match(str(text))
    return match.group(1).lower() if match else None


def is_url(location: object) -> bool:
    """Whether a store root is an object store URL (a ``str`` with a protocol), not a local folder."""
    return isinstance(location, str) and protocol_of(location) is not None


def out_location(text: str | Path) -> Path | str:
    """The local folder or the supported URL that ``text`` names; ``OutLocationError`` otherwise.

    A URL needs its filesystem's package (``s3fs`` for ``s3://``, ``gcsfs`` for ``gs://``): its
    absence is said here, naming the pip package, before anything is written."""
    if isinstance(text, Path):
        return text
    match = _SCHEME.match(text)
    if match is None:
        return Path(text)
    protocol, slashes = match.group(1).lower(), match.group(2)
    if protocol == "file":
        if not slashes:
            raise OutLocationError(f"--out {text!r}: write file:///absolute/path (or just the folder's path)")
        return Path(text[len("file://"):] or "/")
    if not slashes or protocol not in SUPPORTED:
        known = ", ".join(f"{p}://" for p in ("file", "s3", "gs", "az", "memory"))
        raise OutLocationError(f"--out {text!r} looks like a URL but is not one this runner writes to (supported: "
                               f"{known}); a local folder is a plain path")
    module, package = SUPPORTED[protocol]
    if find_spec(module) is None:
        raise OutLocationError(f"--out {text}: writing to {protocol}:// needs the Python package {package!r}: "
                               f"pip install {package}  (or pip install 'compliant-joint[s3]' for s3://)")
    rest = text[match.end():].strip("/")
    if protocol not in IN_PROCESS and not rest:
        raise OutLocationError(f"--out {text!r}: name a bucket (and optionally a prefix): {protocol}://BUCKET/PREFIX")
    if any(part in ("..", ".") for part in rest.split("/")):
        raise OutLocationError(f"--out {text!r}: '.' and '..' are not allowed in a URL's path")
    return f"{protocol}://{rest}"


def check_executor(location: Path | str, executor: str, workers: int | None) -> None:
    """A ``memory://`` store is this process's memory: refuse executors whose workers are other processes."""
    if is_url(location) and protocol_of(location) in IN_PROCESS and (executor != "local" or (workers or 0) > 1):
        raise OutLocationError(f"--out {location}: a memory:// store lives in this process only; its worker "
                               "processes could not write there. Use --executor local --workers 1.")


def default_report_dir(location: str) -> Path:
    """Where a URL run's local copy, plots and reports go unless told: results/<protocol>/<bucket>/<prefix>."""
    protocol = protocol_of(location) or "url"
    return Path("results") / protocol / location.split("://", 1)[1]
