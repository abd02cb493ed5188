"""Loading the native library and choosing its instruction-set path (the package's doc
says how it is built and chosen)."""

from __future__ import annotations

import contextlib
import ctypes
import os
from pathlib import Path

from branchguard.engine.native.build import compile_library, library_file, prune
from branchguard.errors import BranchguardError

# path names, in bg_native.c's numbering (ISA_PORTABLE = 0 ...)
ISA_IDS = {"portable": 0, "avx2": 1, "avx512bw": 2, "avxvnni": 3, "vnni": 4, "neon-nodot": 5,
           "neon": 6}
ISA_NAMES = {v: k for k, v in ISA_IDS.items()}
# what each path needs, for messages
ISA_NEEDS = {"vnni": "AVX512-VNNI", "avx512bw": "AVX-512 F/BW/DQ/VL", "avxvnni": "AVX-VNNI",
             "avx2": "AVX2 and FMA", "neon": "ARM64 with the dot-product extension",
             "neon-nodot": "ARM64", "portable": "a C compiler"}
SPINCOUNT = 3000  # GOMP_SPINCOUNT unless the user sets it or OMP_WAIT_POLICY (library())


class _Op(ctypes.Structure):
    _fields_ = [(n, ctypes.c_int32) for n in (
        "kind", "src", "dst", "aux", "h", "w", "cin", "ho", "wo", "cout", "kh", "kw",
        "stride", "pad", "groups", "kc", "kpad", "nc", "nblk", "lo", "hi", "out32", "kw4",
        "nonneg", "rq32", "rqu")] + \
        [(n, ctypes.c_void_p) for n in ("wp", "wd", "bias", "mult", "rnd", "shift", "mult2",
                                        "rnd2", "shift2", "mx", "mb", "wp16", "bias_v",
                                        "wd4", "rnd2u")]


_LIB = {}


class IsaError(BranchguardError):
    """A forced path (BRANCHGUARD_NATIVE_ISA) that is unknown or that this CPU cannot run:
    the user asked for it, so it is said, never silently replaced by another backend."""


def library() -> ctypes.CDLL:
    """The compiled backend, built once per source, compiler and flags (see module doc)."""
    if "lib" in _LIB:
        return _LIB["lib"]
    cc, flags, so = library_file()
    if "OMP_WAIT_POLICY" not in os.environ:
        # libgomp reads this when it loads (with this library, below): a thread that waits at
        # a barrier spins this many rounds, then sleeps. Its default (300,000) spins for
        # milliseconds, so a waiting thread steals the core that its partner, preempted by
        # another process, needs: 13x slower at two threads beside a CPU burner, measured;
        # 3,000 costs little when idle (docs/benchmarks.md, "The engine"; docs/results/engine.md)
        os.environ.setdefault("GOMP_SPINCOUNT", str(SPINCOUNT))
    with contextlib.suppress(OSError):  # a read-only cache: nothing will prune it either
        os.utime(so)  # "used now": prune() keeps what any process loaded recently
    try:
        lib = ctypes.CDLL(str(so))
    except OSError:  # another process pruned it between the check and the load: build again
        compile_library(cc, flags, so)
        lib = ctypes.CDLL(str(so))
    prune(keep=so)
    for f in ("bg_native_init", "bg_native_supported"):
        getattr(lib, f).restype = ctypes.c_int
        getattr(lib, f).argtypes = [ctypes.c_int]
    lib.bg_native_isa.restype = ctypes.c_int
    lib.bg_native_pool_stats.restype = None
    lib.bg_native_pool_stats.argtypes = [ctypes.POINTER(ctypes.c_long)]
    lib.bg_native_kmax.restype = ctypes.c_int
    lib.bg_native_cmax.restype = ctypes.c_int
    lib.bg_native_run.restype = None
    lib.bg_native_run.argtypes = [ctypes.POINTER(_Op), ctypes.c_int, ctypes.c_int,
                                  ctypes.POINTER(ctypes.c_void_p), ctypes.c_void_p,
                                  ctypes.c_int]
    lib.bg_native_run_each.restype = None
    lib.bg_native_run_each.argtypes = [
        ctypes.POINTER(_Op), ctypes.c_int, ctypes.c_int, ctypes.c_void_p, ctypes.c_long,
        ctypes.c_void_p, ctypes.c_long, ctypes.c_int, ctypes.POINTER(ctypes.c_void_p),
        ctypes.c_int, ctypes.c_void_p, ctypes.c_long, ctypes.c_int]
    want = os.environ.get("BRANCHGUARD_NATIVE_ISA", "").strip().lower() or None
    _select(lib, want, "BRANCHGUARD_NATIVE_ISA=")
    _LIB["lib"], _LIB["path"] = lib, so
    return lib


def library_path() -> Path | None:
    """The file of the library this process loaded (None before library())."""
    return _LIB.get("path")


def _select(lib, name: str | None, where: str = "") -> str:
    if name is not None and name not in ISA_IDS:
        raise IsaError(f"{where}{name}: not a native path (one of {', '.join(ISA_IDS)})")
    got = lib.bg_native_init(-1 if name is None else ISA_IDS[name])
    if got < 0:
        have = [n for n, i in ISA_IDS.items() if lib.bg_native_supported(i)]
        raise IsaError(f"{where}{name}: this CPU lacks {ISA_NEEDS[name]} (it runs: "
                       f"{', '.join(have)})")
    return ISA_NAMES[got]


def set_isa(name: str | None) -> str:
    """Run every stage of this process on path ``name`` (None: the best this CPU has);
    returns the path now in use. Tests run each path the machine has."""
    return _select(library(), name)


def isa() -> str:
    """The path in use: one of ``ISA_IDS``."""
    return ISA_NAMES[library().bg_native_isa()]


def pool_stats() -> dict:
    """The worker pool's counters since this process started (bg_pool.inc): calls it ran
    (jobs), and how often a worker joined one, left one to the others because the cores were
    taken by other processes (cold), or came after it had closed (late)."""
    out = (ctypes.c_long * 4)()
    library().bg_native_pool_stats(out)
    return dict(zip(("jobs", "joined", "cold", "late"), out, strict=True))


def supported_isas() -> list[str]:
    """The paths this CPU runs, fastest first."""
    lib = library()
    order = ("vnni", "avx512bw", "avxvnni", "avx2", "neon", "neon-nodot", "portable")
    return [n for n in order if lib.bg_native_supported(ISA_IDS[n])]


def available() -> bool:
    """Whether the backend builds and loads here; a bad BRANCHGUARD_NATIVE_ISA is raised."""
    try:
        library()
        return True
    except IsaError:
        raise
    except (BranchguardError, OSError):
        return False
