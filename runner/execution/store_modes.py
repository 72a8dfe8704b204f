"""Where a Dask worker's batch files go: into the shared results folder, or back to the client.

Three store modes, chosen per run:

- ``shared``: the workers see the client's results folder (one machine, NFS, a cluster
  file system) and write each batch's file there themselves, as the local executor does;
- ``return``: they do not (Kubernetes pods, cloud VMs, an HPC allocation without the
  client's disk): a worker writes a chunk's batch files into a scratch folder of its own,
  returns their bytes with the records as the chunk's one result, and the client writes
  the bytes under their final names. The bytes are the very files a shared-mode worker
  would have written, so both modes store identical files;
- ``url``: ``--out`` is an object store URL (``s3://``...): the workers write each batch
  there themselves (one PUT), with their own credentials (``runner.object_store``).

``auto`` (the default) decides by probing rather than guessing: the client writes a
token file with a random content into the results folder (a token object under the URL)
and every worker checks whether it reads that content at the same path. A worker that
cannot read the URL (no credentials, another endpoint) makes it return mode: the client
then writes the returned files into the object store.
"""

from __future__ import annotations

import secrets
import shutil
import tempfile
from dataclasses import dataclass, field, replace
from pathlib import Path

from ..locations import is_url
from ..store import StudyStore, open_store
from .records import CaseRecord
from .tasks import CaseTask
from .worker import run_chunk

STORE_MODES = ("auto", "shared", "return")  # what --store-mode takes; a URL's "shared" is "url"
PROBE_PREFIX = ".cjoint-probe-"


@dataclass
class ReturnedChunk:
    """A chunk's outcome in return mode: its records and its batch files' bytes by name."""

    records: list[CaseRecord]
    files: dict[str, bytes] = field(default_factory=dict)


def run_chunk_returning(tasks: list[CaseTask]) -> ReturnedChunk:
    """Run a chunk on a worker that cannot see the results folder: the files go to a scratch
    folder of the worker (removed afterwards) and come back as bytes.

    The tasks are run unchanged except for their root, so the files are written by the same
    code (``run_chunk``) as in shared mode and are the same bytes."""
    scratch = Path(tempfile.mkdtemp(prefix="cjoint-return-"))
    try:
        local = [replace(t, root=str(scratch)) for t in tasks]
        StudyStore(scratch, tasks[0].study).prepare()
        records = run_chunk(local)
        store = StudyStore(scratch, tasks[0].study)
        files = {r.file: store.read_file_bytes(r.file) for r in records if r.ok and r.file and store.has_file(r.file)}
        return ReturnedChunk(records, files)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def store_returned(chunk: ReturnedChunk, tasks: list[CaseTask]) -> list[CaseRecord]:
    """Write a returned chunk's batch files into the client's results folder; returns its records.

    A record that says ok but came without its file (it cannot happen unless a worker
    misbehaves), or whose file the client refuses (truncated in transit), is turned into a
    failure rather than a manifest row without a file."""
    store = open_store(tasks[0].root, tasks[0].study)
    refused: dict[str, str] = {}
    for name, data in chunk.files.items():
        try:
            store.write_batch_bytes(name, data)
        except Exception as exc:  # noqa: BLE001 - this batch's cases fail, the others are stored
            refused[name] = str(exc)
    for record in chunk.records:
        if record.ok and (record.file not in chunk.files or record.file in refused):
            record.status = "failed"
            record.error = refused.get(record.file, "the worker returned no batch file for this case")
            record.file = ""
    return chunk.records


def _sees_token(root: str, name: str, token: str) -> bool:
    """On a worker: whether ``root/name`` holds ``token`` (the client's probe file or object)."""
    try:
        if is_url(root):
            from ..object_store import url_filesystem

            fs, base = url_filesystem(root)
            return fs.cat_file(f"{base}/{name}") == token.encode()
        return (Path(root) / name).read_text() == token
    except Exception:  # noqa: BLE001 - unreadable for any reason (no file, no credentials, no package): blind
        return False


def probe_shared(client, root: str) -> dict[str, bool]:
    """Whether each connected worker sees the results folder ``root`` (the path exactly as the
    tasks name it: a relative path means the workers' own working folder; a URL as the workers'
    credentials and endpoint resolve it).

    The client writes a token file with random content into ``root``; each worker reads it."""
    token = secrets.token_hex(16)
    name = f"{PROBE_PREFIX}{token[:12]}"
    if is_url(root):
        from ..object_store import url_filesystem

        fs, base = url_filesystem(root)
        write, remove = (lambda: fs.pipe_file(f"{base}/{name}", token.encode())), (lambda: fs.rm_file(f"{base}/{name}"))
    else:
        folder = Path(root)
        folder.mkdir(parents=True, exist_ok=True)
        write, remove = (lambda: (folder / name).write_text(token)), (lambda: (folder / name).unlink(missing_ok=True))
    write()
    try:
        return client.run(_sees_token, root, name, token)
    finally:
        remove()


def choose_mode(client, root: str, requested: str) -> tuple[str, str]:
    """The store mode of a run and why: ``requested`` unless it is ``auto``, then by probing."""
    if requested not in STORE_MODES:
        raise ValueError(f"unknown store mode {requested!r}; known: {', '.join(STORE_MODES)}")
    direct = "url" if is_url(root) else "shared"  # the workers write themselves
    if requested != "auto":
        return (direct if requested == "shared" else requested), "as asked by --store-mode"
    seen = probe_shared(client, root)
    blind = sorted(addr for addr, ok in seen.items() if not ok)
    if not blind:
        return direct, f"all {len(seen)} workers {'write to' if is_url(root) else 'see'} {root}"
    return "return", f"{len(blind)} of {len(seen)} workers do not see {root}"


def check_shared(records: list[CaseRecord], tasks: list[CaseTask]) -> list[CaseRecord]:
    """Shared mode, on the client: an ok record whose batch file the client does not see is a failure.

    The probe covers the workers connected at the start; a worker that joined later and
    writes into a folder of its own at the same path must not leave a manifest row that
    claims a file the client has not got."""
    store = open_store(tasks[0].root, tasks[0].study)
    seen: dict[str, bool] = {}
    for record in records:
        if record.ok and not seen.setdefault(record.file, bool(record.file) and store.has_file(record.file)):
            record.status = "failed"
            record.error = "the worker wrote the batch file where this process cannot see it (use --store-mode return)"
            record.file = ""
    return records
