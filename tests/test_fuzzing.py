"""The fuzz targets (branchguard/fuzzing.py): a deterministic mutation of every seed corpus
here, and, where atheris and clang are installed, a short coverage-guided run of each
(benchmarks/fuzz.py; the million-input runs are in docs/security.md)."""

import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

from branchguard import fuzzing

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REGRESSIONS = os.path.join(os.path.dirname(__file__), "fuzz_regressions")


def _mutants(seed: bytes, rng, n: int):
    for _ in range(n):
        b = bytearray(seed)
        for _ in range(int(rng.integers(1, 5))):
            op = rng.integers(0, 4)
            if op == 0 and b:                       # flip a byte
                b[int(rng.integers(len(b)))] ^= int(rng.integers(1, 256))
            elif op == 1 and b:                     # cut
                del b[int(rng.integers(len(b))):]
            elif op == 2:                           # insert random bytes
                i = int(rng.integers(len(b) + 1))
                b[i:i] = rng.integers(0, 256, int(rng.integers(1, 16)), dtype=np.uint8).tobytes()
            elif b:                                 # an extreme value in a length field
                i = int(rng.integers(len(b)))
                b[i:i + 4] = bytes([255, 255, 255, 127])[:len(b) - i]
        yield bytes(b)


@pytest.mark.parametrize("name", sorted(fuzzing.TARGETS))
def test_targets_survive_mutations_of_their_seeds(name):
    target, seeds = fuzzing.TARGETS[name], fuzzing.seeds(name)
    assert seeds, f"{name}: empty seed corpus"
    rng = np.random.default_rng(2026)
    runs = 0
    for seed in seeds:
        target(seed)
        for m in _mutants(seed, rng, max(4, 1500 // len(seeds))):
            target(m)  # any exception but the parser's own error is a finding
            runs += 1
    assert runs >= 1000


def test_earlier_findings_stay_fixed():
    """Every crash input a fuzzer found is kept here, named after its target."""
    if not os.path.isdir(REGRESSIONS):
        pytest.skip("no findings kept yet")
    for f in sorted(os.listdir(REGRESSIONS)):
        name = f.split("-", 1)[0]
        with open(os.path.join(REGRESSIONS, f), "rb") as fh:
            fuzzing.TARGETS[name](fh.read())


@pytest.mark.slow
def test_a_short_coverage_guided_run_of_every_target_finds_nothing(tmp_path):
    pytest.importorskip("atheris")
    targets = ["protocol", "cpx", "bgm", "key"]
    if shutil.which("clang"):
        targets += ["c-protocol", "c-protocol-auth", "c-cpx"]
    out = subprocess.run([sys.executable, os.path.join(ROOT, "benchmarks", "fuzz.py"),
                          "--runs", "2000", "--targets", ",".join(targets), "--work",
                          str(tmp_path), "--timeout", "300"], capture_output=True, text=True,
                         timeout=900)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    for t in targets:
        assert f"{t} " in out.stdout and "findings 0" in out.stdout
