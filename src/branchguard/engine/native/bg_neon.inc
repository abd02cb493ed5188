/* ARM64 (AArch64 Advanced SIMD) kernels, included by bg_native.c twice:
 *   BG_DOT 1: SDOT (the dot-product extension, Armv8.2+: Cortex-A55/A76 and later, Apple
 *             M1 and later), four s8 x s8 products into each int32 lane;
 *   BG_DOT 0: any ARMv8-A: SMULL/SMULL2 (s8 x s8 -> s16, |v * w| <= 128 * 127 < 2^15)
 *             and SADALP (pairs of s16 added into s32 lanes).
 * Both multiply the signed activation v = u - 128 (the biased byte with its top bit
 * flipped) by the weight, so they add the layer's own bias (bias_v), not the folded one;
 * padding taps hold u = 128, v = 0. Weights are the int8 [kpad/4][16][4] packing of the
 * VNNI kernels: four registers of 4 outputs x 4 K per step. */

/* 16 accumulators of channels c0.. (four int32x4) -> 16 biased bytes, with the flat per-
 * channel (M, 2^(S-1), S): int64 products by SMULL, SSHL by -S (a flooring shift), the
 * clamp in int64 */
BG_TGT static inline uint8x16_t BGN(rq16)(const bg_op *op, long c0, const int32x4_t acc[4]) {
    int32x4_t r[4];
    int64x2_t lo = vdupq_n_s64(op->lo), hi = vdupq_n_s64(op->hi);
    for (int h = 0; h < 4; h++) {
        const int64_t *m = op->mult + c0 + 4 * h, *rn = op->rnd + c0 + 4 * h;
        const int64_t *s = op->shift + c0 + 4 * h;
        int32x2_t m01 = vmovn_s64(vld1q_s64(m)), m23 = vmovn_s64(vld1q_s64(m + 2));
        int64x2_t e = vaddq_s64(vmull_s32(vget_low_s32(acc[h]), m01), vld1q_s64(rn));
        int64x2_t o = vaddq_s64(vmull_s32(vget_high_s32(acc[h]), m23), vld1q_s64(rn + 2));
        e = vshlq_s64(e, vnegq_s64(vld1q_s64(s)));
        o = vshlq_s64(o, vnegq_s64(vld1q_s64(s + 2)));
        e = vbslq_s64(vcgtq_s64(lo, e), lo, e);
        e = vbslq_s64(vcgtq_s64(e, hi), hi, e);
        o = vbslq_s64(vcgtq_s64(lo, o), lo, o);
        o = vbslq_s64(vcgtq_s64(o, hi), hi, o);
        r[h] = vaddq_s32(vcombine_s32(vmovn_s64(e), vmovn_s64(o)), vdupq_n_s32(128));
    }
    uint16x8_t a = vcombine_u16(vmovn_u32(vreinterpretq_u32_s32(r[0])),
                                vmovn_u32(vreinterpretq_u32_s32(r[1])));
    uint16x8_t b = vcombine_u16(vmovn_u32(vreinterpretq_u32_s32(r[2])),
                                vmovn_u32(vreinterpretq_u32_s32(r[3])));
    return vcombine_u8(vmovn_u16(a), vmovn_u16(b));
}

BG_TGT static inline void BGN(store)(const bg_op *op, int i, long c0, int nlane,
                                     int32x4_t acc[4], uint8_t *y, long ldy, int32_t *y32,
                                     int nb) {
    int n = nlane >= 16 ? 16 : nlane;
    if (op->out32) {
        int32_t tmp[16];
        for (int h = 0; h < 4; h++) vst1q_s32(tmp + 4 * h, acc[h]);
        memcpy(y32 + (long)i * op->cout + c0, tmp, 4 * n);
        return;
    }
    uint8x16_t v = BGN(rq16)(op, c0, acc);
    if (n == 16) {
        vst1q_u8(y + i * ldy + nb * 16, v);
        return;
    }
    uint8_t tmp[16];
    vst1q_u8(tmp, v);
    memcpy(y + i * ldy + nb * 16, tmp, n);
}

/* R rows (<= 4 with SDOT, <= 2 without) x 16 outputs of N-block nb */
BG_TGT static inline __attribute__((always_inline)) void BGN(gemm_block)(
        const bg_op *op, int g, int nb, const uint8_t *x, long ldx, const int R, uint8_t *y,
        long ldy, int32_t *y32) {
    const int8_t *wb = op->wp + ((long)g * op->nblk + nb) * op->kpad * 16;
    int kq = op->kpad / 4, c0 = g * op->nc + nb * 16, nlane = op->nc - nb * 16;
#if BG_DOT
    int32x4_t acc[4][4];
    for (int i = 0; i < R; i++)
        for (int h = 0; h < 4; h++) acc[i][h] = vld1q_s32(op->bias_v + c0 + 4 * h);
    for (int k = 0; k < kq; k++) {
        int8x16_t w0 = vld1q_s8(wb + k * 64), w1 = vld1q_s8(wb + k * 64 + 16);
        int8x16_t w2 = vld1q_s8(wb + k * 64 + 32), w3 = vld1q_s8(wb + k * 64 + 48);
        for (int i = 0; i < R; i++) {
            uint32_t xv;
            memcpy(&xv, x + i * ldx + 4 * k, 4);
            int8x16_t xb = vreinterpretq_s8_u32(vdupq_n_u32(xv ^ 0x80808080u));
            acc[i][0] = vdotq_s32(acc[i][0], w0, xb);
            acc[i][1] = vdotq_s32(acc[i][1], w1, xb);
            acc[i][2] = vdotq_s32(acc[i][2], w2, xb);
            acc[i][3] = vdotq_s32(acc[i][3], w3, xb);
        }
    }
    for (int i = 0; i < R; i++) BGN(store)(op, i, c0, nlane, acc[i], y, ldy, y32, nb);
#else
    /* per row and per 4 outputs two accumulators of pairs: [c0 k01, c0 k23, c1 k01, c1 k23]
     * from the low half of the step's register, the same for c2, c3 from the high half */
    int32x4_t pa[2][4], pb[2][4];
    for (int i = 0; i < R; i++)
        for (int h = 0; h < 4; h++) pa[i][h] = pb[i][h] = vdupq_n_s32(0);
    for (int k = 0; k < kq; k++) {
        int8x16_t w[4];
        for (int h = 0; h < 4; h++) w[h] = vld1q_s8(wb + k * 64 + 16 * h);
        for (int i = 0; i < R; i++) {
            uint32_t xv;
            memcpy(&xv, x + i * ldx + 4 * k, 4);
            int8x16_t xb = vreinterpretq_s8_u32(vdupq_n_u32(xv ^ 0x80808080u));
            for (int h = 0; h < 4; h++) {
                pa[i][h] = vpadalq_s16(pa[i][h], vmull_s8(vget_low_s8(w[h]), vget_low_s8(xb)));
                pb[i][h] = vpadalq_s16(pb[i][h], vmull_high_s8(w[h], xb));
            }
        }
    }
    for (int i = 0; i < R; i++) {
        int32x4_t acc[4];
        for (int h = 0; h < 4; h++)  /* pairwise: [c0, c1] from pa, [c2, c3] from pb */
            acc[h] = vaddq_s32(vpaddq_s32(pa[i][h], pb[i][h]),
                               vld1q_s32(op->bias_v + c0 + 4 * h));
        BGN(store)(op, i, c0, nlane, acc, y, ldy, y32, nb);
    }
#endif
}

BG_TGT static void BGN(gemm_rows)(const bg_op *op, int g, const uint8_t *x, long ldx,
                                  int rows, uint8_t *y, long ldy, int32_t *y32,
                                  int16_t *scratch) {
    (void)scratch;
#if BG_DOT
    enum { RN = 4 };
#else
    enum { RN = 2 };
#endif
    for (int r0 = 0; r0 < rows; r0 += RN) {
        int n = rows - r0 < RN ? rows - r0 : RN;
        const uint8_t *xr = x + r0 * ldx;
        uint8_t *yr = y ? y + r0 * ldy : NULL;
        int32_t *yr32 = y32 ? y32 + (long)r0 * op->cout : NULL;
        for (int nb = 0; nb < op->nblk; nb++) {
            switch (n) {
#if BG_DOT
            case 4: BGN(gemm_block)(op, g, nb, xr, ldx, 4, yr, ldy, yr32); break;
            case 3: BGN(gemm_block)(op, g, nb, xr, ldx, 3, yr, ldy, yr32); break;
#endif
            case 2: BGN(gemm_block)(op, g, nb, xr, ldx, 2, yr, ldy, yr32); break;
            default: BGN(gemm_block)(op, g, nb, xr, ldx, 1, yr, ldy, yr32); break;
            }
        }
    }
}

/* Depthwise on biased bytes with the folded bias, as every other path: u widened to int16,
 * times the weight (int16 range) with SMLAL into int32 lanes. */
BG_TGT static void BGN(dw_row)(const bg_op *op, const uint8_t *x, int b, int oi, uint8_t *y) {
    long c_n = op->cout;
    int taps = op->kh * op->kw;
    uint8_t *yo = y + ((long)b * op->ho + oi) * op->wo * c_n;
    const uint8_t *tap[32][64];
    for (int js = 0; js < op->wo; js += 32) {
        int nj = op->wo - js < 32 ? op->wo - js : 32;
        for (int j = 0; j < nj; j++) dw_taps(op, x, b, oi, js + j, tap[j]);
        for (long c0 = 0; c0 < c_n; c0 += 16) {
            int16x8_t w[64][2];
            for (int t = 0; t < taps; t++)
                for (int h = 0; h < 2; h++) {
                    const int32_t *wt = op->wd + t * c_n + c0 + 8 * h;
                    w[t][h] = vcombine_s16(vmovn_s32(vld1q_s32(wt)),
                                           vmovn_s32(vld1q_s32(wt + 4)));
                }
            for (int j = 0; j < nj; j++) {
                int32x4_t acc[4];
                for (int h = 0; h < 4; h++) acc[h] = vld1q_s32(op->bias + c0 + 4 * h);
                for (int t = 0; t < taps; t++) {
                    uint8x16_t u = vld1q_u8(tap[j][t] + c0);
                    int16x8_t ul = vreinterpretq_s16_u16(vmovl_u8(vget_low_u8(u)));
                    int16x8_t uh = vreinterpretq_s16_u16(vmovl_high_u8(u));
                    acc[0] = vmlal_s16(acc[0], vget_low_s16(ul), vget_low_s16(w[t][0]));
                    acc[1] = vmlal_high_s16(acc[1], ul, w[t][0]);
                    acc[2] = vmlal_s16(acc[2], vget_low_s16(uh), vget_low_s16(w[t][1]));
                    acc[3] = vmlal_high_s16(acc[3], uh, w[t][1]);
                }
                uint8x16_t v = BGN(rq16)(op, c0, acc);
                int n = c_n - c0 >= 16 ? 16 : (int)(c_n - c0);
                if (n == 16) {
                    vst1q_u8(yo + (js + j) * c_n + c0, v);
                } else {
                    uint8_t tmp[16];
                    vst1q_u8(tmp, v);
                    memcpy(yo + (js + j) * c_n + c0, tmp, n);
                }
            }
        }
    }
}
