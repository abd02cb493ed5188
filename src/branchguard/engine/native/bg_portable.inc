/* bg_native.c's portable kernels and the matrix-product op (one translation unit with it:
 * included where the file's order needs them). */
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
