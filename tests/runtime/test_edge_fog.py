"""Edge and fog as real processes/sockets on 127.0.0.1."""

import subprocess
import sys
import time

import numpy as np
import pytest

from branchguard.engine import IntegerModel, save_model
from branchguard.protocol.crypto import load_key
from branchguard.runtime.edge import EdgeConfig, EdgeRuntime, FogRefused
from branchguard.runtime.options import OnAlarm
from branchguard.runtime.trust import TrustMonitor, TrustState
from tests.runtime.conftest import Proxy


def images(n, seed=0):
    return np.random.default_rng(seed).integers(0, 256, (n, 96, 160), dtype=np.uint8)


def edge_for(model, port, **kw) -> EdgeRuntime:
    kw.setdefault("on_alarm", OnAlarm.FALLBACK)    # these tests read the fallback's poses
    edge = EdgeRuntime(model, EdgeConfig("127.0.0.1", port, **kw))
    edge.connect()
    return edge


@pytest.mark.slow
@pytest.mark.parametrize("fog_backend", ["fast", "int8"])
def test_benign_frames_without_mismatch(int_model, model_file, start_fog, fog_backend):
    """The edge (its default, ``native``) verifies a fog on another backend over real
    sockets: 0 false alarms in 24 frames, 2 of 8 branches each (1,000 frames:
    benchmarks/runtime.py; every backend on many more frames: tests/engine; a NumPy or
    int8 fog takes 0.2-0.3 s a frame on a CPU without VNNI)."""
    if fog_backend == "int8":
        pytest.importorskip("numba")
    # a generous budget: on a loaded machine a NumPy batch can exceed the default 200 ms,
    # and this test is about the bytes, not the time (overload: tests/runtime/test_hardening)
    fog = start_fog(model_file, "--backend", fog_backend, "--budget-ms", "5000")
    edge = edge_for(int_model, fog.port, verify=2, deadline_ms=6000)
    recs = [edge.step(im) for im in images(24)]
    edge.close()
    assert edge.engine.backend != fog_backend
    assert sum(r.match is True for r in recs) == 24
    assert all(r.source == "fog" and r.state == "TRUSTED" for r in recs)
    assert fog.wait_for("closed", frames=24)["how"] == "Close"


def test_attack_switch_follows_the_signals(int_model, model_file, start_fog):
    """--attack-switch: the malicious reply hook wires SIGUSR1/SIGUSR2 itself when the fog
    starts (its ``start``); off until SIGUSR1, on until SIGUSR2, each flip an event."""
    import signal

    fog = start_fog(model_file, "--malicious", "tamper-all", "--set", "magnitude=flip",
                    "--attack-switch")
    edge = edge_for(int_model, fog.port, verify=8, deadline_ms=2000, recovery_frames=1)
    before = edge.step(images(1)[0])
    fog.proc.send_signal(signal.SIGUSR1)
    fog.wait_for("attack", active=True)
    during = edge.step(images(1, 1)[0])
    fog.proc.send_signal(signal.SIGUSR2)
    fog.wait_for("attack", active=False)
    after = edge.step(images(1, 2)[0])
    edge.close()
    assert (before.match, during.match, after.match) == (True, False, True)


def test_tampered_branch_is_detected_and_output_switches(int_model, model_file, start_fog):
    fog = start_fog(model_file, "--malicious", "tamper-one", "--set", "branch=3", "--set",
                    "magnitude=flip", "--from-frame", "4")
    edge = edge_for(int_model, fog.port, verify=8, deadline_ms=2000, recovery_frames=5)
    recs = [edge.step(im) for im in images(6)]
    edge.close()
    assert [r.match for r in recs] == [True, True, True, False, False, False]
    assert [r.source for r in recs] == ["fog"] * 3 + ["fallback"] * 3
    assert recs[3].state == "ALARM"
    # with a single verified branch the alarm needs the attacked branch to be drawn
    fog2 = start_fog(model_file, "--malicious", "tamper-one", "--set", "branch=5")
    # (recovery longer than the run: trust cannot come back, which 30 frames allowed 1.8 %)
    edge = edge_for(int_model, fog2.port, verify=1, deadline_ms=2000, on_alarm="hover",
                    recovery_frames=100)
    recs = [edge.step(im) for im in images(80, 1)]
    edge.close()
    assert all((r.match is False) == (r.verified == [5]) for r in recs)
    assert any(r.match is False for r in recs)  # P(miss in 80 frames) = (7/8)^80 < 1e-4
    assert all(r.source == "hover" for r in recs[[r.match for r in recs].index(False):])
    # watch: the fallback's pose, labelled so that the drone holds position and turns to it
    fog3 = start_fog(model_file, "--malicious", "tamper-one", "--set", "branch=3", "--set",
                     "magnitude=flip", "--from-frame", "4")
    edge = edge_for(int_model, fog3.port, verify=8, deadline_ms=2000, recovery_frames=5,
                    on_alarm="watch")
    recs = [edge.step(im) for im in images(6)]
    edge.close()
    assert [r.source for r in recs] == ["fog"] * 3 + ["watch"] * 3
    for im, r in zip(images(6)[3:], recs[3:], strict=True):
        pose, _ = int_model.read(edge.engine.fallback(im[None])[0], fallback=True)
        assert r.pose == ([float(v) for v in pose] if pose is not None else None)


def test_fog_killed_then_back(int_model, model_file, start_fog):
    fog = start_fog(model_file)
    port = fog.port
    edge = edge_for(int_model, port, deadline_ms=300, backoff_s=(0.05, 0.2))
    assert [edge.step(im).source for im in images(3)] == ["fog"] * 3
    fog.stop(kill=True)
    t0 = time.perf_counter()
    lost = edge.step(images(1)[0])
    assert lost.source == "fallback" and lost.state == "LINK_LOST"
    assert time.perf_counter() - t0 < 0.3 + 1.5  # one deadline, not a hang (+ compute, loaded CI)
    start_fog(model_file, port=port)
    for _ in range(200):  # bounded: reconnect with backoff
        rec = edge.step(images(1)[0])
        if rec.source == "fog":
            break
        time.sleep(0.02)
    assert rec.source == "fog" and rec.state == "TRUSTED" and edge.reconnects >= 1
    edge.close()


def test_wrong_fingerprint_is_refused_on_both_sides(int_model, model_file, start_fog, tmp_path):
    other = IntegerModel(int_model.config, int_model.trunk, int_model.branches, int_model.head,
                         int_model.head_scale, int_model.fallback, int_model.fallback_scale,
                         extra={"other": True})
    other_file = tmp_path / "other.bgm"
    save_model(other, str(other_file))
    fog = start_fog(model_file)
    with pytest.raises(FogRefused, match="model fingerprint mismatch"):
        edge_for(other, fog.port)
    r = subprocess.run([sys.executable, "-m", "branchguard", "edge", "run", "--model",
                        str(other_file), "--fog", f"127.0.0.1:{fog.port}", "--source",
                        "synth", "--frames", "2"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "fingerprint mismatch" in r.stderr
    assert "Traceback" not in r.stderr
    assert "model fingerprint mismatch" in fog.wait_for("refused", code=1)["reason"]


def test_authenticated_mode(int_model, model_file, start_fog, key_files):
    good, bad = key_files
    fog = start_fog(model_file, "--key-file", str(good), "--metrics-port", "0")
    edge = edge_for(int_model, fog.port, key=load_key(str(good)), deadline_ms=2000)
    assert all(edge.step(im).match for im in images(3))
    edge.close()
    # a wrong key: the first sealed TRUNK fails on the fog, the edge loses the link
    edge = edge_for(int_model, fog.port, key=load_key(str(bad)), deadline_ms=2000)
    assert edge.step(images(1)[0]).link is False
    fog.wait_for("protocol-error", code=7)
    # the fog counts it, and its per-edge view says how each session ended
    from branchguard.runtime.top import metrics_url, scrape

    m = scrape(metrics_url(f"127.0.0.1:{fog.ready['metrics_port']}"))
    assert m.get("branchguard_auth_failures_total") == 1
    assert m.get("branchguard_protocol_errors_total", code="7") == 1
    deadline = time.monotonic() + 10
    while len(m.edges["closed"]) < 2 and time.monotonic() < deadline:
        time.sleep(0.05)
        m = scrape(metrics_url(f"127.0.0.1:{fog.ready['metrics_port']}"))
    first, second = m.edges["closed"]
    assert first["auth"] and first["served"] == 3 and first["ended"] == "CLOSE 0"
    assert second["served"] == 0 and second["ended"].startswith("ERROR 7 sent")
    # a plain edge is refused by an authenticated fog
    with pytest.raises(FogRefused, match="requires authenticated mode"):
        edge_for(int_model, fog.port)


@pytest.mark.parametrize("attack", ["flip", "replay"])
def test_authenticated_mode_rejects_mitm(int_model, model_file, start_fog, key_files, attack):
    good, _ = key_files
    fog = start_fog(model_file, "--key-file", str(good))
    recorded = {}

    def edit(index, msg):
        if attack == "flip" and index == 2:  # second TRUNK: flip one byte
            msg = bytearray(msg)
            msg[40] ^= 0x10
            return [bytes(msg)]
        if attack == "replay":
            if index == 1:
                recorded["first"] = msg
            if index == 2:
                return [recorded["first"]]  # replay TRUNK 1 instead of TRUNK 2
        return [msg]

    proxy = Proxy(fog.port, edit)
    edge = edge_for(int_model, proxy.port, key=load_key(str(good)), deadline_ms=1500)
    first, second = edge.step(images(1)[0]), edge.step(images(1, 1)[0])
    assert first.match is True and second.link is False and second.source == "fallback"
    # a flipped byte fails to open; a verbatim replay opens but carries an old seq
    fog.wait_for("protocol-error", code=7 if attack == "flip" else 8)


def test_trust_monitor_recovery_rule():
    m = TrustMonitor(recovery_frames=3)
    assert m.update(True, True) is TrustState.TRUSTED
    assert m.update(True, False) is TrustState.ALARM
    assert [m.update(True, True) for _ in range(3)] == [TrustState.RECOVERING,
                                                         TrustState.RECOVERING,
                                                         TrustState.TRUSTED]
    m.update(True, False)
    assert m.update(False, None) is TrustState.LINK_LOST
    assert m.update(True, True) is TrustState.RECOVERING  # the alarm survives the link loss
    # unverified frames (match None) neither raise nor clear an alarm, nor count toward it
    assert [m.update(True, None) for _ in range(5)] == [TrustState.RECOVERING] * 5
    assert [m.update(True, True) for _ in range(2)] == [TrustState.RECOVERING,
                                                         TrustState.TRUSTED]
    assert m.update(True, None) is TrustState.TRUSTED  # verify = 0, no alarm: blind trust


def test_unverified_frames_report_no_match(int_model, model_file, start_fog):
    fog = start_fog(model_file)
    edge = edge_for(int_model, fog.port, verify=0, deadline_ms=2000)
    recs = [edge.step(im) for im in images(3)]
    edge.close()
    assert all(r.match is None and r.verified == [] and r.source == "fog" for r in recs)


def test_the_reconnect_backoff_counts_on_the_given_clock(int_model):
    """A simulation passes its own clock: however long the host takes, the edge tries the
    fog again only when that clock has passed the backoff (here nothing listens)."""
    with __import__("socket").socket() as s:       # a free port, closed again
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    now = [0.0]
    edge = EdgeRuntime(int_model, EdgeConfig("127.0.0.1", port, backoff_s=(0.1, 2.0),
                                             on_alarm=OnAlarm.FALLBACK),
                       clock=lambda: now[0])
    tries = []
    real = edge.connect
    edge.connect = lambda timeout=None: (tries.append(now[0]), real(timeout=timeout))
    im = images(1)[0]
    assert edge.step(im).source == "fallback" and tries == [0.0]
    time.sleep(0.25)                                 # wall time passes, the clock does not
    edge.step(im)
    assert tries == [0.0]
    now[0] = 0.1                                     # past the first backoff (0.05-0.1 s)
    edge.step(im)
    assert tries == [0.0, 0.1]
    edge.close()
