/* branchguard's integer kernels written as PULP-NN writes them (pulp-platform/pulp-nn;
 * Garofalo et al., arXiv:1908.11263), on the intrinsics of bg_simd.h, each op divided over
 * the cluster's cores as PULP-NN divides it: convolutions over output rows (im2col per core,
 * a 4 x 2 block of output channels x pixels of int8 dot products), depthwise convolutions,
 * the residual add, the pools over channels, linear layers over neurons. The same bits as
 * docs/integer-spec.md and bg_kernels.c on every build: integer sums are exact in any order
 * (section 4 bounds them), and the requantization is the spec's, to the bit.
 *
 * Built with -fno-strict-aliasing (buffers of int8 are filled a word at a time).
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

/* section 3: clamp((acc * M + 2^(S-1)) >> S, lo, hi) on 32-bit words, to the bit. The 64-bit
 * product is P = h 2^32 + l (mulh, mul); the rounding term 2^(S-1) goes into l with its carry
 * into h; for 0 < S < 32 the shifted value's low word is h << (32 - S) | l >> S and its high
 * word h >> S: when that high word is not the low word's sign, the value is outside int32 and
 * clamps to lo or hi by its sign. S >= 32 shifts h alone. (|P| < 2^62 by section 4, so h + 1
 * cannot overflow.) The common case, |acc| < 2^(S-1), takes a shorter exact path. */
/* floor((h 2^32 + l + 2^(S-1)) / 2^S) clamped to [lo, hi], for 1 <= S <= 62 and
 * |h 2^32 + l| < 2^62 */
static inline int32_t round_shift(int32_t h, uint32_t l, int s, int lo, int hi) {
    int32_t q;
    if (s < 32) {
        const uint32_t r = 1u << (s - 1), l2 = l + r;
        h += l2 < r;
        q = (int32_t)(((uint32_t)h << (32 - s)) | (l2 >> s));
        if (asr32(h, s) != asr32(q, 31)) return h < 0 ? lo : hi;
    } else {
        const uint32_t r = s == 32 ? 0u : 1u << (s - 33);
        h += s == 32 ? (int32_t)(l >> 31) : (int32_t)r;   /* 2^31 into l: its carry */
        q = asr32(h, s - 32);
    }
    return bg_min(bg_max(q, lo), hi);
}

static inline int32_t rq(int32_t acc, int32_t m, int s, int lo, int hi) {
    if (s < 32 && (uint32_t)acc + (1u << (s - 1)) < (1u << s)) {
        /* |acc| < 2^(S-1): acc 2^(32-S) fits, and (acc M + 2^(S-1)) / 2^S is
         * (acc 2^(32-S) M + 2^31) / 2^32: mulh plus the carry out of the low word */
        const int32_t a = (int32_t)((uint32_t)acc << (32 - s));
        const int32_t q = (int32_t)(((int64_t)a * m) >> 32)
                          + (int32_t)(((uint32_t)a * (uint32_t)m) >> 31);
        return bg_min(bg_max(q, lo), hi);
    }
    return round_shift((int32_t)(((int64_t)acc * m) >> 32), (uint32_t)acc * (uint32_t)m, s, lo,
                       hi);
}

static inline void part(int n, int core, int ncores, int *lo, int *hi) {
    const int chunk = (n + ncores - 1) / ncores;
    *lo = core * chunk < n ? core * chunk : n;
    *hi = *lo + chunk < n ? *lo + chunk : n;
}

/* the K taps of output pixel p (of group g) into col, zeros past K up to kp and outside the
 * image (padding is 0). `top`: the zero rows above x's first row (op->pad for a whole map; an
 * L1 tile of output rows holds the input rows it needs, bg_tiled.c, and 0 or op->pad above) */
static void im2col(const bg_conv *op, int top, const int8_t *x, int g, int p, int kp,
                   int8_t *col) {
    const int cg = op->cin / op->groups, oy = p / op->wo, ox = p % op->wo;
    const int y0 = oy * op->stride - top, x0 = ox * op->stride - op->pad;
    const int hw = op->h * op->w;
    int k = 0;
    if (op->kh == 1 && op->kw == 1) {          /* pointwise: one byte per channel */
        const int8_t *src = x + (size_t)g * cg * hw + y0 * op->w + x0;
        if (y0 >= 0 && y0 < op->h && x0 >= 0 && x0 < op->w)
            for (; k < cg; k++, src += hw) col[k] = *src;
    } else if (y0 >= 0 && y0 + op->kh <= op->h && x0 >= 0 && x0 + op->kw <= op->w) {
        /* the whole window inside: kh rows of kw bytes per channel, no checks */
        const int kh = op->kh, kw = op->kw, w = op->w;
        const int8_t *xc = x + (size_t)g * cg * hw + y0 * w + x0;
        for (int c = 0; c < cg; c++, xc += hw) {
            const int8_t *r = xc;
            for (int i = 0; i < kh; i++, r += w)
                for (int j = 0; j < kw; j++) col[k++] = r[j];
        }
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
 * block, 6 word loads and 8 dot products per 4 bytes of K. The op's fields are read into
 * locals first: the loads' asm clobbers memory, which would reload them after the loop. */
static void block(const bg_conv *op, int o, int n, int p, int two, int kp, const int8_t *c0,
                  const int8_t *c1, int8_t *y) {
    const int8_t *const wt = op->weight;
    const int32_t *const bias = op->bias, *const mult = op->mult;
    const int8_t *const shift = op->shift;
    const int lo = op->lo, hi = op->hi, pix = op->ho * op->wo;
    const int o1 = n > 1 ? o + 1 : o, o2 = n > 2 ? o + 2 : o, o3 = n > 3 ? o + 3 : o;
    const int8_t *p0 = c0, *p1 = c1;
    const int8_t *w0 = wt + (size_t)o * kp, *w1 = wt + (size_t)o1 * kp,
                 *w2 = wt + (size_t)o2 * kp, *w3 = wt + (size_t)o3 * kp;
    int32_t s00 = bias[o], s01 = bias[o1], s02 = bias[o2], s03 = bias[o3];
    int32_t s10 = s00, s11 = s01, s12 = s02, s13 = s03;
    for (int k = 0; k < kp; k += 4) {
        const uint32_t x0 = bg_lw_inc(&p0), x1 = bg_lw_inc(&p1);
        const uint32_t v0 = bg_lw_inc(&w0), v1 = bg_lw_inc(&w1), v2 = bg_lw_inc(&w2),
                       v3 = bg_lw_inc(&w3);
        s00 = bg_sdot4(s00, x0, v0); s01 = bg_sdot4(s01, x0, v1);
        s02 = bg_sdot4(s02, x0, v2); s03 = bg_sdot4(s03, x0, v3);
        s10 = bg_sdot4(s10, x1, v0); s11 = bg_sdot4(s11, x1, v1);
        s12 = bg_sdot4(s12, x1, v2); s13 = bg_sdot4(s13, x1, v3);
    }
    int8_t *yo = y + (size_t)o * pix + p;
    yo[0] = (int8_t)rq(s00, mult[o], shift[o], lo, hi);
    if (two) yo[1] = (int8_t)rq(s10, mult[o], shift[o], lo, hi);
    if (n > 1) {
        yo += pix;
        yo[0] = (int8_t)rq(s01, mult[o1], shift[o1], lo, hi);
        if (two) yo[1] = (int8_t)rq(s11, mult[o1], shift[o1], lo, hi);
    }
    if (n > 2) {
        yo += pix;
        yo[0] = (int8_t)rq(s02, mult[o2], shift[o2], lo, hi);
        if (two) yo[1] = (int8_t)rq(s12, mult[o2], shift[o2], lo, hi);
    }
    if (n > 3) {
        yo += pix;
        yo[0] = (int8_t)rq(s03, mult[o3], shift[o3], lo, hi);
        if (two) yo[1] = (int8_t)rq(s13, mult[o3], shift[o3], lo, hi);
    }
}

/* the full 4 x 2 block (4 outputs, 2 pixels), the common case, with nothing to decide */
static void block_full(const bg_conv *op, int o, int p, int kp, const int8_t *c0,
                       const int8_t *c1, int8_t *y) {
    const int32_t *const mult = op->mult + o;
    const int8_t *const shift = op->shift + o;
    const int lo = op->lo, hi = op->hi, pix = op->ho * op->wo;
    const int8_t *p0 = c0, *p1 = c1, *w0 = op->weight + (size_t)o * kp;
    const int8_t *w1 = w0 + kp, *w2 = w1 + kp, *w3 = w2 + kp;
    const int32_t *b = op->bias + o;
    int32_t s00 = b[0], s01 = b[1], s02 = b[2], s03 = b[3];
    int32_t s10 = s00, s11 = s01, s12 = s02, s13 = s03;
    for (int k = 0; k < kp; k += 4) {
        const uint32_t x0 = bg_lw_inc(&p0), x1 = bg_lw_inc(&p1);
        const uint32_t v0 = bg_lw_inc(&w0), v1 = bg_lw_inc(&w1), v2 = bg_lw_inc(&w2),
                       v3 = bg_lw_inc(&w3);
        s00 = bg_sdot4(s00, x0, v0); s01 = bg_sdot4(s01, x0, v1);
        s02 = bg_sdot4(s02, x0, v2); s03 = bg_sdot4(s03, x0, v3);
        s10 = bg_sdot4(s10, x1, v0); s11 = bg_sdot4(s11, x1, v1);
        s12 = bg_sdot4(s12, x1, v2); s13 = bg_sdot4(s13, x1, v3);
    }
    int8_t *yo = y + (size_t)o * pix + p;
    yo[0] = (int8_t)rq(s00, mult[0], shift[0], lo, hi);
    yo[1] = (int8_t)rq(s10, mult[0], shift[0], lo, hi);
    yo += pix;
    yo[0] = (int8_t)rq(s01, mult[1], shift[1], lo, hi);
    yo[1] = (int8_t)rq(s11, mult[1], shift[1], lo, hi);
    yo += pix;
    yo[0] = (int8_t)rq(s02, mult[2], shift[2], lo, hi);
    yo[1] = (int8_t)rq(s12, mult[2], shift[2], lo, hi);
    yo += pix;
    yo[0] = (int8_t)rq(s03, mult[3], shift[3], lo, hi);
    yo[1] = (int8_t)rq(s13, mult[3], shift[3], lo, hi);
}

/* a 3 x 3 window inside the image: nine loads and nine MACs, the weights in registers */
static inline int32_t taps9(int32_t acc, const int8_t *r, int w, const int32_t *k) {
    acc = bg_mac(acc, r[0], k[0]); acc = bg_mac(acc, r[1], k[1]); acc = bg_mac(acc, r[2], k[2]);
    r += w;
    acc = bg_mac(acc, r[0], k[3]); acc = bg_mac(acc, r[1], k[4]); acc = bg_mac(acc, r[2], k[5]);
    r += w;
    acc = bg_mac(acc, r[0], k[6]); acc = bg_mac(acc, r[1], k[7]); acc = bg_mac(acc, r[2], k[8]);
    return acc;
}

/* the taps of output (oy, ox) of channel xc that lie inside the image (padding is 0) */
static int32_t taps_border(const bg_conv *op, int top, const int8_t *xc, const int8_t *wc,
                           int oy, int ox, int32_t acc) {
    const int y0 = oy * op->stride - top, x0 = ox * op->stride - op->pad;
    for (int i = 0; i < op->kh; i++) {
        const int yy = y0 + i;
        if (yy < 0 || yy >= op->h) continue;
        for (int j = 0; j < op->kw; j++) {
            const int xx = x0 + j;
            if (xx >= 0 && xx < op->w) acc = bg_mac(acc, xc[yy * op->w + xx], wc[i * op->kw + j]);
        }
    }
    return acc;
}

/* one input channel per output channel: each core takes its channels (PULP-NN's depthwise
 * split); per output pixel the taps in a register sum, a multiply-accumulate each. A 3 x 3
 * layer first copies the channel into a zero-bordered buffer (the padding made explicit, as
 * PULP-NN's im2col does), so that every window is inside and needs no bounds checks. */
static void depthwise(const bg_conv *op, int top, const int8_t *x, int8_t *y, int core,
                      int ncores, int8_t *scratch, int scratch_bytes) {
    const int kk = op->kh * op->kw, kp = (kk + 3) & ~3, hw = op->h * op->w;
    const int st = op->stride, pad = op->pad, w = op->w, h = op->h, ho = op->ho, wo = op->wo;
    const int lo = op->lo, hi = op->hi;
    /* the bordered buffer: rows of pw bytes, the channel's row at column 4 (word aligned, so
     * that whole rows copy a word at a time), its window starting at column 4 - pad */
    const int pw = (4 + w + pad + 3) & ~3, ph = top + h + pad;
    const int flat = op->kh == 3 && op->kw == 3 && pad <= 4 && ph * pw <= scratch_bytes;
    const int words = w % 4 == 0 && ((uintptr_t)x & 3) == 0 && hw % 4 == 0;
    int c0, c1;
    part(op->cout, core, ncores, &c0, &c1);
    if (flat) {                                /* the border stays zero for every channel */
        uint32_t *z = (uint32_t *)(void *)scratch;   /* word aligned, pw a multiple of 4 */
        for (int i = 0; i < ph * pw / 4; i++) z[i] = 0;
    }
    for (int c = c0; c < c1; c++) {
        const int8_t *xc = x + (size_t)c * hw, *wc = op->weight + (size_t)c * kp;
        const int32_t m = op->mult[c], b = op->bias[c];
        const int s = op->shift[c];
        int8_t *yc = y + (size_t)c * ho * wo;
        if (!flat) {
            for (int oy = 0; oy < ho; oy++)
                for (int ox = 0; ox < wo; ox++)
                    yc[oy * wo + ox] =
                        (int8_t)rq(taps_border(op, top, xc, wc, oy, ox, b), m, s, lo, hi);
            continue;
        }
        for (int i = 0; i < h; i++) {          /* the channel inside its zero border */
            int8_t *d = scratch + (i + top) * pw + 4;
            const int8_t *src = xc + i * w;
            if (words) {
                const int8_t *sp = src;
                uint32_t *dw = (uint32_t *)(void *)d;
                for (int j = 0; j < w; j += 4) *dw++ = bg_lw_inc(&sp);
            } else {
                for (int j = 0; j < w; j++) d[j] = src[j];
            }
        }
        int32_t k[9];
        for (int t = 0; t < 9; t++) k[t] = wc[t];
        for (int oy = 0; oy < ho; oy++) {
            const int8_t *r = scratch + oy * st * pw + 4 - pad;
            int8_t *yr = yc + oy * wo;
            int ox = 0;
            if (st == 1)                       /* two outputs share four columns a row */
                for (; ox + 1 < wo; ox += 2, r += 2) {
                    int32_t a0 = b, a1 = b;
                    const int8_t *q = r;
                    for (int i = 0; i < 3; i++, q += pw) {
                        const int32_t v0 = q[0], v1 = q[1], v2 = q[2], v3 = q[3];
                        a0 = bg_mac(a0, v0, k[3 * i]); a0 = bg_mac(a0, v1, k[3 * i + 1]);
                        a0 = bg_mac(a0, v2, k[3 * i + 2]);
                        a1 = bg_mac(a1, v1, k[3 * i]); a1 = bg_mac(a1, v2, k[3 * i + 1]);
                        a1 = bg_mac(a1, v3, k[3 * i + 2]);
                    }
                    yr[ox] = (int8_t)rq(a0, m, s, lo, hi);
                    yr[ox + 1] = (int8_t)rq(a1, m, s, lo, hi);
                }
            for (; ox < wo; ox++, r += st)
                yr[ox] = (int8_t)rq(taps9(b, r, pw, k), m, s, lo, hi);
        }
    }
}

/* The cores divide a convolution's output pixels, in pairs (PULP-NN divides output rows, and
 * has row x column variants: pixels are the finest of these, and keep every core busy on a
 * map or an L1 tile of few rows), or, when that leaves a core more work, its output channels
 * in blocks of 4 (each core im2cols every pixel: K bytes per pixel, little beside its share
 * of the dot products) -- whichever split gives the busiest core fewer instructions. */
void bgp_conv2d_rows(const bg_conv *op, int top, const int8_t *x, int8_t *y, int core,
                     int ncores, int8_t *scratch, int scratch_bytes) {
    const int cg = op->cin / op->groups, og = op->cout / op->groups;
    if (cg == 1 && og == 1) {
        depthwise(op, top, x, y, core, ncores, scratch, scratch_bytes);
        return;
    }
    const int kp = (cg * op->kh * op->kw + 3) & ~3, nb = (og + 3) / 4;
    int8_t *c0 = scratch, *c1 = scratch + kp;
    /* the busiest core's work in each split, in instructions as the kernel spends them: an
     * im2col of K bytes per pixel (~5 a byte), a block of 4 outputs per pixel pair (~16 per
     * 4 bytes of K and ~100 around it) */
    const long col = 5L * kp, blk = 4L * kp + 100;
    const int pix = op->ho * op->wo, pairs = (pix + 1) / 2;
    const long pairs_core = (pairs + ncores - 1) / ncores, blocks_core = (nb + ncores - 1) / ncores;
    const long by_pixels = 2 * pairs_core * (col + nb * blk / 2);
    const long by_blocks = (long)pix * (col + blocks_core * blk / 2);
    int q0 = 0, q1 = pairs, b0 = 0, b1 = nb;
    if (by_pixels <= by_blocks) part(pairs, core, ncores, &q0, &q1);
    else part(nb, core, ncores, &b0, &b1);
    if (b0 >= b1 || q0 >= q1) return;
    const int p1 = 2 * q1 < pix ? 2 * q1 : pix;
    for (int g = 0; g < op->groups; g++)
        for (int p = 2 * q0; p < p1; p += 2) {
            const int two = p + 1 < p1;
            im2col(op, top, x, g, p, kp, c0);
            if (two) im2col(op, top, x, g, p + 1, kp, c1);
            for (int b = b0; b < b1; b++) {
                const int o = 4 * b;
                if (two && og - o >= 4)
                    block_full(op, g * og + o, p, kp, c0, c1, y);
                else
                    block(op, g * og + o, og - o < 4 ? og - o : 4, p, two, kp, c0,
                          two ? c1 : c0, y);
            }
        }
}

void bgp_conv2d(const bg_conv *op, const int8_t *x, int8_t *y, int core, int ncores,
                int8_t *scratch) {
    bgp_conv2d_rows(op, op->pad, x, y, core, ncores, scratch, 2 * BG_KMAX);
}

/* section 5: y = clamp((x Mx + f Mf + 2^(S-1)) >> S) on 32-bit words: each product's low word
 * (mul) and high word (mulh), the low words' carry, then round_shift; y may alias f */
void bgp_residual_add(const bg_residual *op, const int8_t *x, const int8_t *f, int8_t *y,
                      int core, int ncores) {
    int c0, c1;
    part(op->c, core, ncores, &c0, &c1);
    for (int c = c0; c < c1; c++) {
        const int s = op->shift[c];
        const int32_t mx = op->mult_x[c], mb = op->mult_body[c];
        const size_t base = (size_t)c * op->hw;
        for (int i = 0; i < op->hw; i++) {
            const int32_t a = x[base + i], b = f[base + i];
            const uint32_t l1 = (uint32_t)a * (uint32_t)mx, l2 = (uint32_t)b * (uint32_t)mb;
            const uint32_t l = l1 + l2;
            const int32_t h = (int32_t)(((int64_t)a * mx) >> 32) + (int32_t)(((int64_t)b * mb) >> 32)
                              + (l < l1);
            y[base + i] = (int8_t)round_shift(h, l, s, -128, 127);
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

/* rq() itself, for the host tests that check it against the spec's exact integers */
int32_t bgp_requant(int32_t acc, int32_t m, int s, int lo, int hi) { return rq(acc, m, s, lo, hi); }
