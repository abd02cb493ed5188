"""Model files: round trip, fingerprint, and clear refusals of damaged files."""

import struct
import subprocess
import sys

import numpy as np
import pytest

from branchguard.engine import Engine, load_model, parse_model
from branchguard.errors import BranchguardError


def test_roundtrip_keeps_bits_and_fingerprint(int_model, model_file):
    loaded = load_model(str(model_file))
    assert loaded.fingerprint == int_model.fingerprint and len(loaded.fingerprint) == 64
    images = np.random.default_rng(1).integers(0, 256, (2, 96, 160), dtype=np.uint8)
    a, b = Engine(int_model), Engine(loaded)
    assert np.array_equal(a.head(a.branches(a.trunk(images))), b.head(b.branches(b.trunk(images))))
    assert np.array_equal(a.fallback(images), b.fallback(images))


def test_fingerprint_changes_with_one_weight(int_model, model_file, tmp_path):
    blob = bytearray(model_file.read_bytes())
    blob[-1] ^= 1
    with pytest.raises(BranchguardError, match="fingerprint does not match"):
        parse_model(bytes(blob), "flipped.bgm")


def test_truncated(model_file):
    blob = model_file.read_bytes()
    for cut in (5, 20, len(blob) // 2, len(blob) - 1):
        with pytest.raises(BranchguardError, match="truncated|bad magic"):
            parse_model(blob[:cut], "cut.bgm")


def test_wrong_version_and_magic(model_file):
    blob = bytearray(model_file.read_bytes())
    v3 = bytes(blob[:8]) + struct.pack("<I", 3) + bytes(blob[12:])
    with pytest.raises(BranchguardError, match="version 3 is not supported"):
        parse_model(v3, "v3.bgm")
    with pytest.raises(BranchguardError, match="bad magic"):
        parse_model(b"PK\x03\x04" + bytes(blob[4:]), "zip.bgm")


def test_cli_inspect_and_refusal(model_file, tmp_path):
    r = subprocess.run([sys.executable, "-m", "branchguard", "models", "inspect", str(model_file)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and "fingerprint" in r.stdout and "branch 7" in r.stdout
    bad = tmp_path / "bad.bgm"
    bad.write_bytes(model_file.read_bytes()[:1000])
    r = subprocess.run([sys.executable, "-m", "branchguard", "models", "inspect", str(bad)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "truncated" in r.stderr and "Traceback" not in r.stderr


def rebuild(blob: bytes, edit_header=None, edit_data=None) -> bytes:
    """A model file with its header and/or tensor data edited and a valid fingerprint, as a
    careless or hostile writer would produce: only the reader's own checks can refuse it."""
    import hashlib
    import json

    hlen = struct.unpack_from("<I", blob, 12)[0]
    header = json.loads(blob[16:16 + hlen])
    data = bytearray(blob[16 + hlen + 32:])
    if edit_header:
        edit_header(header)
    if edit_data:
        edit_data(header, data)
    hbytes = json.dumps(header, sort_keys=True, separators=(",", ":")).encode()
    fp = hashlib.sha256(hbytes + bytes(data)).digest()
    return b"BGMODEL\0" + struct.pack("<II", 1, len(hbytes)) + hbytes + fp + bytes(data)


def first_conv(header):
    return header["trunk"]["ops"][0]


def test_reader_refuses_what_the_spec_forbids(model_file):
    """integer-spec s.10: weights -127..127, tensors that tile the data, header version 1 (or
    2 with 5 outputs),
    exactly the specified keys; each refused with a message naming the problem."""
    blob = model_file.read_bytes()
    assert load_model(str(model_file)).fingerprint  # the unedited file loads

    def weight_minus_128(header, data):
        w = first_conv(header)["weight"]
        data[w["offset"]] = 0x80  # int8 -128
    overlapping = lambda h: first_conv(h)["bias"].update(offset=first_conv(h)["weight"]["offset"])  # noqa: E731
    cases = {
        "weight -128 found": rebuild(blob, edit_data=weight_minus_128),
        "tensors overlap": rebuild(blob, overlapping),
        "header version 3 is not supported": rebuild(blob, lambda h: h.update(version=3)),
        "the file says version 1, its header 2": rebuild(blob, lambda h: h.update(version=2)),
        "a version 2 model's head and fallback have 5 outputs": bytes(blob[:8]) + struct.pack(
            "<I", 2) + rebuild(blob, lambda h: h.update(version=2))[12:],
        "trailing bytes": rebuild(blob, edit_data=lambda h, d: d.extend(b"\0" * 8)),
        "unknown keys ['colour']": rebuild(blob, lambda h: first_conv(h).update(colour=1)),
        "missing keys ['extra']": rebuild(blob, lambda h: h.pop("extra")),
        "out_dtype is 'int8'": rebuild(blob, lambda h: h["head"].update(out_dtype="int8")),
        "stride must be an integer": rebuild(blob, lambda h: first_conv(h).update(stride=2.0)),
        "stage trunk op 0 \\(Conv\\): stride >= 1": rebuild(
            blob, lambda h: first_conv(h).update(stride=0)),
        "with groups 3 does not fit": rebuild(blob, lambda h: first_conv(h).update(groups=3)),
        "its ops make": rebuild(blob, lambda h: h["trunk"].update(out_shape=[32, 12, 21])),
    }
    for message, bad in cases.items():
        with pytest.raises(BranchguardError, match=message.replace("[", r"\[").replace(
                "]", r"\]")):
            parse_model(bad, "edited.bgm")
