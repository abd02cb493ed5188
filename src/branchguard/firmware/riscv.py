"""The exported C on a GAP8-class core: RV32IMC, ilp32, under qemu-riscv32 with an
instruction-counting plugin (docs/firmware.md).

Needs Debian's gcc-riscv64-unknown-elf, picolibc-riscv64-unknown-elf (its headers only: the
program uses no libc) and qemu-user, and a host gcc for the plugin.
"""

from __future__ import annotations

import os
import shutil
import subprocess

import numpy as np

from branchguard.errors import BranchguardError

CROSS = "riscv64-unknown-elf-gcc"
QEMU = "qemu-riscv32"
PICOLIBC_INCLUDE = "/usr/lib/picolibc/riscv64-unknown-elf/include"
APT = "gcc-riscv64-unknown-elf picolibc-riscv64-unknown-elf qemu-user"


def available() -> str:
    """'' when the toolchain is here, else what is missing."""
    missing = [t for t in (CROSS, QEMU, "gcc", "riscv64-unknown-elf-nm") if not shutil.which(t)]
    if not os.path.isdir(PICOLIBC_INCLUDE):
        missing.append("picolibc headers")
    return ", ".join(missing)


def build(export_dir: str, opt: str = "-O2") -> tuple[str, str, int]:
    """(RV32 program, plugin, bg_mark's address) built in ``export_dir`` (from export_c)."""
    if (what := available()):
        raise BranchguardError(f"RISC-V build needs {what} (apt install {APT})")
    d = export_dir
    exe, plugin = os.path.join(d, "bg_rv32"), os.path.join(d, "bg_insn_plugin.so")
    srcs = [os.path.join(d, f) for f in ("bg_rv32_main.c", "bg_model_data.c", "bg_model.c",
                                         "bg_kernels.c")]
    subprocess.run([CROSS, "-march=rv32imc", "-mabi=ilp32", opt, "-std=c99", "-Wall",
                    "-Wextra", "-Werror", "-ffreestanding", "-nostdlib", "-static", "-isystem",
                    PICOLIBC_INCLUDE, "-o", exe, *srcs, "-lgcc"], check=True)
    subprocess.run(["gcc", "-shared", "-fPIC", "-O2", "-Wall", "-Wextra", "-o", plugin,
                    os.path.join(d, "bg_insn_plugin.c")], check=True)
    nm = subprocess.run(["riscv64-unknown-elf-nm", exe], capture_output=True, text=True,
                        check=True).stdout
    mark = next(int(line.split()[0], 16) for line in nm.splitlines()
                if line.split()[-1] == "bg_mark")
    return exe, plugin, mark


def run(exe: str, plugin: str, mark: int, images: np.ndarray) -> tuple[bytes, list[int], int]:
    """(stdout bytes, instruction count at each bg_mark entry, total) for these frames."""
    r = subprocess.run([QEMU, "-plugin", f"{plugin},mark={mark:#x}", exe],
                       input=np.ascontiguousarray(images, np.uint8).tobytes(),
                       capture_output=True, timeout=600)
    if r.returncode != 0:
        raise BranchguardError(f"{exe} under {QEMU} failed ({r.returncode}): "
                               f"{r.stderr.decode(errors='replace')[-400:]}")
    total, marks = 0, []
    for line in r.stderr.decode().splitlines():
        key, _, value = line.partition(" ")
        if key == "insns":
            total = int(value)
        elif key == "mark":
            marks.append(int(value))
    return r.stdout, marks, total


def stage_counts(model, marks: list[int]) -> list[dict]:
    """Instructions per stage of each frame from the marks bg_rv32_main.c makes: 0 before the
    trunk, 1 after it, 2+k after branch k, 2+N after the head, then (with a fallback) 3+N
    before and 4+N after the fallback."""
    n = model.num_branches
    per = n + 3 + (2 if model.fallback is not None else 0)
    if not marks or len(marks) % per:
        raise BranchguardError(f"expected {per} marks per frame, got {len(marks)}")
    frames = []
    for f in range(len(marks) // per):
        m = marks[f * per:(f + 1) * per]
        row = {"trunk": m[1] - m[0]}
        for k in range(n):
            row[f"branch{k}"] = m[2 + k] - m[1 + k]
        row["head"] = m[2 + n] - m[1 + n]
        if model.fallback is not None:
            row["fallback"] = m[4 + n] - m[3 + n]
        frames.append(row)
    return frames
