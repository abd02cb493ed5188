"""The native backend on a CPU this machine can only emulate (ARM64 under qemu-user).

A prepared ``NativeStage`` is written out as one file (its op table, with each pointer
turned into an offset into the data that follows) and run by ``bg_native_main.c``, built with
a cross compiler as a static binary: the kernels are the same source the backend compiles
here, so matching bytes under emulation prove the ARM paths' arithmetic without a Python for
that CPU. Speed under emulation means nothing.

    stage = NativeStage(plan)
    run = CrossRunner.find("aarch64")            # None without the tools
    y = run(stage, x, isa="neon", cpu="max")     # what the ARM64 NEON path computes
"""

from __future__ import annotations

import contextlib
import ctypes
import hashlib
import os
import shutil
import struct
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from branchguard.engine.native import INCLUDES, ISA_IDS, SOURCE, NativeStage, _cache_dir, _Op
from branchguard.errors import BranchguardError

MAIN = SOURCE.with_name("bg_native_main.c")
POINTERS = [n for n, t in _Op._fields_ if t is ctypes.c_void_p]
TOOLS = {"aarch64": ("aarch64-linux-gnu-gcc", "qemu-aarch64")}


def export(stage: NativeStage) -> bytes:
    """The stage as bg_native_main.c reads it (see there)."""
    blobs, where, off = [], [], 0
    for a in stage.keep:
        raw = np.ascontiguousarray(a).view(np.uint8).reshape(-1)
        where.append((a.ctypes.data, a.nbytes, off))
        blobs.append(raw.tobytes() + b"\0" * (-raw.nbytes % 64))
        off += raw.nbytes + (-raw.nbytes % 64)
    ops = []
    for op in stage.ops:
        o = _Op.from_buffer_copy(op)
        for name in POINTERS:
            p = getattr(o, name)
            if not p:
                continue
            hit = [base + (p - addr) for addr, n, base in where if addr <= p < addr + max(n, 1)]
            if not hit:
                raise BranchguardError(f"native export: {name} points outside the stage's arrays")
            setattr(o, name, hit[0] + 1)
        ops.append(bytes(o))
    per = int(np.prod(stage.plan.out_shape))
    head = struct.pack("<4s9IQ", b"BGNX", len(stage.ops), stage.nbuf, stage.out_buf,
                       stage.elems[0], per, int(stage.out32), stage.plan.out_shape[0],
                       stage.max_elems, 0, off)
    return head + b"".join(ops) + b"".join(blobs)


@dataclass
class CrossRunner:
    arch: str
    binary: Path
    qemu: str

    @classmethod
    def find(cls, arch: str = "aarch64") -> CrossRunner | None:
        """Build the runner for ``arch`` (cached by source hash); None without the tools."""
        cc, qemu = TOOLS[arch]
        if not (shutil.which(cc) and shutil.which(qemu)):
            return None
        src = MAIN.read_bytes() + SOURCE.read_bytes() + b"".join(
            SOURCE.with_name(n).read_bytes() for n in INCLUDES)
        flags = ["-O2", "-std=gnu11", "-static"]
        tag = hashlib.sha256(src + " ".join([cc, *flags]).encode()).hexdigest()[:16]
        binary = _cache_dir() / f"bg_native_main-{arch}-{tag}"
        if not binary.exists():
            tmp = binary.with_name(f"{binary.name}.{os.getpid()}.tmp")
            r = subprocess.run([cc, *flags, "-I", str(SOURCE.parent), "-o", str(tmp),
                                str(MAIN)], capture_output=True, text=True)
            if r.returncode:
                raise BranchguardError(f"{cc} did not build the native runner: "
                                       f"{(r.stderr.strip().splitlines() or ['?'])[-1]}")
            tmp.replace(binary)
        with contextlib.suppress(OSError):
            os.utime(binary)  # "used now" for prune()
        return cls(arch, binary, qemu)

    def __call__(self, stage: NativeStage, x: np.ndarray, isa: str | None = None,
                 cpu: str = "max", images: bool = False, timeout: float = 600) -> np.ndarray:
        """``stage`` on ``x`` (NCHW int8, or (B, H, W) camera images with ``images``) under
        qemu, on path ``isa`` (None: the best the emulated ``cpu`` has)."""
        batch = x.shape[0]
        u = (np.ascontiguousarray(x, np.uint8).reshape(-1) if images
             else stage.biased_input(x))
        with tempfile.TemporaryDirectory() as d:
            d = Path(d)
            (d / "stage").write_bytes(export(stage))
            (d / "in").write_bytes(u.tobytes())
            r = subprocess.run([self.qemu, "-cpu", cpu, str(self.binary), str(d / "stage"),
                                str(d / "in"), str(d / "out"), str(batch),
                                str(-1 if isa is None else ISA_IDS[isa])],
                               capture_output=True, text=True, timeout=timeout)
            if r.returncode:
                raise BranchguardError(f"the {self.arch} runner failed: {r.stderr.strip()}")
            self.last_isa = {v: k for k, v in ISA_IDS.items()}[int(r.stdout.split()[-1])]
            raw = np.frombuffer((d / "out").read_bytes(), np.uint8)
        return stage.decode_output(raw, batch)
