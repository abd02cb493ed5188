"""The fog's Prometheus metrics (``fog serve --metrics-port``), all prefixed ``branchguard_``
and with bounded labels only (outcomes, protocol codes and replica ranks, never peers or
sessions).

Each FogServer has its own registry, so several servers in one process (tests) do not mix.
What the fog knows of each edge (its name, peer, frames, how its session ended) is not a
metric (a label per session would be unbounded): it is the JSON document ``/sessions`` on
the same port (EdgeBook), for ``fog top`` and for scripts.
"""

from __future__ import annotations

import itertools
import json
import threading
import time
from collections import deque

from branchguard.protocol import Code

OUTCOMES = ("served", "declined", "dropped", "failed")


class _NullSeries:
    """A metric that records nothing (NoMetrics)."""

    def labels(self, *_values) -> _NullSeries:
        return self

    def inc(self, _amount: float = 1) -> None:
        pass

    def observe(self, _value: float) -> None:
        pass

    def set(self, _value: float) -> None:
        pass


class _NullBook:
    def opened(self, _session) -> None:
        return None

    def closed(self, _key, _ended: str) -> None:
        pass


class NoMetrics:
    """FogMetrics's interface recording nothing: a fog without --metrics-port calls the
    same methods and nothing is kept."""

    enabled = False

    def __init__(self) -> None:
        series = _NullSeries()
        for name in ("frames", "batch", "queue_wait", "compute", "replica_compute",
                     "sessions", "connections", "refusals", "errors", "auth_failures",
                     "replicas"):
            setattr(self, name, series)
        self.edges = _NullBook()


class FogMetrics:
    """What a running fog exposes; see docs/fleet.md for each metric."""

    enabled = True

    def __init__(self) -> None:
        from prometheus_client import CollectorRegistry, Counter, Gauge, Histogram

        self.registry = r = CollectorRegistry()
        self.frames = Counter("branchguard_frames", "TRUNK frames by outcome: served "
                              "(BRANCHES sent), declined (DECLINE sent), dropped (the edge "
                              "went away first), failed (computing them failed)",
                              ["outcome"], registry=r)
        self.batch = Histogram("branchguard_batch_size", "Frames per computed batch",
                               buckets=(1, 2, 4, 8, 16, 32, 64), registry=r)
        self.queue_wait = Histogram("branchguard_queue_wait_seconds", "From a frame's arrival "
                                    "to its batch starting to compute",
                                    buckets=(.001, .0025, .005, .01, .025, .05, .1, .2, .5),
                                    registry=r)
        self.compute = Histogram("branchguard_compute_seconds", "Computing all branches of "
                                 "one batch (the pool's round trip)",
                                 buckets=(.001, .0025, .005, .01, .025, .05, .1, .2, .5),
                                 registry=r)
        self.replica_compute = Histogram("branchguard_replica_compute_seconds", "Computing "
                                         "all branches of one batch on a replica, timed by "
                                         "the replica (no transport), by replica (local "
                                         "for the fog's own engine)", ["replica"],
                                         buckets=(.001, .0025, .005, .01, .025, .05, .1, .2,
                                                  .5), registry=r)
        self.sessions = Gauge("branchguard_sessions", "Open sessions", registry=r)
        self.connections = Counter("branchguard_connections", "Accepted TCP connections",
                                   registry=r)
        self.refusals = Counter("branchguard_refusals", "Refused handshakes by REFUSE code",
                                ["code"], registry=r)
        self.errors = Counter("branchguard_protocol_errors", "Sessions ended by a protocol "
                              "error, by ERROR code", ["code"], registry=r)
        self.auth_failures = Counter("branchguard_auth_failures", "Messages that failed "
                                     "authentication (wrong key, tampered, forged)",
                                     registry=r)
        self.edges = EdgeBook()
        self.replicas = Gauge("branchguard_pool_replicas", "Compute replicas the pool uses "
                              "(1 for the local pool)", registry=r)
        for outcome in OUTCOMES:  # every series exists from the start, at 0
            self.frames.labels(outcome)
        for code in Code:
            self.refusals.labels(str(int(code)))
            self.errors.labels(str(int(code)))

    def serve(self, host: str, port: int) -> int:
        """Expose /metrics (Prometheus text) and /sessions (EdgeBook JSON) over HTTP, from a
        daemon thread; returns the bound port (0 picks one)."""
        from socketserver import ThreadingMixIn
        from wsgiref.simple_server import WSGIRequestHandler, WSGIServer, make_server

        from prometheus_client import make_wsgi_app

        prometheus = make_wsgi_app(self.registry)

        def app(environ, start_response):
            if environ.get("PATH_INFO", "").rstrip("/") == "/sessions":
                body = json.dumps(self.edges.snapshot()).encode()
                start_response("200 OK", [("Content-Type", "application/json"),
                                          ("Content-Length", str(len(body)))])
                return [body]
            return prometheus(environ, start_response)

        class Server(ThreadingMixIn, WSGIServer):
            daemon_threads = True
            allow_reuse_address = True

        class Quiet(WSGIRequestHandler):
            def log_message(self, *args) -> None:  # no line per scrape
                pass

        server = make_server(host, port, app, Server, Quiet)
        threading.Thread(target=server.serve_forever, name="fog-metrics", daemon=True).start()
        return server.server_address[1]

    def text(self) -> str:
        from prometheus_client import generate_latest

        return generate_latest(self.registry).decode()


class EdgeBook:
    """The fog's own view of each edge: every open session and the last ``KEPT`` closed ones,
    with the edge's name from its HELLO, its peer, the mode, frames served and declined, and
    how the session ended (CLOSE, an ERROR sent or received and its code, a dropped
    connection, the fog stopping). The edges' verdicts (a branch mismatch, their trust state)
    are not here: an edge never tells the fog (docs/runtime.md has the edge's own report).
    Written from the fog's event loop, read from the HTTP thread."""

    KEPT = 32

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._open: dict[int, tuple] = {}
        self._closed: deque[dict] = deque(maxlen=self.KEPT)
        self._ids = itertools.count(1)

    def opened(self, session) -> int:
        with self._lock:
            key = next(self._ids)
            self._open[key] = (session, time.time())
            return key

    def closed(self, key: int, ended: str) -> None:
        with self._lock:
            entry = self._open.pop(key, None)
            if entry is not None:
                self._closed.append(self._row(key, *entry, ended, time.time()))

    @staticmethod
    def _row(key: int, session, opened: float, ended: str | None, closed: float | None) -> dict:
        return {"id": key, "name": session.name, "peer": session.peer,
                "auth": bool(session.auth), "opened": round(opened, 3),
                "closed": None if closed is None else round(closed, 3),
                "served": session.served, "declined": session.declined, "ended": ended}

    def snapshot(self) -> dict:
        """{"at": unix time, "open": [row, ...], "closed": [row, ...] (oldest first)}."""
        with self._lock:
            return {"at": round(time.time(), 3),
                    "open": [self._row(k, s, t, None, None)
                             for k, (s, t) in sorted(self._open.items())],
                    "closed": list(self._closed)}
