"""How a study's tasks are cut into chunks, the unit both executors schedule."""

from __future__ import annotations

from .tasks import CaseTask

MAX_CHUNK = 256  # cases per chunk: bounds the work lost when a worker dies and the wait for progress
GUIDED_SHARE = 4  # a chunk takes 1/(GUIDED_SHARE x workers) of the cases still to hand out
TAIL_CHUNKS = 64  # the smallest chunk: 1/TAIL_CHUNKS of a worker's share


def chunked(tasks: list[CaseTask], workers: int, batchable: bool) -> list[list[CaseTask]]:
    """Split tasks into chunks: one case each, or for batchable kinds guided chunks.

    Guided self-scheduling: each chunk is a fixed share of what remains, so the first chunks
    are large (big batches, few tasks for the scheduler) and the last ones small, so that
    the workers finish together (the idle tail is at most one small chunk) while progress
    and resumability keep a fine grain at the end. Both executors take chunks in order.
    """
    if not batchable or len(tasks) <= 1:
        return [[t] for t in tasks]
    share = GUIDED_SHARE * max(1, workers)
    smallest = max(1, len(tasks) // (TAIL_CHUNKS * max(1, workers)))
    chunks, start = [], 0
    while start < len(tasks):
        size = min(MAX_CHUNK, max(smallest, -(-(len(tasks) - start) // share)))
        chunks.append(tasks[start:start + size])
        start += size
    return chunks
