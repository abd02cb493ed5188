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

import ctypes

import numpy as np

from branchguard.engine.native import build  # noqa: F401  (the package's interface)
from branchguard.engine.native.build import (  # noqa: F401
    INCLUDES,
    SOURCE,
    _cache_dir,
    cached_libraries,
    prune,
)
from branchguard.engine.native.fits import (  # noqa: F401
    RQU_BIAS,
    _fits_rq32,
    _fits_rqu,
    _interleaved_taps,
    _padded,
    _wrap32,
)
from branchguard.engine.native.loader import (  # noqa: F401
    _LIB,
    ISA_IDS,
    ISA_NAMES,
    ISA_NEEDS,
    SPINCOUNT,
    IsaError,
    _Op,
    available,
    isa,
    library,
    library_path,
    pool_stats,
    set_isa,
    supported_isas,
)
from branchguard.engine.prepare import StagePlan, visit
from branchguard.errors import BranchguardError

OP_GEMM, OP_DEPTHWISE, OP_RESIDUAL, OP_MAXPOOL, OP_GAP, OP_FLATTEN = 1, 2, 3, 4, 5, 6
SLACK = 64  # bytes after every buffer: the dot product reads whole groups of 4 past a row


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
