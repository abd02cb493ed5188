"""The CPX transport (docs/protocol.md section 11): packing, reassembly, bad packets, and a
fog and an edge talking through it."""

import socket

import numpy as np
import pytest

from branchguard.protocol import cpx


def test_a_message_becomes_packets_of_at_most_1020_data_bytes_the_last_flagged():
    msg = bytes(range(256)) * 9                        # 2,304 bytes: 1020 + 1020 + 264
    wire = cpx.pack(msg, cpx.WIFI_HOST, cpx.GAP8)
    packets, at = [], 0
    while at < len(wire):
        n = int.from_bytes(wire[at:at + 2], "little")
        packets.append(wire[at + 2:at + 2 + n])
        at += 2 + n
    assert [len(p) - 2 for p in packets] == [1020, 1020, 264]
    assert [p[0] for p in packets] == [3 | 4 << 3, 3 | 4 << 3, 3 | 4 << 3 | 0x40]
    assert all(p[1] == 5 for p in packets)             # APP, version 0
    d = cpx.Deframer(cpx.WIFI_HOST)
    assert b"".join(d.feed(wire[i:i + 7]) for i in range(0, len(wire), 7)) == msg
    assert not d.partial


@pytest.mark.parametrize("packet, why", [
    (bytes([1, 0, 3, 5]), "length 1"),                 # shorter than its header
    ((1023).to_bytes(2, "little") + bytes([3, 5]), "length 1023"),
    (bytes([3, 0, 4, 5, 0]), "for target 4"),          # addressed to GAP8, not the host
    (bytes([3, 0, 3, 3, 0]), "function 3"),            # CRTP, not APP
    (bytes([3, 0, 3, 5 | 1 << 6, 0]), "version 1"),
    (bytes([3, 0, 3 | 0x80, 5, 0]), "bit 7"),
])
def test_bad_packets_are_refused(packet, why):
    with pytest.raises(cpx.CpxViolation, match=why):
        cpx.Deframer(cpx.WIFI_HOST).feed(packet)


@pytest.mark.slow
def test_edge_and_fog_over_cpx_and_bad_cpx_input_closes_only_its_connection(model_file,
                                                                          tmp_path):
    from branchguard.engine import load_model
    from branchguard.runtime.edge import EdgeConfig, EdgeRuntime
    from branchguard.sim.launch import fog_process

    model = load_model(str(model_file))
    images = np.random.default_rng(0).integers(0, 256, (4, 96, 160), dtype=np.uint8)
    with fog_process(str(model_file), str(tmp_path), "--backend", "native", "--transport",
                     "cpx") as fog:
        edge = EdgeRuntime(model, EdgeConfig(port=fog.port, transport="cpx",
                                             deadline_ms=2000))
        edge.connect()
        bad = socket.create_connection(("127.0.0.1", fog.port))
        bad.sendall(bytes([3, 0, 3 | 4 << 3 | 0x40, 3, 0]))     # a CRTP packet
        bad.settimeout(5)
        reply = bad.recv(4096)
        assert reply[4:6] == b"BG" and reply[7] == 6     # ERROR, in a CPX packet
        ev = fog.wait_for("protocol-error")
        assert ev["code"] == 6 and "CPX" in ev["reason"]
        records = [edge.step(im) for im in images]       # the other session is unaffected
        edge.close()
    assert all(r.link and r.match and r.source == "fog" for r in records)
