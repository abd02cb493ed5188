"""benchmarks/hide_isa.py: a command sees a CPU without the hidden extensions, and the native
engine's run-time dispatch then picks the next path down (skips without CPUID faulting)."""

import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TOOL = os.path.join(ROOT, "benchmarks", "hide_isa.py")


def _flags() -> set[str]:
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("flags"):
                    return set(line.split(":", 1)[1].split())
    except OSError:
        pass
    return set()


FLAGS = _flags()
needs = pytest.mark.skipif("cpuid_fault" not in FLAGS or "avx2" not in FLAGS,
                           reason="needs x86-64 Linux with CPUID faulting (cpuid_fault) and AVX2")
PROBE = ("from branchguard.engine import native; print(native.isa(), "
         "','.join(native.supported_isas()))")


def _under(hide: str) -> list[str]:
    r = subprocess.run([sys.executable, TOOL, "--hide", hide, "--", sys.executable, "-c",
                        PROBE], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    return r.stdout.split()


@needs
def test_hiding_avx512_leaves_the_avx2_path():
    path, paths = _under("avx512")
    assert path == "avx2" and "avx512bw" not in paths and "vnni" not in paths


@needs
@pytest.mark.skipif("avx512bw" not in FLAGS, reason="needs AVX-512BW")
def test_hiding_vnni_leaves_avx512bw():
    path, paths = _under("vnni")
    assert path == "avx512bw" and "vnni" not in paths.split(",")


def test_a_missing_command_is_one_line_and_exit_2():
    r = subprocess.run([sys.executable, TOOL], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "Traceback" not in r.stderr
