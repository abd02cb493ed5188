"""The fog's Prometheus metrics (``fog serve --metrics-port``), all prefixed ``branchguard_``
and with bounded labels only (outcomes and protocol codes, never peers or sessions).

Each FogServer has its own registry, so several servers in one process (tests) do not mix.
"""

from __future__ import annotations

from branchguard.protocol import Code

OUTCOMES = ("served", "declined", "dropped", "failed")


class FogMetrics:
    """What a running fog exposes; see docs/fleet.md for each metric."""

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
        self.replicas = Gauge("branchguard_pool_replicas", "Compute replicas the pool uses "
                              "(1 for the local pool)", registry=r)
        for outcome in OUTCOMES:  # every series exists from the start, at 0
            self.frames.labels(outcome)
        for code in Code:
            self.refusals.labels(str(int(code)))
            self.errors.labels(str(int(code)))

    def serve(self, host: str, port: int) -> int:
        """Expose /metrics over HTTP; returns the bound port (0 picks one)."""
        from prometheus_client import start_http_server

        server, _ = start_http_server(port, addr=host, registry=self.registry)
        return server.server_address[1]

    def text(self) -> str:
        from prometheus_client import generate_latest

        return generate_latest(self.registry).decode()
