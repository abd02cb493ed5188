"""Hardening: no collapse under load, an edge that never stops flying, clean errors.

Every case as a user meets it: real fog and edge processes, real sockets on 127.0.0.1.
"""

import json
import socket
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from branchguard.engine import load_model
from branchguard.protocol import (
    NEED_DATA,
    Branches,
    Close,
    Connection,
    Decline,
    Hello,
    Role,
    Trunk,
)
from branchguard.runtime.edge import EdgeConfig, EdgeRuntime
from branchguard.runtime.options import OnAlarm


def wait_for_frames(report, n: int, timeout: float = 60.0) -> None:
    """Until the edge's streamed --json report holds ``n`` frame records (bounded)."""
    deadline = time.monotonic() + timeout
    while not report.exists() or report.read_text().count('"seq"') < n:
        assert time.monotonic() < deadline, f"the edge wrote fewer than {n} frames"
        time.sleep(0.02)


def cli(*args, timeout=120):
    return subprocess.run([sys.executable, "-m", "branchguard", *args], capture_output=True,
                          text=True, timeout=timeout)


def cli_bg(*args):
    return subprocess.Popen([sys.executable, "-m", "branchguard", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


class RawEdge:
    """A protocol client that computes nothing: it sends zero trunk tensors."""

    def __init__(self, port: int, model, name: str = "raw"):
        self.conn = Connection(Role.EDGE)
        self.sock = socket.create_connection(("127.0.0.1", port), timeout=10)
        self.t = bytes(int(np.prod(model.trunk.out_shape)))
        self.sock.sendall(self.conn.send(Hello(
            bytes.fromhex(model.fingerprint), model.num_branches, tuple(model.trunk.out_shape),
            tuple(model.branches[0].out_shape), 0, bytes(16), name)))
        self.accepted = self.next()

    def send_trunk(self) -> int:
        seq = self.conn.next_trunk_seq
        self.sock.sendall(self.conn.send(Trunk(seq, self.t)))
        return seq

    def next(self):
        while (ev := self.conn.next_event()) is NEED_DATA:
            self.conn.receive_data(self.sock.recv(1 << 16))
        return ev


@pytest.mark.slow
def test_overloaded_fog_declines_instead_of_queueing_and_recovers_at_once(
        int_model, model_file, start_fog):
    """16 edges keeping 4 frames each in flight, ~20x what a NumPy fog computes within its
    200 ms budget: every reply still comes in time (the rest are declined at once), and a
    fresh edge is served within a second of the load stopping."""
    fog = start_fog(model_file, "--backend", "fast", "--budget-ms", "200")
    stop, lock = threading.Event(), threading.Lock()
    latencies, declined = [], []

    def load(k: int) -> None:
        e = RawEdge(fog.port, int_model, f"load-{k}")
        sent = {e.send_trunk(): time.monotonic() for _ in range(4)}
        while not stop.is_set():
            ev = e.next()
            waited = time.monotonic() - sent.pop(ev.seq)
            with lock:
                (latencies if isinstance(ev, Branches) else declined).append(waited)
            sent[e.send_trunk()] = time.monotonic()
        e.sock.close()

    with ThreadPoolExecutor(16) as pool:
        futures = [pool.submit(load, k) for k in range(16)]
        time.sleep(4.0)
        stop.set()
        for f in futures:
            f.result(timeout=30)
    assert declined and latencies
    assert max(latencies) < 1.0, sorted(latencies)[-5:]  # the old fog queued: seconds
    t0 = time.monotonic()
    edge = EdgeRuntime(int_model, EdgeConfig("127.0.0.1", fog.port, deadline_ms=1000))
    edge.connect()
    rec = edge.step(np.zeros((96, 160), np.uint8))
    assert rec.source == "fog" and time.monotonic() - t0 < 1.0
    edge.close()


def test_work_for_closed_connections_is_dropped(int_model, model_file, start_fog):
    fog = start_fog(model_file, "--backend", "fast", "--budget-ms", "5000")
    for k in range(10):  # 80 frames (2 s of computing), every edge gone at once
        e = RawEdge(fog.port, int_model, f"gone-{k}")
        for _ in range(8):
            e.send_trunk()
        e.sock.close()
    fog.wait_count("closed", 10, timeout=30)  # the fog saw every edge go
    fog.stop()
    [counts] = fog.events("stopped")
    assert counts["dropped"] >= 40 and counts["computed"] <= 40, counts


def test_sigterm_on_a_loaded_fog_closes_every_session_cleanly(int_model, model_file, start_fog):
    fog = start_fog(model_file, "--backend", "fast", "--budget-ms", "5000")
    edges = [RawEdge(fog.port, int_model, f"e{k}") for k in range(16)]
    for e in edges:
        for _ in range(8):
            e.send_trunk()
    fog.wait_count("accepted", 16)
    assert fog.stop() == 0  # SIGTERM, with frames queued and in flight
    log = fog.log()
    assert "Traceback" not in log and "Error" not in log, log
    assert fog.events("stopped")[0]["closed_sessions"] == 16
    for e in edges:  # each edge reads what was answered, then the fog's CLOSE
        while isinstance(ev := e.next(), (Branches, Decline)):
            pass
        assert isinstance(ev, Close), ev


def test_max_sessions_refuses_busy_and_the_edge_flies_on(int_model, model_file, start_fog):
    fog = start_fog(model_file, "--backend", "native", "--max-sessions", "1")
    first = RawEdge(fog.port, int_model)
    edge = EdgeRuntime(int_model, EdgeConfig("127.0.0.1", fog.port, deadline_ms=500,
                                             backoff_s=(0.05, 0.1), on_alarm=OnAlarm.FALLBACK))
    rec = edge.step(np.zeros((96, 160), np.uint8))  # connects on the way: refused, busy
    assert rec.source == "fallback" and rec.pose is not None
    assert any("server busy" in r for r in edge.stats.refusals)
    first.sock.close()
    for _ in range(100):  # bounded: the edge retries with backoff and is served
        time.sleep(0.02)
        if edge.step(np.zeros((96, 160), np.uint8)).source == "fog":
            break
    assert edge.stats.timely >= 1
    edge.close()


def test_backoff_grows_through_accepted_but_useless_sessions(tiny_model_file, start_fog):
    """A fog that accepts but never answers: the edge's backoff doubles on every lost frame
    (a handshake does not reset it; only a timely reply does), with jitter."""
    model = load_model(str(tiny_model_file()))
    fog = start_fog(tiny_model_file(), "--malicious", "drop")
    edge = EdgeRuntime(model, EdgeConfig("127.0.0.1", fog.port, deadline_ms=30,
                                         backoff_s=(0.02, 0.64)))
    edge.connect()
    t_end = time.monotonic() + 2.5
    while time.monotonic() < t_end:
        edge.step(np.zeros((96, 160), np.uint8))
        time.sleep(0.005)
    # 0.02 + 0.04 + ... + 0.64 with jitter in [0.5, 1] of each: at most ~12 handshakes in
    # 2.5 s (reset on every handshake, as before, gave one per ~50 ms: ~40)
    assert 3 <= edge.reconnects <= 14, edge.reconnects
    assert edge.stats.timely == 0 and edge.stats.late >= 4
    waits = []
    for _ in range(30):
        edge._backoff = 0.4
        before = time.perf_counter()
        edge._schedule_retry()
        waits.append(edge._next_attempt - before)
    assert all(0.2 - 1e-3 <= w <= 0.4 + 1e-3 for w in waits) and len({round(w, 4)
                                                                         for w in waits}) > 5


@pytest.mark.slow
def test_edge_memory_is_flat_over_five_thousand_frames(tiny_model_file, start_fog, tmp_path,
                                                       noise_dataset):
    """The report is streamed: 5,000 frames through a fog use no more memory than 500
    (keeping the records grew RSS by ~1.7 KB per frame before: 7.6 MB here; the 10^6-frame
    soak is benchmarks/soak.py)."""
    model = tiny_model_file()
    fog = start_fog(model, "--backend", "native")
    data = noise_dataset(16)
    rss = {}
    for n in (500, 5000):
        out = tmp_path / f"run-{n}.json"
        r = cli("edge", "run", "--model", str(model), "--fog", f"127.0.0.1:{fog.port}",
                "--source", str(data), "--loop", "--frames", str(n), "--json", str(out),
                timeout=300)
        assert r.returncode == 0, r.stderr
        report = json.loads(out.read_text())
        assert len(report["frames"]) == n and report["summary"]["fog_frames"] == n
        rss[n] = report["summary"]["max_rss_mb"]
    assert rss[5000] - rss[500] < 2.0, rss


def test_refusal_mid_run_keeps_the_edge_flying(tiny_model_file, start_fog, tmp_path):
    """The fog is replaced mid-run by one serving another model: the edge logs the refusal
    once, flies on the fallback, keeps retrying, finishes every frame and writes the report."""
    fog = start_fog(tiny_model_file(seed=0))
    port = fog.port
    out = tmp_path / "run.json"
    edge = cli_bg("edge", "run", "--model", str(tiny_model_file(seed=0)), "--fog",
                  f"127.0.0.1:{port}", "--source", "synth", "--frames", "400", "--fps", "40",
                  "--json", str(out))
    wait_for_frames(out, 30)  # flying on the right fog (10 s in all: the new fog is up in 1-4)
    fog.stop(kill=True)
    start_fog(tiny_model_file(seed=1), port=port)
    stdout, stderr = edge.communicate(timeout=120)
    assert edge.returncode == 0, stderr
    report = json.loads(out.read_text())
    s = report["summary"]
    assert s["frames"] == 400 and all(f["pose"] is not None for f in report["frames"])
    assert s["fog_frames"] > 0 and s["fallback_frames"] > 0
    [(reason, count)] = s["refusals"].items()
    assert "model fingerprint mismatch" in reason and count >= 1
    assert stderr.count("refused this edge") == 1, stderr
    assert "Traceback" not in stderr


def test_edge_started_first_meets_a_wrong_fog(tiny_model_file, start_fog, tmp_path):
    with socket.socket() as s:  # a port nobody listens on yet
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    out = tmp_path / "run.json"
    edge = cli_bg("edge", "run", "--model", str(tiny_model_file(seed=0)), "--fog",
                  f"127.0.0.1:{port}", "--source", "synth", "--frames", "400", "--fps", "40",
                  "--json", str(out))
    wait_for_frames(out, 1)  # the edge flies first, on its fallback
    start_fog(tiny_model_file(seed=1), port=port)  # up within 1-4 s; the edge flies 10 s
    _, stderr = edge.communicate(timeout=120)
    assert edge.returncode == 3, stderr  # every frame ran; the fog was never usable
    s = json.loads(out.read_text())["summary"]
    assert s["frames"] == 400 and s["fallback_frames"] == 400 and s["refusals"]
    assert "never answered a frame in time" in stderr.splitlines()[-1]


def test_wrong_key_is_said_once_counted_and_fails_the_run(tiny_model_file, start_fog,
                                                          key_files, tmp_path):
    good, bad = key_files
    fog = start_fog(tiny_model_file(), "--key-file", str(good))
    out = tmp_path / "run.json"
    r = cli("edge", "run", "--model", str(tiny_model_file()), "--fog", f"127.0.0.1:{fog.port}",
            "--source", "synth", "--frames", "30", "--key-file", str(bad), "--json", str(out))
    assert r.returncode == 3, r.stderr
    assert r.stderr.count("authentication fails") == 1, r.stderr
    assert "same --key-file" in r.stderr
    s = json.loads(out.read_text())["summary"]
    assert s["auth_failures"] >= 1 and s["fog_frames"] == 0 and s["frames"] == 30


def test_refusal_names_every_difference_end_to_end(tiny_model_file, start_fog):
    fog = start_fog(tiny_model_file(branches=4))
    r = cli("edge", "run", "--model", str(tiny_model_file(branches=8)), "--fog",
            f"127.0.0.1:{fog.port}", "--frames", "2")
    assert r.returncode == 2, r.stderr
    for text in ("model fingerprint mismatch", "branch count mismatch: edge N=8, fog N=4"):
        assert text in r.stderr
    assert "branch count mismatch" in fog.wait_for("refused")["reason"]


def test_fog_default_backend_is_the_fastest_installed(tiny_model_file, tmp_path):
    """The fog's default is the measured choice for its model and thread count (cached:
    the fog and this process agree), and its listening event names the native path."""
    from branchguard.engine import choose, native
    from branchguard.sim.launch import fog_process

    with fog_process(tiny_model_file(), tmp_path) as fog:  # no --backend (start_fog adds one)
        ready = fog.ready
    c = choose.choose(load_model(str(tiny_model_file())), 1)
    assert ready["backend"] == c.backend and c.cached
    if ready["backend"] == "native":
        assert ready["native_isa"] == native.isa()
    assert ready["frame_ms"] > 0


def test_bad_input_is_one_line_exit_2_before_any_work(tiny_model_file, tmp_path):
    """Each case exits 2 with one 'error:' line naming the problem, through a pipe (no
    terminal wrapping), and before any work: no frame, no warm-up, no listening."""
    import h5py

    model = str(tiny_model_file())
    bad_key = tmp_path / "latin1.key"
    bad_key.write_bytes(b"\xe9" * 64)
    bad_meta = tmp_path / "bad-meta.h5"
    with h5py.File(bad_meta, "w") as f:
        f["images"] = np.zeros((2, 96, 160), np.uint8)
        f["poses"] = np.zeros((2, 4), np.float32)
        f.attrs["meta"] = "{not json"
    busy = socket.socket()
    busy.bind(("127.0.0.1", 0))
    busy.listen()
    edge = ("edge", "run", "--model", model, "--fog", "127.0.0.1:9", "--frames", "3")
    fog = ("fog", "serve", "--model", model)
    long_path = "/no/such/" + "folder/" * 12 + "model.bgm"
    cases = [
        ((*edge, "--recovery-frames", "0"), "--recovery-frames must be at least 1"),
        ((*edge, "--recovery-frames", "-3"), "--recovery-frames must be at least 1"),
        ((*edge, "--deadline-ms", "nan"), "--deadline-ms must be a positive number"),
        ((*edge, "--deadline-ms", "inf"), "--deadline-ms must be a positive number"),
        ((*edge, "--source", "synth", "--seed", "-1"), "--seed must be 0 or more"),
        ((*edge, "--key-file", str(bad_key)), "64 hexadecimal digits"),
        ((*fog, "--key-file", str(bad_key)), "64 hexadecimal digits"),
        ((*fog, "--port", str(busy.getsockname()[1])), "already in use"),
        ((*fog, "--host", "192.0.2.1"), "not on this machine"),
        ((*fog, "--host", "a..b"), "cannot resolve"),
        (("edge", "run", "--model", model, "--fog", "a..b:5005"), "cannot resolve host 'a..b'"),
        ((*fog, "--port", "0", "--port-file", str(tmp_path / "no" / "p")), "does not exist"),
        ((*edge, "--source", str(bad_meta)), "'meta' attribute is not JSON"),
        ((*edge, "--json", str(tmp_path / "missing" / "f.json")), "does not exist"),
        (("edge", "run", "--model", long_path), "cannot read model file"),
        ((*edge, "--no-such-option"), "No such option"),
        ((*fog, "--device", "gpu0"), "device must be cpu, cuda or cuda:N"),
        ((*fog, "--device", "cuda", "--backend", "native"), "only the torch backend runs"),
        ((*fog, "--device", "cuda", "--pool", "ray", "--replicas", "0"),
         "--replicas must be at least 1"),
    ]
    if not _cuda():  # this machine: a CPU build of torch
        cases.append(((*fog, "--device", "cuda"), "sees no CUDA device"))
    with ThreadPoolExecutor(4) as pool:
        results = list(pool.map(lambda c: cli(*c[0]), cases))
    busy.close()
    for (args, text), r in zip(cases, results, strict=True):
        lines = r.stderr.strip().splitlines()
        assert r.returncode == 2, (args, r.stderr)
        assert len(lines) == 1 and lines[0].startswith("error: ") and text in lines[0], \
            (args, r.stderr)
        assert r.stdout == "", (args, r.stdout)  # no frame ran, nothing was served


def _cuda() -> bool:
    try:
        import torch
    except ImportError:
        return False
    return torch.cuda.is_available()


def test_edge_waits_as_a_declining_fog_asks(tiny_model_file):
    """A fog that declines frame 1 with 'retry after 300 ms': the edge sends nothing more for
    300 ms (flying those frames on its fallback), then asks again on the same session."""
    from branchguard.protocol import Accept, Decline

    model = load_model(str(tiny_model_file()))
    listener = socket.create_server(("127.0.0.1", 0))
    trunks = []

    def fog():
        sock, _ = listener.accept()
        conn = Connection(Role.FOG)
        with sock:
            while data := sock.recv(1 << 16):
                conn.receive_data(data)
                while (ev := conn.next_event()) is not NEED_DATA:
                    if isinstance(ev, Hello):
                        sock.sendall(conn.send(Accept(ev.fingerprint, ev.branches)))
                    elif isinstance(ev, Trunk):
                        trunks.append(time.monotonic())
                        reply = Decline(ev.seq, 5, 300) if ev.seq == 1 else \
                            Branches(ev.seq, bytes(conn.branches_bytes))
                        sock.sendall(conn.send(reply))
                    else:
                        return
    threading.Thread(target=fog, daemon=True).start()
    edge = EdgeRuntime(model, EdgeConfig("127.0.0.1", listener.getsockname()[1], verify=0,
                                         deadline_ms=500, on_alarm=OnAlarm.FALLBACK))
    edge.connect()
    recs = []
    for _ in range(60):
        recs.append(edge.step(np.zeros((96, 160), np.uint8)))
        time.sleep(0.01)
        if recs[-1].source == "fog":
            break
    edge.close()
    listener.close()
    assert len(trunks) == 2 and trunks[1] - trunks[0] >= 0.3 - 0.01, trunks
    assert edge.stats.declined == 1 and edge.stats.waited >= 10 and edge.reconnects == 0
    assert recs[1].error.startswith("declined: waiting") and recs[1].source == "fallback"
    assert recs[-1].source == "fog"


def _pump(port: int, model, seconds: float, in_flight: int = 1):
    """A raw edge keeping ``in_flight`` frames outstanding for ``seconds``: (time of each
    reply since the start, whether it was served)."""
    e = RawEdge(port, model, "pump")
    t0 = time.monotonic()
    for _ in range(in_flight):
        e.send_trunk()
    out = []
    while time.monotonic() - t0 < seconds:
        ev = e.next()
        if isinstance(ev, (Branches, Decline)):
            out.append((time.monotonic() - t0, isinstance(ev, Branches)))
            e.send_trunk()
    e.sock.close()
    return out


def test_fog_with_a_wrong_start_up_estimate_serves_within_2_s(tiny_model_file, start_fog):
    """The start-up measurement is made a million times too high (fault injection): every
    frame looks hopeless to the cost model, yet the first one to find the fog idle is
    computed, and that batch corrects the model: frames are served from then on."""
    path = tiny_model_file()
    fog = start_fog(path, "--backend", "fast", "--cost-scale", "1e6", "--budget-ms", "200")
    replies = _pump(fog.port, load_model(str(path)), 3.0, in_flight=4)
    served = [t for t, ok in replies if ok]
    assert served and served[0] < 2.0, replies[:10]
    late = [ok for t, ok in replies if t > 1.0]
    assert late and sum(late) / len(late) > 0.9, f"{sum(late)} of {len(late)} served after 1 s"


def test_a_fog_too_slow_for_its_budget_still_serves_every_frame_that_finds_it_idle(
        int_model, model_file, start_fog):
    """A budget of 1 ms that no frame of this model meets on a CPU: the fog says so once at
    start, and still computes each frame an idle fog receives (one frame in flight)."""
    fog = start_fog(model_file, "--backend", "fast", "--budget-ms", "1")
    replies = _pump(fog.port, int_model, 2.0, in_flight=1)
    assert len(replies) >= 3 and all(ok for _, ok in replies), replies
    fog.stop()
    assert "more than the 1 ms budget" in fog.log()
