/* branchguard "native" backend: a whole stage in one call, NHWC, bit for bit the spec.
 *
 * docs/integer-spec.md sections 1-7 define the arithmetic; section 9 proves the rewritings
 * this file uses:
 *   - activations are kept biased, u = v + 128 (uint8), so that a convolution is the
 *     unsigned x signed dot product sum(w * u) that VPDPBUSD computes, and
 *     sum(w * v) = sum(w * u) - 128 * sum(w): the second term is folded into the bias
 *     (the caller packs it; padding taps then hold u = 128, i.e. v = 0); the ARM kernels
 *     multiply v = u - 128 itself and add the layer's own bias;
 *   - int32 accumulation wraps (two's complement, every path alike, the portable one
 *     through uint32); the true sum + bias is below 2^31 (section 4), so the wrapped result
 *     equals it whatever the order and the intermediate overflows.
 * Requantization is the reference's int64 arithmetic, ((acc) * M + 2^(S-1)) >> S with an
 * arithmetic (flooring) shift, clamped; no floating point anywhere.
 *
 * One source, several instruction sets, chosen at run time (bg_native_init): AVX512-VNNI,
 * AVX-VNNI, AVX-512BW and AVX2 on x86-64 (bg_x512.inc, bg_x256.inc, each included twice
 * with its own target attribute), NEON with and without the dot-product extension on
 * AArch64 (bg_neon.inc), and portable C99 for any CPU. Every path gives the same bits
 * (tests force each one the CPU has). Threads: OpenMP, exactly the count the caller
 * passes; 1 means no parallel region at all.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>
#include <stdatomic.h>
#include <time.h>
#endif
#if defined(__x86_64__)
#include <immintrin.h>
#define BG_X86 1
#endif
#if defined(__aarch64__)
#include <arm_neon.h>
#include <sys/auxv.h>
#define BG_ARM 1
#ifndef HWCAP_ASIMDDP
#define HWCAP_ASIMDDP (1 << 20)
#endif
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
    int32_t nonneg;                   /* 1: the input is >= 0 (it follows a clamp with lo >=
                                       * 0): VPMADDUBSW on v = u - 128 cannot saturate */
    int32_t rq32;                     /* 1: rnd2 holds 2^(S-1) + 128 * 2^S and q + 128 fits
                                       * int32 for every reachable acc (rq16v) */
    int32_t rqu;                      /* 1: rnd2u (rnd2 + 2^30 * 2^S) keeps acc * M + rnd2u in
                                       * [0, 2^63) and its shift in [0, 2^31) for every
                                       * reachable acc: a logical shift is the floor (AVX2) */
    const int8_t *wp;                 /* GEMM: [g][nblk][kpad/4][16][4] */
    const int32_t *wd;                /* depthwise: [kh*kw][C] int32 weights */
    const int32_t *bias;              /* (cout): GEMM bias - 128*sum(w); depthwise plain */
    const int64_t *mult, *rnd, *shift;/* (cout) each, padded to a multiple of 16 */
    const int64_t *mult2, *rnd2, *shift2; /* the same, even/odd order per 16 (rqv) */
    const int64_t *mx, *mb;           /* residual */
    const int16_t *wp16;              /* GEMM for AVX2 / AVX-512BW: [g][nblk][kpad/2][16][2] */
    const int32_t *bias_v;            /* (cout): the layer's own bias, for the paths that
                                       * multiply v = u - 128 (ARM, VPMADDUBSW) */
    const int8_t *wd4;                /* depthwise 3 x 3 after a ReLU, for VPMADDUBSW
                                       * (bg_x512.inc): [C/64][3][4][16][4] */
    const int64_t *rnd2u;             /* rnd2 + 2^30 * 2^S (rqu), rnd2's order */
} bg_op;

/* instruction-set paths; the numbers are the Python side's (native/__init__.py) */
enum { ISA_PORTABLE = 0, ISA_AVX2 = 1, ISA_AVX512BW = 2, ISA_AVXVNNI = 3, ISA_VNNI = 4,
       ISA_NEON = 5, ISA_NEONDOT = 6, ISA_COUNT = 7 };

static int isa = ISA_PORTABLE;
typedef void (*gemm_fn)(const bg_op *, int, const uint8_t *, long, int, uint8_t *, long,
                        int32_t *, int16_t *);
typedef void (*dw_fn)(const bg_op *, const uint8_t *, int, int, uint8_t *);
/* 1 while the threads of a parallel region share each op (run_ops with par = 1). Then an
 * op's loop is cut into chunks that the threads claim one at a time from a counter of the
 * op's own (an atomic add), and each thread goes on to the next op once every chunk of this
 * one is finished: a thread that starts late (its core taken by another process, or woken
 * late from sleep) takes fewer chunks instead of holding the others at a barrier, as a static
 * split would. Which thread computes an output changes nothing in it. */
static _Thread_local int par_mode = 0;  /* 0, or the count of threads sharing the ops */
#ifdef _OPENMP
#define CHUNKS_PER_THREAD 3
static _Thread_local atomic_long *cur_claim, *cur_fin;  /* the op in progress */
static _Thread_local long cur_chunks;                   /* its chunk count */
#endif

/* The next part [*start, *end) of an op's loop over n items for this thread: returns 0 when
 * there is none left. *state is 0 before the first call of an op. Without par_mode the whole
 * loop is one part. Every op calls it (through FOR_PARTS) exactly once per op, in a loop. */
static int next_part(long n, long *state, long *start, long *end) {
#ifdef _OPENMP
    if (par_mode) {
        if (*state == 0) {
            long most = (long)par_mode * CHUNKS_PER_THREAD;  /* par_mode: the team */
            cur_chunks = n < most ? n : most;
        } else {
            atomic_fetch_add(cur_fin, 1);  /* the part this thread claimed last is done */
        }
        *state = 1;
        long c = atomic_fetch_add(cur_claim, 1);
        if (c >= cur_chunks) return 0;
        *start = n * c / cur_chunks;
        *end = n * (c + 1) / cur_chunks;
        return 1;
    }
#endif
    if (*state) return 0;
    *state = 1;
    *start = 0;
    *end = n;
    return 1;
}

#define FOR_PARTS(n, s, e) for (long s = 0, e = 0, s##_state = 0; next_part((n), &s##_state, &s, &e);)

/* ---------------------------------------------------------------- portable path -------- */

static inline int64_t asr64(int64_t v, int64_t s) {  /* floor(v / 2^s) */
    return v >= 0 ? (v >> s) : ~((~v) >> s);
}

static inline uint8_t rq_u8(int32_t acc, int64_t m, int64_t r, int64_t s, int lo, int hi) {
    int64_t q = asr64((int64_t)acc * m + r, s);
    q = q < lo ? lo : (q > hi ? hi : q);
    return (uint8_t)(q + 128);
}

/* rows x (16*nblk) of one group: x rows of kpad biased bytes at stride ldx. The 16 lanes
 * of a block are one inner loop of independent uint32 sums, which compilers vectorise with
 * whatever SIMD the build targets (the last resort of a CPU with none of the paths below). */
static void gemm_rows_c(const bg_op *op, int g, const uint8_t *x, long ldx, int rows,
                        uint8_t *y, long ldy, int32_t *y32, int16_t *scratch) {
    (void)scratch;
    const int8_t *wg = op->wp + (long)g * op->nblk * op->kpad * 16;
    int kq = op->kpad / 4;
    for (int r = 0; r < rows; r++) {
        const uint8_t *xr = x + r * ldx;
        for (int nb = 0; nb < op->nblk; nb++) {
            const int8_t *wb = wg + (long)nb * op->kpad * 16;
            int c0 = g * op->nc + nb * 16, n = op->nc - nb * 16 < 16 ? op->nc - nb * 16 : 16;
            uint32_t acc[16];
            for (int l = 0; l < 16; l++) acc[l] = (uint32_t)op->bias[c0 + l];  /* padded */
            for (int k = 0; k < kq; k++) {
                const int8_t *wk = wb + k * 64;
                int32_t x0 = xr[4 * k], x1 = xr[4 * k + 1], x2 = xr[4 * k + 2],
                        x3 = xr[4 * k + 3];
                for (int l = 0; l < 16; l++)
                    acc[l] += (uint32_t)(x0 * wk[4 * l] + x1 * wk[4 * l + 1] +
                                         x2 * wk[4 * l + 2] + x3 * wk[4 * l + 3]);
            }
            for (int l = 0; l < n; l++) {
                int c = c0 + l;
                if (op->out32)
                    y32[r * op->cout + c] = (int32_t)acc[l];
                else
                    y[r * ldy + nb * 16 + l] = rq_u8((int32_t)acc[l], op->mult[c], op->rnd[c],
                                                     op->shift[c], op->lo, op->hi);
            }
        }
    }
}

#define BG_ROWS_SWITCH(CALL) \
    switch (rows) { \
    case 8: CALL(8); break; case 7: CALL(7); break; case 6: CALL(6); break; \
    case 5: CALL(5); break; case 4: CALL(4); break; case 3: CALL(3); break; \
    case 2: CALL(2); break; default: CALL(1); break; }

static void dw_row_c(const bg_op *op, const uint8_t *x, int b, int oi, uint8_t *y);
/* the kernels of the path in use (bg_native_init) */
static gemm_fn gemm_rows = gemm_rows_c;
static dw_fn dw_row = dw_row_c;

/* ---------------------------------------------------------------- ops ------------------ */

/* a convolution that is a matrix product (pointwise, grouped, k x k through im2col) or the
 * linear layer (h = w = 1, cin = features) */
/* the rows of one micro-kernel call rewritten for the paths that need it (as int16, or as
 * v = u - 128), one per thread; looked up once per op (a thread-local in a shared library
 * costs a call each time it is named) and passed down */
static _Thread_local int16_t SCRATCH16[RB * KMAX + 32];

/* im2col of n rows from output pixel (b, oi, oj) on, for one input channel with K laid out as
 * (kh, kw4): inside the image each window row is one 32-bit word (kw4 = 4: bytes past kw
 * meet zero weights, and a read past the row's end the next row or the slack), copied as
 * such; at the borders byte by byte, u = 128 (v = 0) outside. Its own function: inside
 * op_gemm the compiler spilled its counters and made each row's copy a memmove call (half
 * of the first layer's time). */
__attribute__((noinline)) static void im2col_kw4(const bg_op *op, const uint8_t *x, long b,
                                                  int oi, int oj, int n, uint8_t *col) {
    /* every field in a local: a byte store may alias *op, which would reload them */
    const int kh = op->kh, kw = op->kw, kw4 = op->kw4, st = op->stride, h = op->h, w = op->w,
              pad = op->pad, kpad = op->kpad, ho = op->ho, wo = op->wo;
    for (int i = 0; i < n; i++, col += kpad) {
        int ii0 = oi * st - pad, jj0 = oj * st - pad, k = 0;
        if (kw4 == 4 && ii0 >= 0 && ii0 + kh <= h && jj0 >= 0 && jj0 + kw <= w) {
            const uint8_t *src = x + (b * h + ii0) * (long)w + jj0;
            for (int di = 0; di < kh; di++, k += 4) {
                uint32_t v;
                memcpy(&v, src + (long)di * w, 4);
                memcpy(col + k, &v, 4);
            }
        } else {
            for (int di = 0; di < kh; di++, k += kw4) {
                int ii = ii0 + di;
                for (int dj = 0; dj < kw4; dj++) {
                    int jj = jj0 + dj;
                    col[k + dj] = (dj < kw && ii >= 0 && ii < h && jj >= 0 && jj < w)
                                  ? x[(b * h + ii) * (long)w + jj] : 128;
                }
            }
        }
        for (; k < kpad; k++) col[k] = 128;
        if (++oj == wo) {
            oj = 0;
            if (++oi == ho) { oi = 0; b++; }
        }
    }
}

static void op_gemm(const bg_op *op, int batch, const uint8_t *x, uint8_t *y, int32_t *y32) {
    int16_t *scratch = SCRATCH16;
    long pix = (long)op->ho * op->wo, rows = batch * pix;
    long nblocks = (rows + RB - 1) / RB;
    int direct = op->kh == 1 && op->kw == 1 && op->stride == 1 && op->pad == 0;
    int cg = op->cin / op->groups;
    FOR_PARTS(op->groups * nblocks, i0, i1) {
        /* the block's group and its first output pixel (b, pi, pj), divided out once per part
         * and then stepped: a 64-bit division per block cost 7 % of a K = 16 layer */
        int g = (int)(i0 / nblocks);
        long blk = i0 % nblocks, pb = 0;
        int pi = 0, pj = 0;
        if (!direct) {
            long r = blk * RB;
            pb = r / pix;
            pi = (int)(r % pix / op->wo);
            pj = (int)(r % pix % op->wo);
        }
        for (long i = i0; i < i1; i++, blk++) {
            if (blk == nblocks) {  /* the next group starts at row 0 */
                blk = 0;
                g++;
                pb = pi = pj = 0;
            }
            long r0 = blk * RB;
            int n = rows - r0 < RB ? (int)(rows - r0) : RB;
            uint8_t *yo = y ? y + r0 * op->cout + (long)g * op->nc : NULL;
            int32_t *yo32 = y32 ? y32 + r0 * op->cout : NULL;
            if (direct) {
                gemm_rows(op, g, x + r0 * op->cin + (long)g * cg, op->cin, n, yo, op->cout, yo32,
                          scratch);
                continue;
            }
            uint8_t col[RB * KMAX];
            long b = pb;
            int oi = pi, oj = pj - 1;
            for (pj += RB; pj >= op->wo;) {  /* the next block's first pixel */
                pj -= op->wo;
                if (++pi == op->ho) { pi = 0; pb++; }
            }
            if (op->kw4) {
                im2col_kw4(op, x, b, oi, oj + 1, n, col);
                gemm_rows(op, g, col, op->kpad, n, yo, op->cout, yo32, scratch);
                continue;
            }
            for (int i = 0; i < n; i++) {  /* im2col, (i, j, c) order; padding is v = 0 */
                if (++oj == op->wo) {
                    oj = 0;
                    if (++oi == op->ho) { oi = 0; b++; }
                }
                uint8_t *cr = col + (long)i * op->kpad;
                int k = 0;
                int ii0 = oi * op->stride - op->pad, jj0 = oj * op->stride - op->pad;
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
            gemm_rows(op, g, col, op->kpad, n, yo, op->cout, yo32, scratch);
        }
    }
}

/* Depthwise: acc = bias' + sum over all kh*kw taps of w * u, where bias' = bias - 128 * sum(w)
 * and a tap outside the image reads u = 128 (v = 0) from PAD128; VPDPWSSD multiplies the
 * 16-bit u (high half 0) by the 16-bit weight and adds, exact in int32. */
static uint8_t PAD128[16384 + 64];  /* + 64: vector reads past the widest layer */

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

/* The nine tap pointers of output pixel (b, oi, oj) of a 3 x 3 layer: inside the image three
 * rows at fixed offsets from r0 (rows_in: the window's rows are inside), else dw_taps. */
static inline void taps9(const bg_op *op, const uint8_t *x, int b, int oi, int oj,
                         const uint8_t *r0, int rows_in, const uint8_t **tap) {
    long c_n = op->cout;
    int j0 = oj * op->stride - op->pad;
    if (rows_in && j0 >= 0 && j0 + 2 < op->w) {
        const uint8_t *p = r0 + (long)j0 * c_n;
        for (int di = 0; di < 3; di++, p += (long)op->w * c_n)
            for (int dj = 0; dj < 3; dj++) tap[3 * di + dj] = p + dj * c_n;
    } else {
        dw_taps(op, x, b, oi, oj, tap);
    }
}

static void res_px_c(const bg_op *op, const uint8_t *x, const uint8_t *f, uint8_t *y, long p0,
                     long p1, int c0);

/* ---------------------------------------------------------------- SIMD paths ----------- */
#ifdef BG_X86
#define BG_WIDE 0
#define BGX(n) n##_vnni
#define BG_TGT __attribute__((target("avx512f,avx512bw,avx512dq,avx512vl,avx512vnni")))
#include "bg_x512.inc"
#undef BGX
#undef BG_TGT
#undef BG_WIDE
#define BG_WIDE 1
#define BGX(n) n##_avx512bw
#define BG_TGT __attribute__((target("avx512f,avx512bw,avx512dq,avx512vl")))
#include "bg_x512.inc"
#undef BGX
#undef BG_TGT
#undef BG_WIDE
#define BG_WIDE 0
#define BGY(n) n##_avxvnni
#define BG_TGT __attribute__((target("avx2,fma,avxvnni")))
#include "bg_x256.inc"
#undef BGY
#undef BG_TGT
#undef BG_WIDE
#define BG_WIDE 1
#define BGY(n) n##_avx2
#define BG_TGT __attribute__((target("avx2,fma")))
#include "bg_x256.inc"
#undef BGY
#undef BG_TGT
#undef BG_WIDE
#endif
#ifdef BG_ARM
#define BG_DOT 1
#define BGN(n) n##_neondot
#define BG_TGT __attribute__((target("arch=armv8.2-a+dotprod")))
#include "bg_neon.inc"
#undef BGN
#undef BG_TGT
#undef BG_DOT
#define BG_DOT 0
#define BGN(n) n##_neon
#define BG_TGT
#include "bg_neon.inc"
#undef BGN
#undef BG_TGT
#undef BG_DOT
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
    FOR_PARTS(rows, r0, r1)
        for (long r = r0; r < r1; r++) dw_row(op, x, (int)(r / op->ho), (int)(r % op->ho), y);
}

/* section 5: y = clamp((x Mx + f Mb + 2^(S-1)) >> S, -128, 127), all biased bytes; pixels
 * p0..p1 - 1 (the SIMD paths do 8 or 4 channels a step in int64 lanes and call this for the
 * rest of a pixel's channels, from channel c0 on) */
static void res_px_c(const bg_op *op, const uint8_t *x, const uint8_t *f, uint8_t *y, long p0,
                     long p1, int c0) {
    int c_n = op->cout;
    for (long p = p0; p < p1; p++) {
        for (int c = c0; c < c_n; c++) {
            long i = p * c_n + c;
            int64_t v = ((int64_t)x[i] - 128) * op->mx[c] + ((int64_t)f[i] - 128) * op->mb[c]
                        + op->rnd[c];
            v = asr64(v, op->shift[c]);
            v = v < -128 ? -128 : (v > 127 ? 127 : v);
            y[i] = (uint8_t)(v + 128);
        }
    }
}

static void res_rows_c(const bg_op *op, const uint8_t *x, const uint8_t *f, uint8_t *y,
                       long p0, long p1) {
    res_px_c(op, x, f, y, p0, p1, 0);
}

typedef void (*res_fn)(const bg_op *, const uint8_t *, const uint8_t *, uint8_t *, long, long);
static res_fn res_rows = res_rows_c;

static void op_residual(const bg_op *op, int batch, const uint8_t *x, const uint8_t *f,
                        uint8_t *y) {
    long pix = (long)batch * op->h * op->w;
    FOR_PARTS(pix, p0, p1) res_rows(op, x, f, y, p0, p1);
}

static void op_maxpool(const bg_op *op, int batch, const uint8_t *x, uint8_t *y) {
    long rows = (long)batch * op->ho;
    int c_n = op->cout;
    FOR_PARTS(rows, r0, r1) for (long r = r0; r < r1; r++) {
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
    FOR_PARTS(batch, b0, b1) for (long b = b0; b < b1; b++) {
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
    FOR_PARTS(batch, b0, b1) for (long b = b0; b < b1; b++)
        for (long p = 0; p < hw; p++)
            for (int c = 0; c < c_n; c++)
                y[(b * c_n + c) * hw + p] = x[(b * hw + p) * c_n + c];
}

#ifdef _OPENMP
/* Waiting for the other threads' chunks of an op: spinning briefly, then yielding the core.
 * OpenMP's own barrier waits by its wait policy: spinning for milliseconds (the default)
 * starves a partner that another process preempted, sleeping costs a wake-up per op; this
 * never sleeps within a call and gives the core up while it waits. */
static void wait_parts(void) {
    for (int spins = 0; atomic_load(cur_fin) < cur_chunks; spins++)
        if (spins > 200) sched_yield();
}
#endif

/* par > 1: the number of threads sharing every op; ``fin`` and ``claim`` hold a counter per
 * op (the chunks claimed and finished), shared by the threads of the call */
static void run_ops(const bg_op *ops, int n_ops, int batch, uint8_t **buf, int32_t *out32,
                    int par, void *claim, void *fin) {
    par_mode = par;
    for (int i = 0; i < n_ops; i++) {
        const bg_op *op = &ops[i];
        const uint8_t *x = buf[op->src];
        uint8_t *y = op->dst >= 0 ? buf[op->dst] : NULL;
#ifdef _OPENMP
        if (par) {
            cur_claim = (atomic_long *)claim + i;
            cur_fin = (atomic_long *)fin + i;
            cur_chunks = 0;
        }
#else
        (void)claim;
        (void)fin;
#endif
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
        if (par) wait_parts();  /* the next op reads what every thread wrote */
#endif
    }
}

/* Sample after sample through the whole stage (its activations stay in the caches):
 * sample j's biased input is xin + j * in_elems and its output goes to yout + j * out_elems
 * (or out32 + j * n32 for an int32 final layer); buf holds one sample. */
static void run_each(const bg_op *ops, int n_ops, long j0, long j1, const uint8_t *xin,
                     long in_elems, uint8_t *yout, long out_elems, int out_buf, uint8_t **buf,
                     int32_t *out32, long n32) {
    for (long j = j0; j < j1; j++) {
        memcpy(buf[0], xin + j * in_elems, in_elems);
        run_ops(ops, n_ops, 1, buf, out32 ? out32 + j * n32 : NULL, 0, NULL, NULL);
        if (!out32) memcpy(yout + j * out_elems, buf[out_buf], out_elems);
    }
}

/* ---------------------------------------------------------------- the thread pool ----- */
#ifdef _OPENMP
#include "bg_pool.inc"
#else
void bg_native_pool_stats(long *out) { out[0] = out[1] = out[2] = out[3] = 0; }
#endif

/* ---------------------------------------------------------------- entry points --------- */

/* Whether this CPU (and this build) can run a path. */
int bg_native_supported(int which) {
    switch (which) {
    case ISA_PORTABLE: return 1;
#ifdef BG_X86
    case ISA_AVX2:
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case ISA_AVX512BW:
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
               __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
    case ISA_AVXVNNI:
        __builtin_cpu_init();
        return bg_native_supported(ISA_AVX2) && __builtin_cpu_supports("avxvnni");
    case ISA_VNNI:
        __builtin_cpu_init();
        return bg_native_supported(ISA_AVX512BW) && __builtin_cpu_supports("avx512vnni");
#endif
#ifdef BG_ARM
    case ISA_NEON: return 1;  /* Advanced SIMD is part of every ARMv8-A */
    case ISA_NEONDOT: return (getauxval(AT_HWCAP) & HWCAP_ASIMDDP) != 0;
#endif
    default: return 0;
    }
}

/* The best path this CPU runs: the fastest first. */
static int best_isa(void) {
    static const int order[] = {ISA_VNNI, ISA_AVX512BW, ISA_AVXVNNI, ISA_AVX2, ISA_NEONDOT,
                                ISA_NEON};
    for (unsigned i = 0; i < sizeof order / sizeof order[0]; i++)
        if (bg_native_supported(order[i])) return order[i];
    return ISA_PORTABLE;
}

/* Select a path for every stage of this process: which = -1 picks the best; returns the
 * path now in use, or -1 (nothing changed) where this CPU cannot run the one asked for. */
int bg_native_init(int which) {
    memset(PAD128, 128, sizeof PAD128);
    if (which < 0) which = best_isa();
    if (which >= ISA_COUNT || !bg_native_supported(which)) return -1;
    gemm_rows = gemm_rows_c;
    dw_row = dw_row_c;
    res_rows = res_rows_c;
    switch (which) {
#ifdef BG_X86
    case ISA_VNNI:
        gemm_rows = gemm_rows_vnni; dw_row = dw_row_vnni; res_rows = res_rows_vnni; break;
    case ISA_AVX512BW:
        gemm_rows = gemm_rows_avx512bw; dw_row = dw_row_avx512bw;
        res_rows = res_rows_avx512bw;
        break;
    case ISA_AVXVNNI:
        gemm_rows = gemm_rows_avxvnni; dw_row = dw_row_avxvnni; res_rows = res_rows_avxvnni;
        break;
    case ISA_AVX2: gemm_rows = gemm_rows_avx2; dw_row = dw_row_avx2; res_rows = res_rows_avx2; break;
#endif
#ifdef BG_ARM
    case ISA_NEONDOT: gemm_rows = gemm_rows_neondot; dw_row = dw_row_neondot; break;
    case ISA_NEON: gemm_rows = gemm_rows_neon; dw_row = dw_row_neon; break;
#endif
    default: break;
    }
    isa = which;
    return isa;
}

int bg_native_isa(void) { return isa; }

int bg_native_kmax(void) { return KMAX; }
int bg_native_cmax(void) { return (int)sizeof PAD128; }  /* widest depthwise layer */

/* The stage input is biased NHWC in buf[0]; the result is in buf[ops[n_ops-1].dst], or in
 * out32 for an int32 final layer. threads > 1: the threads share every op, claiming its
 * chunks (next_part). */
void bg_native_run(const bg_op *ops, int n_ops, int batch, uint8_t **buf, int32_t *out32,
                   int threads) {
#ifdef _OPENMP
    if (threads > 1) {
        atomic_long *counts = malloc(2 * (size_t)(n_ops > 0 ? n_ops : 1) * sizeof *counts);
        if (counts != NULL) {
            for (int i = 0; i < 2 * n_ops; i++) atomic_init(&counts[i], 0);
            if (!pool_run(ops, n_ops, batch, buf, out32, counts, threads)) {
#pragma omp parallel num_threads(threads)
                run_ops(ops, n_ops, batch, buf, out32, omp_get_num_threads(), counts,
                        counts + n_ops);
            }
            free(counts);
            return;
        }  /* no memory for the counters: one thread */
    }
#else
    (void)threads;
#endif
    run_ops(ops, n_ops, batch, buf, out32, 0, NULL, NULL);
}

/* The batch shared by ``threads`` threads (each with its own buffers, bufs[t * nbuf...]),
 * each taking the next sample not yet taken until none is left: no barriers. */
void bg_native_run_each(const bg_op *ops, int n_ops, int batch, const uint8_t *xin,
                        long in_elems, uint8_t *yout, long out_elems, int out_buf,
                        uint8_t **bufs, int nbuf, int32_t *out32, long n32, int threads) {
#ifdef _OPENMP
    if (threads > 1) {
        atomic_long next;  /* the next sample to take: a thread held back takes fewer */
        atomic_init(&next, 0);
        if (pool_run_each(ops, n_ops, batch, xin, in_elems, yout, out_elems, out_buf, bufs,
                          nbuf, out32, n32, &next, threads))
            return;
#pragma omp parallel num_threads(threads)
        {
            int t = omp_get_thread_num();
            for (long j; (j = atomic_fetch_add(&next, 1)) < batch;)
                run_each(ops, n_ops, j, j + 1, xin, in_elems, yout, out_elems, out_buf,
                         bufs + (long)t * nbuf, out32, n32);
        }
        return;
    }
#else
    (void)threads;
#endif
    run_each(ops, n_ops, 0, batch, xin, in_elems, yout, out_elems, out_buf, bufs, out32, n32);
}
