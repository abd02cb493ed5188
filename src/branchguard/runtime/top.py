"""`branchguard fog top`: a fog's Prometheus endpoint read the way people read `htop`.

Two scrapes a refresh apart give rates (frames/s by outcome, connections/s) and, from the
histograms' bucket counts in between, latency percentiles over that interval (linear within
a bucket, as Prometheus' histogram_quantile). The fog's ``/sessions`` document beside
``/metrics`` gives one row per edge (runtime/metrics.py EdgeBook). Only the standard library
and prometheus-client's parser; rendering is rich (cli/top.py).
"""

from __future__ import annotations

import json
import time
import urllib.error
import urllib.request
from dataclasses import dataclass, field

from branchguard.errors import BranchguardError

OUTCOMES = ("served", "declined", "dropped", "failed")
LATENCIES = ("compute_seconds", "queue_wait_seconds")


def metrics_url(value: str) -> str:
    """``HOST:PORT``, ``http://HOST:PORT`` or a full URL -> the /metrics URL."""
    v = value.strip()
    if not v:
        raise BranchguardError("--metrics: empty (give HOST:PORT or a URL)")
    if "://" not in v:
        v = "http://" + v
    scheme, _, rest = v.partition("://")
    if scheme not in ("http", "https"):
        raise BranchguardError(f"--metrics {value}: only http and https URLs")
    host, _, path = rest.partition("/")
    if not host:
        raise BranchguardError(f"--metrics {value}: no host")
    return f"{scheme}://{host}/{path or 'metrics'}"


@dataclass
class Scrape:
    at: float
    samples: dict = field(default_factory=dict)  # (name, ((label, value), ...)) -> value
    edges: dict | None = None                    # the fog's /sessions document, if it has one

    def get(self, name: str, **labels) -> float:
        return self.samples.get((name, tuple(sorted(labels.items()))), 0.0)

    def buckets(self, name: str, **labels) -> list[tuple[float, float]]:
        """(upper bound, cumulative count) of histogram ``name`` (the series with these
        labels besides ``le``), +Inf last."""
        out = []
        for (n, ls), v in self.samples.items():
            if n == f"{name}_bucket":
                d = dict(ls)
                le = float(d.pop("le"))
                if d == labels:
                    out.append((le, v))
        return sorted(out)

    def label_values(self, name: str, label: str) -> list[str]:
        """The values ``label`` takes in the series of ``name``."""
        return sorted({dict(ls)[label] for (n, ls), _ in self.samples.items()
                       if n == name and label in dict(ls)})


def scrape(url: str, timeout: float = 3.0) -> Scrape:
    """One read of the endpoint; unreachable or not Prometheus text: BranchguardError."""
    from prometheus_client.parser import text_string_to_metric_families

    try:
        with urllib.request.urlopen(url, timeout=timeout) as r:
            text = r.read(1 << 22).decode("utf-8", "replace")
    except (urllib.error.URLError, OSError, ValueError) as exc:
        why = getattr(exc, "reason", exc)
        raise BranchguardError(f"cannot read the fog's metrics at {url}: {why}") from None
    at = time.monotonic()
    samples = {}
    try:
        for family in text_string_to_metric_families(text):
            for s in family.samples:
                samples[(s.name, tuple(sorted(s.labels.items())))] = s.value
    except ValueError as exc:
        raise BranchguardError(f"{url} is not Prometheus text: {exc}") from None
    if not any(n.startswith("branchguard_") for n, _ in samples):
        raise BranchguardError(f"{url} serves no branchguard_ metrics (is it a fog's "
                               "--metrics-port?)")
    return Scrape(at, samples, _sessions(url, timeout))


def _sessions(url: str, timeout: float) -> dict | None:
    """The /sessions document beside the metrics URL; None where there is none (a fog behind
    a proxy that serves only /metrics) or it is not the EdgeBook's JSON."""
    base = url[:-len("/metrics")] if url.endswith("/metrics") else url.rstrip("/")
    try:
        with urllib.request.urlopen(base + "/sessions", timeout=timeout) as r:
            doc = json.loads(r.read(1 << 22))
    except (urllib.error.URLError, OSError, ValueError):
        return None
    ok = isinstance(doc, dict) and all(isinstance(doc.get(k), list) for k in ("open", "closed"))
    return doc if ok else None


def edge_rows(prev: Scrape, cur: Scrape) -> list[dict]:
    """One row per edge the fog knows (open sessions first, then the recently closed, newest
    first), with frames/s served over the interval for the open ones."""
    if cur.edges is None:
        return []
    before = {r["id"]: r for r in (prev.edges or {}).get("open", [])}
    dt = max(cur.at - prev.at, 1e-9)
    rows = []
    for r in cur.edges["open"]:
        was = before.get(r["id"])
        rate = None if was is None else (r["served"] - was["served"]) / dt
        rows.append({**r, "state": "open", "served_per_s": rate,
                     "age_s": max(0.0, cur.edges["at"] - r["opened"])})
    for r in reversed(cur.edges["closed"]):
        rows.append({**r, "state": "closed", "served_per_s": None,
                     "age_s": max(0.0, r["closed"] - r["opened"])})
    return rows


def quantile(q: float, prev: list, cur: list) -> float | None:
    """The q-quantile of the observations between two readings of one histogram, linear
    within a bucket; None when there were none. Beyond the last finite bound: that bound."""
    if not cur:
        return None
    before = dict(prev)
    counts = [(le, c - before.get(le, 0.0)) for le, c in cur]
    total = counts[-1][1]
    if total <= 0:
        return None
    rank, lo, below = q * total, 0.0, 0.0
    for le, c in counts:
        if c >= rank:
            if le == float("inf"):
                return lo
            inside = c - below
            return lo + (le - lo) * ((rank - below) / inside if inside > 0 else 1.0)
        lo, below = le, c
    return lo


@dataclass
class View:
    """What one refresh shows."""
    interval_s: float
    sessions: int
    replicas: int
    rates: dict            # outcome -> frames/s over the interval
    totals: dict           # outcome -> frames since the fog started
    connections_per_s: float
    declined_share: float  # declined / all frames over the interval (0 when none)
    latency_ms: dict       # "compute" / "queue wait" / "replica R" -> {"p50": ms, "p95": ...,
    #                        "p99": ...}; replica R: its own compute time (no transport)
    batch_mean: float | None
    auth_failures: int
    errors: dict           # ERROR code -> sessions ended so, since start (non-zero only)
    refusals: dict         # REFUSE code -> handshakes refused, since start (non-zero only)
    edges: list = field(default_factory=list)  # edge_rows(): what the fog knows per edge


def view(prev: Scrape, cur: Scrape) -> View:
    dt = max(cur.at - prev.at, 1e-9)
    rates = {o: (cur.get("branchguard_frames_total", outcome=o)
                 - prev.get("branchguard_frames_total", outcome=o)) / dt for o in OUTCOMES}
    all_rate = sum(rates.values())
    lat = {}

    def percentiles(name, **labels):
        b0, b1 = prev.buckets(name, **labels), cur.buckets(name, **labels)
        return {f"p{int(q * 100)}": None if (v := quantile(q, b0, b1)) is None else v * 1000
                for q in (0.5, 0.95, 0.99)}

    for name in LATENCIES:
        lat[name.removesuffix("_seconds").replace("_", " ")] = percentiles(f"branchguard_{name}")
    replica = "branchguard_replica_compute_seconds"
    for r in cur.label_values(f"{replica}_count", "replica"):
        lat[f"replica {r}"] = percentiles(replica, replica=r)
    n = cur.get("branchguard_batch_size_count") - prev.get("branchguard_batch_size_count")
    s = cur.get("branchguard_batch_size_sum") - prev.get("branchguard_batch_size_sum")

    def coded(name):
        return {dict(ls)["code"]: int(v) for (nm, ls), v in cur.samples.items()
                if nm == name and v}

    return View(
        interval_s=dt, sessions=int(cur.get("branchguard_sessions")),
        replicas=int(cur.get("branchguard_pool_replicas")), rates=rates,
        totals={o: int(cur.get("branchguard_frames_total", outcome=o)) for o in OUTCOMES},
        connections_per_s=(cur.get("branchguard_connections_total")
                           - prev.get("branchguard_connections_total")) / dt,
        declined_share=rates["declined"] / all_rate if all_rate > 0 else 0.0,
        latency_ms=lat, batch_mean=s / n if n > 0 else None,
        auth_failures=int(cur.get("branchguard_auth_failures_total")),
        errors=coded("branchguard_protocol_errors_total"),
        refusals=coded("branchguard_refusals_total"), edges=edge_rows(prev, cur))
