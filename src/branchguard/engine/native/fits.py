"""The native kernels' data layouts and the exact overflow checks that let a layer take a
narrower requantization (docs/integer-spec.md section 9)."""

from __future__ import annotations

import numpy as np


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
