"""Writing files so that neither a reader, a crash, a full disk nor a second run sees half of one.

- ``atomic_write``: write to a temporary name owned by this process, then rename; on any
  failure (a full disk, Ctrl-C) the temporary file is removed and the error names the path;
- ``remove_stale_temporaries``: temporary files whose writer process is gone (a killed run);
  those of a living process are left alone, as it may still rename them into place;
- ``table_digest``: a checksum of a table's content, stored in a case file and checked
  before the file is reused (a footer-intact file with flipped bytes reads as other data);
- ``FolderLock``: an exclusive ``flock`` on a lock file, so two runs never write one study.
"""

from __future__ import annotations

import errno
import fcntl
import hashlib
import json
import os
import re
import secrets
from pathlib import Path
from typing import Callable, TextIO

import pyarrow as pa

from .paths import LOCK_NAME  # defined beside the reserved names it belongs to

TMP_MARK = ".tmp-"
_TMP_PID = re.compile(re.escape(TMP_MARK) + r"(\d+)(-[0-9a-f]+)?$")


class StoreError(RuntimeError):
    """A result folder cannot be written or read as asked."""


def temporary_name(path: Path) -> Path:
    """A hidden name beside ``path`` that carries this process's id (and a random part, for threads)."""
    return path.with_name(f".{path.name}{TMP_MARK}{os.getpid()}-{secrets.token_hex(4)}")


def atomic_write(path: Path, write: Callable[[Path], None]) -> Path:
    """Call ``write(tmp)`` and rename ``tmp`` to ``path``; on failure remove ``tmp`` and re-raise.

    A full disk or another write error becomes a ``StoreError`` naming ``path`` (the writers'
    own messages, e.g. pyarrow's "Error writing bytes to file", do not say which file)."""
    path = Path(path)
    tmp = temporary_name(path)
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException as exc:
        tmp.unlink(missing_ok=True)
        if isinstance(exc, OSError) or _is_disk_error(exc):
            raise StoreError(f"cannot write {path}: {_reason(exc)}") from exc
        raise
    return path


def atomic_write_bytes(path: Path, data: bytes) -> None:
    atomic_write(path, lambda tmp: tmp.write_bytes(data))


def _is_disk_error(exc: BaseException) -> bool:
    """pyarrow reports a failed write as ArrowIOError/OSError, sometimes only in the message."""
    return isinstance(exc, pa.ArrowException) and ("errno" in str(exc).lower() or "space" in str(exc).lower())


def _reason(exc: BaseException) -> str:
    if getattr(exc, "errno", None) == errno.ENOSPC or "No space left" in str(exc):
        return "no space left on the device (free some space, then run again to resume)"
    return f"{type(exc).__name__}: {exc}"


def remove_stale_temporaries(folder: Path, pids: set[int] | None = None) -> int:
    """Remove temporary files in ``folder`` left by processes that are gone (or, with ``pids``,
    those of these processes only); returns how many. Never touches a living writer's file."""
    removed = 0
    if not folder.is_dir():
        return 0
    for tmp in folder.glob(f".*{TMP_MARK}*"):
        match = _TMP_PID.search(tmp.name)
        if match is None:
            continue
        pid = int(match.group(1))
        if (pids is not None and pid in pids) or (pids is None and not process_alive(pid)):
            tmp.unlink(missing_ok=True)
            removed += 1
    return removed


def process_alive(pid: int) -> bool:
    """Whether process ``pid`` exists and is not a zombie (a killed worker whose parent died too stays
    a zombie until something reaps it, and writes nothing any more)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # someone else's process: alive
        return True
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return True  # no /proc: trust kill(0)
    return stat.rpartition(")")[2].split()[:1] not in (["Z"], ["X"])


def table_digest(table: pa.Table) -> str:
    """SHA-256 of a table's content (names, types, values), the same for the table written and read back.

    Fixed-width columns without nulls hash their values' bytes; others their values as JSON."""
    h = hashlib.sha256()
    for field in table.schema:
        h.update(json.dumps([field.name, str(field.type)]).encode())
        column = table.column(field.name).combine_chunks()
        if column.null_count == 0 and (pa.types.is_integer(field.type) or pa.types.is_floating(field.type)
                                       or pa.types.is_boolean(field.type)):
            h.update(column.to_numpy(zero_copy_only=False).tobytes())
        else:
            h.update(json.dumps(column.to_pylist(), default=str).encode())
    return h.hexdigest()


class FolderLock:
    """An exclusive lock on ``folder/.cjoint.lock`` for as long as a run writes there.

    ``flock`` is released by the kernel when the holder exits, however it exits (a killed run
    never leaves a stale lock). A second run waits, saying who holds the lock."""

    def __init__(self, folder: Path):
        self.path = Path(folder) / LOCK_NAME
        self._file: TextIO | None = None

    def acquire(self, on_wait: Callable[[str], None] | None = None) -> "FolderLock":
        self.path.parent.mkdir(parents=True, exist_ok=True)
        handle = open(self.path, "a+")
        try:
            try:
                fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                if on_wait is not None:
                    handle.seek(0)
                    holder = handle.read().strip() or "another cjoint run"
                    on_wait(f"{self.path.parent} is in use by {holder}; waiting for it to finish (Ctrl-C to stop)")
                fcntl.flock(handle, fcntl.LOCK_EX)  # interruptible: Ctrl-C raises KeyboardInterrupt here
            handle.seek(0)
            handle.truncate()
            handle.write(f"cjoint run pid {os.getpid()}\n")
            handle.flush()
        except BaseException:
            handle.close()
            raise
        self._file = handle
        return self

    def release(self) -> None:
        if self._file is not None:
            self._file.close()  # closing the descriptor drops the flock
            self._file = None

    def __enter__(self) -> "FolderLock":
        return self.acquire()

    def __exit__(self, *exc) -> None:
        self.release()


PNG_COMPRESS_LEVEL = 1  # zlib level of figure PNGs: lossless at every level; 1 encodes in ~0.6 of the time of 6


def save_figure_atomically(fig, path: Path, **savefig_kwargs) -> Path:
    """``fig.savefig`` through ``atomic_write``: a stopped run or a full disk leaves no half-drawn PNG.

    The format comes from ``path``'s suffix (the temporary name has none). A PNG of a figure on the Agg
    canvas is drawn once (``_print_png_once``): the same pixels as ``savefig`` at about half its cost."""
    path = Path(path)
    fmt = path.suffix.lstrip(".") or "png"
    if fmt == "png" and set(savefig_kwargs) <= {"dpi"} and _on_agg(fig):
        return atomic_write(path, lambda tmp: _print_png_once(fig, tmp, savefig_kwargs.get("dpi")))
    return atomic_write(path, lambda tmp: fig.savefig(tmp, format=fmt, **savefig_kwargs))


def _on_agg(fig) -> bool:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    return isinstance(fig.canvas, FigureCanvasAgg)


def _print_png_once(fig, target: Path, dpi: float | None) -> None:
    """Draw ``fig`` once at ``dpi`` and write it as PNG.

    ``savefig`` draws a figure that has a layout engine twice: a dry run in which the engine places the axes,
    then the real drawing, whose own run of the engine is switched off. The Agg canvas's ``print_png`` draws
    once and runs the engine inside that drawing: byte-identical PNGs at the same zlib level (checked on every
    figure of the main job), minus the dry run, which cost about a third of each figure."""
    if dpi is not None:
        fig.set_dpi(dpi)
    fig.canvas.print_png(target, pil_kwargs={"compress_level": PNG_COMPRESS_LEVEL})
