/* branchguard's integer kernels written as PULP-NN writes them (pulp-platform/pulp-nn;
 * Garofalo et al., arXiv:1908.11263), on the intrinsics of bg_simd.h, each op divided over
 * the cluster's cores as PULP-NN divides it: convolutions over output rows (im2col per core,
 * a 4 x 2 block of output channels x pixels of int8 dot products), depthwise convolutions,
 * the residual add, the pools over channels, linear layers over neurons. The same bits as
 * docs/integer-spec.md and bg_kernels.c on every build: integer sums are exact in any order
 * (section 4 bounds them), and the requantization is the spec's, to the bit.
 *
 * Layout: tensors are int8, one sample, C order (C, H, W), as the stage interpreter passes
 * them; a convolution's and a linear layer's weights come packed by the exporter
 * (`export c --kernels pulp`): each output's row of K = cin/groups * kh * kw (or `in`) bytes
 * padded with zeros to a multiple of 4, so that every row is a whole number of words.
 *
 * Each kernel computes the slice of its outputs that belongs to core `core` of `ncores`;
 * the caller runs every core's slice of an op before any core starts the next op (a barrier
 * on the cluster, one slice after another on the host: the same bytes). */
#include "bg_pulp.h"

#include "bg_simd.h"

/* floor(v / 2^s), 0 <= s <= 31, defined for every v (C leaves >> of a negative number
 * implementation-defined; compilers emit one arithmetic shift for this) */
static inline int32_t asr32(int32_t v, int s) { return v >= 0 ? v >> s : ~((~v) >> s); }

/* section 3: clamp((acc * M + 2^(S-1)) >> S, lo, hi). For S >= 33 the low word of the
 * 64-bit product cannot change the result (floor((H 2^32 + L + 2^(S-1)) / 2^S) with
 * 0 <= L < 2^32 is floor((H + 2^(S-33)) / 2^(S-32))), so it costs one mulh, an add and a
 * shift; below that, the 64-bit sum. */
static inline int32_t rq(int32_t acc, int32_t m, int s, int lo, int hi) {
    int32_t q;
    if (s >= 33) {
        const int32_t h = (int32_t)(((int64_t)acc * m) >> 32);    /* mulh: exact */
        q = asr32(h + (1 << (s - 33)), s - 32);
    } else {
        const int64_t v = bg_asr((int64_t)acc * m + ((int64_t)1 << (s - 1)), s);
        q = v < lo ? lo : (v > hi ? hi : (int32_t)v);
    }
    return bg_min(bg_max(q, lo), hi);
}

static inline void part(int n, int core, int ncores, int *lo, int *hi) {
    const int chunk = (n + ncores - 1) / ncores;
    *lo = core * chunk < n ? core * chunk : n;
    *hi = *lo + chunk < n ? *lo + chunk : n;
}

/* the K taps of output pixel p (of group g) into col, zeros past K up to kp and outside the
 * image (padding is 0) */
static void im2col(const bg_conv *op, const int8_t *x, int g, int p, int kp, int8_t *col) {
    const int cg = op->cin / op->groups, oy = p / op->wo, ox = p % op->wo;
    const int y0 = oy * op->stride - op->pad, x0 = ox * op->stride - op->pad;
    const int hw = op->h * op->w;
    int k = 0;
    if (op->kh == 1 && op->kw == 1) {          /* pointwise: one byte per channel */
        const int8_t *src = x + (size_t)g * cg * hw + y0 * op->w + x0;
        const int inside = y0 >= 0 && y0 < op->h && x0 >= 0 && x0 < op->w;
        for (; k < cg; k++, src += hw) col[k] = inside ? *src : 0;
    } else {
        for (int c = 0; c < cg; c++) {
            const int8_t *xc = x + (size_t)(g * cg + c) * hw;
            for (int i = 0; i < op->kh; i++) {
                const int yy = y0 + i;
                for (int j = 0; j < op->kw; j++, k++) {
                    const int xx = x0 + j;
                    col[k] = (yy >= 0 && yy < op->h && xx >= 0 && xx < op->w)
                             ? xc[yy * op->w + xx] : 0;
                }
            }
        }
    }
    for (; k < kp; k++) col[k] = 0;
}

/* outputs o .. o + n - 1 (n <= 4) of pixels p and p + 1 (two = 0: p only): PULP-NN's 4 x 2
 * block, 6 word loads and 8 dot products per 4 bytes of K */
static void block(const bg_conv *op, int o, int n, int p, int two, int kp, const int8_t *c0,
                  const int8_t *c1, int8_t *y) {
    const int8_t *w[4];
    int32_t a0[4], a1[4];
    for (int j = 0; j < 4; j++) {
        const int oo = o + (j < n ? j : 0);    /* a missing output repeats the first */
        w[j] = op->weight + (size_t)oo * kp;
        a0[j] = a1[j] = op->bias[oo];
    }
    const int8_t *p0 = c0, *p1 = c1, *w0 = w[0], *w1 = w[1], *w2 = w[2], *w3 = w[3];
    int32_t s00 = a0[0], s01 = a0[1], s02 = a0[2], s03 = a0[3];
    int32_t s10 = a1[0], s11 = a1[1], s12 = a1[2], s13 = a1[3];
    for (int k = 0; k < kp; k += 4) {
        const uint32_t x0 = bg_lw_inc(&p0), x1 = bg_lw_inc(&p1);
        const uint32_t v0 = bg_lw_inc(&w0), v1 = bg_lw_inc(&w1), v2 = bg_lw_inc(&w2),
                       v3 = bg_lw_inc(&w3);
        s00 = bg_sdot4(s00, x0, v0); s01 = bg_sdot4(s01, x0, v1);
        s02 = bg_sdot4(s02, x0, v2); s03 = bg_sdot4(s03, x0, v3);
        s10 = bg_sdot4(s10, x1, v0); s11 = bg_sdot4(s11, x1, v1);
        s12 = bg_sdot4(s12, x1, v2); s13 = bg_sdot4(s13, x1, v3);
    }
    const int32_t s0[4] = {s00, s01, s02, s03}, s1[4] = {s10, s11, s12, s13};
    const int pix = op->ho * op->wo;
    for (int j = 0; j < n; j++) {
        const int oo = o + j;
        y[(size_t)oo * pix + p] = (int8_t)rq(s0[j], op->mult[oo], op->shift[oo], op->lo, op->hi);
        if (two)
            y[(size_t)oo * pix + p + 1] =
                (int8_t)rq(s1[j], op->mult[oo], op->shift[oo], op->lo, op->hi);
    }
}

/* one input channel per output channel: each core takes its channels; per output pixel the
 * kh * kw taps in a register sum (a multiply-accumulate each) */
static void depthwise(const bg_conv *op, const int8_t *x, int8_t *y, int core, int ncores) {
    const int kk = op->kh * op->kw, kp = (kk + 3) & ~3, hw = op->h * op->w;
    int c0, c1;
    part(op->cout, core, ncores, &c0, &c1);
    for (int c = c0; c < c1; c++) {
        const int8_t *xc = x + (size_t)c * hw, *wc = op->weight + (size_t)c * kp;
        int8_t *yc = y + (size_t)c * op->ho * op->wo;
        for (int oy = 0; oy < op->ho; oy++) {
            const int y0 = oy * op->stride - op->pad;
            const int rows_in = y0 >= 0 && y0 + op->kh <= op->h;
            for (int ox = 0; ox < op->wo; ox++) {
                const int x0 = ox * op->stride - op->pad;
                int32_t acc = op->bias[c];
                if (rows_in && x0 >= 0 && x0 + op->kw <= op->w) {   /* inside: no checks */
                    const int8_t *r = xc + y0 * op->w + x0;
                    for (int i = 0; i < op->kh; i++, r += op->w)
                        for (int j = 0; j < op->kw; j++)
                            acc = bg_mac(acc, r[j], wc[i * op->kw + j]);
                } else {
                    for (int i = 0; i < op->kh; i++) {
                        const int yy = y0 + i;
                        if (yy < 0 || yy >= op->h) continue;
                        for (int j = 0; j < op->kw; j++) {
                            const int xx = x0 + j;
                            if (xx >= 0 && xx < op->w)
                                acc = bg_mac(acc, xc[yy * op->w + xx], wc[i * op->kw + j]);
                        }
                    }
                }
                yc[oy * op->wo + ox] =
                    (int8_t)rq(acc, op->mult[c], op->shift[c], op->lo, op->hi);
            }
        }
    }
}

void bgp_conv2d(const bg_conv *op, const int8_t *x, int8_t *y, int core, int ncores,
                int8_t *scratch) {
    const int cg = op->cin / op->groups, og = op->cout / op->groups;
    if (cg == 1 && og == 1) {
        depthwise(op, x, y, core, ncores);
        return;
    }
    const int kp = (cg * op->kh * op->kw + 3) & ~3;
    int8_t *c0 = scratch, *c1 = scratch + kp;
    int r0, r1;                                  /* this core's output rows */
    part(op->ho, core, ncores, &r0, &r1);
    const int p1 = r1 * op->wo;
    for (int g = 0; g < op->groups; g++)
        for (int p = r0 * op->wo; p < p1; p += 2) {
            const int two = p + 1 < p1;
            im2col(op, x, g, p, kp, c0);
            if (two) im2col(op, x, g, p + 1, kp, c1);
            for (int o = 0; o < og; o += 4)
                block(op, g * og + o, og - o < 4 ? og - o : 4, p, two, kp, c0, two ? c1 : c0,
                      y);
        }
}

void bgp_residual_add(const bg_residual *op, const int8_t *x, const int8_t *f, int8_t *y,
                      int core, int ncores) {
    int c0, c1;
    part(op->c, core, ncores, &c0, &c1);
    for (int c = c0; c < c1; c++) {
        const int s = op->shift[c];
        const int64_t mx = op->mult_x[c], mb = op->mult_body[c], r = (int64_t)1 << (s - 1);
        for (int i = 0; i < op->hw; i++) {
            const size_t k = (size_t)c * op->hw + i;
            y[k] = bg_clamp8(bg_asr(x[k] * mx + f[k] * mb + r, s), -128, 127);
        }
    }
}

void bgp_maxpool(int c, int h, int w, int k, int stride, const int8_t *x, int8_t *y, int core,
                 int ncores) {
    const int ho = (h - k) / stride + 1, wo = (w - k) / stride + 1;
    int c0, c1;
    part(c, core, ncores, &c0, &c1);
    for (int ch = c0; ch < c1; ch++)
        for (int oy = 0; oy < ho; oy++)
            for (int ox = 0; ox < wo; ox++) {
                int32_t m = -128;
                for (int i = 0; i < k; i++)
                    for (int j = 0; j < k; j++)
                        m = bg_max(m, x[((size_t)ch * h + oy * stride + i) * w + ox * stride + j]);
                y[((size_t)ch * ho + oy) * wo + ox] = (int8_t)m;
            }
}

void bgp_gap(int c, int hw, const int32_t *mult, const int8_t *shift, const int8_t *x,
             int8_t *y, int core, int ncores) {
    int c0, c1;
    part(c, core, ncores, &c0, &c1);
    for (int ch = c0; ch < c1; ch++) {
        int32_t acc = 0;
        const int8_t *p = x + (size_t)ch * hw;
        for (int i = 0; i < hw; i++) acc += bg_lb_inc(&p);
        y[ch] = (int8_t)rq(acc, mult[ch], shift[ch], -128, 127);
    }
}

/* neurons over the cores; the input is read a word at a time (x is word aligned: the arena
 * aligns every tensor) and its last partial word byte by byte */
void bgp_linear(const bg_linear *op, const int8_t *x, int8_t *y, int core, int ncores) {
    const int kp = (op->in + 3) & ~3, whole = op->in & ~3;
    int o0, o1;
    part(op->out, core, ncores, &o0, &o1);
    for (int o = o0; o < o1; o++) {
        int32_t acc = op->bias[o];
        const int8_t *wo = op->weight + (size_t)o * kp, *xp = x;
        for (int i = 0; i < whole; i += 4) acc = bg_sdot4(acc, bg_lw_inc(&xp), bg_lw_inc(&wo));
        for (int i = whole; i < op->in; i++) acc = bg_mac(acc, *xp++, *wo++);
        if (op->requant) y[o] = (int8_t)rq(acc, op->mult[o], op->shift[o], op->lo, op->hi);
        else memcpy(y + 4 * (size_t)o, &acc, 4);
    }
}
