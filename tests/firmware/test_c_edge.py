"""The C edge (protocol codec + edge loop) against the conformance vectors and a real
Python fog process (docs/firmware.md)."""

import json
import shutil
import subprocess

import numpy as np
import pytest

from branchguard.engine import Engine, load_model
from branchguard.firmware.export import export_c
from branchguard.sim.launch import fog_process

SHIPPED = "models/mbv2-8.bgm"
# one worker builds the exported edge (~7 s of compiling) and runs every test of the module
# (make test: --dist loadfile)
pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(shutil.which("gcc") is None or shutil.which("make") is None,
                                 reason="needs gcc and make")]


@pytest.fixture(scope="session")  # a module fixture is built again whenever the worker
def built(tmp_path_factory):       # comes back to this module from another one
    out = tmp_path_factory.mktemp("c-edge")
    export_c(load_model(SHIPPED), str(out))
    subprocess.run(["make", "-s", "-j2", "-C", str(out),
                    "CFLAGS=-std=c99 -O3 -Wall -Wextra -pedantic -Werror"], check=True)
    return out


def test_c_codec_passes_every_plain_edge_vector_whole_and_byte_by_byte(built):
    with open("docs/conformance/protocol-v1.json") as f:
        doc = json.load(f)
    h = doc["edge_hello"]
    vectors = [v for v in doc["vectors"] if v["receiver"] == "edge" and not v["auth"]]
    assert len(vectors) >= 15
    for v in vectors:
        for bytewise in ("0", "1"):
            args = [str(built / "bg_vectors"), h["fingerprint"], str(h["branches"]),
                    *map(str, h["trunk_shape"]), *map(str, h["branch_shape"]),
                    str(h["max_payload"]), str(v["edge_sent_trunks"]), bytewise]
            r = subprocess.run(args, input=bytes.fromhex(v["input"]), capture_output=True,
                               timeout=10)
            assert r.returncode == 0 and r.stdout.decode().split("\n")[:-1] == v["expect"], \
                v["name"]


def _vector_args(built, doc, v, bytewise):
    h = doc["edge_hello"]
    args = [str(built / "bg_vectors"), h["fingerprint"], str(h["branches"]),
            *map(str, h["trunk_shape"]), *map(str, h["branch_shape"]), str(h["max_payload"]),
            str(v["edge_sent_trunks"]), bytewise]
    return args + ([doc["psk"], h["edge_nonce"]] if v["auth"] else [])


def test_c_codec_passes_every_authenticated_edge_vector_whole_and_byte_by_byte(built):
    with open("docs/conformance/protocol-v1.json") as f:
        doc = json.load(f)
    vectors = [v for v in doc["vectors"] if v["receiver"] == "edge" and v["auth"]]
    assert len(vectors) >= 15
    for v in vectors:
        for bytewise in ("0", "1"):
            r = subprocess.run(_vector_args(built, doc, v, bytewise),
                               input=bytes.fromhex(v["input"]), capture_output=True, timeout=10)
            assert r.returncode == 0 and r.stdout.decode().split("\n")[:-1] == v["expect"], \
                (v["name"], bytewise, r.stdout)


def test_c_authenticated_codec_without_int128_as_on_a_32_bit_mcu(tmp_path):
    """GAP8 (RV32) has no unsigned __int128: karamel's headers then use HACL*'s verified
    portable 128-bit arithmetic. Forced here (KRML_VERIFIED_UINT128), the codec must still
    pass the authenticated vectors."""
    out = tmp_path / "c32"
    export_c(load_model(SHIPPED), str(out))
    subprocess.run(["make", "-s", "-j2", "-C", str(out), "bg_vectors",
                    "HACL_CFLAGS=-std=c99 -O1 -D_DEFAULT_SOURCE -DKRML_VERIFIED_UINT128"],
                   check=True)
    with open("docs/conformance/protocol-v1.json") as f:
        doc = json.load(f)
    for v in (v for v in doc["vectors"] if v["receiver"] == "edge" and v["auth"]):
        r = subprocess.run(_vector_args(out, doc, v, "0"), input=bytes.fromhex(v["input"]),
                           capture_output=True, timeout=10)
        assert r.stdout.decode().split("\n")[:-1] == v["expect"], v["name"]


def test_c_key_schedule_and_sealing_equal_the_worked_derivation(built):
    """HKDF, the nonce and the sealed TRUNK 1 (encoded by the codec after it received the
    ACCEPT) byte for byte: the vectors only check what the edge receives."""
    with open("docs/conformance/protocol-v1.json") as f:
        d = json.load(f)["derivation"]
    r = subprocess.run([str(built / "bg_vectors"), "derive", d["psk"], d["edge_nonce"],
                        d["fog_nonce"], d["hello_payload"], d["accept_payload"],
                        d["trunk_1_plaintext"]], capture_output=True, text=True, timeout=10)
    assert r.returncode == 0
    assert r.stdout.split() == [d["session_key"], d["trunk_1_nonce"], d["trunk_1_message"]]


def _frames(path, n=12):
    rng = np.random.default_rng(5)
    images = rng.integers(0, 256, (n, 96, 160), dtype=np.uint8)
    images.tofile(path)
    return images


def _run_edge(built, port, frames, *args):
    report = built / "report.json"
    r = subprocess.run([str(built / "bg_edge"), "--fog", f"127.0.0.1:{port}", "--frames",
                        str(frames), "--json", str(report), *args], capture_output=True,
                       text=True, timeout=60)
    return r, (json.loads(report.read_text()) if report.exists() else None)


@pytest.mark.parametrize("on_alarm", ["fallback", "watch"])
def test_c_edge_catches_a_tampering_fog_on_exactly_the_attacked_frames(built, tmp_path, on_alarm):
    model = load_model(SHIPPED)
    engine = Engine(model, "fast")
    images = _frames(tmp_path / "frames.u8")
    with fog_process(SHIPPED, str(tmp_path), "--backend", "native", "--malicious", "tamper-all",
                     "--set", "magnitude=lsb", "--from-frame", "4", "--to-frame", "7") as fog:
        # a generous deadline: on a loaded machine a late reply would shift the fog's
        # session frame numbers (a reconnect restarts them) and with them the attacked frames
        r, rep = _run_edge(built, fog.port, tmp_path / "frames.u8", "--recovery-frames", "2",
                           "--verify", "2", "--deadline-ms", "10000", "--on-alarm", on_alarm)
    assert r.returncode == 0, r.stderr
    assert rep["fingerprint"] == model.fingerprint
    states = [rec["state"] for rec in rep["records"]]
    assert states[3:6] == ["ALARM"] * 3 and states[6] == "RECOVERING"
    assert states[:3] == ["TRUSTED"] * 3 and states[7:] == ["TRUSTED"] * 5
    assert all(len(set(rec["verified"])) == 2 for rec in rep["records"])
    for im, rec in zip(images[3:7], rep["records"][3:7], strict=True):
        assert rec["source"] == on_alarm   # watch: the fallback's output, labelled watch
        assert rec["acc"] == [int(v) for v in engine.fallback(im[None])[0]]


def test_c_edge_refused_by_a_fog_of_another_model(built, tmp_path, model_file):
    _frames(tmp_path / "frames.u8", 3)
    with fog_process(str(model_file), str(tmp_path), "--backend", "native") as fog:
        r, rep = _run_edge(built, fog.port, tmp_path / "frames.u8")
    assert r.returncode == 3 and "model fingerprint mismatch" in r.stderr
    assert rep["refusals"] >= 1 and rep["fallback_frames"] == 3     # it flew on its fallback


def test_c_edge_over_cpx(built, tmp_path):
    _frames(tmp_path / "frames.u8", 4)
    with fog_process(SHIPPED, str(tmp_path), "--backend", "native", "--transport", "cpx") as fog:
        r, rep = _run_edge(built, fog.port, tmp_path / "frames.u8", "--transport", "cpx")
        assert r.returncode == 0, r.stderr
        # a C edge speaking plain TCP to a CPX fog is told so and flies on its fallback
        r2, rep2 = _run_edge(built, fog.port, tmp_path / "frames.u8")
    assert rep["fog_frames"] == 4 and rep["mismatches"] == 0
    assert r2.returncode == 3 and rep2["fallback_frames"] == 4


INTEROP_FRAMES = 100      # benchmarks/firmware.py --interop runs 300 (docs/firmware.md)


def _mixed_frames(path, n=INTEROP_FRAMES):
    from branchguard.sim.sources import synth_sequence

    images = np.random.default_rng(9).integers(0, 256, (n, 96, 160), dtype=np.uint8)
    k = 60 * n // 100  # 60 % rendered, the rest random
    images[:k] = np.stack([im for im, _ in synth_sequence(k, seed=6)])
    images.tofile(path)
    return images


def test_c_edge_over_tcp_equal_to_the_python_edge(built, tmp_path):
    """Rendered and random frames: no mismatch, no false alarm, every head accumulator
    what the Python edge computes from the same fog's branches."""
    from threadpoolctl import threadpool_limits

    from branchguard.engine import fastest_cpu_backend

    model = load_model(SHIPPED)
    images = _mixed_frames(tmp_path / "frames.u8")
    with fog_process(SHIPPED, str(tmp_path), "--backend", "native") as fog:
        r, rep = _run_edge(built, fog.port, tmp_path / "frames.u8", "--deadline-ms", "2000")
    assert r.returncode == 0, r.stderr
    n = INTEROP_FRAMES
    assert rep["frames"] == n and rep["verified_frames"] == n
    assert rep["mismatches"] == 0 and rep["fog_frames"] == n         # no false alarm
    with threadpool_limits(1):
        e = Engine(model, fastest_cpu_backend())
        for im, rec in zip(images, rep["records"], strict=True):
            acc = e.head(e.branches(e.trunk(im[None])))[0]
            assert rec["acc"] == [int(v) for v in acc]


def test_c_edge_over_cpx_against_a_tamper_one_fog(built, tmp_path):
    """A fog that alters one branch per reply from frame 15 to 34: caught (never outside the
    window), flown on the fallback, trusted again after it stops; over CPX."""
    n = 55  # the window, 10 recovery frames and some trusted ones after (K = 8: ~0.2 s each)
    _mixed_frames(tmp_path / "frames.u8", n)
    with fog_process(SHIPPED, str(tmp_path), "--backend", "native", "--transport", "cpx",
                     "--malicious", "tamper-one", "--set", "magnitude=lsb", "--from-frame", "15",
                     "--to-frame", "35") as fog:
        # K = N: every altered reply is caught (with K = 1 a one-branch change escaped all 20
        # frames with probability (7/8)^20 = 7 %, a flaky test)
        r, rep = _run_edge(built, fog.port, tmp_path / "frames.u8", "--transport", "cpx",
                           "--deadline-ms", "10000", "--recovery-frames", "10", "--verify", "8")
    assert r.returncode == 0, r.stderr
    recs = rep["records"]
    assert rep["frames"] == n
    assert all(x["state"] == "TRUSTED" and x["match"] for x in recs[:14])
    alarms = [x["seq"] for x in recs if x["state"] == "ALARM"]
    assert alarms == list(range(15, 35))                       # every frame caught, no other
    # the default reaction (runtime/options.py): Frontnet's poses, labelled watch
    assert all(x["source"] == "watch" for x in recs if x["state"] != "TRUSTED")
    assert recs[-1]["state"] == "TRUSTED" and recs[-1]["source"] == "fog"


@pytest.mark.parametrize("args, why", [
    (["--on-alarm", "hoover"], "--on-alarm must be fallback, hover or watch"),
    (["--verify", "9"], "--verify must be a whole number in 0..8"),
    (["--verify", "1x"], "--verify must be a whole number"),
    (["--recovery-frames", "0"], "--recovery-frames must be a whole number in 1.."),
    (["--deadline-ms", "-5"], "--deadline-ms must be a number of milliseconds"),
    (["--count"], "option --count has no value"),
])
def test_c_edge_bad_options_are_one_line_and_exit_2(built, tmp_path, args, why):
    _frames(tmp_path / "frames.u8", 1)
    r = subprocess.run([str(built / "bg_edge"), "--fog", "127.0.0.1:9", "--frames",
                        str(tmp_path / "frames.u8"), *args], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 2 and why in r.stderr, r.stderr
    assert r.stderr.strip().count("\n") == 0


def test_c_edge_refuses_model_tables_with_an_unknown_step_kind(built, tmp_path):
    """bg_run_stage used to skip a step of unknown kind silently (default: break)."""
    broken = tmp_path / "broken"
    shutil.copytree(built, broken)
    data = (broken / "bg_model_data.c").read_text()
    assert ".kind = BG_CONV" in data
    (broken / "bg_model_data.c").write_text(data.replace(".kind = BG_CONV", ".kind = 42", 1))
    (broken / "bg_model_data.o").unlink()  # only the tables and the edge are built again
    subprocess.run(["make", "-s", "-j2", "-C", str(broken), "bg_edge", "CFLAGS=-std=c99 -O2"],
                   check=True)
    _frames(tmp_path / "frames.u8", 1)
    r = subprocess.run([str(broken / "bg_edge"), "--fog", "127.0.0.1:9", "--frames",
                        str(tmp_path / "frames.u8")], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "not runnable (stage 0)" in r.stderr, r.stderr


def _key(path):
    from branchguard.protocol.crypto import write_key

    write_key(str(path))
    return path


def test_c_edge_authenticated_against_the_python_fog(built, tmp_path):
    """bg_edge --key-file against fog serve --key-file: every frame verified with K = N,
    no mismatch, every pose from the fog; with another key it is never served and flies on
    its fallback; a plain C edge is refused by the authenticated fog. (30 frames: the 100
    of test_c_edge_over_tcp_equal_to_the_python_edge cost 0.2 s each here with K = 8.)"""
    n = 30
    _mixed_frames(tmp_path / "frames.u8", n)
    key, other = _key(tmp_path / "a.key"), _key(tmp_path / "b.key")
    with fog_process(SHIPPED, str(tmp_path), "--backend", "native", "--key-file", str(key)) as fog:
        r, rep = _run_edge(built, fog.port, tmp_path / "frames.u8", "--key-file", str(key),
                           "--verify", "8", "--deadline-ms", "5000")
        assert r.returncode == 0, r.stderr
        assert rep["auth"] is True and rep["auth_failures"] == 0
        assert rep["verified_frames"] == n and rep["mismatches"] == 0 and rep["fog_frames"] == n
        _frames(tmp_path / "few.u8", 3)
        r, bad = _run_edge(built, fog.port, tmp_path / "few.u8", "--key-file", str(other),
                           "--deadline-ms", "5000")
        fog.wait_for("protocol-error", code=7)
        assert bad["fog_frames"] == 0 and bad["fallback_frames"] == 3
        assert bad["auth_failures"] >= 1
        r, plain = _run_edge(built, fog.port, tmp_path / "few.u8")
        assert r.returncode == 3 and "requires authenticated mode" in r.stderr, r.stderr
        assert plain["fallback_frames"] == 3


def test_c_edge_authenticated_through_a_tampering_proxy(built, tmp_path):
    """attack proxy --mode tamper-one (no key: it flips a ciphertext bit) between an
    authenticated fog and the C edge: every reply it touched fails to open on the edge (an
    authentication failure, never a pose and never a comparison), the others are served."""
    from branchguard.sim.launch import ServerProcess

    _mixed_frames(tmp_path / "frames.u8", 60)
    key = _key(tmp_path / "a.key")
    with fog_process(SHIPPED, str(tmp_path), "--backend", "native", "--key-file",
                     str(key)) as fog, \
            ServerProcess(["attack", "proxy", "--listen", "127.0.0.1:0", "--upstream",
                           f"127.0.0.1:{fog.port}", "--mode", "tamper-one", "--from-frame",
                           "10", "--model", SHIPPED], str(tmp_path), "proxy") as proxy:
        r, rep = _run_edge(built, proxy.port, tmp_path / "frames.u8", "--key-file", str(key),
                           "--verify", "8", "--deadline-ms", "5000")
        touched = len(proxy.events("touched"))
    assert r.returncode == 0, r.stderr
    recs = rep["records"]
    assert all(x["source"] == "fog" and x["match"] for x in recs[:9])
    assert touched >= 1 and rep["auth_failures"] == touched
    assert rep["mismatches"] == 0                 # nothing altered was ever compared
    assert rep["fog_frames"] + rep["fallback_frames"] == 60
    assert sum(1 for x in recs if not x["link"]) >= touched


def test_c_edge_bad_key_file_is_one_line_and_exit_2(built, tmp_path):
    _frames(tmp_path / "frames.u8", 1)
    cases = {"missing.key": (None, "cannot read key file"),
             "short.key": (b"abcd\n", "has 4 hexadecimal digits, expected 64"),
             "bad.key": (b"zz" * 32, "found other bytes")}
    for name, (content, why) in cases.items():
        path = tmp_path / name
        if content is not None:
            path.write_bytes(content)
        r = subprocess.run([str(built / "bg_edge"), "--fog", "127.0.0.1:9", "--frames",
                            str(tmp_path / "frames.u8"), "--key-file", str(path)],
                           capture_output=True, text=True, timeout=60)
        assert r.returncode == 2 and why in r.stderr and r.stderr.count("\n") == 1, r.stderr


@pytest.fixture(scope="session")
def built_pulp(tmp_path_factory):
    """The same edge on the PULP kernels (export c --kernels pulp: 8 cores' slices in turn)."""
    out = tmp_path_factory.mktemp("c-edge-pulp")
    export_c(load_model(SHIPPED), str(out), kernels="pulp")
    subprocess.run(["make", "-s", "-j2", "-C", str(out), "bg_edge",
                    "CFLAGS=-std=c99 -O3 -Wall -Wextra -pedantic -Werror"], check=True)
    return out


@pytest.mark.parametrize("transport", ["tcp", "cpx"])
def test_the_pulp_c_edge_against_the_python_fog(built_pulp, tmp_path, transport):
    """bg_edge built on the PULP kernels: every frame verified (K = N) with no mismatch, and
    the head accumulators the engine's, over TCP and over CPX."""
    model = load_model(SHIPPED)
    images = _mixed_frames(tmp_path / "frames.u8", 20)
    with fog_process(SHIPPED, str(tmp_path), "--backend", "native", "--transport",
                     transport) as fog:
        r, rep = _run_edge(built_pulp, fog.port, tmp_path / "frames.u8", "--transport",
                           transport, "--verify", "8", "--deadline-ms", "10000")
    assert r.returncode == 0, r.stderr
    assert rep["fog_frames"] == 20 and rep["mismatches"] == 0 and rep["verified_frames"] == 20
    e = Engine(model, "fast")
    for im, rec in zip(images, rep["records"], strict=True):
        assert rec["acc"] == [int(v) for v in e.head(e.branches(e.trunk(im[None])))[0]]
