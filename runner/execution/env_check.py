"""Before a Dask run's first case: the workers must run the client's code on the client's packages.

A case key (``runner.execution.tasks.case_key``) is computed on the client from the code
checksum; a worker with other physics code or another numpy/scipy/FMPy would store a
result under a key that claims a computation it did not do, and a later resume would
trust it. So the client compares each worker's package versions, code checksum and
Python version with its own and refuses the run on any difference.
"""

from __future__ import annotations

import platform


class WorkerEnvironmentError(RuntimeError):
    """A Dask worker's packages or code differ from the client's."""


def environment() -> dict:
    """What must agree between the client and a worker (looked up at call time, through the
    module, so that what a worker reports is what its own process would use)."""
    from .. import provenance

    return {"python": platform.python_version(), "code_checksum": provenance.code_checksum(),
            **{f"package {name}": version for name, version in provenance.versions().items()}}


def differences(mine: dict, theirs: dict) -> list[str]:
    """Human-readable differences, e.g. 'package numpy 1.0 (client 2.3.1)'."""
    out = []
    for name in sorted(set(mine) | set(theirs)):
        if mine.get(name) != theirs.get(name):
            out.append(f"{name} {theirs.get(name, 'missing')} (client {mine.get(name, 'missing')})")
    return out


def check_workers(client) -> int:
    """Refuse (``WorkerEnvironmentError``) when a connected worker differs from the client;
    returns how many workers were checked."""
    mine = environment()
    try:
        reports = client.run(environment)
    except Exception as exc:  # e.g. a worker without this project: it cannot unpickle the function
        raise WorkerEnvironmentError(f"a Dask worker could not report its environment ({type(exc).__name__}: {exc}); "
                                     "is compliant-joint installed on the workers? No case was run.") from None
    problems = [f"worker {addr}: " + "; ".join(diff)
                for addr, theirs in sorted(reports.items()) if (diff := differences(mine, theirs))]
    if problems:
        raise WorkerEnvironmentError(
            "the Dask workers do not run the client's code and packages, so their results would not mean what "
            "the case keys say; no case was run. Install the same versions (and the same code) on the workers:\n  "
            + "\n  ".join(problems))
    return len(reports)


_MINE: list[dict] = []  # this process's environment, computed once


def guarded(fn, expected: dict, chunk):
    """On a worker: run ``fn(chunk)`` only if this worker's environment is ``expected`` (the
    client's); a worker that joined after the check and differs fails its chunks with the reason."""
    if not _MINE:
        _MINE.append(environment())
    diff = differences(expected, _MINE[0])
    if diff:
        raise WorkerEnvironmentError("this worker differs from the client: " + "; ".join(diff))
    return fn(chunk)
