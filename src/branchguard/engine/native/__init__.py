"""``native`` backend (CPU): a whole stage in one C call, NHWC, integer only.

``bg_native.c`` (beside this file) runs every op of a prepared stage (engine/prepare.py) in
one call: convolutions as int8 dot products with the requantization fused after each block
of outputs, depthwise convolutions, the residual add, pools and the linear layers, all in
the reference's own int64 arithmetic; docs/integer-spec.md section 9 proves the rewritings.

One source holds a path per instruction set, chosen at run time by what the CPU has
(``supported_isas()``, fastest first: AVX512-VNNI, AVX-512BW, AVX-VNNI, AVX2 on x86-64;
NEON with the dot-product extension, then plain NEON, on ARM64; portable C anywhere), the
same bits on each.
``BRANCHGUARD_NATIVE_ISA=vnni|avx512bw|avxvnni|avx2|neon|neon-nodot|portable`` forces
one (an unsupported one is an error that names what the CPU has); ``set_isa`` does the same
in a running process, and ``isa()`` names the path in use.
Samples run one after another through the whole stage (one sample's activations stay in
the caches). Threads are OpenMP, exactly ``threads``: a batch of at least ``threads`` samples
is shared by them sample by sample (no barriers), a smaller one shares every op (its chunks claimed
one at a time, so a thread that starts late takes fewer; each op waits for the last one).

The library is compiled on first use with ``cc`` (or ``$CC``) into a per-user cache
(``$BRANCHGUARD_CACHE``, else ``~/.cache/branchguard``) under a hash of the source and the
command, so a changed source or compiler builds anew (build.py, which also prunes it).
Needs NumPy and a C compiler; no torch, no Numba.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
from pathlib import Path

import numpy as np

from branchguard.engine.native import build
from branchguard.engine.native.build import (  # noqa: F401  (the package's interface)
    INCLUDES,
    SOURCE,
    _cache_dir,
    cached_libraries,
    prune,
)
from branchguard.engine.prepare import StagePlan, visit
from branchguard.errors import BranchguardError

# path names, in bg_native.c's numbering (ISA_PORTABLE = 0 ...)
ISA_IDS = {"portable": 0, "avx2": 1, "avx512bw": 2, "avxvnni": 3, "vnni": 4, "neon-nodot": 5,
           "neon": 6}
ISA_NAMES = {v: k for k, v in ISA_IDS.items()}
# what each path needs, for messages
ISA_NEEDS = {"vnni": "AVX512-VNNI", "avx512bw": "AVX-512 F/BW/DQ/VL", "avxvnni": "AVX-VNNI",
             "avx2": "AVX2 and FMA", "neon": "ARM64 with the dot-product extension",
             "neon-nodot": "ARM64", "portable": "a C compiler"}
OP_GEMM, OP_DEPTHWISE, OP_RESIDUAL, OP_MAXPOOL, OP_GAP, OP_FLATTEN = 1, 2, 3, 4, 5, 6
SPINCOUNT = 3000  # GOMP_SPINCOUNT unless the user sets it or OMP_WAIT_POLICY (library())
SLACK = 64  # bytes after every buffer: the dot product reads whole groups of 4 past a row


def _interleaved_taps(wd: np.ndarray) -> np.ndarray:
    """A 3 x 3 depthwise layer's weights (C, 9) in the order of bg_x512.inc's dw_row_ubs:
    [C/64][group of four taps][vector i][lane k][tap in the group], where lane k of vector i
    is channel 16 (k // 4) + 4 i + k % 4 of its 64; taps 9-11 and channels past C are 0.
    Where C leaves 32 channels after its whole chunks (C = 32, 96, ...), the last chunk holds
    those 32 twice: two pixels of them fill one vector (dw_pair_ubs)."""
    c = wd.shape[0]
    chunks = -(-c // 64)
    w = np.zeros((chunks * 64, 12), np.int8)
    w[:c, :9] = wd
    if c % 64 == 32:
        w[c:c + 32, :9] = wd[c - 32:]
    ch, q, i, k, t = np.indices((chunks, 3, 4, 16, 4))
    return w[64 * ch + 16 * (k // 4) + 4 * i + k % 4, 4 * q + t]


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
    cc, flags, so = build.library_file()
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
        build.compile_library(cc, flags, so)
        lib = ctypes.CDLL(str(so))
    build.prune(keep=so)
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


def _fits_rq32(bound: int, mult: np.ndarray, shift: np.ndarray) -> bool:
    """Whether ``(acc * M + 2^(S-1) + 128 * 2^S) >> S`` stays an int32, and its int64 sum
    below 2^63, for every |acc| <= bound (exact Python integers, per channel)."""
    for m, s in zip(mult.tolist(), shift.tolist(), strict=True):
        r = (1 << (s - 1)) + (128 << s)
        if s > 54 or bound * m + r >= 2**62:
            return False
        if (bound * m + r) >> s >= 2**31 or (r - bound * m) >> s < -2**31:
            return False
    return True


RQU_BIAS = 1 << 30   # rnd2u = rnd2 + RQU_BIAS * 2^S: the shifted sum is q (+ 128) + RQU_BIAS


def _fits_rqu(bound: int, mult: np.ndarray, rnd2: np.ndarray, shift: np.ndarray) -> bool:
    """Whether ``acc * M + rnd2 + 2^30 * 2^S`` lies in [0, 2^63) and its shift by S in
    [0, 2^31) for every |acc| <= bound (exact Python integers, per channel): then a logical
    64-bit shift gives floor(...) exactly and its low 32 bits are q + 2^30 (AVX2's rq8)."""
    for m, r, s in zip(mult.tolist(), rnd2.tolist(), shift.tolist(), strict=True):
        lo = r - bound * abs(m) + (RQU_BIAS << s)
        hi = r + bound * abs(m) + (RQU_BIAS << s)
        if s > 62 or lo < 0 or hi >= 2**63 or hi >> s >= 2**31:
            return False
    return True


def _wrap32(a) -> np.ndarray:
    """int64 values modulo 2^32 as int32: the sums wrap the same way (spec section 9)."""
    return np.asarray(a, np.int64).astype(np.uint32).view(np.int32)


def _padded(a, n: int, dtype) -> np.ndarray:
    out = np.zeros(n + 16, dtype)
    out[:len(a)] = a
    return out


class NativeStage:
    """A prepared stage as one C call: NCHW (or (B, F)) int8 in, like every backend out."""

    def __init__(self, plan: StagePlan, threads: int = 1):
        self.lib, self.plan, self.threads = library(), plan, threads
        self.kmax = self.lib.bg_native_kmax()
        self.keep = []  # every array a descriptor points into
        self.ops = []
        self.elems = [int(np.prod(plan.in_shape))]
        self.nbuf = 1
        self.pinned = set()  # buffers holding a residual's input while its body runs
        self.lo = None  # lower clamp of the tensor the next op reads (None: -128 or unknown)
        cur = self._emit_all(plan.ops, 0)
        self.out_buf = cur
        self.table = (_Op * max(1, len(self.ops)))(*self.ops)
        self.max_elems = max(self.elems)
        self.capacity = 0
        self.out32 = bool(self.ops) and self.ops[-1].out32 == 1

    # ---- building the op table ------------------------------------------------------------
    def _arr(self, a, dtype) -> int:
        a = np.ascontiguousarray(a, dtype)
        self.keep.append(a)
        return a.ctypes.data

    def _free(self, cur: int) -> int:
        for i in range(self.nbuf):
            if i != cur and i not in self.pinned:
                return i
        self.nbuf += 1
        return self.nbuf - 1

    def _emit_all(self, plans, cur: int) -> int:
        for p in plans:
            cur = self._emit(p, cur)
        return cur

    def _requant(self, op: _Op, rq, n: int, groups: int = 1) -> None:
        """Per-channel (M, 2^(S-1), S) twice: flat for the portable path, and for the SIMD
        path per chunk of 16 outputs (each group's N padded to chunks) with the 8 even
        channels first, then the 8 odd ones (rqv in bg_native.c). Where every channel
        allows it (rq32), the SIMD rounding term also holds 128 * 2^S: the shift then gives
        q + 128, and the clamp runs in int32. Where the bounds allow it (rqu), rnd2u adds
        2^30 * 2^S more, for AVX2's logical shift (bg_x256.inc rq8)."""
        nc = n // groups
        nblk = -(-nc // 16)
        mult, shift = np.asarray(rq.mult, np.int64), np.asarray(rq.shift, np.int64)
        rnd = np.asarray(rq.rounding, np.int64)
        op.rq32 = int(_fits_rq32(rq.bound, mult, shift))
        rnd2 = rnd + (np.int64(128) << shift) if op.rq32 else rnd
        op.rqu = int(_fits_rqu(rq.bound, mult, rnd2, shift))
        rnd2u = rnd2 + (np.int64(RQU_BIAS) << shift) if op.rqu else rnd2
        for name, a, a2 in (("mult", mult, mult), ("rnd", rnd, rnd2), ("shift", shift, shift),
                            ("rnd", None, rnd2u)):
            chunks = np.zeros((groups, nblk * 16), np.int64)
            chunks[:, :nc] = a2.reshape(groups, nc)
            chunks = chunks.reshape(-1, 8, 2).transpose(0, 2, 1)
            packed = self._arr(chunks.reshape(-1), np.int64)
            if a is None:  # rnd2u: only the packed form
                op.rnd2u = packed
                continue
            setattr(op, name, self._arr(_padded(a, n, np.int64), np.int64))
            setattr(op, f"{name}2", packed)
        op.lo, op.hi = rq.lo, rq.hi

    def _gemm(self, op: _Op, weight: np.ndarray, groups: int, bias: np.ndarray, where: str):
        """Pack (cout, cg, kh, kw) weights as [g][nblk][kpad/4][16][4] with K in (i, j, c)
        order, and fold -128 * sum(w) into the bias (section 9.4)."""
        cout, cg, kh, kw = weight.shape
        nc, kc = cout // groups, cg * kh * kw
        kpad, nblk = -(-kc // 4) * 4, -(-nc // 16)
        if kpad > self.kmax:
            raise BranchguardError(f"{where}: K={kc} exceeds the native backend's {self.kmax}")
        w = weight.reshape(groups, nc, cg, kh, kw).transpose(0, 1, 3, 4, 2).reshape(
            groups, nc, kc).astype(np.int8)
        if cg == 1 and groups == 1 and kh * kw > 1 and kw % 4 and kh * -(-kw // 4) * 4 <= self.kmax:
            # one input channel (a camera image): K as (kh, kw padded to 4) with zero
            # weights in the padding, so im2col copies each window row as whole words
            op.kw4 = -(-kw // 4) * 4
            wk = np.zeros((1, nc, kh, op.kw4), np.int8)
            wk[0, :, :, :kw] = weight.reshape(nc, kh, kw)
            kc = kpad = kh * op.kw4
            w = wk.reshape(1, nc, kc)
        packed = np.zeros((groups, nblk * 16, kpad), np.int8)
        packed[:, :nc, :kc] = w
        packed = packed.reshape(groups, nblk, 16, kpad // 4, 4).transpose(0, 1, 3, 2, 4)
        # the AVX2 / AVX-512BW kernels take steps of 2 K as int16: [g][nblk][kpad/2][16][2]
        wide = packed.reshape(groups, nblk, kpad // 4, 16, 2, 2).transpose(0, 1, 2, 4, 3, 5)
        folded = bias.astype(np.int64) - 128 * weight.reshape(cout, -1).astype(np.int64).sum(1)
        op.wp = self._arr(packed, np.int8)
        op.wp16 = self._arr(wide.astype(np.int16), np.int16)
        op.bias = self._arr(_padded(_wrap32(folded), cout, np.int32), np.int32)
        op.bias_v = self._arr(_padded(bias.astype(np.int32), cout, np.int32), np.int32)
        op.groups, op.kc, op.kpad, op.nc, op.nblk = groups, kc, kpad, nc, nblk

    def _emit(self, p, cur: int) -> int:
        return visit(p, self, cur)  # conv, linear, ... below: the output's buffer

    def flatten(self, p, cur: int) -> int:
        if len(p.in_shape) == 1 or p.in_shape[1:] == (1, 1):
            return cur  # (B, C) or (B, C, 1, 1): NHWC and NCHW orders agree
        op = _Op(kind=OP_FLATTEN, cin=p.in_shape[0], h=p.in_shape[1], w=p.in_shape[2])
        return self._push(op, p, cur)

    def residual(self, p, cur: int) -> int:
        self.pinned.add(cur)
        f = self._emit_all(p.body, cur)
        self.pinned.discard(cur)
        self.lo = None  # section 5 clamps to -128..127
        c = p.in_shape[0]
        op = _Op(kind=OP_RESIDUAL, src=f, dst=f, aux=cur, h=p.in_shape[1], w=p.in_shape[2],
                 cout=c)
        op.mx, op.mb = self._arr(p.mult_x, np.int64), self._arr(p.mult_body, np.int64)
        op.rnd = self._arr(p.rounding, np.int64)
        op.shift = self._arr(p.shift, np.int64)
        self.ops.append(op)  # y = f in place: each element reads x[i], f[i], then writes
        return f

    def _layer(self) -> _Op:
        # a GEMM reading the output of a clamp with lo >= 0 may use VPMADDUBSW (bg_x512.inc)
        return _Op(nonneg=int(self.lo is not None and self.lo >= 0))

    def conv(self, p, cur: int) -> int:
        op, c, o, where = self._layer(), p.op, p.out_shape, "native ConvPlan"
        op.h, op.w, op.cin = p.in_shape[1], p.in_shape[2], p.in_shape[0]
        op.ho, op.wo, op.cout = o[1], o[2], o[0]
        op.kh, op.kw = c.weight.shape[2:]
        op.stride, op.pad = c.stride, c.padding
        if p.kind == "depthwise":
            if o[0] > self.lib.bg_native_cmax() or op.kh * op.kw > 64:
                raise BranchguardError(f"{where}: a depthwise layer wider than "
                                       f"{self.lib.bg_native_cmax()} channels or with "
                                       "more than 64 taps")
            op.kind, op.groups = OP_DEPTHWISE, c.groups
            wd = c.weight[:, 0].reshape(o[0], -1).astype(np.int64)
            # [taps][C], + 16 so that a vector read past the last channel stays inside
            op.wd = self._arr(_padded(wd.T.reshape(-1), wd.size, np.int32), np.int32)
            # outside the image a tap reads u = 128 (v = 0): fold -128 * sum(w) (9.4)
            op.bias = self._arr(_padded(_wrap32(c.bias - 128 * wd.sum(1)), o[0],
                                        np.int32), np.int32)
            if op.nonneg and wd.shape[1] == 9 and (o[0] >= 64 or o[0] % 64 == 32):  # bg_x512.inc
                op.wd4 = self._arr(_interleaved_taps(wd), np.int8)
                op.bias_v = self._arr(_padded(np.asarray(c.bias, np.int32), o[0],
                                              np.int32), np.int32)
        else:
            op.kind = OP_GEMM
            self._gemm(op, c.weight, c.groups, c.bias, where)
        self._requant(op, p.requant, o[0], c.groups if p.kind != "depthwise" else 1)
        self.lo = p.requant.lo
        return self._push(op, p, cur)

    def linear(self, p, cur: int) -> int:
        op, c = self._layer(), p.op
        n_out, n_in = c.weight.shape
        op.kind, op.h = OP_GEMM, 1
        op.w = op.ho = op.wo = op.kh = op.kw = op.stride = 1
        op.cin, op.cout = n_in, n_out
        self._gemm(op, c.weight.reshape(n_out, n_in, 1, 1), 1, p.bias, "native LinearPlan")
        if p.requant is None:
            op.out32 = 1
        else:
            self._requant(op, p.requant, n_out)
        self.lo = p.requant.lo if p.requant is not None else None
        return self._push(op, p, cur)

    def maxpool(self, p, cur: int) -> int:
        op = self._layer()
        op.kind, op.kh = OP_MAXPOOL, p.op.kernel
        op.kw, op.stride = p.op.kernel, p.op.stride
        op.h, op.w, op.cout = p.in_shape[1], p.in_shape[2], p.in_shape[0]
        op.ho, op.wo = p.out_shape[1], p.out_shape[2]
        return self._push(op, p, cur)  # max pooling keeps its input's range: self.lo stands

    def gap(self, p, cur: int) -> int:
        op = self._layer()
        op.kind, op.h, op.w, op.cout = OP_GAP, p.in_shape[1], p.in_shape[2], p.in_shape[0]
        self._requant(op, p.requant, p.in_shape[0])
        self.lo = None  # section 6 clamps to -128..127
        return self._push(op, p, cur)

    def _push(self, op: _Op, p, cur: int) -> int:
        op.src, op.dst = cur, self._free(cur)
        self.ops.append(op)
        self.elems.append(int(np.prod(p.out_shape)))
        return op.dst

    # ---- running --------------------------------------------------------------------------
    def _grow(self, batch: int) -> None:
        """Buffers for ``batch`` samples: one sample's worth per thread (samples run one
        after another), and a batch's worth in set 0 for a batch smaller than the thread
        count (then the threads share every op); staging for the whole batch in and out."""
        if batch <= self.capacity:
            return
        self.capacity = max(batch, 2 * self.capacity)
        t = self.threads
        shared = max(1, min(self.capacity, t - 1))
        sizes = [shared] + [1] * (t - 1)
        self.sets = [[np.zeros(n * self.max_elems + SLACK, np.uint8) for _ in range(self.nbuf)]
                     for n in sizes]
        flat = [b.ctypes.data for bufs in self.sets for b in bufs]
        self.all_ptrs = (ctypes.c_void_p * len(flat))(*flat)
        self.ptrs0 = (ctypes.c_void_p * self.nbuf)(*flat[:self.nbuf])
        self.x_in = np.zeros(self.capacity * self.elems[0] + SLACK, np.uint8)
        self.y_out = np.zeros(self.capacity * int(np.prod(self.plan.out_shape)) + SLACK,
                              np.uint8)
        self.acc = np.zeros(self.capacity * max(1, self.plan.out_shape[0]), np.int32)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        nhwc = x.transpose(0, 2, 3, 1) if x.ndim == 4 else x
        # biased bytes u = v + 128 are the int8 bit patterns with the sign bit flipped
        return self._run(nhwc.shape[0], lambda out: np.bitwise_xor(
            nhwc.view(np.uint8), 0x80, out=out.reshape(nhwc.shape)))

    def run_images(self, images: np.ndarray) -> np.ndarray:
        """The stage on camera images (B, H, W) uint8, for a stage whose input is (1, H, W):
        spec section 1 makes v = byte - 128, so the biased input u = v + 128 is the byte."""
        images = np.ascontiguousarray(images, np.uint8)
        return self._run(images.shape[0], lambda out: np.copyto(out, images.reshape(-1)))

    def biased_input(self, x: np.ndarray) -> np.ndarray:
        """What the C call reads for ``x`` (NCHW int8, or (B, F)): biased NHWC bytes."""
        nhwc = x.transpose(0, 2, 3, 1) if x.ndim == 4 else x
        return np.bitwise_xor(np.ascontiguousarray(nhwc).view(np.uint8), 0x80).reshape(-1)

    def decode_output(self, u: np.ndarray, batch: int) -> np.ndarray:
        """The C call's output (biased NHWC bytes, or int32) as every backend returns it."""
        shape = self.plan.out_shape
        if self.out32:
            return np.asarray(u).view(np.int32)[:batch * shape[0]].reshape(batch, shape[0]).copy()
        out = np.empty((batch, *shape), np.int8)
        u = np.asarray(u, np.uint8)[:batch * int(np.prod(shape))]
        if len(shape) == 3:
            u = u.reshape(batch, shape[1], shape[2], shape[0]).transpose(0, 3, 1, 2)
        else:
            u = u.reshape(batch, *shape)
        np.bitwise_xor(u, 0x80, out=out.view(np.uint8))
        return out

    def _run(self, batch: int, fill) -> np.ndarray:
        self._grow(batch)
        t = self.threads
        n_in, shape = batch * self.elems[0], self.plan.out_shape
        per = int(np.prod(shape))
        if t > 1 and batch < t:  # too few samples to split: the threads share every op
            fill(self.sets[0][0][:n_in])
            self.lib.bg_native_run(self.table, len(self.ops), batch, self.ptrs0,
                                   self.acc.ctypes.data, t)
            u = self.sets[0][self.out_buf][:batch * per]
        else:
            fill(self.x_in[:n_in])
            self.lib.bg_native_run_each(
                self.table, len(self.ops), batch, self.x_in.ctypes.data, self.elems[0],
                self.y_out.ctypes.data, per, self.out_buf, self.all_ptrs, self.nbuf,
                self.acc.ctypes.data if self.out32 else None, shape[0], t)
            u = self.y_out[:batch * per]
        return self.decode_output(self.acc if self.out32 else u, batch)
