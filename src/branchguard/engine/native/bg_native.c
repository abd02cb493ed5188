/* branchguard "native" backend: a whole stage in one call, NHWC, bit for bit the spec.
 *
 * docs/integer-spec.md sections 1-7 define the arithmetic; section 9.4 proves the two
 * rewritings this file uses:
 *   - activations are kept biased, u = v + 128 (uint8), so that a convolution is the
 *     unsigned x signed dot product sum(w * u) that AVX512-VNNI's VPDPBUSD computes, and
 *     sum(w * v) = sum(w * u) - 128 * sum(w): the second term is folded into the bias
 *     (the caller packs it; padding taps then hold u = 128, i.e. v = 0);
 *   - int32 accumulation wraps (two's complement, VPDPBUSD and the portable path alike, the
 *     latter through uint32); the true sum + bias is below 2^31 (section 4), so the
 *     wrapped result equals it whatever the order and the intermediate overflows.
 * Requantization is the reference's int64 arithmetic, ((acc) * M + 2^(S-1)) >> S with an
 * arithmetic (flooring) shift, clamped; no floating point anywhere.
 *
 * Two code paths: AVX512 (F, BW, DQ, VL, VNNI), chosen at run time where the CPU has it,
 * and portable C99 for any other CPU; both give the same bits (tests force each). Threads:
 * OpenMP, exactly the count the caller passes; 1 means no parallel region at all.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#if defined(__x86_64__)
#include <immintrin.h>
#define BG_X86 1
#endif

enum { OP_GEMM = 1, OP_DEPTHWISE = 2, OP_RESIDUAL = 3, OP_MAXPOOL = 4, OP_GAP = 5,
       OP_FLATTEN = 6 };

#define RB 8      /* rows (output pixels) per micro-kernel call */
#define KMAX 8192 /* largest padded K a GEMM op may have (im2col scratch on the stack) */

typedef struct {
    int32_t kind, src, dst, aux;      /* buffer indices; aux: the residual's input x */
    int32_t h, w, cin, ho, wo, cout;  /* per-sample shapes, NHWC */
    int32_t kh, kw, stride, pad, groups;
    int32_t kc, kpad, nc, nblk;       /* GEMM per group: K, K padded to 4, N, N/16 rounded up */
    int32_t lo, hi, out32;            /* clamp; out32: the final linear layer, int32 out */
    int32_t kw4;                      /* > 0: one input channel, K laid out (kh, kw4) with kw
                                       * padded to kw4 (a multiple of 4) by zero weights */
    int32_t rq32;                     /* 1: rnd2 holds 2^(S-1) + 128 * 2^S and q + 128 fits
                                       * int32 for every reachable acc (rq16v) */
    const int8_t *wp;                 /* GEMM: [g][nblk][kpad/4][16][4] */
    const int32_t *wd;                /* depthwise: [kh*kw][C] int32 weights */
    const int32_t *bias;              /* (cout): GEMM bias - 128*sum(w); depthwise plain */
    const int64_t *mult, *rnd, *shift;/* (cout) each, padded to a multiple of 16 */
    const int64_t *mult2, *rnd2, *shift2; /* the same, even/odd order per 16 (rqv) */
    const int64_t *mx, *mb;           /* residual */
} bg_op;

static int use_simd = 0;
/* 1 while the threads of a parallel region share each op (run_ops with par = 1): share()
 * gives each its part of a loop and run_ops puts a barrier after every op */
static _Thread_local int par_mode = 0;

static void share(long n, long *start, long *end) {
#ifdef _OPENMP
    if (par_mode) {
        int t = omp_get_thread_num(), nt = omp_get_num_threads();
        *start = n * t / nt;
        *end = n * (t + 1) / nt;
        return;
    }
#endif
    *start = 0;
    *end = n;
}

/* ---------------------------------------------------------------- portable path -------- */

static inline int64_t asr64(int64_t v, int64_t s) {  /* floor(v / 2^s) */
    return v >= 0 ? (v >> s) : ~((~v) >> s);
}

static inline uint8_t rq_u8(int32_t acc, int64_t m, int64_t r, int64_t s, int lo, int hi) {
    int64_t q = asr64((int64_t)acc * m + r, s);
    q = q < lo ? lo : (q > hi ? hi : q);
    return (uint8_t)(q + 128);
}

/* rows x (16*nblk) of one group: x rows of kpad biased bytes at stride ldx */
static void gemm_rows_c(const bg_op *op, int g, const uint8_t *x, long ldx, int rows,
                        uint8_t *y, long ldy, int32_t *y32) {
    const int8_t *wg = op->wp + (long)g * op->nblk * op->kpad * 16;
    for (int r = 0; r < rows; r++) {
        const uint8_t *xr = x + r * ldx;
        for (int n = 0; n < op->nc; n++) {
            int nb = n / 16, lane = n % 16, c = g * op->nc + n;
            const int8_t *wb = wg + (long)nb * op->kpad * 16;
            uint32_t acc = (uint32_t)op->bias[c];
            for (int k = 0; k < op->kpad; k++)
                acc += (uint32_t)((int32_t)xr[k] * (int32_t)wb[(k / 4) * 64 + lane * 4 + k % 4]);
            if (op->out32)
                y32[r * op->cout + c] = (int32_t)acc;
            else
                y[r * ldy + n] = rq_u8((int32_t)acc, op->mult[c], op->rnd[c], op->shift[c],
                                       op->lo, op->hi);
        }
    }
}

/* ---------------------------------------------------------------- AVX512 path ---------- */
#ifdef BG_X86
#define SIMD __attribute__((target("avx512f,avx512bw,avx512dq,avx512vl,avx512vnni")))

/* Requantization constants of channels c0..c0+15 in registers: (M, 2^(S-1), S) of the even
 * channels c0, c0+2, ... in one vector and of the odd ones in another, each as int64 lanes
 * (the "2" arrays hold them in that order, 16 to a chunk). */
typedef struct { __m512i me, mo, re, ro, se, so, lo, hi; int rq32; } rqv;

SIMD static inline rqv rq_load(const bg_op *op, long c0) {
    rqv q;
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
SIMD static inline __m128i rq16v(__m512i acc, const rqv *q) {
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

/* rows (<= RB) x 16 outputs of N-block nb: R is a constant in every call below, so the
 * loops unroll and the accumulators stay in registers */
SIMD static inline __attribute__((always_inline)) void gemm_block(
        const bg_op *op, int g, int nb, const uint8_t *x, long ldx, const int R, uint8_t *y,
        long ldy, int32_t *y32) {
    const int8_t *wb = op->wp + ((long)g * op->nblk + nb) * op->kpad * 16;
    int kq = op->kpad / 4, c0 = g * op->nc + nb * 16, nlane = op->nc - nb * 16;
    __mmask16 mask = nlane >= 16 ? 0xFFFF : (__mmask16)((1u << nlane) - 1);
    __m512i b = _mm512_maskz_loadu_epi32(mask, op->bias + c0);
    __m512i acc[RB];
    for (int i = 0; i < R; i++) acc[i] = b;
    for (int k = 0; k < kq; k++) {
        __m512i wv = _mm512_loadu_si512(wb + k * 64);
        for (int i = 0; i < R; i++) {
            int32_t xv;
            memcpy(&xv, x + i * ldx + 4 * k, 4);
            acc[i] = _mm512_dpbusd_epi32(acc[i], _mm512_set1_epi32(xv), wv);
        }
    }
    if (op->out32) {
        for (int i = 0; i < R; i++)
            _mm512_mask_storeu_epi32(y32 + (long)i * op->cout + c0, mask, acc[i]);
        return;
    }
    rqv q = rq_load(op, ((long)g * op->nblk + nb) * 16);
    for (int i = 0; i < R; i++)
        _mm_mask_storeu_epi8(y + i * ldy + nb * 16, mask, rq16v(acc[i], &q));
}

/* two N-blocks (nb, nb + 1, both full) at once: each broadcast row word feeds two dot
 * products */
SIMD static inline __attribute__((always_inline)) void gemm_block2(
        const bg_op *op, int g, int nb, const uint8_t *x, long ldx, const int R, uint8_t *y,
        long ldy) {
    const int8_t *wb = op->wp + ((long)g * op->nblk + nb) * op->kpad * 16;
    const int8_t *wb2 = wb + (long)op->kpad * 16;
    int kq = op->kpad / 4, c0 = g * op->nc + nb * 16;
    __m512i b0 = _mm512_loadu_si512(op->bias + c0), b1 = _mm512_loadu_si512(op->bias + c0 + 16);
    __m512i acc0[RB], acc1[RB];
    for (int i = 0; i < R; i++) {
        acc0[i] = b0;
        acc1[i] = b1;
    }
    for (int k = 0; k < kq; k++) {
        __m512i w0 = _mm512_loadu_si512(wb + k * 64), w1 = _mm512_loadu_si512(wb2 + k * 64);
        for (int i = 0; i < R; i++) {
            int32_t xv;
            memcpy(&xv, x + i * ldx + 4 * k, 4);
            __m512i xb = _mm512_set1_epi32(xv);
            acc0[i] = _mm512_dpbusd_epi32(acc0[i], xb, w0);
            acc1[i] = _mm512_dpbusd_epi32(acc1[i], xb, w1);
        }
    }
    rqv q0 = rq_load(op, ((long)g * op->nblk + nb) * 16);
    rqv q1 = rq_load(op, ((long)g * op->nblk + nb + 1) * 16);
    for (int i = 0; i < R; i++) {
        _mm_storeu_si128((__m128i *)(y + i * ldy + nb * 16), rq16v(acc0[i], &q0));
        _mm_storeu_si128((__m128i *)(y + i * ldy + nb * 16 + 16), rq16v(acc1[i], &q1));
    }
}

#define BG_ROWS_SWITCH(CALL) \
    switch (rows) { \
    case 8: CALL(8); break; case 7: CALL(7); break; case 6: CALL(6); break; \
    case 5: CALL(5); break; case 4: CALL(4); break; case 3: CALL(3); break; \
    case 2: CALL(2); break; default: CALL(1); break; }

SIMD static void gemm_rows_simd(const bg_op *op, int g, const uint8_t *x, long ldx,
                                int rows, uint8_t *y, long ldy, int32_t *y32) {
    int nb = 0;
    if (!op->out32) {  /* pairs of full N-blocks */
#define BG_CALL2(R) gemm_block2(op, g, nb, x, ldx, R, y, ldy)
        for (; nb + 1 < op->nblk && (nb + 2) * 16 <= op->nc; nb += 2) BG_ROWS_SWITCH(BG_CALL2)
#undef BG_CALL2
    }
#define BG_CALL1(R) gemm_block(op, g, nb, x, ldx, R, y, ldy, y32)
    for (; nb < op->nblk; nb++) BG_ROWS_SWITCH(BG_CALL1)
#undef BG_CALL1
}
#endif

static void gemm_rows(const bg_op *op, int g, const uint8_t *x, long ldx, int rows,
                      uint8_t *y, long ldy, int32_t *y32) {
#ifdef BG_X86
    if (use_simd) {
        gemm_rows_simd(op, g, x, ldx, rows, y, ldy, y32);
        return;
    }
#endif
    gemm_rows_c(op, g, x, ldx, rows, y, ldy, y32);
}

/* ---------------------------------------------------------------- ops ------------------ */

/* a convolution that is a matrix product (pointwise, grouped, k x k through im2col) or the
 * linear layer (h = w = 1, cin = features) */
static void op_gemm(const bg_op *op, int batch, const uint8_t *x, uint8_t *y, int32_t *y32) {
    long pix = (long)op->ho * op->wo, rows = batch * pix;
    long nblocks = (rows + RB - 1) / RB;
    int direct = op->kh == 1 && op->kw == 1 && op->stride == 1 && op->pad == 0;
    int cg = op->cin / op->groups;
    for (int g = 0; g < op->groups; g++) {
long blk0, blk1;
        share(nblocks, &blk0, &blk1);
        for (long blk = blk0; blk < blk1; blk++) {
            long r0 = blk * RB;
            int n = rows - r0 < RB ? (int)(rows - r0) : RB;
            uint8_t *yo = y ? y + r0 * op->cout + (long)g * op->nc : NULL;
            int32_t *yo32 = y32 ? y32 + r0 * op->cout : NULL;
            if (direct) {
                gemm_rows(op, g, x + r0 * op->cin + (long)g * cg, op->cin, n, yo, op->cout, yo32);
                continue;
            }
            uint8_t col[RB * KMAX];
            long b = r0 / pix, p0 = r0 % pix;
            int oi = (int)(p0 / op->wo), oj = (int)(p0 % op->wo) - 1;
            for (int i = 0; i < n; i++) {  /* im2col, (i, j, c) order; padding is v = 0 */
                if (++oj == op->wo) {
                    oj = 0;
                    if (++oi == op->ho) { oi = 0; b++; }
                }
                uint8_t *cr = col + (long)i * op->kpad;
                int k = 0;
                int ii0 = oi * op->stride - op->pad, jj0 = oj * op->stride - op->pad;
                if (op->kw4) {  /* one input channel: each window row is a word or two */
                    int inside = ii0 >= 0 && ii0 + op->kh <= op->h && jj0 >= 0 &&
                                 jj0 + op->kw <= op->w;
                    for (int di = 0; di < op->kh; di++, k += op->kw4) {
                        int ii = ii0 + di;
                        const uint8_t *src = x + (b * op->h + ii) * op->w + jj0;
                        if (inside) {  /* bytes past kw meet zero weights (and the slack) */
                            for (int q = 0; q < op->kw4; q += 4) {
                                uint32_t v;
                                memcpy(&v, src + q, 4);
                                memcpy(cr + k + q, &v, 4);
                            }
                            continue;
                        }
                        for (int dj = 0; dj < op->kw4; dj++) {
                            int jj = jj0 + dj;
                            cr[k + dj] = (dj < op->kw && ii >= 0 && ii < op->h && jj >= 0 &&
                                          jj < op->w) ? src[dj] : 128;
                        }
                    }
                    for (; k < op->kpad; k++) cr[k] = 128;
                    continue;
                }
                if (op->groups == 1 && ii0 >= 0 && ii0 + op->kh <= op->h && jj0 >= 0 &&
                    jj0 + op->kw <= op->w) {
                    /* inside the image, one group: each window row is kw * cin bytes in a
                     * row of NHWC memory */
                    int n_row = op->kw * op->cin;
                    for (int di = 0; di < op->kh; di++, k += n_row) {
                        const uint8_t *src = x + ((b * op->h + ii0 + di) * op->w + jj0)
                                                 * op->cin;
                        if (n_row >= 32)
                            memcpy(cr + k, src, n_row);
                        else
                            for (int c = 0; c < n_row; c++) cr[k + c] = src[c];
                    }
                    for (; k < op->kpad; k++) cr[k] = 128;
                    continue;
                }
                for (int di = 0; di < op->kh; di++) {
                    int ii = ii0 + di;
                    for (int dj = 0; dj < op->kw; dj++, k += cg) {
                        int jj = jj0 + dj;
                        if (ii < 0 || ii >= op->h || jj < 0 || jj >= op->w) {
                            for (int c = 0; c < cg; c++) cr[k + c] = 128;
                            continue;
                        }
                        const uint8_t *src = x + ((b * op->h + ii) * op->w + jj) * op->cin
                                             + (long)g * cg;
                        if (cg >= 32)
                            memcpy(cr + k, src, cg);
                        else
                            for (int c = 0; c < cg; c++) cr[k + c] = src[c];
                    }
                }
                for (; k < op->kpad; k++) cr[k] = 128;
            }
            gemm_rows(op, g, col, op->kpad, n, yo, op->cout, yo32);
        }
    }
}

/* Depthwise: acc = bias' + sum over all kh*kw taps of w * u, where bias' = bias - 128 * sum(w)
 * and a tap outside the image reads u = 128 (v = 0) from PAD128; VPDPWSSD multiplies the
 * 16-bit u (high half 0) by the 16-bit weight and adds, exact in int32. */
static uint8_t PAD128[16384];

static void dw_taps(const bg_op *op, const uint8_t *x, int b, int oi, int oj,
                    const uint8_t **tap) {
    int t = 0;
    long c_n = op->cout;
    for (int di = 0; di < op->kh; di++) {
        int ii = oi * op->stride + di - op->pad;
        const uint8_t *row = (ii < 0 || ii >= op->h) ? NULL
                             : x + ((long)b * op->h + ii) * op->w * c_n;
        int jj = oj * op->stride - op->pad;
        for (int dj = 0; dj < op->kw; dj++, t++, jj++)
            tap[t] = (row == NULL || jj < 0 || jj >= op->w) ? PAD128 : row + jj * c_n;
    }
}

#ifdef BG_X86
SIMD static inline __m512i dw_tap(__m512i acc, const uint8_t *p, __mmask16 mask, __m512i w) {
    return _mm512_dpwssd_epi32(acc, _mm512_cvtepu8_epi32(_mm_maskz_loadu_epi8(mask, p)), w);
}

SIMD static void dw_row_simd(const bg_op *op, const uint8_t *x, int b, int oi, uint8_t *y) {
    long c_n = op->cout;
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
        for (long c0 = 0; c0 < c_n; c0 += 16) {
            int nlane = (int)(c_n - c0);
            __mmask16 mask = nlane >= 16 ? 0xFFFF : (__mmask16)((1u << nlane) - 1);
            __m512i bias = _mm512_maskz_loadu_epi32(mask, op->bias + c0);
            rqv q = rq_load(op, c0);
            if (taps == 9) {
                __m512i w[9];
                for (int t = 0; t < 9; t++)
                    w[t] = _mm512_maskz_loadu_epi32(mask, op->wd + t * c_n + c0);
                for (int j = 0; j < nj; j++) {
                    __m512i acc = bias;
                    if (inner[j]) {
                        long o = ((js + j) * st - op->pad) * c_n + c0;
                        const uint8_t *p0 = r0 + o, *p1 = r1 + o, *p2 = r2 + o;
                        acc = dw_tap(acc, p0, mask, w[0]);
                        acc = dw_tap(acc, p0 + c_n, mask, w[1]);
                        acc = dw_tap(acc, p0 + 2 * c_n, mask, w[2]);
                        acc = dw_tap(acc, p1, mask, w[3]);
                        acc = dw_tap(acc, p1 + c_n, mask, w[4]);
                        acc = dw_tap(acc, p1 + 2 * c_n, mask, w[5]);
                        acc = dw_tap(acc, p2, mask, w[6]);
                        acc = dw_tap(acc, p2 + c_n, mask, w[7]);
                        acc = dw_tap(acc, p2 + 2 * c_n, mask, w[8]);
                    } else {
                        for (int t = 0; t < 9; t++)
                            acc = dw_tap(acc, tap[j][t] + c0, mask, w[t]);
                    }
                    _mm_mask_storeu_epi8(yo + (js + j) * c_n + c0, mask, rq16v(acc, &q));
                }
                continue;
            }
            for (int j = 0; j < nj; j++) {
                __m512i acc = bias;
                for (int t = 0; t < taps; t++)
                    acc = dw_tap(acc, tap[j][t] + c0, mask,
                                 _mm512_maskz_loadu_epi32(mask, op->wd + t * c_n + c0));
                _mm_mask_storeu_epi8(yo + (js + j) * c_n + c0, mask, rq16v(acc, &q));
            }
        }
    }
}
#endif

static void dw_row_c(const bg_op *op, const uint8_t *x, int b, int oi, uint8_t *y) {
    int c_n = op->cout, taps = op->kh * op->kw;
    const uint8_t *tap[64];
    for (int oj = 0; oj < op->wo; oj++) {
        uint8_t *yo = y + (((long)b * op->ho + oi) * op->wo + oj) * c_n;
        dw_taps(op, x, b, oi, oj, tap);
        for (int c = 0; c < c_n; c++) {
            uint32_t acc = (uint32_t)op->bias[c];
            for (int t = 0; t < taps; t++)
                acc += (uint32_t)((int32_t)tap[t][c] * op->wd[(long)t * c_n + c]);
            yo[c] = rq_u8((int32_t)acc, op->mult[c], op->rnd[c], op->shift[c], op->lo, op->hi);
        }
    }
}

static void op_depthwise(const bg_op *op, int batch, const uint8_t *x, uint8_t *y) {
    long rows = (long)batch * op->ho;
long r0, r1;
    share(rows, &r0, &r1);
    for (long r = r0; r < r1; r++) {
#ifdef BG_X86
        if (use_simd) {
            dw_row_simd(op, x, (int)(r / op->ho), (int)(r % op->ho), y);
            continue;
        }
#endif
        dw_row_c(op, x, (int)(r / op->ho), (int)(r % op->ho), y);
    }
}

/* section 5: y = clamp((x Mx + f Mb + 2^(S-1)) >> S, -128, 127), all biased bytes */
static void op_residual(const bg_op *op, int batch, const uint8_t *x, const uint8_t *f,
                        uint8_t *y) {
    long pix = (long)batch * op->h * op->w;
    int c_n = op->cout;
long p0, p1;
    share(pix, &p0, &p1);
    for (long p = p0; p < p1; p++) {
        for (int c = 0; c < c_n; c++) {
            long i = p * c_n + c;
            int64_t v = ((int64_t)x[i] - 128) * op->mx[c] + ((int64_t)f[i] - 128) * op->mb[c]
                        + op->rnd[c];
            v = asr64(v, op->shift[c]);
            v = v < -128 ? -128 : (v > 127 ? 127 : v);
            y[i] = (uint8_t)(v + 128);
        }
    }
}

static void op_maxpool(const bg_op *op, int batch, const uint8_t *x, uint8_t *y) {
    long rows = (long)batch * op->ho;
    int c_n = op->cout;
long r0, r1;
    share(rows, &r0, &r1);
    for (long r = r0; r < r1; r++) {
        long b = r / op->ho;
        int oi = (int)(r % op->ho);
        for (int oj = 0; oj < op->wo; oj++) {
            uint8_t *yo = y + ((b * op->ho + oi) * op->wo + oj) * c_n;
            for (int c = 0; c < c_n; c++) yo[c] = 0;
            for (int di = 0; di < op->kh; di++)
                for (int dj = 0; dj < op->kw; dj++) {
                    const uint8_t *xp = x + ((b * op->h + oi * op->stride + di) * op->w
                                             + oj * op->stride + dj) * c_n;
                    for (int c = 0; c < c_n; c++) yo[c] = xp[c] > yo[c] ? xp[c] : yo[c];
                }
        }
    }
}

/* section 6: per channel, requant of the int sum over H x W (no bias) */
static void op_gap(const bg_op *op, int batch, const uint8_t *x, uint8_t *y) {
    long hw = (long)op->h * op->w;
    int c_n = op->cout;
long b0, b1;
    share(batch, &b0, &b1);
    for (long b = b0; b < b1; b++) {
        for (int c = 0; c < c_n; c++) {
            int64_t s = 0;
            for (long p = 0; p < hw; p++) s += (int64_t)x[(b * hw + p) * c_n + c] - 128;
            int64_t q = asr64(s * op->mult[c] + op->rnd[c], op->shift[c]);
            q = q < op->lo ? op->lo : (q > op->hi ? op->hi : q);
            y[b * c_n + c] = (uint8_t)(q + 128);
        }
    }
}

/* the spec flattens in NCHW order: (h, w, c) -> (c, h, w) per sample */
static void op_flatten(const bg_op *op, int batch, const uint8_t *x, uint8_t *y) {
    long hw = (long)op->h * op->w;
    int c_n = op->cin;
    long b0, b1;
    share(batch, &b0, &b1);
    for (long b = b0; b < b1; b++)
        for (long p = 0; p < hw; p++)
            for (int c = 0; c < c_n; c++)
                y[(b * c_n + c) * hw + p] = x[(b * hw + p) * c_n + c];
}

static void run_ops(const bg_op *ops, int n_ops, int batch, uint8_t **buf, int32_t *out32,
                    int par) {
    par_mode = par;
    for (int i = 0; i < n_ops; i++) {
        const bg_op *op = &ops[i];
        const uint8_t *x = buf[op->src];
        uint8_t *y = op->dst >= 0 ? buf[op->dst] : NULL;
        switch (op->kind) {
        case OP_GEMM: op_gemm(op, batch, x, y, op->out32 ? out32 : NULL); break;
        case OP_DEPTHWISE: op_depthwise(op, batch, x, y); break;
        case OP_RESIDUAL: op_residual(op, batch, buf[op->aux], x, y); break;
        case OP_MAXPOOL: op_maxpool(op, batch, x, y); break;
        case OP_GAP: op_gap(op, batch, x, y); break;
        case OP_FLATTEN: op_flatten(op, batch, x, y); break;
        default: break;
        }
#ifdef _OPENMP
        if (par) {  /* the next op reads what every thread wrote */
#pragma omp barrier
        }
#endif
    }
}

/* ---------------------------------------------------------------- entry points --------- */

/* 1 where the AVX512-VNNI path will run; force = 0 selects the portable path */
int bg_native_init(int allow_simd) {
    memset(PAD128, 128, sizeof PAD128);
#ifdef BG_X86
    __builtin_cpu_init();
    use_simd = allow_simd && __builtin_cpu_supports("avx512f") &&
               __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq") &&
               __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512vnni");
#else
    (void)allow_simd;
    use_simd = 0;
#endif
    return use_simd;
}

int bg_native_kmax(void) { return KMAX; }
int bg_native_cmax(void) { return (int)sizeof PAD128; }  /* widest depthwise layer */

/* The stage input is biased NHWC in buf[0]; the result is in buf[ops[n_ops-1].dst], or in
 * out32 for an int32 final layer. threads > 1: the threads share every op (one barrier
 * after each). */
void bg_native_run(const bg_op *ops, int n_ops, int batch, uint8_t **buf, int32_t *out32,
                   int threads) {
#ifdef _OPENMP
    if (threads > 1) {
#pragma omp parallel num_threads(threads)
        run_ops(ops, n_ops, batch, buf, out32, 1);
        return;
    }
#else
    (void)threads;
#endif
    run_ops(ops, n_ops, batch, buf, out32, 0);
}

/* Sample after sample through the whole stage (its activations stay in the caches):
 * sample j's biased input is xin + j * in_elems and its output goes to yout + j * out_elems
 * (or out32 + j * n32 for an int32 final layer); buf holds one sample. */
static void run_each(const bg_op *ops, int n_ops, long j0, long j1, const uint8_t *xin,
                     long in_elems, uint8_t *yout, long out_elems, int out_buf, uint8_t **buf,
                     int32_t *out32, long n32) {
    for (long j = j0; j < j1; j++) {
        memcpy(buf[0], xin + j * in_elems, in_elems);
        run_ops(ops, n_ops, 1, buf, out32 ? out32 + j * n32 : NULL, 0);
        if (!out32) memcpy(yout + j * out_elems, buf[out_buf], out_elems);
    }
}

/* The batch split between ``threads`` threads (each with its own buffers, bufs[t * nbuf...]),
 * each running its samples one after another: no barriers. */
void bg_native_run_each(const bg_op *ops, int n_ops, int batch, const uint8_t *xin,
                        long in_elems, uint8_t *yout, long out_elems, int out_buf,
                        uint8_t **bufs, int nbuf, int32_t *out32, long n32, int threads) {
#ifdef _OPENMP
    if (threads > 1) {
#pragma omp parallel num_threads(threads)
        {
            int t = omp_get_thread_num(), nt = omp_get_num_threads();
            run_each(ops, n_ops, (long)batch * t / nt, (long)batch * (t + 1) / nt, xin,
                     in_elems, yout, out_elems, out_buf, bufs + (long)t * nbuf, out32, n32);
        }
        return;
    }
#else
    (void)threads;
#endif
    run_each(ops, n_ops, 0, batch, xin, in_elems, yout, out_elems, out_buf, bufs, out32, n32);
}
