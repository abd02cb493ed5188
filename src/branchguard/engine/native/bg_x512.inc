/* 512-bit x86 kernels, included by bg_native.c twice:
 *   BG_WIDE 0: AVX512-VNNI. A step is a quad of K: VPDPBUSD sums four u8 x s8 products
 *              into each int32 lane (weights [kpad/4][16][4] int8).
 *   BG_WIDE 1: AVX-512BW without VNNI. A step is a pair of K: the u8 activations are
 *              zero-extended to int16 and VPMADDWD multiplies them by int16 weights
 *              ([kpad/2][16][2]), adding each pair into an int32 lane; VPADDD accumulates.
 *              |u * w| <= 255 * 128, so a pair is below 2^16 and nothing saturates (unlike
 *              VPMADDUBSW, whose int16 pair sums saturate at 2^15 - 1; spec section 9).
 * BGX(name) gives each copy its own names; BG_TGT its target attribute. Both read a step's
 * activations as one 32-bit word per row (4 bytes, or 2 int16) and 64 bytes of weights per
 * 16 outputs, so the loops are the same. */

typedef struct { __m512i me, mo, re, ro, se, so, lo, hi; int rq32; } BGX(rqv);

/* Requantization constants of channels c0..c0+15 in registers: (M, 2^(S-1), S) of the even
 * channels c0, c0+2, ... in one vector and of the odd ones in another, each as int64 lanes
 * (the "2" arrays hold them in that order, 16 to a chunk). */
BG_TGT static inline BGX(rqv) BGX(rq_load)(const bg_op *op, long c0) {
    BGX(rqv) q;
    q.me = _mm512_loadu_si512(op->mult2 + c0);
    q.mo = _mm512_loadu_si512(op->mult2 + c0 + 8);
    q.re = _mm512_loadu_si512(op->rnd2 + c0);
    q.ro = _mm512_loadu_si512(op->rnd2 + c0 + 8);
    q.se = _mm512_loadu_si512(op->shift2 + c0);
    q.so = _mm512_loadu_si512(op->shift2 + c0 + 8);
    q.rq32 = op->rq32;
    if (op->rq32) {  /* the clamp in int32 lanes, on q + 128 */
        q.lo = _mm512_set1_epi32(op->lo + 128);
        q.hi = _mm512_set1_epi32(op->hi + 128);
    } else {
        q.lo = _mm512_set1_epi64(op->lo);
        q.hi = _mm512_set1_epi64(op->hi);
    }
    return q;
}

/* 16 int32 accumulators -> 16 biased bytes. VPMULDQ multiplies the low int32 of each int64
 * lane: the even accumulators in place, the odd ones after a 32-bit shift; both products
 * are the exact int64 acc * M (|acc| < 2^31, 0 <= M < 2^31). With rq32 the rounding term
 * also adds 128 * 2^S, so the shift yields q + 128 exactly, which fits an int32 lane: the
 * even and odd results are merged first and clamped once, in 16 int32 lanes. */
BG_TGT static inline __m128i BGX(rq16)(__m512i acc, const BGX(rqv) *q) {
    __m512i e = _mm512_add_epi64(_mm512_mul_epi32(acc, q->me), q->re);
    __m512i o = _mm512_add_epi64(_mm512_mul_epi32(_mm512_srli_epi64(acc, 32), q->mo), q->ro);
    e = _mm512_srav_epi64(e, q->se);
    o = _mm512_srav_epi64(o, q->so);
    if (q->rq32) {
        __m512i v = _mm512_mask_blend_epi32(0xAAAA, e, _mm512_slli_epi64(o, 32));
        return _mm512_cvtepi32_epi8(_mm512_min_epi32(_mm512_max_epi32(v, q->lo), q->hi));
    }
    e = _mm512_min_epi64(_mm512_max_epi64(e, q->lo), q->hi);
    o = _mm512_min_epi64(_mm512_max_epi64(o, q->lo), q->hi);
    __m512i v = _mm512_mask_blend_epi32(0xAAAA, e, _mm512_slli_epi64(o, 32));
    return _mm512_cvtepi32_epi8(_mm512_add_epi32(v, _mm512_set1_epi32(128)));
}

/* MODE 1 (BG_WIDE copies only): a layer whose input is >= 0 (it follows a clamp with lo >= 0,
 * a ReLU): v = u - 128 is 0..127, and VPMADDUBSW's pairs v * w + v' * w' are at most
 * 2 * 127 * 127 = 32,258 < 2^15, so they cannot saturate; VPMADDWD by ones adds the pairs
 * into int32. Quads of K against the int8 weights, the layer's own bias (spec section 9). */
#define BGX_UBS(acc, x, w) _mm512_add_epi32((acc), _mm512_madd_epi16( \
    _mm512_maddubs_epi16((x), (w)), _mm512_set1_epi16(1)))
#if BG_WIDE
#define BGX_DOT(acc, x, w) _mm512_add_epi32((acc), _mm512_madd_epi16((x), (w)))
#define BGX_DOTW(acc, x, w) _mm512_add_epi32((acc), _mm512_madd_epi16((x), (w)))
#define BGX_STEPS(op) ((op)->kpad / 2)
#define BGX_W(op) ((const char *)(op)->wp16)
#define BGX_WBLK(op) ((long)(op)->kpad * 32)
#else
#define BGX_DOT(acc, x, w) _mm512_dpbusd_epi32((acc), (x), (w))
#define BGX_DOTW(acc, x, w) _mm512_dpwssd_epi32((acc), (x), (w))
#define BGX_STEPS(op) ((op)->kpad / 4)
#define BGX_W(op) ((const char *)(op)->wp)
#define BGX_WBLK(op) ((long)(op)->kpad * 16)
#endif

/* STEP(i) for each row i < R (R a constant: the tests fold away), RB = 8 rows at most */
#define BGX_EACH_ROW(STEP)                                                          \
    do {                                                                           \
        STEP(0);                                                                   \
        if (R > 1) STEP(1);                                                        \
        if (R > 2) STEP(2);                                                        \
        if (R > 3) STEP(3);                                                        \
        if (R > 4) STEP(4);                                                        \
        if (R > 5) STEP(5);                                                        \
        if (R > 6) STEP(6);                                                        \
        if (R > 7) STEP(7);                                                        \
    } while (0)
_Static_assert(RB == 8, "BGX_EACH_ROW names 8 rows");

/* rows (<= RB) x 16 outputs of N-block nb: R is a constant in every call below, so the
 * loops unroll and the accumulators stay in registers. x: R rows of steps, ldx bytes apart. */
BG_TGT static inline __attribute__((always_inline)) void BGX(gemm_block)(
        const bg_op *op, int g, int nb, const char *x, long ldx, const int R, uint8_t *y,
        long ldy, int32_t *y32, const int MODE) {
    const char *wb = (MODE ? (const char *)op->wp : BGX_W(op)) +
                     ((long)g * op->nblk + nb) * (MODE ? (long)op->kpad * 16 : BGX_WBLK(op));
    int kq = MODE ? op->kpad / 4 : BGX_STEPS(op), c0 = g * op->nc + nb * 16;
    int nlane = op->nc - nb * 16;
    __mmask16 mask = nlane >= 16 ? 0xFFFF : (__mmask16)((1u << nlane) - 1);
    __m512i b = _mm512_maskz_loadu_epi32(mask, (MODE ? op->bias_v : op->bias) + c0);
    /* named accumulators (BGX_EACH_ROW), not an array: with arrays gcc 12 moved each one to
     * another register at every step of the k loop */
    __m512i a_0 = b, a_1 = b, a_2 = b, a_3 = b, a_4 = b, a_5 = b, a_6 = b, a_7 = b;
    for (int k = 0; k < kq; k++) {
        __m512i wv = _mm512_loadu_si512(wb + k * 64);
#define BGX_STEP(i)                                                                 \
        do {                                                                       \
            int32_t xv;                                                            \
            memcpy(&xv, x + (i) * ldx + 4 * k, 4);                                  \
            __m512i xb = _mm512_set1_epi32(xv);                                    \
            a_##i = MODE ? BGX_UBS(a_##i, xb, wv) : BGX_DOT(a_##i, xb, wv);        \
        } while (0)
        BGX_EACH_ROW(BGX_STEP);
#undef BGX_STEP
    }
    __m512i acc[RB] = {a_0, a_1, a_2, a_3, a_4, a_5, a_6, a_7};
    if (op->out32) {
        for (int i = 0; i < R; i++)
            _mm512_mask_storeu_epi32(y32 + (long)i * op->cout + c0, mask, acc[i]);
        return;
    }
    BGX(rqv) q = BGX(rq_load)(op, ((long)g * op->nblk + nb) * 16);
    for (int i = 0; i < R; i++)
        _mm_mask_storeu_epi8(y + i * ldy + nb * 16, mask, BGX(rq16)(acc[i], &q));
}

/* two N-blocks (nb, nb + 1, both full) at once: each broadcast row word feeds two dot
 * products */
BG_TGT static inline __attribute__((always_inline)) void BGX(gemm_block2)(
        const bg_op *op, int g, int nb, const char *x, long ldx, const int R, uint8_t *y,
        long ldy, const int MODE) {
    long blk = MODE ? (long)op->kpad * 16 : BGX_WBLK(op);
    const char *wb = (MODE ? (const char *)op->wp : BGX_W(op)) + ((long)g * op->nblk + nb) * blk;
    const char *wb2 = wb + blk;
    int kq = MODE ? op->kpad / 4 : BGX_STEPS(op), c0 = g * op->nc + nb * 16;
    const int32_t *bias = MODE ? op->bias_v : op->bias;
    __m512i b0 = _mm512_loadu_si512(bias + c0), b1 = _mm512_loadu_si512(bias + c0 + 16);
    __m512i a_0 = b0, a_1 = b0, a_2 = b0, a_3 = b0, a_4 = b0, a_5 = b0, a_6 = b0, a_7 = b0;
    __m512i c_0 = b1, c_1 = b1, c_2 = b1, c_3 = b1, c_4 = b1, c_5 = b1, c_6 = b1, c_7 = b1;
    for (int k = 0; k < kq; k++) {
        __m512i w0 = _mm512_loadu_si512(wb + k * 64), w1 = _mm512_loadu_si512(wb2 + k * 64);
#define BGX_STEP(i)                                                                 \
        do {                                                                       \
            int32_t xv;                                                            \
            memcpy(&xv, x + (i) * ldx + 4 * k, 4);                                  \
            __m512i xb = _mm512_set1_epi32(xv);                                    \
            a_##i = MODE ? BGX_UBS(a_##i, xb, w0) : BGX_DOT(a_##i, xb, w0);        \
            c_##i = MODE ? BGX_UBS(c_##i, xb, w1) : BGX_DOT(c_##i, xb, w1);        \
        } while (0)
        BGX_EACH_ROW(BGX_STEP);
#undef BGX_STEP
    }
    __m512i acc0[RB] = {a_0, a_1, a_2, a_3, a_4, a_5, a_6, a_7};
    __m512i acc1[RB] = {c_0, c_1, c_2, c_3, c_4, c_5, c_6, c_7};
    BGX(rqv) q0 = BGX(rq_load)(op, ((long)g * op->nblk + nb) * 16);
    BGX(rqv) q1 = BGX(rq_load)(op, ((long)g * op->nblk + nb + 1) * 16);
    for (int i = 0; i < R; i++) {
        _mm_storeu_si128((__m128i *)(y + i * ldy + nb * 16), BGX(rq16)(acc0[i], &q0));
        _mm_storeu_si128((__m128i *)(y + i * ldy + nb * 16 + 16), BGX(rq16)(acc1[i], &q1));
    }
}

BG_TGT static void BGX(gemm_rows)(const bg_op *op, int g, const uint8_t *x8, long ldx8,
                                  int rows, uint8_t *y, long ldy, int32_t *y32,
                                  int16_t *x16) {
    (void)x16;  /* used by the BG_WIDE copies only */
    const char *x = (const char *)x8;
    long ldx = ldx8;
    int mode = 0;
#if BG_WIDE
    if (op->nonneg) {  /* the rows as v = u - 128 (0..127), for VPMADDUBSW */
        uint8_t *xv = (uint8_t *)x16;
        for (int i = 0; i < rows; i++) {
            const uint8_t *src = x8 + i * ldx8;
            uint8_t *dst = xv + (long)i * op->kpad;
            for (int k = 0; k < op->kpad; k += 64) {
                int n = op->kpad - k < 64 ? op->kpad - k : 64;
                __mmask64 m = n >= 64 ? ~0ULL : ((1ULL << n) - 1);
                _mm512_mask_storeu_epi8(dst + k, m, _mm512_xor_si512(
                    _mm512_maskz_loadu_epi8(m, src + k), _mm512_set1_epi8((char)0x80)));
            }
        }
        x = (const char *)xv;
        ldx = op->kpad;
        mode = 1;
    } else {  /* the rows as int16 (zero-extended), kpad apart: a step's pair is one word */
        for (int i = 0; i < rows; i++) {
            const uint8_t *src = x8 + i * ldx8;
            int16_t *dst = x16 + (long)i * op->kpad;
            for (int k = 0; k < op->kpad; k += 32) {
                int n = op->kpad - k < 32 ? op->kpad - k : 32;
                __m256i v = _mm256_maskz_loadu_epi8((__mmask32)(n >= 32 ? 0xFFFFFFFFu
                                                                : ((1u << n) - 1)), src + k);
                _mm512_storeu_si512(dst + k, _mm512_cvtepu8_epi16(v));
            }
        }
        x = (const char *)x16;
        ldx = (long)op->kpad * 2;
    }
#endif
    int nb = 0;
    if (mode) {
        if (!op->out32) {
#define BG_CALL2(R) BGX(gemm_block2)(op, g, nb, x, ldx, R, y, ldy, 1)
            for (; nb + 1 < op->nblk && (nb + 2) * 16 <= op->nc; nb += 2) BG_ROWS_SWITCH(BG_CALL2)
#undef BG_CALL2
        }
#define BG_CALL1(R) BGX(gemm_block)(op, g, nb, x, ldx, R, y, ldy, y32, 1)
        for (; nb < op->nblk; nb++) BG_ROWS_SWITCH(BG_CALL1)
#undef BG_CALL1
        return;
    }
    if (!op->out32) {  /* pairs of full N-blocks */
#define BG_CALL2(R) BGX(gemm_block2)(op, g, nb, x, ldx, R, y, ldy, 0)
        for (; nb + 1 < op->nblk && (nb + 2) * 16 <= op->nc; nb += 2) BG_ROWS_SWITCH(BG_CALL2)
#undef BG_CALL2
    }
#define BG_CALL1(R) BGX(gemm_block)(op, g, nb, x, ldx, R, y, ldy, y32, 0)
    for (; nb < op->nblk; nb++) BG_ROWS_SWITCH(BG_CALL1)
#undef BG_CALL1
}

/* Depthwise: acc = bias' + sum over all kh*kw taps of w * u, where bias' = bias - 128 * sum(w)
 * and a tap outside the image reads u = 128 (v = 0) from PAD128; each int32 lane holds u in
 * its low int16 (high half 0) and the weight as an int32 whose low int16 is the weight, so
 * VPDPWSSD (or VPMADDWD + VPADDD) adds u * w + 0 * (its high half): exact in int32. */
BG_TGT static inline __m512i BGX(dw_tap)(__m512i acc, const uint8_t *p, __mmask16 mask,
                                         __m512i w) {
    return BGX_DOTW(acc, _mm512_cvtepu8_epi32(_mm_maskz_loadu_epi8(mask, p)), w);
}

#if BG_WIDE
/* Depthwise 3 x 3 with 64 or more channels after a ReLU (op->nonneg, spec section 9): v = u - 128 is 0..127 and the
 * weights -127..127, so VPMADDUBSW's pairs of taps are at most 32,258 and cannot saturate.
 * 64 channels at a time: the taps' bytes are interleaved four to a 32-bit lane (VPUNPCK*BW,
 * VPUNPCK*WD) so that one VPMADDUBSW + VPMADDWD by ones + VPADDD adds four taps of 16
 * channels, where the widening form needs four of each. Taps 0-3, 4-7 and 8 (with three zero
 * taps) make three groups; the weights are packed to the interleaved order (wd4: [C/64]
 * [3][4][16][4] int8: vector i, lane k holds channel 16 (k / 4) + 4 i + k % 4), and the four
 * accumulators are put back in channel order (a 4 x 4 transpose of 128-bit blocks) before
 * the layer's own bias and the requantization. */
/* four taps' bytes t (v = u - 128, or zero) interleaved and multiplied into acc */
BG_TGT static inline void BGX(dw4_madd)(__m512i acc[4], const __m512i t[4], const int8_t *w) {
    const __m512i ones = _mm512_set1_epi16(1);
    __m512i abl = _mm512_unpacklo_epi8(t[0], t[1]), abh = _mm512_unpackhi_epi8(t[0], t[1]);
    __m512i cdl = _mm512_unpacklo_epi8(t[2], t[3]), cdh = _mm512_unpackhi_epi8(t[2], t[3]);
    __m512i v[4] = {_mm512_unpacklo_epi16(abl, cdl), _mm512_unpackhi_epi16(abl, cdl),
                    _mm512_unpacklo_epi16(abh, cdh), _mm512_unpackhi_epi16(abh, cdh)};
    for (int i = 0; i < 4; i++)
        acc[i] = _mm512_add_epi32(acc[i], _mm512_madd_epi16(
            _mm512_maddubs_epi16(v[i], _mm512_loadu_si512(w + 64 * i)), ones));
}

BG_TGT static inline void BGX(dw4_group)(__m512i acc[4], const uint8_t *const *p, int n,
                                         long c0, __mmask64 m, const int8_t *w) {
    const __m512i flip = _mm512_set1_epi8((char)0x80);
    __m512i t[4];
    for (int i = 0; i < 4; i++)
        t[i] = i < n ? _mm512_xor_si512(_mm512_maskz_loadu_epi8(m, p[i] + c0), flip)
                     : _mm512_setzero_si512();
    BGX(dw4_madd)(acc, t, w);
}

/* dw4_group for 32 channels c0..c0+31 of two pixels at once (taps pa, pb): pixel a's bytes
 * fill the low 256 bits and b's the high 256, against the chunk that holds these 32 channels'
 * weights twice (_interleaved_taps); after the transpose o[0], o[1] are a's channels and
 * o[2], o[3] b's. */
BG_TGT static inline void BGX(dw4_pair)(__m512i acc[4], const uint8_t *const *pa,
                                        const uint8_t *const *pb, int n, long c0,
                                        const int8_t *w) {
    const __m512i flip = _mm512_set1_epi8((char)0x80);
    __m512i t[4];
    for (int i = 0; i < 4; i++)
        t[i] = i < n ? _mm512_xor_si512(_mm512_inserti64x4(
                           _mm512_castsi256_si512(_mm256_loadu_si256((const __m256i *)(pa[i] + c0))),
                           _mm256_loadu_si256((const __m256i *)(pb[i] + c0)), 1), flip)
                     : _mm512_setzero_si512();
    BGX(dw4_madd)(acc, t, w);
}

/* the four accumulators of dw4_group / dw4_pair back in channel order: a 4 x 4 transpose of
 * 128-bit blocks */
BG_TGT static inline void BGX(dw4_order)(const __m512i acc[4], __m512i o[4]) {
    __m512i t0 = _mm512_shuffle_i32x4(acc[0], acc[1], 0x44);
    __m512i t1 = _mm512_shuffle_i32x4(acc[0], acc[1], 0xEE);
    __m512i t2 = _mm512_shuffle_i32x4(acc[2], acc[3], 0x44);
    __m512i t3 = _mm512_shuffle_i32x4(acc[2], acc[3], 0xEE);
    o[0] = _mm512_shuffle_i32x4(t0, t2, 0x88);
    o[1] = _mm512_shuffle_i32x4(t0, t2, 0xDD);
    o[2] = _mm512_shuffle_i32x4(t1, t3, 0x88);
    o[3] = _mm512_shuffle_i32x4(t1, t3, 0xDD);
}

/* The last 32 channels (c0 = C - 32, after C's whole chunks of 64) two pixels at a time (the
 * row's last pixel, if its count is odd, paired with itself and stored once). */
BG_TGT static void BGX(dw_pair_ubs)(const bg_op *op, const uint8_t *x, int b, int oi,
                                    uint8_t *y, long c0) {
    long c_n = op->cout;
    uint8_t *yo = y + ((long)b * op->ho + oi) * op->wo * c_n;
    const uint8_t *ta[9], *tb[9];
    int i0 = oi * op->stride - op->pad, rows_in = i0 >= 0 && i0 + 2 < op->h;
    const uint8_t *r0 = x + ((long)b * op->h + (rows_in ? i0 : 0)) * op->w * c_n;
    const int8_t *w = op->wd4 + (c0 / 64) * 3 * 256;
    BGX(rqv) q[2] = {BGX(rq_load)(op, c0), BGX(rq_load)(op, c0 + 16)};
    __m512i bias[2] = {_mm512_loadu_si512(op->bias_v + c0),
                       _mm512_loadu_si512(op->bias_v + c0 + 16)};
    for (int oj = 0; oj < op->wo; oj += 2) {
        int two = oj + 1 < op->wo;
        taps9(op, x, b, oi, oj, r0, rows_in, ta);
        taps9(op, x, b, oi, two ? oj + 1 : oj, r0, rows_in, tb);
        __m512i acc[4] = {_mm512_setzero_si512(), _mm512_setzero_si512(),
                          _mm512_setzero_si512(), _mm512_setzero_si512()}, o[4];
        BGX(dw4_pair)(acc, ta, tb, 4, c0, w);
        BGX(dw4_pair)(acc, ta + 4, tb + 4, 4, c0, w + 256);
        BGX(dw4_pair)(acc, ta + 8, tb + 8, 1, c0, w + 512);
        BGX(dw4_order)(acc, o);
        for (int s = 0; s < 2; s++) {
            _mm_storeu_si128((__m128i *)(yo + oj * c_n + c0 + 16 * s),
                             BGX(rq16)(_mm512_add_epi32(o[s], bias[s]), &q[s]));
            if (two)
                _mm_storeu_si128((__m128i *)(yo + (oj + 1) * c_n + c0 + 16 * s),
                                 BGX(rq16)(_mm512_add_epi32(o[2 + s], bias[s]), &q[s]));
        }
    }
}

BG_TGT static void BGX(dw_row_ubs)(const bg_op *op, const uint8_t *x, int b, int oi,
                                   uint8_t *y, long c_end) {
    long c_n = op->cout;
    uint8_t *yo = y + ((long)b * op->ho + oi) * op->wo * c_n;
    const uint8_t *tap[9];
    int i0 = oi * op->stride - op->pad, rows_in = i0 >= 0 && i0 + 2 < op->h;
    const uint8_t *r0 = x + ((long)b * op->h + (rows_in ? i0 : 0)) * op->w * c_n;
    for (int oj = 0; oj < op->wo; oj++) {
        taps9(op, x, b, oi, oj, r0, rows_in, tap);
        for (long c0 = 0, chunk = 0; c0 < c_end; c0 += 64, chunk++) {
            long nlane = c_n - c0;
            __mmask64 m = nlane >= 64 ? ~0ULL : ((1ULL << nlane) - 1);
            const int8_t *w = op->wd4 + chunk * 3 * 256;
            __m512i acc[4] = {_mm512_setzero_si512(), _mm512_setzero_si512(),
                              _mm512_setzero_si512(), _mm512_setzero_si512()}, o[4];
            BGX(dw4_group)(acc, tap, 4, c0, m, w);
            BGX(dw4_group)(acc, tap + 4, 4, c0, m, w + 256);
            BGX(dw4_group)(acc, tap + 8, 1, c0, m, w + 512);
            BGX(dw4_order)(acc, o);
            for (int s = 0; s < 4 && 16 * s < nlane; s++) {
                long c = c0 + 16 * s;
                __mmask16 mk = nlane - 16 * s >= 16 ? 0xFFFF
                               : (__mmask16)((1u << (nlane - 16 * s)) - 1);
                BGX(rqv) q = BGX(rq_load)(op, c);
                __m512i a = _mm512_add_epi32(o[s], _mm512_maskz_loadu_epi32(mk, op->bias_v + c));
                _mm_mask_storeu_epi8(yo + oj * c_n + c, mk, BGX(rq16)(a, &q));
            }
        }
    }
}
#endif

BG_TGT static void BGX(dw_row)(const bg_op *op, const uint8_t *x, int b, int oi, uint8_t *y) {
    long c_n = op->cout, c_start = 0;
#if BG_WIDE
    if (op->nonneg && op->wd4 && op->kh * op->kw == 9) {
        /* whole chunks of 64 channels four taps a step; 32 left over, two pixels a vector;
         * any other rest (a part chunk, where most of the 64 lanes would be idle) by the
         * 16-lane widening code below */
        c_start = c_n & ~63L;
        if (c_start) BGX(dw_row_ubs)(op, x, b, oi, y, c_start);
        if (c_n - c_start == 32) {
            BGX(dw_pair_ubs)(op, x, b, oi, y, c_start);
            return;
        }
        if (c_start == c_n) return;
    }
#endif
    int taps = op->kh * op->kw, st = op->stride;
    uint8_t *yo = y + ((long)b * op->ho + oi) * op->wo * c_n;
    /* 3 x 3 pixels whose window lies inside the image read three rows at constant offsets;
     * the others (borders, other kernels) read through tap pointers made once per pixel */
    int i0 = oi * st - op->pad, rows_in = taps == 9 && i0 >= 0 && i0 + 2 < op->h;
    const uint8_t *r0 = x + ((long)b * op->h + (rows_in ? i0 : 0)) * op->w * c_n;
    const uint8_t *r1 = r0 + op->w * c_n, *r2 = r1 + op->w * c_n;
    const uint8_t *tap[32][64];
    int inner[32];
    for (int js = 0; js < op->wo; js += 32) {
        int nj = op->wo - js < 32 ? op->wo - js : 32;
        for (int j = 0; j < nj; j++) {
            int j0 = (js + j) * st - op->pad;
            inner[j] = rows_in && j0 >= 0 && j0 + 2 < op->w;
            if (!inner[j]) dw_taps(op, x, b, oi, js + j, tap[j]);
        }
        for (long c0 = c_start; c0 < c_n; c0 += 16) {
            int nlane = (int)(c_n - c0);
            __mmask16 mask = nlane >= 16 ? 0xFFFF : (__mmask16)((1u << nlane) - 1);
            __m512i bias = _mm512_maskz_loadu_epi32(mask, op->bias + c0);
            BGX(rqv) q = BGX(rq_load)(op, c0);
            if (taps == 9) {
                __m512i w[9];
                for (int t = 0; t < 9; t++)
                    w[t] = _mm512_maskz_loadu_epi32(mask, op->wd + t * c_n + c0);
                for (int j = 0; j < nj; j++) {
                    __m512i acc = bias;
                    if (inner[j]) {
                        long o = ((js + j) * st - op->pad) * c_n + c0;
                        const uint8_t *p0 = r0 + o, *p1 = r1 + o, *p2 = r2 + o;
                        acc = BGX(dw_tap)(acc, p0, mask, w[0]);
                        acc = BGX(dw_tap)(acc, p0 + c_n, mask, w[1]);
                        acc = BGX(dw_tap)(acc, p0 + 2 * c_n, mask, w[2]);
                        acc = BGX(dw_tap)(acc, p1, mask, w[3]);
                        acc = BGX(dw_tap)(acc, p1 + c_n, mask, w[4]);
                        acc = BGX(dw_tap)(acc, p1 + 2 * c_n, mask, w[5]);
                        acc = BGX(dw_tap)(acc, p2, mask, w[6]);
                        acc = BGX(dw_tap)(acc, p2 + c_n, mask, w[7]);
                        acc = BGX(dw_tap)(acc, p2 + 2 * c_n, mask, w[8]);
                    } else {
                        for (int t = 0; t < 9; t++)
                            acc = BGX(dw_tap)(acc, tap[j][t] + c0, mask, w[t]);
                    }
                    _mm_mask_storeu_epi8(yo + (js + j) * c_n + c0, mask, BGX(rq16)(acc, &q));
                }
                continue;
            }
            for (int j = 0; j < nj; j++) {
                __m512i acc = bias;
                for (int t = 0; t < taps; t++)
                    acc = BGX(dw_tap)(acc, tap[j][t] + c0, mask,
                                      _mm512_maskz_loadu_epi32(mask, op->wd + t * c_n + c0));
                _mm_mask_storeu_epi8(yo + (js + j) * c_n + c0, mask, BGX(rq16)(acc, &q));
            }
        }
    }
}

/* Residual add (section 5) 8 channels a step: bytes widened to int64 lanes, v = u - 128
 * times M (VPMULDQ: the low int32 of each lane, |v| <= 128 and 0 <= M < 2^31, exact in
 * int64), the rounding term, the arithmetic shift (VPSRAVQ), the clamp, u = v + 128 back to
 * bytes (VPMOVQB); the pixel's last channels (a count not a multiple of 8) in scalar code. */
BG_TGT static void BGX(res_rows)(const bg_op *op, const uint8_t *x, const uint8_t *f,
                                 uint8_t *y, long p0, long p1) {
    int c_n = op->cout, c8 = c_n & ~7;
    const __m512i k128 = _mm512_set1_epi64(128), lo = _mm512_set1_epi64(-128),
                  hi = _mm512_set1_epi64(127);
    for (long p = p0; p < p1; p++) {
        const uint8_t *xp = x + p * c_n, *fp = f + p * c_n;
        uint8_t *yp = y + p * c_n;
        for (int c = 0; c < c8; c += 8) {
            __m512i xv = _mm512_sub_epi64(_mm512_cvtepu8_epi64(
                _mm_loadl_epi64((const __m128i *)(xp + c))), k128);
            __m512i fv = _mm512_sub_epi64(_mm512_cvtepu8_epi64(
                _mm_loadl_epi64((const __m128i *)(fp + c))), k128);
            __m512i v = _mm512_add_epi64(
                _mm512_add_epi64(_mm512_mul_epi32(xv, _mm512_loadu_si512(op->mx + c)),
                                 _mm512_mul_epi32(fv, _mm512_loadu_si512(op->mb + c))),
                _mm512_loadu_si512(op->rnd + c));
            v = _mm512_srav_epi64(v, _mm512_loadu_si512(op->shift + c));
            v = _mm512_add_epi64(_mm512_min_epi64(_mm512_max_epi64(v, lo), hi), k128);
            _mm_storel_epi64((__m128i *)(yp + c), _mm512_cvtepi64_epi8(v));
        }
        if (c8 < c_n) res_px_c(op, x, f, y, p, p + 1, c8);
    }
}

#undef BGX_DOT
#undef BGX_DOTW
#undef BGX_STEPS
#undef BGX_W
#undef BGX_WBLK
#undef BGX_EACH_ROW
