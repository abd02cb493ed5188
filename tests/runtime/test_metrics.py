"""The fog's Prometheus endpoint, scraped over loopback and parsed as Prometheus would."""

import contextlib
import urllib.request

import numpy as np
from prometheus_client.parser import text_string_to_metric_families

from branchguard.engine import load_model
from branchguard.runtime.edge import EdgeConfig, EdgeRuntime, FogRefused


def scrape(port: int) -> dict:
    with urllib.request.urlopen(f"http://127.0.0.1:{port}/metrics", timeout=10) as r:
        text = r.read().decode()
    out = {}
    for family in text_string_to_metric_families(text):
        for s in family.samples:
            out[(s.name, tuple(sorted(s.labels.items())))] = s.value
    return out


def test_metrics_count_frames_sessions_refusals_and_batches(tiny_model_file, start_fog):
    model = load_model(str(tiny_model_file()))
    fog = start_fog(tiny_model_file(), "--metrics-port", "0", "--backend", "native")
    port = fog.ready["metrics_port"]
    assert port and fog.ready["pool"] == "LocalPool"
    edge = EdgeRuntime(model, EdgeConfig("127.0.0.1", fog.port, deadline_ms=2000))
    edge.connect()
    for _ in range(25):
        assert edge.step(np.zeros((96, 160), np.uint8)).source == "fog"
    m = scrape(port)
    assert m[("branchguard_frames_total", (("outcome", "served"),))] == 25
    assert m[("branchguard_frames_total", (("outcome", "declined"),))] == 0
    assert m[("branchguard_sessions", ())] == 1
    assert m[("branchguard_batch_size_count", ())] == 25
    assert m[("branchguard_compute_seconds_count", ())] == 25
    assert m[("branchguard_pool_replicas", ())] == 1
    edge.close()
    other = load_model(str(tiny_model_file(seed=1)))
    with contextlib.suppress(FogRefused):
        EdgeRuntime(other, EdgeConfig("127.0.0.1", fog.port)).connect()
    fog.wait_for("refused")
    m = scrape(port)
    assert m[("branchguard_refusals_total", (("code", "1"),))] == 1
    assert m[("branchguard_connections_total", ())] == 2
    assert m[("branchguard_sessions", ())] == 0
    assert m[("branchguard_replica_compute_seconds_count", (("replica", "local"),))] == 25
    # bounded label sets only: outcomes, protocol codes, replicas; no peers or sessions
    names = {k[0] for k in m}
    labels = {label for _, ls in m for label, _ in ls}
    assert labels <= {"outcome", "code", "le", "replica"} and all(n.startswith("branchguard_")
                                                                  for n in names)
    assert {v for _, ls in m for label, v in ls if label == "replica"} == {"local"}


def test_no_metrics_has_every_series_of_fog_metrics():
    """A fog without --metrics-port calls the same series on NoMetrics (which keeps
    nothing), so the runtime needs no `if metrics` of its own."""
    from branchguard.runtime.metrics import FogMetrics, NoMetrics

    real, null = FogMetrics(), NoMetrics()
    series = {k for k, v in vars(real).items() if k not in ("registry",)}
    assert series <= set(vars(null)), series - set(vars(null))
    null.frames.labels("served").inc(3)
    null.batch.observe(4)
    null.sessions.set(2)
    assert null.edges.opened(object()) is None and not null.enabled and real.enabled
