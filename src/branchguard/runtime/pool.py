"""Where the fog's branches are computed: the ComputePool interface, and LocalPool, the
fog's own engine in a worker thread. The fleet package's RayPool (Ray Serve replicas) is the
other implementation."""

from __future__ import annotations

import asyncio
import concurrent.futures
import time
from collections.abc import Awaitable, Callable
from typing import Protocol

import numpy as np

from branchguard.engine import Engine


class ComputePool(Protocol):
    """What the fog's scheduler and server need from a pool. Optionally also ``warm(x)``
    (awaited once before the fog listens) and ``shared`` (the pool serves other fogs too)."""

    concurrency: int                # batches in flight at once
    replicas: int
    # None, or called per batch computed with the replica's name and its own compute time
    # (no transport): the fog's per-replica metrics
    observe: Callable[[str, float], None] | None

    def compute(self, x: np.ndarray) -> Awaitable[np.ndarray]:
        """The branches of a batch of trunk tensors, started at once."""

    def compute_blocking(self, x: np.ndarray) -> np.ndarray:
        """The same, in the caller's thread (the start-up cost measurement)."""

    def close(self) -> None:
        """Release threads, processes or the Serve application."""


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
