/* branchguard integer kernels: docs/integer-spec.md in C99, bit for bit.
 *
 * No malloc, no floats, no library beyond <stdint.h> and <stddef.h>. Tensors are int8, one
 * sample, C order (C, H, W). Accumulators are int32 (section 4 bounds them below 2^31);
 * requantization products are int64. Right shifts of negative values go through bg_asr(),
 * which floors, because C leaves >> of a negative number implementation-defined. */
#ifndef BG_KERNELS_H
#define BG_KERNELS_H

#include <stddef.h>
#include <stdint.h>

/* floor(v / 2^s) for 0 <= s <= 62, defined for every v */
static inline int64_t bg_asr(int64_t v, int s) {
    return v >= 0 ? (v >> s) : ~((~v) >> s);
}

static inline int8_t bg_clamp8(int64_t v, int lo, int hi) {
    return (int8_t)(v < lo ? lo : (v > hi ? hi : v));
}

/* section 3: clamp((acc * M + (1 << (S - 1))) >> S, lo, hi) */
static inline int8_t bg_requant(int64_t acc, int64_t m, int s, int lo, int hi) {
    return bg_clamp8(bg_asr(acc * m + ((int64_t)1 << (s - 1)), s), lo, hi);
}

typedef struct {
    int cin, h, w;              /* input */
    int cout, kh, kw, stride, pad, groups;
    int ho, wo;                 /* output */
    const int8_t *weight;       /* (cout, cin/groups, kh, kw) */
    const int32_t *bias;        /* (cout) */
    const int32_t *mult;        /* (cout), 0 <= M < 2^31 */
    const int8_t *shift;        /* (cout), 1..62 */
    int lo, hi;
} bg_conv;

typedef struct {
    int c, hw;
    const int32_t *mult_x, *mult_body;
    const int8_t *shift;
} bg_residual;

typedef struct {
    int in, out, requant;       /* requant 0: the final layer, int32 output */
    const int8_t *weight;       /* (out, in) */
    const int32_t *bias;
    const int32_t *mult;        /* NULL when requant is 0 */
    const int8_t *shift;
    int lo, hi;
} bg_linear;

/* section 1: camera byte v -> v - 128 */
void bg_input(const uint8_t *image, size_t n, int8_t *out);
/* section 4: standard, depthwise, pointwise and grouped convolution + requantization */
void bg_conv2d(const bg_conv *op, const int8_t *x, int8_t *y);
/* section 5: y = clamp((x Mx + f Mf + round) >> S); y may alias f */
void bg_residual_add(const bg_residual *op, const int8_t *x, const int8_t *f, int8_t *y);
/* section 6 */
void bg_maxpool(int c, int h, int w, int k, int stride, const int8_t *x, int8_t *y);
void bg_gap(int c, int hw, const int32_t *mult, const int8_t *shift, const int8_t *x, int8_t *y);
/* section 7: flatten is the identity on C-order memory; linear writes int8 values, or (the
 * final layer) int32 values in the machine's byte order, 4 bytes each, into y */
void bg_linear_fwd(const bg_linear *op, const int8_t *x, int8_t *y);

#endif
