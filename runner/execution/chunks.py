"""How a study's tasks are cut into chunks (the unit both executors schedule) and a chunk into
batches (the unit a batchable kind computes together), both sized by the cases' work."""

from __future__ import annotations

from typing import Any

from .tasks import CaseTask

MAX_CHUNK = 256  # cases per chunk of cases whose work is unknown or large: bounds the work lost when a worker dies
GUIDED_SHARE = 4  # a chunk takes 1/(GUIDED_SHARE x workers) of the cases still to hand out
TAIL_CHUNKS = 64  # the smallest chunk: 1/TAIL_CHUNKS of a worker's share
BATCH = 32  # cases per batch when a case's work is unknown, and the least for any batch
WORK_PER_BATCH = 200_000  # case-steps a batch advances together (~0.1-0.3 s of numpy RK4, ~1 s with the results)
MAX_BATCH = 2_000  # and at most this many cases: a batch's series stay a few tens of MB


def case_steps(case: Any) -> int | None:
    """Time steps of one case from its ``simulation`` block (t_end, t_start, step or dt), or None when
    the case has none (its kind integrates otherwise: the batch size falls back to BATCH)."""
    sim = case.get("simulation") if isinstance(case, dict) else None
    if not isinstance(sim, dict):
        return None
    try:
        span = float(sim.get("t_end")) - float(sim.get("t_start") or 0.0)
        step = float(sim.get("step") or sim.get("dt"))
    except (TypeError, ValueError):
        return None
    if not span > 0 or not step > 0:
        return None
    return max(1, int(span / step))


def batch_cases(tasks: list[CaseTask]) -> int:
    """Cases per batch for these tasks (of one study): WORK_PER_BATCH case-steps, within [BATCH, MAX_BATCH].

    A fixed small batch pays the batched kernel's per-step overhead (and the kind's per-batch set-up)
    once per few cases: a 2,000-case sweep of 200-step cases computed ~35 % dearer in batches of 32
    than in one batch. Sizing by work keeps long cases in small batches (bounded memory, a fine grain
    of progress) and gives short ones large batches. The first task stands for the study: a sweep's
    cases mostly share their grid (a batch whose grids differ is run case by case by the kind anyway).
    """
    if not tasks:
        return BATCH
    steps = case_steps(getattr(tasks[0], "case", None))
    if steps is None:
        return BATCH
    return max(BATCH, min(MAX_BATCH, WORK_PER_BATCH // steps))


def chunked(tasks: list[CaseTask], workers: int, batchable: bool) -> list[list[CaseTask]]:
    """Split tasks into chunks: one case each, or for batchable kinds guided chunks.

    Guided self-scheduling: each chunk is a fixed share of what remains, so the first chunks
    are large (big batches, few tasks for the scheduler) and the last ones small, so that
    the workers finish together (the idle tail is at most one small chunk) while progress
    and resumability keep a fine grain at the end. Both executors take chunks in order.
    A chunk holds at most MAX_CHUNK cases, or one batch (``batch_cases``) where that is larger.
    """
    if not batchable or len(tasks) <= 1:
        return [[t] for t in tasks]
    per_batch = batch_cases(tasks)
    largest = MAX_CHUNK if per_batch <= BATCH else max(MAX_CHUNK, per_batch)
    share = GUIDED_SHARE * max(1, workers)
    smallest = max(1, len(tasks) // (TAIL_CHUNKS * max(1, workers)))
    chunks, start = [], 0
    while start < len(tasks):
        size = min(largest, max(smallest, -(-(len(tasks) - start) // share)))
        chunks.append(tasks[start:start + size])
        start += size
    return chunks
