/* 256-bit x86 kernels, included by bg_native.c twice:
 *   BG_WIDE 0: AVX-VNNI (the VEX-encoded VPDPBUSD of Alder Lake and Zen 4 client CPUs),
 *              quads of K against [kpad/4][16][4] int8 weights;
 *   BG_WIDE 1: AVX2, pairs of K: zero-extended int16 activations times int16 weights
 *              ([kpad/2][16][2]) with VPMADDWD, accumulated with VPADDD. Exact: a pair is at
 *              most 2 * 255 * 128 < 2^31 (VPMADDUBSW's saturating int16 sums are not used).
 * The same packed weights as the 512-bit kernels: 64 bytes per step and 16 outputs, here
 * two registers of 8 outputs each. 16 registers: at most 4 rows per call. */

typedef struct { __m256i me[2], mo[2], re[2], ro[2], se[2], so[2]; int rq32, rqu, lo, hi; }
    BGY(rqv);

BG_TGT static inline BGY(rqv) BGY(rq_load)(const bg_op *op, long c0) {
    BGY(rqv) q;
    const int64_t *rnd = op->rqu ? op->rnd2u : op->rnd2;
    for (int h = 0; h < 2; h++) {  /* half h: channels c0 + 8h .. c0 + 8h + 7 */
        q.me[h] = _mm256_loadu_si256((const __m256i *)(op->mult2 + c0 + 4 * h));
        q.mo[h] = _mm256_loadu_si256((const __m256i *)(op->mult2 + c0 + 8 + 4 * h));
        q.re[h] = _mm256_loadu_si256((const __m256i *)(rnd + c0 + 4 * h));
        q.ro[h] = _mm256_loadu_si256((const __m256i *)(rnd + c0 + 8 + 4 * h));
        q.se[h] = _mm256_loadu_si256((const __m256i *)(op->shift2 + c0 + 4 * h));
        q.so[h] = _mm256_loadu_si256((const __m256i *)(op->shift2 + c0 + 8 + 4 * h));
    }
    q.rq32 = op->rq32;
    q.rqu = op->rqu;
    q.lo = op->lo;
    q.hi = op->hi;
    return q;
}

/* floor(v / 2^s) per int64 lane (AVX2 has no VPSRAVQ): x ^ m >> s ^ m with m the sign */
BG_TGT static inline __m256i BGY(srav64)(__m256i v, __m256i s) {
    __m256i m = _mm256_cmpgt_epi64(_mm256_setzero_si256(), v);
    return _mm256_xor_si256(_mm256_srlv_epi64(_mm256_xor_si256(v, m), s), m);
}

BG_TGT static inline __m256i BGY(clamp64)(__m256i v, __m256i lo, __m256i hi) {
    v = _mm256_blendv_epi8(v, lo, _mm256_cmpgt_epi64(lo, v));
    return _mm256_blendv_epi8(v, hi, _mm256_cmpgt_epi64(v, hi));
}

/* 8 int32 accumulators (half h of a chunk) -> 8 int32 lanes holding the biased bytes q + 128;
 * the arithmetic of rq16 in the 512-bit kernels, 4 int64 lanes at a time */
BG_TGT static inline __m256i BGY(rq8)(__m256i acc, const BGY(rqv) *q, int h) {
    __m256i e = _mm256_add_epi64(_mm256_mul_epi32(acc, q->me[h]), q->re[h]);
    __m256i o = _mm256_add_epi64(_mm256_mul_epi32(_mm256_srli_epi64(acc, 32), q->mo[h]),
                                 q->ro[h]);
    if (q->rqu) {  /* the sums are >= 0 and their shifts q + 2^30 (+ 128) < 2^31: the logical
                    * shift is the floor, one instruction where srav64 takes four */
        __m256i v = _mm256_blend_epi32(_mm256_srlv_epi64(e, q->se[h]),
                                       _mm256_slli_epi64(_mm256_srlv_epi64(o, q->so[h]), 32),
                                       0xAA);
        v = _mm256_sub_epi32(v, _mm256_set1_epi32(1 << 30));
        int bias = q->rq32 ? 128 : 0;  /* rq32: v is q + 128 already */
        v = _mm256_max_epi32(v, _mm256_set1_epi32(q->lo + bias));
        v = _mm256_min_epi32(v, _mm256_set1_epi32(q->hi + bias));
        return q->rq32 ? v : _mm256_add_epi32(v, _mm256_set1_epi32(128));
    }
    e = BGY(srav64)(e, q->se[h]);
    o = BGY(srav64)(o, q->so[h]);
    if (q->rq32) {
        __m256i v = _mm256_blend_epi32(e, _mm256_slli_epi64(o, 32), 0xAA);
        v = _mm256_max_epi32(v, _mm256_set1_epi32(q->lo + 128));
        return _mm256_min_epi32(v, _mm256_set1_epi32(q->hi + 128));
    }
    __m256i lo = _mm256_set1_epi64x(q->lo), hi = _mm256_set1_epi64x(q->hi);
    e = BGY(clamp64)(e, lo, hi);
    o = BGY(clamp64)(o, lo, hi);
    __m256i v = _mm256_blend_epi32(e, _mm256_slli_epi64(o, 32), 0xAA);
    return _mm256_add_epi32(v, _mm256_set1_epi32(128));
}

/* two halves of 8 values in 0..255 -> 16 bytes */
BG_TGT static inline __m128i BGY(pack16)(__m256i a, __m256i b) {
    __m128i lo = _mm_packs_epi32(_mm256_castsi256_si128(a), _mm256_extracti128_si256(a, 1));
    __m128i hi = _mm_packs_epi32(_mm256_castsi256_si128(b), _mm256_extracti128_si256(b, 1));
    return _mm_packus_epi16(lo, hi);
}

BG_TGT static inline void BGY(store16)(uint8_t *dst, __m128i v, int n) {
    if (n >= 16) {
        _mm_storeu_si128((__m128i *)dst, v);
        return;
    }
    uint8_t tmp[16];
    _mm_storeu_si128((__m128i *)tmp, v);
    memcpy(dst, tmp, n);
}

/* MODE 1 (AVX2 only): the input is >= 0, VPMADDUBSW cannot saturate (bg_x512.inc) */
#define BGY_UBS(acc, x, w) _mm256_add_epi32((acc), _mm256_madd_epi16( \
    _mm256_maddubs_epi16((x), (w)), _mm256_set1_epi16(1)))
#if BG_WIDE
#define BGY_DOT(acc, x, w) _mm256_add_epi32((acc), _mm256_madd_epi16((x), (w)))
#define BGY_DOTW(acc, x, w) _mm256_add_epi32((acc), _mm256_madd_epi16((x), (w)))
#define BGY_STEPS(op) ((op)->kpad / 2)
#define BGY_W(op) ((const char *)(op)->wp16)
#define BGY_WBLK(op) ((long)(op)->kpad * 32)
#else
#define BGY_DOT(acc, x, w) _mm256_dpbusd_avx_epi32((acc), (x), (w))
#define BGY_DOTW(acc, x, w) _mm256_dpwssd_avx_epi32((acc), (x), (w))
#define BGY_STEPS(op) ((op)->kpad / 4)
#define BGY_W(op) ((const char *)(op)->wp)
#define BGY_WBLK(op) ((long)(op)->kpad * 16)
#endif

/* R (<= 4) rows x 16 outputs of N-block nb */
BG_TGT static inline __attribute__((always_inline)) void BGY(gemm_block)(
        const bg_op *op, int g, int nb, const char *x, long ldx, const int R, uint8_t *y,
        long ldy, int32_t *y32, const int MODE) {
    const char *wb = (MODE ? (const char *)op->wp : BGY_W(op)) +
                     ((long)g * op->nblk + nb) * (MODE ? (long)op->kpad * 16 : BGY_WBLK(op));
    int kq = MODE ? op->kpad / 4 : BGY_STEPS(op), c0 = g * op->nc + nb * 16;
    int nlane = op->nc - nb * 16;
    /* bias is padded by 16 zeros: a partial block reads zeros past its last channel */
    const int32_t *bias = MODE ? op->bias_v : op->bias;
    __m256i b0 = _mm256_loadu_si256((const __m256i *)(bias + c0));
    __m256i b1 = _mm256_loadu_si256((const __m256i *)(bias + c0 + 8));
    /* named accumulators, not arrays: with arrays gcc 12 renamed each one through a move per
     * step of the k loop and kept a copy on the stack (~30 % more instructions there) */
    __m256i a00 = b0, a01 = b1, a10 = b0, a11 = b1, a20 = b0, a21 = b1, a30 = b0, a31 = b1;
#define BGY_ROW(i, acc0, acc1)                                                   \
    do {                                                                        \
        int32_t xv;                                                             \
        memcpy(&xv, x + (i) * ldx + 4 * k, 4);                                   \
        __m256i xb = _mm256_set1_epi32(xv);                                     \
        acc0 = MODE ? BGY_UBS(acc0, xb, w0) : BGY_DOT(acc0, xb, w0);            \
        acc1 = MODE ? BGY_UBS(acc1, xb, w1) : BGY_DOT(acc1, xb, w1);            \
    } while (0)
    for (int k = 0; k < kq; k++) {
        __m256i w0 = _mm256_loadu_si256((const __m256i *)(wb + k * 64));
        __m256i w1 = _mm256_loadu_si256((const __m256i *)(wb + k * 64 + 32));
        BGY_ROW(0, a00, a01);
        if (R > 1) BGY_ROW(1, a10, a11);
        if (R > 2) BGY_ROW(2, a20, a21);
        if (R > 3) BGY_ROW(3, a30, a31);
    }
#undef BGY_ROW
    __m256i a0[4] = {a00, a10, a20, a30}, a1[4] = {a01, a11, a21, a31};
    if (op->out32) {
        for (int i = 0; i < R; i++) {
            int32_t tmp[16];
            _mm256_storeu_si256((__m256i *)tmp, a0[i]);
            _mm256_storeu_si256((__m256i *)(tmp + 8), a1[i]);
            memcpy(y32 + (long)i * op->cout + c0, tmp, 4 * (nlane >= 16 ? 16 : nlane));
        }
        return;
    }
    BGY(rqv) q = BGY(rq_load)(op, ((long)g * op->nblk + nb) * 16);
    for (int i = 0; i < R; i++)
        BGY(store16)(y + i * ldy + nb * 16,
                     BGY(pack16)(BGY(rq8)(a0[i], &q, 0), BGY(rq8)(a1[i], &q, 1)), nlane);
}

BG_TGT static void BGY(gemm_rows)(const bg_op *op, int g, const uint8_t *x8, long ldx8,
                                  int rows, uint8_t *y, long ldy, int32_t *y32,
                                  int16_t *x16) {
    (void)x16;  /* used by the BG_WIDE copies only */
    const char *x = (const char *)x8;
    long ldx = ldx8;
    int mode = 0;
#if BG_WIDE
    if (op->nonneg) {  /* v = u - 128 (0..127) for VPMADDUBSW; reads up to 28 bytes of slack */
        uint8_t *xv = (uint8_t *)x16;
        for (int i = 0; i < rows; i++) {
            const uint8_t *src = x8 + i * ldx8;
            uint8_t *dst = xv + (long)i * op->kpad;
            for (int k = 0; k < op->kpad; k += 32)
                _mm256_storeu_si256((__m256i *)(dst + k), _mm256_xor_si256(
                    _mm256_loadu_si256((const __m256i *)(src + k)),
                    _mm256_set1_epi8((char)0x80)));
        }
        x = (const char *)xv;
        ldx = op->kpad;
        mode = 1;
    } else {
        for (int i = 0; i < rows; i++) {  /* reads up to 12 bytes past kpad: the slack */
            const uint8_t *src = x8 + i * ldx8;
            int16_t *dst = x16 + (long)i * op->kpad;
            for (int k = 0; k < op->kpad; k += 16)
                _mm256_storeu_si256((__m256i *)(dst + k), _mm256_cvtepu8_epi16(
                    _mm_loadu_si128((const __m128i *)(src + k))));
        }
        x = (const char *)x16;
        ldx = (long)op->kpad * 2;
    }
#endif
    for (int r0 = 0; r0 < rows; r0 += 4) {
        int n = rows - r0 < 4 ? rows - r0 : 4;
        const char *xr = x + r0 * ldx;
        uint8_t *yr = y ? y + r0 * ldy : NULL;
        int32_t *yr32 = y32 ? y32 + (long)r0 * op->cout : NULL;
        for (int nb = 0; nb < op->nblk; nb++) {
#define BG_CALL(R, M) BGY(gemm_block)(op, g, nb, xr, ldx, R, yr, ldy, yr32, M)
            if (mode) {
                switch (n) {
                case 4: BG_CALL(4, 1); break; case 3: BG_CALL(3, 1); break;
                case 2: BG_CALL(2, 1); break; default: BG_CALL(1, 1); break;
                }
            } else {
                switch (n) {
                case 4: BG_CALL(4, 0); break; case 3: BG_CALL(3, 0); break;
                case 2: BG_CALL(2, 0); break; default: BG_CALL(1, 0); break;
                }
            }
#undef BG_CALL
        }
    }
}

/* a tap's 8 biased bytes as int32 lanes (u in the low int16), times int32 weights whose low
 * int16 is the weight: exact, as in the 512-bit kernels. Reads past the channel end land
 * in the buffers' slack and in lanes that are never stored. */
BG_TGT static inline __m256i BGY(dw_tap)(__m256i acc, const uint8_t *p, __m256i w) {
    return BGY_DOTW(acc, _mm256_cvtepu8_epi32(_mm_loadl_epi64((const __m128i *)p)), w);
}

#if BG_WIDE
/* Depthwise 3 x 3 after a ReLU (op->nonneg: v = u - 128 is 0..127, so VPMADDUBSW's pairs of
 * taps cannot saturate, spec section 9), 32 channels at a time: bg_x512.inc's dw_row_ubs at
 * 256 bits, four taps per VPMADDUBSW + VPMADDWD + VPADDD where the widening form below needs
 * four of each. The 512-bit interleaved weights (wd4) serve as they are: within a 128-bit
 * block VPUNPCK* interleave alike at either width, so bytes 32h..32h+31 of each of a 64-channel
 * chunk's vectors are the 256-bit order of its channels 32h..32h+31 (lane k of vector i:
 * channel 16 (k / 4) + 4 i + k % 4), and where C leaves 32 after whole chunks, that chunk's
 * first half holds them. */
BG_TGT static inline void BGY(dw4_group)(__m256i acc[4], const uint8_t *const *p, int n,
                                         long c0, const int8_t *w) {
    const __m256i flip = _mm256_set1_epi8((char)0x80), ones = _mm256_set1_epi16(1);
    __m256i t[4];
    for (int i = 0; i < 4; i++)
        t[i] = i < n ? _mm256_xor_si256(_mm256_loadu_si256((const __m256i *)(p[i] + c0)), flip)
                     : _mm256_setzero_si256();
    __m256i abl = _mm256_unpacklo_epi8(t[0], t[1]), abh = _mm256_unpackhi_epi8(t[0], t[1]);
    __m256i cdl = _mm256_unpacklo_epi8(t[2], t[3]), cdh = _mm256_unpackhi_epi8(t[2], t[3]);
    __m256i v[4] = {_mm256_unpacklo_epi16(abl, cdl), _mm256_unpackhi_epi16(abl, cdl),
                    _mm256_unpacklo_epi16(abh, cdh), _mm256_unpackhi_epi16(abh, cdh)};
    for (int i = 0; i < 4; i++)
        acc[i] = _mm256_add_epi32(acc[i], _mm256_madd_epi16(_mm256_maddubs_epi16(
            v[i], _mm256_loadu_si256((const __m256i *)(w + 64 * i))), ones));
}

/* channels 0 .. c_end - 1 (a multiple of 32) of output row oi */
BG_TGT static void BGY(dw_row_ubs)(const bg_op *op, const uint8_t *x, int b, int oi,
                                   uint8_t *y, long c_end) {
    long c_n = op->cout;
    uint8_t *yo = y + ((long)b * op->ho + oi) * op->wo * c_n;
    const uint8_t *tap[9];
    int i0 = oi * op->stride - op->pad, rows_in = i0 >= 0 && i0 + 2 < op->h;
    const uint8_t *r0 = x + ((long)b * op->h + (rows_in ? i0 : 0)) * op->w * c_n;
    for (int oj = 0; oj < op->wo; oj++) {
        taps9(op, x, b, oi, oj, r0, rows_in, tap);
        for (long c0 = 0; c0 < c_end; c0 += 32) {
            const int8_t *w = op->wd4 + (c0 / 64) * 3 * 256 + c0 % 64;
            __m256i acc[4] = {_mm256_setzero_si256(), _mm256_setzero_si256(),
                              _mm256_setzero_si256(), _mm256_setzero_si256()};
            BGY(dw4_group)(acc, tap, 4, c0, w);
            BGY(dw4_group)(acc, tap + 4, 4, c0, w + 256);
            BGY(dw4_group)(acc, tap + 8, 1, c0, w + 512);
            /* lanes back in channel order: acc[i]'s block h holds channels 16 h + 4 i .. + 3 */
            __m256i o[4] = {_mm256_permute2x128_si256(acc[0], acc[1], 0x20),
                            _mm256_permute2x128_si256(acc[2], acc[3], 0x20),
                            _mm256_permute2x128_si256(acc[0], acc[1], 0x31),
                            _mm256_permute2x128_si256(acc[2], acc[3], 0x31)};
            for (int s = 0; s < 2; s++) {
                long c = c0 + 16 * s;
                BGY(rqv) q = BGY(rq_load)(op, c);
                __m256i e = _mm256_add_epi32(o[2 * s], _mm256_loadu_si256(
                                (const __m256i *)(op->bias_v + c)));
                __m256i f = _mm256_add_epi32(o[2 * s + 1], _mm256_loadu_si256(
                                (const __m256i *)(op->bias_v + c + 8)));
                _mm_storeu_si128((__m128i *)(yo + oj * c_n + c),
                                 BGY(pack16)(BGY(rq8)(e, &q, 0), BGY(rq8)(f, &q, 1)));
            }
        }
    }
}
#endif

BG_TGT static void BGY(dw_row)(const bg_op *op, const uint8_t *x, int b, int oi, uint8_t *y) {
    long c_n = op->cout, c_start = 0;
#if BG_WIDE
    if (op->nonneg && op->wd4 && op->kh * op->kw == 9) {  /* whole 32s four taps a step */
        c_start = c_n & ~31L;
        if (c_start) BGY(dw_row_ubs)(op, x, b, oi, y, c_start);
        if (c_start == c_n) return;
    }
#endif
    int taps = op->kh * op->kw;
    uint8_t *yo = y + ((long)b * op->ho + oi) * op->wo * c_n;
    const uint8_t *tap[32][64];
    for (int js = 0; js < op->wo; js += 32) {  /* tap pointers for 32 pixels at a time */
        int nj = op->wo - js < 32 ? op->wo - js : 32;
        for (int j = 0; j < nj; j++) dw_taps(op, x, b, oi, js + j, tap[j]);
        for (long c0 = c_start; c0 < c_n; c0 += 16) {
            __m256i b0 = _mm256_loadu_si256((const __m256i *)(op->bias + c0));
            __m256i b1 = _mm256_loadu_si256((const __m256i *)(op->bias + c0 + 8));
            BGY(rqv) q = BGY(rq_load)(op, c0);
            for (int j = 0; j < nj; j++) {
                __m256i a0 = b0, a1 = b1;
                for (int t = 0; t < taps; t++) {
                    const int32_t *wt = op->wd + t * c_n + c0;
                    a0 = BGY(dw_tap)(a0, tap[j][t] + c0,
                                     _mm256_loadu_si256((const __m256i *)wt));
                    a1 = BGY(dw_tap)(a1, tap[j][t] + c0 + 8,
                                     _mm256_loadu_si256((const __m256i *)(wt + 8)));
                }
                BGY(store16)(yo + (js + j) * c_n + c0,
                             BGY(pack16)(BGY(rq8)(a0, &q, 0), BGY(rq8)(a1, &q, 1)),
                             (int)(c_n - c0));
            }
        }
    }
}

#undef BGY_DOT
#undef BGY_DOTW
#undef BGY_STEPS
#undef BGY_W
#undef BGY_WBLK

/* Residual add (section 5) 4 channels a step, the 512-bit kernels' arithmetic in 4 int64
 * lanes (srav64 above for the arithmetic shift); the pixel's last channels in scalar code */
BG_TGT static void BGY(res_rows)(const bg_op *op, const uint8_t *x, const uint8_t *f,
                                 uint8_t *y, long p0, long p1) {
    int c_n = op->cout, c4 = c_n & ~3;
    const __m256i k128 = _mm256_set1_epi64x(128), lo = _mm256_set1_epi64x(-128),
                  hi = _mm256_set1_epi64x(127), low32 = _mm256_setr_epi32(0, 2, 4, 6, 0, 0, 0, 0);
    for (long p = p0; p < p1; p++) {
        const uint8_t *xp = x + p * c_n, *fp = f + p * c_n;
        uint8_t *yp = y + p * c_n;
        for (int c = 0; c < c4; c += 4) {
            int32_t xw, fw;
            memcpy(&xw, xp + c, 4);
            memcpy(&fw, fp + c, 4);
            __m256i xv = _mm256_sub_epi64(_mm256_cvtepu8_epi64(_mm_cvtsi32_si128(xw)), k128);
            __m256i fv = _mm256_sub_epi64(_mm256_cvtepu8_epi64(_mm_cvtsi32_si128(fw)), k128);
            __m256i v = _mm256_add_epi64(
                _mm256_add_epi64(
                    _mm256_mul_epi32(xv, _mm256_loadu_si256((const __m256i *)(op->mx + c))),
                    _mm256_mul_epi32(fv, _mm256_loadu_si256((const __m256i *)(op->mb + c)))),
                _mm256_loadu_si256((const __m256i *)(op->rnd + c)));
            v = BGY(srav64)(v, _mm256_loadu_si256((const __m256i *)(op->shift + c)));
            v = _mm256_add_epi64(BGY(clamp64)(v, lo, hi), k128);  /* 0..255 per lane */
            __m128i w = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(v, low32));
            w = _mm_packus_epi16(_mm_packus_epi32(w, w), w);
            int32_t out = _mm_cvtsi128_si32(w);
            memcpy(yp + c, &out, 4);
        }
        if (c4 < c_n) res_px_c(op, x, f, y, p, p + 1, c4);
    }
}
