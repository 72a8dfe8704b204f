"""Imported by the runner's forkserver (``runner.execution.local_pool.forkserver_context``), from which the
local executor's pools and the runner's Dask LocalCluster fork their workers: every kind module,
and what it imports (scipy, numba), is loaded once in the server, so each worker starts ready
instead of paying ~2 s of imports for every pool, i.e. for every study of a ``cjoint run``. numba kernels are not run here: running one would start
its thread pool in the server, and forked children must not inherit threads."""

from . import load_kinds

load_kinds()
