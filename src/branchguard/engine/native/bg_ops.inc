/* bg_native.c's depthwise, residual, pool and flatten ops and the op loop (one translation
 * unit with it, included after the SIMD paths whose kernels they call). */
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
