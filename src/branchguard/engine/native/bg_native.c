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

#include "bg_portable.inc"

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

#include "bg_ops.inc"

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
