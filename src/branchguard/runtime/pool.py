"""Where the fog's branches are computed: its own engine in a worker thread (LocalPool). The
fleet package has a Ray Serve pool with the same interface: ``compute(x)`` (an awaitable of
the branches of a batch), ``compute_blocking(x)``, ``concurrency``, ``replicas``,
``close()``, optionally ``warm(x)`` (awaited once before the fog listens), and ``observe``:
None, or ``observe(replica, seconds)`` called for each batch computed, with the replica's
name and its own compute time (no transport), for the fog's per-replica metrics."""

from __future__ import annotations

import asyncio
import concurrent.futures
import time

import numpy as np

from branchguard.engine import Engine


class LocalPool:
    """Compute on the fog's own engine, one batch at a time in a worker thread (the event
    loop keeps serving connections meanwhile)."""

    concurrency = 1                 # batches in flight at once
    replicas = 1

    def __init__(self, engine: Engine):
        self.engine = engine
        self.observe = None
        self._thread = concurrent.futures.ThreadPoolExecutor(1, thread_name_prefix="fog-compute")

    def compute_blocking(self, x: np.ndarray) -> np.ndarray:
        return self.engine.branches(x)

    def compute(self, x: np.ndarray) -> asyncio.Future:
        """Starts the batch on the worker thread at once (not when a task first runs)."""
        return asyncio.get_running_loop().run_in_executor(self._thread, self._branches, x)

    def _branches(self, x: np.ndarray) -> np.ndarray:
        t0 = time.perf_counter()
        out = self.engine.branches(x)
        if self.observe is not None:
            self.observe("local", time.perf_counter() - t0)
        return out

    def close(self) -> None:
        self._thread.shutdown(wait=False, cancel_futures=True)
