"""Run a command on this machine as if its CPU lacked AVX512-VNNI (or all of AVX-512).

    python benchmarks/hide_isa.py --hide vnni -- python benchmarks/engine.py --threads 1,2

On a VNNI machine this measures branchguard against ONNX Runtime as a user of an older CPU
would see them: every library in the command decides by CPUID, and CPUID then says "no
VNNI" (or "no AVX-512"), so ONNX Runtime's MLAS takes its pre-VNNI u8 x s8 kernels as the
native engine takes its avx512bw (or avx2) path. Forcing only branchguard's path
(BRANCHGUARD_NATIVE_ISA) would leave ONNX Runtime on VNNI. How: benchmarks/hide_isa.c, an
LD_PRELOAD library that turns on Linux's CPUID faulting and answers CPUID with those bits
cleared. The CPU must have CPUID faulting (the ``cpuid_fault`` flag in /proc/cpuinfo: Intel
since Ivy Bridge, and KVM guests); without it this says so and exits 2. It prints what the
command's CPU looks like (``branchguard engine info``'s path line) before running it.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.join(HERE, "hide_isa.c")
CHOICES = ("vnni", "avx512")


def fail(msg: str) -> None:
    print(f"error: {msg}", file=sys.stderr)
    raise SystemExit(2)


def build() -> str:
    """The shim, compiled once per source into a temporary directory of its own."""
    with open(SOURCE, "rb") as f:
        tag = hashlib.sha256(f.read()).hexdigest()[:16]
    lib = os.path.join(tempfile.gettempdir(), f"branchguard-hide-isa-{tag}.so")
    if not os.path.exists(lib):
        cc = shutil.which(os.environ.get("CC", "cc")) or shutil.which("gcc")
        if cc is None:
            fail("no C compiler (cc or gcc) to build benchmarks/hide_isa.c")
        tmp = lib + f".{os.getpid()}"
        r = subprocess.run([cc, "-O2", "-shared", "-fPIC", "-o", tmp, SOURCE],
                           capture_output=True, text=True)
        if r.returncode != 0:
            fail(f"building benchmarks/hide_isa.c failed: {r.stderr.strip().splitlines()[-1]}")
        os.replace(tmp, lib)
    return lib


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--hide", default="vnni", choices=CHOICES,
                    help="vnni: AVX512-VNNI and AVX-VNNI; avx512: every AVX-512 extension")
    ap.add_argument("command", nargs=argparse.REMAINDER, help="-- then the command")
    args = ap.parse_args()
    cmd = args.command[1:] if args.command[:1] == ["--"] else args.command
    if not cmd:
        fail("no command given (put it after --)")
    if os.uname().machine != "x86_64" or not sys.platform.startswith("linux"):
        fail("hiding CPU features needs x86-64 Linux")
    with open("/proc/cpuinfo") as f:
        if " cpuid_fault" not in f.read():
            fail("this CPU has no CPUID faulting (no cpuid_fault flag in /proc/cpuinfo)")
    # the native library is built (or found in the cache) before anything is hidden: a
    # compiler installs its own SIGSEGV handler, so under faulting CPUID gcc stops with an
    # "internal compiler error"
    subprocess.run([sys.executable, "-c", "from branchguard.engine import native; "
                    "native.available()"], capture_output=True)
    env = dict(os.environ, BG_HIDE_ISA=args.hide,
               LD_PRELOAD=" ".join(filter(None, [build(), os.environ.get("LD_PRELOAD")])))
    probe = subprocess.run(
        [sys.executable, "-c", "from branchguard.engine import native; "
         "print(native.isa() if native.available() else 'unavailable', "
         "','.join(native.supported_isas()))"], env=env, capture_output=True, text=True)
    if probe.returncode == 0:
        path, paths = probe.stdout.split()
        print(f"hide_isa: CPUID without {args.hide}; native path {path} (runs {paths})",
              file=sys.stderr)
    try:
        os.execvpe(cmd[0], cmd, env)
    except OSError as e:
        fail(f"cannot run {cmd[0]!r}: {e.strerror}")


if __name__ == "__main__":
    main()
