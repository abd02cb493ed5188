"""The fog's scheduler: frames of every session in one queue, computed in batches by a pool,
shed (DECLINE) when the cost model says they would be answered past their deadline, and the
cost model itself (runtime/fog.py's docstring has the policy)."""

from __future__ import annotations

import asyncio
import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from branchguard.protocol import Code, Decline
from branchguard.runtime.metrics import FogMetrics, NoMetrics
from branchguard.runtime.pool import ComputePool

log = logging.getLogger("branchguard.fog")
FAIRNESS_WINDOW_S = 1.0   # time constant of the per-session service credit


class Client(Protocol):
    """What the scheduler needs of a session (runtime/session.py): whether it has closed,
    and a slot to fill with a reply or a DECLINE."""

    closed: bool

    def fill(self, slot: list, result) -> None: ...


class CostModel:
    """Predicted seconds to compute all branches of a batch of ``b`` frames,
    ``k * (a + c * b)``: ``a`` and ``c`` are timed at start-up, ``k`` (an average of measured
    over predicted time) follows the machine's load as batches are computed."""

    def __init__(self, a: float, c: float, alpha: float = 0.25):
        self.a, self.c, self.alpha, self.k = a, c, alpha, 1.0

    @classmethod
    def measure(cls, compute: Callable[[np.ndarray], object], trunk_shape: tuple,
                max_batch: int) -> CostModel:
        """Time ``compute`` (all branches of a batch, blocking) on batches of 1 and of 8."""
        m = max(2, min(max_batch, 8))
        x = np.zeros((m, *trunk_shape), np.int8)

        def timed(b: int) -> float:
            runs = []
            for _ in range(3):
                t0 = time.perf_counter()
                compute(x[:b])
                runs.append(time.perf_counter() - t0)
            return sorted(runs)[1]
        t1, tm = timed(1), timed(m)
        c = max((tm - t1) / (m - 1), 1e-5)
        return cls(max(t1 - c, 0.0), c)

    def predict(self, b: int) -> float:
        return self.k * (self.a + self.c * b)

    def observe(self, b: int, seconds: float) -> None:
        """Every computed batch: an average follows drift; a measurement more than twice off
        the prediction (a start-up timed on a busy machine or a cold cache, a neighbour that
        came or went) replaces the factor at once, so a wrong estimate lasts one batch."""
        ratio = max(seconds, 1e-7) / max(self.a + self.c * b, 1e-12)
        if not 0.5 <= ratio / self.k <= 2.0:
            self.k = ratio
        else:
            self.k += self.alpha * (ratio - self.k)


@dataclass(eq=False)
class Job:
    session: Client
    seq: int
    tensor: np.ndarray
    arrival: float                  # monotonic seconds
    deadline: float                 # answer by then or decline
    slot: list = field(default_factory=list)


class Scheduler:
    """Frames of all sessions in arrival order (equal budgets make that deadline order),
    computed in batches by the pool, up to ``pool.concurrency`` batches at once. Invariant
    after every change: by the cost model, every queued frame is answered before its
    deadline."""

    def __init__(self, pool: ComputePool, cost: CostModel, max_batch: int,
                 metrics: FogMetrics | NoMetrics | None = None):
        self.pool, self.cost, self.max_batch = pool, cost, max_batch
        self.metrics = metrics if metrics is not None else NoMetrics()
        self.queue: list[Job] = []
        self.running: dict[asyncio.Task, float] = {}  # batch -> predicted end
        self.wake = asyncio.Event()
        self.batches = self.computed = self.served = 0
        self.declined = self.dropped = self.failed = 0
        self._asking: dict[Client, float] = {}  # session -> when it last sent a frame
        # session -> (frames served recently, exponentially forgotten; when last served)
        self._credit: dict[Client, tuple[float, float]] = {}

    def submit(self, job: Job) -> None:
        now = time.monotonic()
        self._asking[job.session] = now
        self._credit.setdefault(job.session, (0.0, now))   # "last served": when it came
        self.queue.append(job)
        self._shed(now)
        self.wake.set()

    def forget(self, session: Client) -> None:
        """Drop the queued frames of a session that has closed."""
        before = len(self.queue)
        self.queue = [j for j in self.queue if j.session is not session]
        self._count("dropped", before - len(self.queue))
        self._asking.pop(session, None)
        self._credit.pop(session, None)

    def credit(self, session: Client, now: float) -> float:
        """Frames served to ``session`` recently (exponentially forgotten): the fairness
        measure that picks whom to decline."""
        credit, t = self._credit.get(session, (0.0, now))
        return credit * math.exp(-(now - t) / FAIRNESS_WINDOW_S)

    def _served(self, session: Client, now: float) -> None:
        self._credit[session] = (self.credit(session, now) + 1.0, now)

    def _count(self, outcome: str, n: int) -> None:
        setattr(self, outcome, getattr(self, outcome) + n)
        if n:
            self.metrics.frames.labels(outcome).inc(n)

    def rate(self) -> float:
        """Frames/s the pool computes with full batches in every slot."""
        return self.pool.concurrency * self.max_batch / self.cost.predict(self.max_batch)

    def retry_after_ms(self, session: Client, now: float) -> int:
        """When a declined session's next frame would be served: sessions that asked in the
        last second share the fog's full-batch rate evenly, so each gets one frame per
        (sessions / rate) seconds, less the time since it was last served (at most 2 s)."""
        for s, t in list(self._asking.items()):
            if now - t > FAIRNESS_WINDOW_S:
                del self._asking[s]
        last = self._credit.get(session, (0.0, now))[1]
        wait = len(self._asking) / self.rate() - (now - last)
        return int(1000 * min(max(wait, 0.0), 2.0))

    def _fit(self, start: float, i: int) -> int:
        """The largest batch from queue[i] that finishes by queue[i]'s deadline (at least 1)."""
        b = min(self.max_batch, len(self.queue) - i)
        while b > 1 and start + self.cost.predict(b) > self.queue[i].deadline:
            b -= 1
        return b

    def _slots(self, now: float) -> list[tuple[float, bool]]:
        """(when each of the pool's slots is free (predicted), whether it is idle now): idle
        slots first."""
        idle = max(0, self.pool.concurrency - len(self.running))
        ends = sorted(max(now, t) for t in self.running.values())
        return [(now, True)] * idle + [(t, False) for t in ends][:self.pool.concurrency - idle]

    def _first_late(self, now: float) -> int | None:
        """Index of the first queued frame the batch plan answers after its deadline. A batch
        that starts at once in an idle slot waits for nobody: its frames are never late
        (what they cost is what this machine takes; declining them would serve nothing)."""
        slots = self._slots(now)
        i = 0
        while i < len(self.queue):
            k = min(range(len(slots)), key=lambda s: slots[s][0])
            start, idle = slots[k]
            b = self._fit(start, i)
            end = start + self.cost.predict(b)
            slots[k] = (end, False)
            if not idle:
                for j in range(i, i + b):
                    if end > self.queue[j].deadline:
                        return j
            i += b
        return None

    def _shed(self, now: float) -> None:
        while (late := self._first_late(now)) is not None:
            # of the frames up to the late one, decline the one whose session was served
            # most recently; ties: the newest
            victim = max(range(late + 1),
                         key=lambda j: (self.credit(self.queue[j].session, now), j))
            job = self.queue.pop(victim)
            self._count("declined", 1)
            job.session.fill(job.slot, Decline(job.seq, Code.BUSY,
                                               self.retry_after_ms(job.session, now)))

    async def _compute(self, batch: list[Job], pending, t0: float) -> None:
        """Waits for a batch the pool has been given (``pending``) and answers its frames. The
        pool's slot is freed as soon as the pool answers, so the next batch computes while
        this one's replies are encoded and written."""
        try:
            try:
                out = await pending
            finally:
                self._free(asyncio.current_task())
        except Exception as exc:  # a pool or engine failure must not kill the server
            log.warning("computing a batch of %d frames failed (%s: %s); declined", len(batch),
                        type(exc).__name__, exc)
            self._count("failed", len(batch))
            for j in batch:
                j.session.fill(j.slot, Decline(j.seq, Code.INTERNAL))
            return
        seconds = time.perf_counter() - t0
        self.cost.observe(len(batch), seconds)
        self.batches += 1
        self.computed += len(batch)
        self.metrics.compute.observe(seconds)
        us = int(1e6 * seconds)
        gone = 0
        now = time.monotonic()
        for j, o in zip(batch, out, strict=True):
            gone += j.session.closed
            if not j.session.closed:
                self._served(j.session, now)
            j.session.fill(j.slot, (o.tobytes(), us))
        self._count("served", len(batch) - gone)
        self._count("dropped", gone)

    async def run(self) -> None:
        while True:
            while not self.queue or len(self.running) >= self.pool.concurrency:
                self.wake.clear()
                await self.wake.wait()
            now = time.monotonic()
            self._shed(now)
            if not self.queue:
                continue
            b = self._fit(now, 0)
            batch, self.queue = self.queue[:b], self.queue[b:]
            self.metrics.batch.observe(b)
            for j in batch:
                self.metrics.queue_wait.observe(now - j.arrival)
            t0 = time.perf_counter()
            task = asyncio.create_task(self._compute(batch, self._start(batch), t0))
            self.running[task] = now + self.cost.predict(b)
            task.add_done_callback(self._done)

    def _start(self, batch: list[Job]) -> asyncio.Future:
        """Gives the pool a batch. A local pool starts computing here, before anything else
        the loop has ready (the replies of the batch before are written meanwhile); a pool
        whose compute is a coroutine, when its task first runs."""
        try:
            pending = self.pool.compute(np.stack([j.tensor for j in batch]))
        except Exception as exc:  # noqa: BLE001 - answered as a failed batch by _compute
            pending = asyncio.get_running_loop().create_future()
            pending.set_exception(exc)
        return asyncio.ensure_future(pending)

    def _free(self, task: asyncio.Task | None) -> None:
        if self.running.pop(task, None) is not None:
            self.wake.set()

    def _done(self, task: asyncio.Task) -> None:
        self._free(task)
        if not task.cancelled() and task.exception() is not None:  # a bug: say so, serve on
            log.error("batch bookkeeping failed", exc_info=task.exception())

    async def stop(self) -> None:
        for task in list(self.running):
            task.cancel()
        if self.running:
            await asyncio.wait(list(self.running), timeout=2.0)
