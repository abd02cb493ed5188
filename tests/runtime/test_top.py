"""`branchguard fog top` against a real fog process while a real edge runs."""

import json
import os
import subprocess
import sys
import threading

import numpy as np
import pytest

from branchguard.engine import load_model
from branchguard.runtime.edge import EdgeConfig, EdgeRuntime
from branchguard.runtime.top import Scrape, metrics_url, quantile, view


def test_fog_top_shows_frames_per_second_while_an_edge_runs(tiny_model_file, start_fog):
    model = load_model(str(tiny_model_file()))
    fog = start_fog(tiny_model_file(), "--metrics-port", "0", "--backend", "native")
    port = fog.ready["metrics_port"]
    edge = EdgeRuntime(model, EdgeConfig("127.0.0.1", fog.port, deadline_ms=2000,
                                         name="drone-7"))
    edge.connect()
    stop = threading.Event()
    sources = []

    def fly():
        for _ in range(3000):  # bounded; stopped as soon as top has its two views
            if stop.is_set():
                return
            sources.append(edge.step(np.zeros((96, 160), np.uint8)).source)

    t = threading.Thread(target=fly)
    t.start()
    try:
        out = subprocess.run([sys.executable, "-m", "branchguard", "fog", "top", "--metrics",
                              f"127.0.0.1:{port}", "--json", "--count", "2", "--interval",
                              "0.5"], capture_output=True, text=True, timeout=60)
    finally:
        stop.set()
        t.join(30)
        edge.close()
    assert out.returncode == 0, out.stderr
    views = [json.loads(line) for line in out.stdout.splitlines()]
    assert len(views) == 2
    assert all(v["sessions"] == 1 and v["replicas"] == 1 for v in views)
    assert all(v["rates"]["served"] > 0 for v in views), views
    assert views[-1]["totals"]["served"] >= 1 and views[-1]["declined_share"] == 0
    assert views[-1]["latency_ms"]["compute"]["p50"] > 0
    assert views[-1]["latency_ms"]["replica local"]["p50"] > 0  # timed by the pool itself
    assert "fog" in sources
    # one row per edge, with its HELLO's name, and after it closes, how it ended
    [row] = views[-1]["edges"]
    assert (row["name"], row["state"], row["auth"]) == ("drone-7", "open", False)
    assert row["served_per_s"] > 0 and row["served"] >= 1
    fog.wait_for("closed")
    table = subprocess.run([sys.executable, "-m", "branchguard", "fog", "top", "--metrics",
                            f"127.0.0.1:{port}", "--count", "1", "--interval", "0.2"],
                           capture_output=True, text=True, timeout=60,
                           env={**os.environ, "COLUMNS": "200"})
    assert table.returncode == 0, table.stderr
    assert "drone-7" in table.stdout and "closed" in table.stdout and "CLOSE 0" in table.stdout


def test_fog_top_on_an_unreachable_endpoint_is_one_line_and_exit_2():
    out = subprocess.run([sys.executable, "-m", "branchguard", "fog", "top", "--metrics",
                          "127.0.0.1:9"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 2
    assert out.stderr.strip().count("\n") == 0 and "cannot read" in out.stderr


def test_quantile_interpolates_like_histogram_quantile():
    b0 = [(0.01, 0), (0.1, 0), (float("inf"), 0)]
    b1 = [(0.01, 10), (0.1, 30), (float("inf"), 30)]  # 10 in (0, 10 ms], 20 in (10, 100]
    assert quantile(0.5, b0, b1) == pytest.approx(0.01 + 0.09 * (15 - 10) / 20)
    assert quantile(0.2, b0, b1) == pytest.approx(0.006)
    assert quantile(0.5, b1, b1) is None  # nothing observed in between
    over = [(0.01, 0), (0.1, 0), (float("inf"), 5)]
    assert quantile(0.99, b0, over) == 0.1  # beyond the last bound: that bound


def test_rates_come_from_two_scrapes():
    k = ("branchguard_frames_total", (("outcome", "served"),))
    a = Scrape(10.0, {k: 100.0})
    b = Scrape(12.0, {k: 150.0, ("branchguard_sessions", ()): 3.0})
    v = view(a, b)
    assert v.rates["served"] == 25.0 and v.sessions == 3 and v.totals["served"] == 150


def test_replicas_percentiles_are_kept_apart():
    name = "branchguard_replica_compute_seconds"

    def hist(at, fast, slow):
        out = {}
        for r, counts in (("0", fast), ("1", slow)):
            for le, c in zip(("0.01", "0.1", "+Inf"), counts, strict=True):
                out[(f"{name}_bucket", (("le", le), ("replica", r)))] = c
            out[(f"{name}_count", (("replica", r),))] = counts[-1]
        return Scrape(at, out)

    v = view(hist(0.0, (0, 0, 0), (0, 0, 0)), hist(1.0, (10, 10, 10), (0, 10, 10)))
    assert v.latency_ms["replica 0"]["p50"] == pytest.approx(5.0)      # all within 10 ms
    assert v.latency_ms["replica 1"]["p50"] == pytest.approx(55.0)     # all in (10, 100] ms
    assert "replica 2" not in v.latency_ms


def test_metrics_url_forms():
    assert metrics_url("127.0.0.1:9100") == "http://127.0.0.1:9100/metrics"
    assert metrics_url("http://h:1/") == "http://h:1/metrics"
    assert metrics_url("https://h:1/x/metrics") == "https://h:1/x/metrics"
