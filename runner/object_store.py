"""A study's results in an object store (``s3://``, ``gs://``, ``memory://``...) through fsspec.

``UrlStudyStore`` is ``StudyStore`` with its file operations on an fsspec filesystem, so the
layout, the batch files' bytes, their digests, the manifest, provenance and units.json are
the same as in a local folder. What differs, and why:

- **no temporary names**: every file (a batch of cases: one PUT) is serialised in memory and stored with one PUT. An
  object store makes an object visible whole or not at all (a failed or killed upload leaves
  nothing under the name), which is what the local store gets from write-then-rename.
- **no flock**: object stores have none; ``ObjectLock`` is a lock object (see there).
- **credentials and endpoint** come from the filesystem's standard sources: for ``s3://`` the
  AWS variables (``AWS_ACCESS_KEY_ID``, ``AWS_SECRET_ACCESS_KEY``, ``AWS_ENDPOINT_URL`` for an
  S3-compatible server, ``AWS_PROFILE``...) or ``~/.aws``; for ``gs://`` Google's application
  default credentials. Dask workers that write into the store need them too.
"""

from __future__ import annotations

import json
import os
import posixpath
import socket
import secrets
import threading
import time
from dataclasses import dataclass
from typing import Any, Callable

import pyarrow as pa
import pyarrow.parquet as pq

from .files import StoreError, process_alive
from .paths import LOCK_NAME
from .case_batches import LEGACY_NAME
from .store import StudyStore, parquet_options, reserved_name_problem

#: protocols without folders: nothing to create before writing (s3fs's makedirs would create a bucket)
OBJECT_PROTOCOLS = {"s3", "s3a", "gs", "gcs", "az", "abfs"}
#: protocols whose ``pipe_file(mode="create")`` is a conditional create (s3fs: ``If-None-Match: *``; memory:
#: a check in this process); the others' lock falls back to create-then-verify
CONDITIONAL_CREATE = {"s3", "s3a", "memory"}
BATCH = 64  # objects fetched concurrently (resume, units.json, the local copy)
FOOTER_TAIL = 64 * 1024  # bytes read from a file's end for its footer (a case file's is a few kB)


def url_filesystem(url: str):
    """The fsspec filesystem of ``url`` and the path inside it (fsspec caches filesystem instances).

    Without a listings cache: other processes (workers) write into the same store, and a cached
    listing would hide their files from this one."""
    import fsspec

    fs, path = fsspec.core.url_to_fs(url, use_listings_cache=False)
    return fs, path.rstrip("/")


def get(fs, path: str) -> bytes:
    """An object's bytes in one request: a ranged GET from byte 0 (s3fs's plain ``cat_file`` sends a
    HEAD first, and for an absent object a listing too)."""
    return fs.cat_file(path, start=0)


def get_many(fs, paths: list[str]) -> list[bytes | Exception]:
    """Objects fetched concurrently, one ranged GET each; an absent one is its FileNotFoundError."""
    return fs.cat_ranges(paths, [0] * len(paths), [None] * len(paths), on_error="return")


def _reason(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {exc}"


@dataclass
class UrlStudyStore(StudyStore):
    """One study's files under an object store URL (``root`` is the URL of the results folder)."""

    root: str
    name: str

    def __post_init__(self) -> None:
        self.fs, self._base = url_filesystem(self.root)
        self.protocol = self.root.split("://", 1)[0]
        if not self.name or "/" in self.name or self.name in (".", ".."):
            raise StoreError(f"refusing to write study {self.name!r} outside the results folder {self.root}")
        self.dir = posixpath.join(self._base, self.name) if self._base else self.name

    @property
    def location(self) -> str:
        return f"{self.root.rstrip('/')}/{self.name}"

    def url(self, path: str) -> str:
        return self.fs.unstrip_protocol(path)

    # -- the file operations of StudyStore, on fsspec ------------------------------------------
    def _join(self, *parts: str) -> str:  # type: ignore[override]
        return posixpath.join(self.dir, *parts)

    def _exists(self, path: str) -> bool:  # type: ignore[override]
        return self.fs.exists(path)

    def _write_bytes(self, path: str, data: bytes) -> None:  # type: ignore[override]
        try:
            self.fs.pipe_file(path, data)
        except Exception as exc:  # PermissionError, a missing bucket, the endpoint unreachable
            raise StoreError(f"cannot write {self.url(path)}: {_reason(exc)}") from exc

    def _write_table(self, table: pa.Table, path: str) -> None:  # type: ignore[override]
        sink = pa.BufferOutputStream()
        pq.write_table(table, sink, **parquet_options(table))  # the bytes a local file would hold
        self._write_bytes(path, sink.getvalue().to_pybytes())

    def _read_table(self, path: str) -> pa.Table:  # type: ignore[override]
        return pq.read_table(pa.BufferReader(get(self.fs, path)))  # one GET, not a GET per page

    def _read_schema(self, path: str) -> pa.Schema:  # type: ignore[override]
        """The footer from the file's last ``FOOTER_TAIL`` bytes (one ranged GET), or from the whole file."""
        try:
            return pq.read_schema(pa.BufferReader(self.fs.cat_file(path, start=-FOOTER_TAIL)))
        except FileNotFoundError:
            raise
        except Exception:  # noqa: BLE001 - a footer larger than the tail
            return pq.read_schema(pa.BufferReader(get(self.fs, path)))

    def _remove(self, path: str) -> None:  # type: ignore[override]
        try:
            self.fs.rm_file(path)
        except FileNotFoundError:
            pass

    def _list(self, pattern: str) -> list[str]:  # type: ignore[override]
        return sorted(self.fs.glob(self._join("cases", pattern)))

    def _read_tables(self, paths: list[str]) -> list[pa.Table | Exception]:  # type: ignore[override]
        """Whole objects, ``BATCH`` at a time concurrently, one GET each (resume reads the files holding
        candidates; a large study would otherwise wait for one round trip per file)."""
        out: list[pa.Table | Exception] = []
        for start in range(0, len(paths), BATCH):
            for data in get_many(self.fs, paths[start:start + BATCH]):
                try:
                    out.append(data if isinstance(data, Exception) else pq.read_table(pa.BufferReader(data)))
                except Exception as exc:  # noqa: BLE001 - damaged: the caller runs its cases again
                    out.append(exc)
        return out

    def read_file_bytes(self, name: str) -> bytes:
        return get(self.fs, self._join("cases", name))

    def case_dataset(self):
        import pyarrow.dataset as ds

        return ds.dataset(self.data_files(), format="parquet", filesystem=self.fs)

    def read_bytes(self, filename: str) -> bytes | None:
        try:
            return get(self.fs, self._join(filename))
        except FileNotFoundError:
            return None

    # -- what a folder has and an object store has not ----------------------------------------
    def check_layout(self) -> None:
        problem = reserved_name_problem(self.name)
        if problem:
            raise StoreError(problem)

    def lock(self, on_wait=None) -> "ObjectLock":
        self.check_layout()
        return ObjectLock(self.fs, self._join(LOCK_NAME), self.url(self._join(LOCK_NAME)),
                          conditional=self.protocol in CONDITIONAL_CREATE).acquire(on_wait)

    def prepare(self) -> None:
        self.check_layout()
        if self.protocol not in OBJECT_PROTOCOLS:  # a filesystem with folders (memory://)
            self.fs.makedirs(self._join("cases"), exist_ok=True)
        self.settle()  # a run killed before it settled left superseded copies

    def remove_dead_temporaries(self) -> int:
        return 0  # every object is written with one PUT: there are no temporary files

    def plot_path(self, filename: str):  # plots are drawn in the run's local copy (runner.run)
        raise StoreError(f"{self.location}: plots of an object store study are drawn in its local copy")

    def _read_schemas(self, paths: list[str]) -> list[pa.Schema]:  # type: ignore[override]
        """The footers of many files, ``BATCH`` at a time concurrently, one ranged GET each (the
        file's last ``FOOTER_TAIL`` bytes; a larger footer is read as ``_read_schema`` does)."""
        schemas = []
        for start in range(0, len(paths), BATCH):
            chunk = paths[start:start + BATCH]
            tails = self.fs.cat_ranges(chunk, [-FOOTER_TAIL] * len(chunk), [None] * len(chunk))
            for path, tail in zip(chunk, tails):
                try:
                    schemas.append(pq.read_schema(pa.BufferReader(tail)))
                except Exception:  # noqa: BLE001 - a footer past the tail, or the GET failed: read it plainly
                    schemas.append(self._read_schema(path))
        return schemas


# -- the lock ----------------------------------------------------------------------------------
HEARTBEAT_S = 20.0  # the holder rewrites the lock object this often
STALE_AFTER_S = 120.0  # a lock whose heartbeat is older than this is taken to be a dead run's
POLL_S = 2.0  # a waiting run looks again this often
SETTLE_S = 0.5  # create-then-verify: wait this long before reading the lock back


class ObjectLock:
    """A lock object ``<study>/.cjoint.lock`` in an object store, held while a run writes the study.

    The object is JSON: an owner token, pid, host, start time and a heartbeat time. Acquiring:

    1. create the object **conditionally** (``pipe_file(mode="create")``: S3's ``If-None-Match: *``,
       refused with ``FileExistsError`` when the object exists); then read it back and check the
       token (a server that ignores the condition is caught when the runs are not simultaneous);
    2. if it exists, the holder is judged: **stale** when its heartbeat is older than
       ``stale_after_s`` (its run is taken to be dead: killed, lost machine) or it is on this
       host and its pid is gone; a stale lock is removed and step 1 tried again; a live one is
       waited for, polling every ``poll_s`` (Ctrl-C stops the wait).

    While held, a thread rewrites the heartbeat every ``heartbeat_s``; it first checks that the
    object is still this lock's, and if another run took it over (this one was stalled past
    ``stale_after_s``), it stops and sets ``lost``, and ``release`` says so.

    Guarantees, honestly: with a store that honours conditional creates (AWS S3 and moto; an
    S3-compatible server only if it implements ``If-None-Match`` on PUT) two runs never both
    create the lock; ``conditional`` is used for ``CONDITIONAL_CREATE`` protocols only. The stale rule is a
    judgement on time: clocks of the machines must agree to well within ``stale_after_s``, and
    a run frozen for longer than that (a suspended laptop) loses its lock to the next run. The
    takeover of a stale lock (read, judge, delete, create) is not atomic: two runs breaking the
    same stale lock at once are arbitrated again by the conditional create. A heartbeat's
    check-then-rewrite is not atomic either: a takeover in the instant between its read and its
    write is overwritten, and then the other run's next heartbeat finds the lock not its own
    and that run warns instead. With a filesystem
    without conditional creates, create-then-verify (write, wait ``settle_s``, read back) only
    narrows the window in which two simultaneous runs can both believe they hold it.
    """

    def __init__(self, fs, path: str, url: str | None = None, *, conditional: bool = True,
                 heartbeat_s: float = HEARTBEAT_S,
                 stale_after_s: float = STALE_AFTER_S, poll_s: float = POLL_S, settle_s: float = SETTLE_S):
        self.fs, self.path, self.url, self.conditional = fs, path, url or path, conditional
        self.heartbeat_s, self.stale_after_s, self.poll_s, self.settle_s = heartbeat_s, stale_after_s, poll_s, settle_s
        self.token = secrets.token_hex(16)
        self.lost = False
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._started = time.time()

    def _body(self) -> bytes:
        now = time.time()
        return json.dumps({"owner": self.token, "pid": os.getpid(), "host": socket.gethostname(),
                           "started": self._started, "heartbeat": now,
                           "heartbeat_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(now))}).encode()

    def holder(self) -> dict[str, Any] | None:
        """The lock object's content, or None when there is none (or it is unreadable: then {})."""
        try:
            return json.loads(get(self.fs, self.path))
        except FileNotFoundError:
            return None
        except (ValueError, OSError):
            return {}

    def is_stale(self, holder: dict[str, Any]) -> bool:
        heartbeat = holder.get("heartbeat")
        if not isinstance(heartbeat, (int, float)) or time.time() - heartbeat > self.stale_after_s:
            return True
        pid = holder.get("pid")
        return holder.get("host") == socket.gethostname() and isinstance(pid, int) and pid != os.getpid() \
            and not process_alive(pid)

    def _create(self) -> bool:
        """Create the lock object if there is none; whether this lock now holds it."""
        try:
            if self.conditional:
                self.fs.pipe_file(self.path, self._body(), mode="create")
            else:  # create-then-verify
                if self.fs.exists(self.path):
                    return False
                self.fs.pipe_file(self.path, self._body())
                time.sleep(self.settle_s)
        except FileExistsError:
            return False
        except Exception as exc:
            raise StoreError(f"cannot create the lock {self.url}: {_reason(exc)}") from exc
        held = self.holder()
        return bool(held) and held.get("owner") == self.token

    def acquire(self, on_wait: Callable[[str], None] | None = None, timeout: float | None = None) -> "ObjectLock":
        """Hold the lock (waiting for a live holder); ``TimeoutError`` after ``timeout`` seconds, if given."""
        deadline = None if timeout is None else time.monotonic() + timeout
        told = False
        while not self._create():
            holder = self.holder()
            if holder is None:
                continue  # released meanwhile
            if self.is_stale(holder):
                if on_wait is not None:
                    on_wait(f"{self.url}: removing a stale lock of {_who(holder)} (no heartbeat for "
                            f"{self.stale_after_s:.0f} s, or its process is gone)")
                self._break(holder)
                continue
            if on_wait is not None and not told:
                on_wait(f"{self.url} is held by {_who(holder)}; waiting for it to finish (Ctrl-C to stop)")
                told = True
            if deadline is not None and time.monotonic() > deadline:
                raise TimeoutError(f"{self.url} is held by {_who(holder)}")
            time.sleep(self.poll_s)
        self._thread = threading.Thread(target=self._beat, name="cjoint-lock-heartbeat", daemon=True)
        self._thread.start()
        return self

    def _break(self, stale: dict[str, Any]) -> None:
        """Remove a stale lock, unless it changed since it was judged (its holder came back)."""
        if self.holder() == stale:
            try:
                self.fs.rm_file(self.path)
            except FileNotFoundError:
                pass

    def _beat(self) -> None:
        while not self._stop.wait(self.heartbeat_s):
            try:
                held = self.holder()
                if not held or held.get("owner") != self.token:
                    self.lost = True
                    return
                self.fs.pipe_file(self.path, self._body())
            except Exception:  # noqa: BLE001 - a missed beat; the next one tries again
                continue

    def release(self) -> None:
        """Stop the heartbeat and remove the lock object if it is still this lock's."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
            self._thread = None
        held = self.holder()
        if held and held.get("owner") == self.token:
            try:
                self.fs.rm_file(self.path)
            except FileNotFoundError:
                pass
        if self.lost:
            import sys

            print(f"warning: the lock {self.url} was taken over by another run while this one wrote the study "
                  "(it had no heartbeat for too long); check the study's results", file=sys.stderr)

    def __enter__(self) -> "ObjectLock":
        return self.acquire()

    def __exit__(self, *exc) -> None:
        self.release()


def _who(holder: dict[str, Any]) -> str:
    if not holder:
        return "another run (unreadable lock)"
    return f"cjoint run pid {holder.get('pid')} on {holder.get('host')} (heartbeat {holder.get('heartbeat_utc')})"


def mirror_study(remote: UrlStudyStore, local: StudyStore, batch: int = BATCH) -> int:
    """Copy a study's files from the object store into a local study folder (the plots and reports are
    drawn there, and local readers use it); returns how many batch files were copied.

    Call with the local folder's lock held. Files no longer in the store are removed from the
    copy, so it never shows a case the store has not got."""
    local.prepare()
    names = remote.data_files()
    wanted = {posixpath.basename(p) for p in names}
    for path in local.data_files():
        if path.name not in wanted:
            path.unlink(missing_ok=True)
    for start in range(0, len(names), batch):  # fsspec fetches a batch concurrently
        chunk = names[start:start + batch]
        for path, data in zip(chunk, get_many(remote.fs, chunk)):
            if isinstance(data, Exception):
                raise StoreError(f"cannot copy {remote.url(path)}: {_reason(data)}")
            name = posixpath.basename(path)
            target = local._join("cases", name)
            if LEGACY_NAME.match(name):
                local._write_bytes(target, data)
            else:
                local.write_batch_bytes(name, data)
    for filename in ("cases.parquet", "provenance.json", "units.json"):
        data = remote.read_bytes(filename)
        if data is not None:
            local.write_file(filename, data)
    return len(names)
