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
    v2 = bytes(blob[:8]) + struct.pack("<I", 2) + bytes(blob[12:])
    with pytest.raises(BranchguardError, match="version 2 is not supported"):
        parse_model(v2, "v2.bgm")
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
