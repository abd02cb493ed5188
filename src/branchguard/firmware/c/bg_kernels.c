/* branchguard integer kernels (bg_kernels.h): plain C99 loops that accumulate a tile of
 * outputs at a time (so that a host compiler vectorises them and an MCU's inner loop is one
 * load, multiply and add per MAC); integer sums are exact in any order (docs/integer-spec.md
 * section 4 bounds every partial sum), so nothing here depends on the compiler. */
#include "bg_kernels.h"

#include <string.h>

/* the convolution loops are kept apart: inlined into one function, their register pressure
 * costs RV32IMC (31 registers) spills in the inner loops (docs/firmware.md) */
#if defined(__GNUC__)
#define BG_NOINLINE __attribute__((noinline))
#else
#define BG_NOINLINE
#endif

void bg_input(const uint8_t *image, size_t n, int8_t *out) {
    for (size_t i = 0; i < n; i++) out[i] = (int8_t)((int)image[i] - 128);
}

/* pointwise (1x1, stride 1, no padding), grouped or not: for a tile of pixels, the products
 * of one input channel at a time are added to int32 accumulators (contiguous: the compiler
 * vectorises it); integer sums are exact in any order */
static void conv_pointwise(const bg_conv *op, const int8_t *x, int8_t *y) {
    enum { TILE = 256 };
    int32_t acc[TILE];
    const int cg = op->cin / op->groups, og = op->cout / op->groups, hw = op->h * op->w;
    for (int o = 0; o < op->cout; o++) {
        const int8_t *w = op->weight + (size_t)o * cg;
        const int8_t *xg = x + (size_t)(o / og) * cg * hw;
        int8_t *yo = y + (size_t)o * hw;
        for (int p0 = 0; p0 < hw; p0 += TILE) {
            const int n = hw - p0 < TILE ? hw - p0 : TILE;
            for (int p = 0; p < n; p++) acc[p] = op->bias[o];
            for (int c = 0; c < cg; c++) {
                const int32_t wc = w[c];
                const int8_t *xc = xg + (size_t)c * hw + p0;
                for (int p = 0; p < n; p++) acc[p] += wc * xc[p];
            }
            for (int p = 0; p < n; p++)
                yo[p0 + p] = bg_requant(acc[p], op->mult[o], op->shift[o], op->lo, op->hi);
        }
    }
}

/* a convolution with one input channel per group (depthwise, or a first layer on the image),
 * k x k, any stride: one output row at a time, in tiles of TILE outputs; each tap (c, i, j) adds w * x to the tile's int32
 * accumulators over the outputs whose input column is inside the image (the padding is zero,
 * so the others get nothing). The inner loop is one multiply-add per output, contiguous at
 * stride 1 (the compiler vectorises it); rows outside the image are skipped as a whole. On
 * RV32IMC this costs fewer instructions per MAC than a register sum per output pixel with
 * its bounds when the window is narrow (docs/firmware.md). */
BG_NOINLINE static void conv_rows(const bg_conv *op, const int8_t *x, int8_t *y) {
    enum { TILE = 256 };
    int32_t acc[TILE];
    const int cg = op->cin / op->groups, og = op->cout / op->groups, s = op->stride;
    for (int o = 0; o < op->cout; o++) {
        const int c0 = (o / og) * cg;
        const int8_t *wo = op->weight + (size_t)o * cg * op->kh * op->kw;
        for (int oy = 0; oy < op->ho; oy++) {
            const int y0 = oy * s - op->pad;     /* rows outside are zero padding */
            const int i0 = y0 < 0 ? -y0 : 0, i1 = op->h - y0 < op->kh ? op->h - y0 : op->kh;
            int8_t *yr = y + ((size_t)o * op->ho + oy) * op->wo;
            for (int t0 = 0; t0 < op->wo; t0 += TILE) {
                const int t1 = op->wo - t0 < TILE ? op->wo : t0 + TILE;
                for (int p = t0; p < t1; p++) acc[p - t0] = op->bias[o];
                for (int c = 0; c < cg; c++) {
                    const int8_t *xc = x + (size_t)(c0 + c) * op->h * op->w;
                    const int8_t *wc = wo + (size_t)c * op->kh * op->kw;
                    for (int i = i0; i < i1; i++) {
                        const int8_t *xr = xc + (size_t)(y0 + i) * op->w;
                        for (int j = 0; j < op->kw; j++) {
                            const int32_t wv = wc[i * op->kw + j];
                            const int d = j - op->pad;   /* output ox reads column ox*s + d */
                            /* first and last output whose column is inside: ox*s + d >= 0
                             * and ox*s + d <= w - 1 */
                            int lo = d >= 0 ? 0 : (-d + s - 1) / s;
                            int hi = op->w - 1 - d < 0 ? -1 : (op->w - 1 - d) / s;
                            if (lo < t0) lo = t0;
                            if (hi > t1 - 1) hi = t1 - 1;
                            if (lo > hi) continue;
                            int32_t *a = acc + (lo - t0);
                            const int8_t *xs = xr + (lo * s + d);  /* inside: lo * s + d >= 0 */
                            if (s == 1)
                                for (int k = 0; k <= hi - lo; k++) a[k] += wv * xs[k];
                            else
                                for (int k = 0; k <= hi - lo; k++) a[k] += wv * xs[k * s];
                        }
                    }
                }
                for (int p = t0; p < t1; p++)
                    yr[p] = bg_requant(acc[p - t0], op->mult[o], op->shift[o], op->lo, op->hi);
            }
        }
    }
}

/* several input channels per group: per output pixel, the sum of its cg * kh * kw taps in a
 * register (on RV32IMC fewer instructions per MAC than conv_rows for Frontnet's 3 x 3 layers
 * on 32-128 channels, whose output rows are short: docs/firmware.md) */
BG_NOINLINE static void conv_pixels(const bg_conv *op, const int8_t *x, int8_t *y) {
    const int cg = op->cin / op->groups, og = op->cout / op->groups;
    for (int o = 0; o < op->cout; o++) {
        const int c0 = (o / og) * cg;
        const int8_t *wo = op->weight + (size_t)o * cg * op->kh * op->kw;
        for (int oy = 0; oy < op->ho; oy++) {
            const int y0 = oy * op->stride - op->pad;     /* rows outside are zero padding */
            const int i0 = y0 < 0 ? -y0 : 0, i1 = op->h - y0 < op->kh ? op->h - y0 : op->kh;
            for (int ox = 0; ox < op->wo; ox++) {
                const int x0 = ox * op->stride - op->pad;
                const int j0 = x0 < 0 ? -x0 : 0, j1 = op->w - x0 < op->kw ? op->w - x0 : op->kw;
                int32_t acc = op->bias[o];
                for (int c = 0; c < cg; c++) {
                    const int8_t *xc = x + (size_t)(c0 + c) * op->h * op->w;
                    const int8_t *wc = wo + (size_t)c * op->kh * op->kw;
                    for (int i = i0; i < i1; i++) {
                        const int8_t *xr = xc + (size_t)(y0 + i) * op->w + x0;
                        const int8_t *wr = wc + i * op->kw;
                        for (int j = j0; j < j1; j++) acc += (int32_t)wr[j] * xr[j];
                    }
                }
                y[((size_t)o * op->ho + oy) * op->wo + ox] =
                    bg_requant(acc, op->mult[o], op->shift[o], op->lo, op->hi);
            }
        }
    }
}

void bg_conv2d(const bg_conv *op, const int8_t *x, int8_t *y) {
    if (op->kh == 1 && op->kw == 1 && op->stride == 1 && op->pad == 0)
        conv_pointwise(op, x, y);
    else if (op->cin != op->groups)  /* several input channels per group */
        conv_pixels(op, x, y);
    else
        conv_rows(op, x, y);
}

void bg_residual_add(const bg_residual *op, const int8_t *x, const int8_t *f, int8_t *y) {
    for (int c = 0; c < op->c; c++) {
        const int s = op->shift[c];
        const int64_t mx = op->mult_x[c], mb = op->mult_body[c], r = (int64_t)1 << (s - 1);
        for (int i = 0; i < op->hw; i++) {
            const size_t k = (size_t)c * op->hw + i;
            y[k] = bg_clamp8(bg_asr(x[k] * mx + f[k] * mb + r, s), -128, 127);
        }
    }
}

void bg_maxpool(int c, int h, int w, int k, int stride, const int8_t *x, int8_t *y) {
    const int ho = (h - k) / stride + 1, wo = (w - k) / stride + 1;
    for (int ch = 0; ch < c; ch++)
        for (int oy = 0; oy < ho; oy++)
            for (int ox = 0; ox < wo; ox++) {
                int m = -128;
                for (int i = 0; i < k; i++)
                    for (int j = 0; j < k; j++) {
                        const int v = x[((size_t)ch * h + oy * stride + i) * w + ox * stride + j];
                        if (v > m) m = v;
                    }
                y[((size_t)ch * ho + oy) * wo + ox] = (int8_t)m;
            }
}

void bg_gap(int c, int hw, const int32_t *mult, const int8_t *shift, const int8_t *x,
            int8_t *y) {
    for (int ch = 0; ch < c; ch++) {
        int32_t acc = 0;
        for (int i = 0; i < hw; i++) acc += x[(size_t)ch * hw + i];
        y[ch] = bg_requant(acc, mult[ch], shift[ch], -128, 127);
    }
}

void bg_linear_fwd(const bg_linear *op, const int8_t *x, int8_t *y) {
    for (int o = 0; o < op->out; o++) {
        int32_t acc = op->bias[o];
        const int8_t *wo = op->weight + (size_t)o * op->in;
        for (int i = 0; i < op->in; i++) acc += (int32_t)wo[i] * x[i];
        if (op->requant) y[o] = bg_requant(acc, op->mult[o], op->shift[o], op->lo, op->hi);
        else memcpy(y + 4 * (size_t)o, &acc, 4);
    }
}
