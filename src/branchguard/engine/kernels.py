"""Fused integer kernels (Numba) for the ``int8`` backend: requantization, depthwise
convolution and the residual add, each one pass over NHWC memory.

Every kernel computes exactly what docs/integer-spec.md says; floating point appears only
where it provably holds the exact integer (spec section 9, engine/fast.py):
- depthwise sums of at most K * 16,256 < 2^24 are exact in float32;
- the requantization ``floor((acc + bias) * M / 2^S + 1/2)`` is evaluated as
  ``acc * mf + cf`` in float64 with ``mf = M * 2^-S`` and ``cf = (bias * M + 2^(S-1)) * 2^-S``:
  each term and the sum are integers times 2^-S below 2^53 (the caller checks the layer's
  worst case), so each is exactly representable and the result is exact; the integer path
  (``use_float`` False) does the int64 arithmetic of the reference instead.
Arrays are C-contiguous unless a parameter says otherwise; per-channel constants are flat
(C,) arrays indexed by the NHWC channel. The kernels release the GIL (``nogil``), so a fog's
event loop keeps serving its connections while its compute thread runs one.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange


@njit(cache=True, nogil=True, boundscheck=False, inline="always")
def _requant_float(acc, mf, cf, lo, hi, out):
    """out[k] = clamp(floor(acc[k] * mf[k] + cf[k]), lo, hi) over one contiguous row."""
    for k in range(acc.shape[0]):
        v = np.floor(acc[k] * mf[k] + cf[k])
        v = lo if v < lo else v
        v = hi if v > hi else v
        out[k] = np.int8(np.int32(v))


@njit(cache=True, nogil=True, boundscheck=False, inline="always")
def _requant_int(acc, bias, m, r, s, lo, hi, out):
    """out[k] = clamp(((acc[k] + bias[k]) * m[k] + r[k]) >> s[k], lo, hi): the reference."""
    for k in range(acc.shape[0]):
        q = ((np.int64(acc[k]) + bias[k]) * m[k] + r[k]) >> s[k]
        q = lo if q < lo else q
        q = hi if q > hi else q
        out[k] = np.int8(q)


@njit(cache=True, nogil=True, boundscheck=False, parallel=True)
def requant_groups_float(acc, mf, cf, lo, hi, out):
    """acc int32 (G, P, N) -> out int8 (P, G*N): group g's N channels land at g*N."""
    groups, rows, n = acc.shape
    flo, fhi = np.float64(lo), np.float64(hi)
    for p in prange(rows):
        for g in range(groups):
            sl = slice(g * n, (g + 1) * n)
            _requant_float(acc[g, p], mf[sl], cf[sl], flo, fhi, out[p, sl])


@njit(cache=True, nogil=True, boundscheck=False, parallel=True)
def requant_groups_int(acc, bias, m, r, s, lo, hi, out):
    groups, rows, n = acc.shape
    for p in prange(rows):
        for g in range(groups):
            sl = slice(g * n, (g + 1) * n)
            _requant_int(acc[g, p], bias[sl], m[sl], r[sl], s[sl], np.int64(lo), np.int64(hi),
                         out[p, sl])


def requant_groups(acc, use_float, mf, cf, bias, m, r, s, lo, hi, out):
    if use_float:
        requant_groups_float(acc, mf, cf, lo, hi, out)
    else:
        requant_groups_int(acc, bias, m, r, s, lo, hi, out)


@njit(cache=True, nogil=True, boundscheck=False)
def _depthwise_acc(x, w, stride, pad, b, i, j, acc):
    """acc (C,) float32 = the k x k window of image b at output (i, j), zero padding."""
    h, wd, c_n = x.shape[1], x.shape[2], x.shape[3]
    acc[:] = 0.0
    for di in range(w.shape[0]):
        ii = i * stride + di - pad
        if ii < 0 or ii >= h:
            continue
        for dj in range(w.shape[1]):
            jj = j * stride + dj - pad
            if jj < 0 or jj >= wd:
                continue
            xr, wr = x[b, ii, jj], w[di, dj]
            for c in range(c_n):
                acc[c] += wr[c] * np.float32(xr[c])


@njit(cache=True, nogil=True, boundscheck=False, parallel=True)
def depthwise_float(x, w, stride, pad, mf, cf, lo, hi, out):
    """x int8 (B, H, W, C), w float32 (kh, kw, C) -> out int8 (B, Ho, Wo, C)."""
    flo, fhi = np.float64(lo), np.float64(hi)
    ho = out.shape[1]
    for row in prange(x.shape[0] * ho):  # one output row of one image per task
        b, i = row // ho, row % ho
        acc = np.empty(x.shape[3], np.float32)
        for j in range(out.shape[2]):
            _depthwise_acc(x, w, stride, pad, b, i, j, acc)
            _requant_float(acc, mf, cf, flo, fhi, out[b, i, j])


@njit(cache=True, nogil=True, boundscheck=False, parallel=True)
def depthwise_int(x, w, stride, pad, bias, m, r, s, lo, hi, out):
    ho = out.shape[1]
    for row in prange(x.shape[0] * ho):
        b, i = row // ho, row % ho
        acc = np.empty(x.shape[3], np.float32)
        for j in range(out.shape[2]):
            _depthwise_acc(x, w, stride, pad, b, i, j, acc)
            _requant_int(acc, bias, m, r, s, np.int64(lo), np.int64(hi), out[b, i, j])


def depthwise(x, w, stride, pad, use_float, mf, cf, bias, m, r, s, lo, hi, out):
    if use_float:
        depthwise_float(x, w, stride, pad, mf, cf, lo, hi, out)
    else:
        depthwise_int(x, w, stride, pad, bias, m, r, s, lo, hi, out)


@njit(cache=True, nogil=True, boundscheck=False, parallel=True)
def residual(x, y, mx, mb, r, scale, out):
    """clamp(floor((x*Mx + y*Mb + 2^(S-1)) * 2^-S), -128, 127) on (P, C); sums < 2^40."""
    rows, c_n = x.shape
    for p in prange(rows):
        for c in range(c_n):
            v = np.floor((np.float64(x[p, c]) * mx[c] + np.float64(y[p, c]) * mb[c] + r[c])
                         * scale[c])
            out[p, c] = np.int8(min(max(v, -128.0), 127.0))
