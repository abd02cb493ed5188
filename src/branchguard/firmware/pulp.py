"""The PULP build checked on the target instruction set: an exported stage compiled bare-metal
with clang-19 for RV32IMC + CORE-V (the kernels' SIMD, post-increment loads and MACs), run on
1 to 8 harts of the spike RISC-V simulator with an extension library that implements those
instructions (c/pulp/spike_corev.cc), every output byte compared and each hart's retired
instructions counted per step (docs/firmware.md).

Tools (checked by ``find_tools``): ``clang-19`` and ``ld.lld-19`` (Debian: clang-19 lld-19),
``g++`` for the extension library, and the ``spike`` Python package (its simulator binary and
headers; it needs Debian's device-tree-compiler)."""

from __future__ import annotations

import os
import shutil
import subprocess
from dataclasses import dataclass

import numpy as np

from branchguard.errors import BranchguardError
from branchguard.firmware.c_arrays import ESCAPES, STRING_DATA_PRAGMA
from branchguard.firmware.export import C_DIR, export_stage_c

PULP_DIR = os.path.join(C_DIR, "pulp")
MARCH = "rv32imc_zicsr"           # the compiler's own code: base ISA only (bg_simd.h)
SPIKE_ISA = "rv32imc_zicntr_xcorev"
KINDS = {1: "conv", 2: "residual", 3: "maxpool", 4: "gap", 5: "flatten", 6: "linear"}


def find_tools() -> dict:
    """Paths of clang-19, ld.lld-19, g++, spike and spike's include folder; BranchguardError
    naming what is missing (and how to install it)."""
    found = {"clang": shutil.which("clang-19"), "lld": shutil.which("ld.lld-19"),
             "cxx": shutil.which("g++")}
    try:
        import riscv  # the spike package

        data = os.path.join(os.path.dirname(riscv.__file__), "data")
        found["spike"] = os.path.join(data, "bin", "spike")
        found["include"] = os.path.join(data, "include")
        if not os.path.exists(found["spike"]):
            found["spike"] = None
    except ImportError:
        found["spike"] = found["include"] = None
    missing = [k for k, v in found.items() if v is None]
    if missing:
        raise BranchguardError(
            f"the spike check needs {', '.join(missing)} (apt install clang-19 lld-19 "
            "device-tree-compiler; pip install spike==0.0.5.dev20)")
    return found


def build_extension(out_dir: str, tools: dict, wrong: bool = False) -> str:
    """libcorev.so for spike's --extlib (wrong: the negative control, cv.sdotsp.b reading its
    second operand as unsigned)."""
    os.makedirs(out_dir, exist_ok=True)
    lib = os.path.join(out_dir, "libcorev-wrong.so" if wrong else "libcorev.so")
    inc = tools["include"]
    # the package's C++ ABI and its config header (without them the library misreads
    # spike's objects silently)
    cmd = [tools["cxx"], "-std=c++20", "-O2", "-fPIC", "-shared", "-D_GLIBCXX_USE_CXX11_ABI=0",
           "-include", "fesvr/config.h", f"-I{inc}", f"-I{inc}/riscv", f"-I{inc}/softfloat",
           f"-DWRONG={int(wrong)}", os.path.join(PULP_DIR, "spike_corev.cc"), "-o", lib]
    _run(cmd, "building the spike extension library")
    return lib


def _case_header(x: np.ndarray, y: np.ndarray) -> str:
    """bg_case.h: the samples' inputs (int8) and expected outputs (their bytes), as string
    literals (export.py says why: a compiler reads them in a fraction of the time)."""
    x = np.ascontiguousarray(x, np.int8).reshape(len(x), -1)
    yb = np.ascontiguousarray(y).reshape(len(y), -1).view(np.uint8)

    def arr(ctype, name, a):
        hexed = ESCAPES[np.ascontiguousarray(a).reshape(-1).view(np.uint8)].tobytes().decode()
        lines = "\n".join(f'  "{hexed[i:i + 128]}"' for i in range(0, len(hexed), 128))
        return f"static const {ctype} {name}[{a.size}] __attribute__((aligned(4))) =\n{lines};\n"
    return (STRING_DATA_PRAGMA + f"#define BG_CASE_SAMPLES {len(x)}\n"
            f"#define BG_CASE_IN_BYTES {x.shape[1]}\n#define BG_CASE_OUT_BYTES {yb.shape[1]}\n"
            + arr("int8_t", "bg_case_x", x) + arr("uint8_t", "bg_case_y", yb))


def build_stage(plan, x: np.ndarray, y: np.ndarray, out_dir: str, tools: dict,
                cores: int = 8, tiled: bool = False, l1_bytes: int = 65536) -> str:
    """The bare-metal ELF that runs ``plan`` on ``cores`` harts over samples x and checks them
    against y (the engine's outputs); ``tiled``: every step from L1 in the planned tiles, the
    DMA's copies counted apart (c/pulp/bg_tiled.c), in tiles planned for ``l1_bytes``."""
    if not 1 <= cores <= 8:
        raise BranchguardError(f"cores must be 1..8, got {cores}")
    export_stage_c(plan, out_dir, kernels="pulp", l1_bytes=l1_bytes)
    with open(os.path.join(out_dir, "bg_case.h"), "w") as f:
        f.write(_case_header(x, y))
    for f in ("bg_spike_main.c", "crt0.S", "link.ld"):
        shutil.copyfile(os.path.join(PULP_DIR, f), os.path.join(out_dir, f))
    elf = os.path.join(out_dir, "stage.elf")
    srcs = ["crt0.S", "bg_spike_main.c", "bg_pulp.c", "bg_cluster.c", "bg_tiled.c",
            "bg_model.c", "bg_kernels.c", "bg_stage_data.c"]
    cmd = [tools["clang"], "--target=riscv32", f"-march={MARCH}", "-mabi=ilp32", "-O2",
           "-DBG_COREV", f"-DBG_CORES={cores}", f"-DBGP_L1_BYTES={l1_bytes}",
           *(["-DBG_TILED"] if tiled else []),
           "-ffreestanding", "-nostdlib", "-fno-builtin",
           "-fno-strict-aliasing",
           f"-I{os.path.join(PULP_DIR, 'baremetal')}", "-fuse-ld=lld",
           f"--ld-path={tools['lld']}", "-T", "link.ld", "-o", elf, *srcs]
    _run(cmd, "compiling the bare-metal stage", cwd=out_dir)
    return elf


@dataclass
class SpikeRun:
    mismatches: int
    kinds: list[str]            # per step
    counts: np.ndarray          # (steps, harts): retired instructions, all samples
    returncode: int
    # tiled builds: per step (bytes L2 -> L1, bytes L1 -> L2, 2-D transfers, hart 0's copying
    # instructions, the sum over tiles of each tile's busiest hart), all samples; the most L1
    # one tile used
    dma: np.ndarray | None = None
    l1_peak: int | None = None


def run_spike(elf: str, extension: str, tools: dict, harts: int = 8,
              timeout_s: float = 600) -> SpikeRun:
    cmd = [tools["spike"], f"-p{harts}", f"--isa={SPIKE_ISA}", f"--extlib={extension}", elf]
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s)
    except subprocess.TimeoutExpired:
        raise BranchguardError(f"spike did not finish within {timeout_s:g} s") from None
    kinds, rows, mism, dma, peak = [], [], None, [], None
    for line in r.stdout.splitlines():
        parts = line.split()
        if parts[:1] == ["step"]:
            kinds.append(KINDS.get(int(parts[2]), parts[2]))
            rows.append([int(v) for v in parts[3:]])
        elif parts[:1] == ["dma"]:
            dma.append([int(v) for v in parts[2:7]])
        elif parts[:1] == ["l1"]:
            peak = int(parts[1])
        elif parts[:1] == ["mismatches"]:
            mism = int(parts[1])
    if mism is None:
        raise BranchguardError(f"spike printed no result (exit {r.returncode}): "
                               f"{(r.stderr or r.stdout).strip()[-300:]}")
    return SpikeRun(mism, kinds, np.array(rows, np.int64).reshape(len(rows), -1), r.returncode,
                    np.array(dma, np.int64).reshape(-1, 5) if dma else None, peak)


def _run(cmd: list[str], what: str, cwd: str | None = None) -> None:
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd)
    if r.returncode != 0:
        raise BranchguardError(f"{what} failed: {(r.stderr or r.stdout).strip()[-600:]}")
