/* Every step of a stage computed from a 64 kB L1 arena in the tiles `export c --kernels pulp`
 * plans (firmware/tiling.py, as DORY plans them: Burrello et al., arXiv:2008.07127): for each
 * tile the DMA's work (bgp_tile_load: the input rows the tile needs with their halo, the
 * weights and per-channel constants of its output channels; bgp_tile_store: the output tile
 * back to L2) is done apart from the cores' work (bgp_tile_compute, each core its slice, as
 * bg_pulp.c divides a whole op), and every byte the DMA moves is counted. The kernels are the
 * whole-map kernels run on the tile's sub-op: a tile of output rows holds the input rows it
 * needs, so its convolution has `top` zero rows above (the map's padding on the first tile,
 * none below it) and the map's padding left, right and below.
 *
 * Order: a convolution's tiles go over output rows inside output-channel blocks, so a block's
 * weights come in once (the DMA moves them when the block changes); a linear layer's input
 * comes in once, with its first tile. Here the copies run between the compute phases, one
 * buffer each; double buffering (the next tile's load during this tile's compute) is what
 * the plan's L1 budget allows for, not executed.
 *
 * Layout in L1 (each part word aligned): the tile's descriptor, the input tile(s), weights,
 * bias, multipliers, shifts, the output tile, then the cores' scratch. */
#include "bg_pulp.h"

#include <string.h>

static int8_t bgp_l1_arena[BGP_L1_BYTES] __attribute__((aligned(8)));

int8_t *bgp_l1(void) { return bgp_l1_arena; }

typedef struct {
    int c, h, w, k, stride;
    const int32_t *mult;                    /* gap */
    const int8_t *shift;
} pool_t;

typedef struct {
    int kind, top, scratch_bytes, ok;
    union { bg_conv conv; bg_residual res; bg_linear lin; pool_t pool; } u;
    int8_t *x, *f, *y, *scratch;
    uint32_t out_off, chunk, chunks, stride_l2;   /* the output tile's way back to L2 */
} desc_t;

#define BGP_DESCRIPTOR 256       /* firmware/tiling.py's DESCRIPTOR: L1 the plan leaves it */
_Static_assert(sizeof(desc_t) <= BGP_DESCRIPTOR, "the tile descriptor outgrew its L1 room");

static inline uint32_t up4(uint32_t n) { return (n + 3u) & ~3u; }
static inline int cdiv(int a, int b) { return (a + b - 1) / b; }

/* one 2-D transfer: n chunks of len bytes, strides in bytes */
static void dma(int8_t *dst, uint32_t dst_stride, const int8_t *src, uint32_t src_stride,
                uint32_t len, uint32_t n, uint32_t *count, bgp_dma *d) {
    for (uint32_t i = 0; i < n; i++) memcpy(dst + i * dst_stride, src + i * src_stride, len);
    *count += len * n;
    d->transfers++;
}

static int dw_of(const bg_conv *op) { return op->groups == op->cin && op->groups == op->cout; }

int bgp_tile_count(const bg_stage *s, const bgp_tile *plan, int i) {
    const bg_step *t = &s->steps[i];
    const bgp_tile *p = &plan[i];
    switch (t->kind) {
    case BG_CONV: {
        const bg_conv *op = (const bg_conv *)t->op;
        if (!p->rows || !p->channels) return -1;
        return cdiv(op->ho, p->rows) * cdiv(op->cout, p->channels);
    }
    case BG_RESIDUAL: return p->channels ? cdiv(((const bg_residual *)t->op)->c, p->channels) : -1;
    case BG_MAXPOOL:
    case BG_GAP: return p->channels ? cdiv(t->c, p->channels) : -1;
    case BG_LINEAR: return p->channels ? cdiv(((const bg_linear *)t->op)->out, p->channels) : -1;
    case BG_FLATTEN: return 1;
    default: return -1;
    }
}

/* a bump allocator over L1 after the descriptor; 0 when it does not fit */
typedef struct { uint32_t used; } l1_t;
static int8_t *take(l1_t *a, uint32_t n) {
    const uint32_t at = a->used;
    a->used += up4(n);
    return a->used <= BGP_L1_BYTES ? bgp_l1_arena + at : 0;
}

static void conv_load(const bg_step *t, const bgp_tile *p, int j, const int8_t *l2,
                      desc_t *dsc, l1_t *a, int ncores, bgp_dma *d) {
    const bg_conv *op = (const bg_conv *)t->op;
    const int dw = dw_of(op), nr = cdiv(op->ho, p->rows);
    const int cb = j / nr, rb = j % nr;
    const int oy0 = rb * p->rows, oy1 = oy0 + p->rows < op->ho ? oy0 + p->rows : op->ho;
    const int oc0 = cb * p->channels,
              oc1 = oc0 + p->channels < op->cout ? oc0 + p->channels : op->cout;
    const int tc = oc1 - oc0, cg = op->cin / op->groups;
    const int need_lo = oy0 * op->stride - op->pad, need_hi = (oy1 - 1) * op->stride - op->pad + op->kh;
    const int r_lo = need_lo > 0 ? need_lo : 0, r_hi = need_hi < op->h ? need_hi : op->h;
    const int rows = r_hi - r_lo, inch = dw ? tc : op->cin, c_in0 = dw ? oc0 : 0;
    const int kp = (cg * op->kh * op->kw + 3) & ~3;
    const int pw = (4 + op->w + op->pad + 3) & ~3;
    const uint32_t hw = (uint32_t)op->h * op->w, len = (uint32_t)rows * op->w;
    /* every region is as large as the layer's largest tile needs, so that it is in the same
     * place for every tile (a block's weights stay for its row tiles) */
    const int tc0 = p->channels < op->cout ? p->channels : op->cout;
    const int in_max = (p->rows - 1) * op->stride + op->kh < op->h
                       ? (p->rows - 1) * op->stride + op->kh : op->h;
    const uint32_t core = dw ? up4((uint32_t)pw * (in_max + 2 * op->pad)) : 2u * kp;
    if (!dw && op->groups > 1 && tc != op->cout) return;   /* grouped: whole maps of channels */
    int8_t *x = take(a, (uint32_t)(dw ? tc0 : op->cin) * in_max * op->w),
           *w = take(a, (uint32_t)tc0 * kp);
    int8_t *b = take(a, 4u * tc0), *m = take(a, 4u * tc0), *sh = take(a, tc0);
    int8_t *y = take(a, (uint32_t)tc0 * p->rows * op->wo), *scr = take(a, ncores * core);
    if (!x || !w || !b || !m || !sh || !y || !scr) return;
    dma(x, len, l2 + t->in + (uint32_t)c_in0 * hw + (uint32_t)r_lo * op->w, hw, len, inch,
        &d->in_bytes, d);
    if (rb == 0) {                              /* a new block of output channels */
        dma(w, 0, op->weight + (uint32_t)oc0 * kp, 0, (uint32_t)tc * kp, 1, &d->in_bytes, d);
        dma(b, 0, (const int8_t *)(op->bias + oc0), 0, 4u * tc, 1, &d->in_bytes, d);
        dma(m, 0, (const int8_t *)(op->mult + oc0), 0, 4u * tc, 1, &d->in_bytes, d);
        dma(sh, 0, op->shift + oc0, 0, (uint32_t)tc, 1, &d->in_bytes, d);
    }
    bg_conv *s = &dsc->u.conv;
    *s = *op;
    s->cin = inch;
    s->h = rows;
    s->cout = tc;
    s->groups = dw ? tc : op->groups;
    s->ho = oy1 - oy0;
    s->weight = w;
    s->bias = (const int32_t *)(void *)b;
    s->mult = (const int32_t *)(void *)m;
    s->shift = sh;
    dsc->top = r_lo - need_lo;
    dsc->x = x;
    dsc->y = y;
    dsc->scratch = scr;
    dsc->scratch_bytes = (int)core;
    dsc->out_off = t->out + ((uint32_t)oc0 * op->ho + oy0) * op->wo;
    dsc->chunk = (uint32_t)(oy1 - oy0) * op->wo;
    dsc->chunks = tc;
    dsc->stride_l2 = (uint32_t)op->ho * op->wo;
    dsc->ok = 1;
}

/* channels c0 .. c1 of tile j of a step tiled over `per` channels */
static void span(int j, int per, int n, int *c0, int *c1) {
    *c0 = j * per;
    *c1 = *c0 + per < n ? *c0 + per : n;
}

static void res_load(const bg_step *t, const bgp_tile *p, int j, const int8_t *l2,
                     desc_t *dsc, l1_t *a, bgp_dma *d) {
    const bg_residual *op = (const bg_residual *)t->op;
    int c0, c1;
    span(j, p->channels, op->c, &c0, &c1);
    const uint32_t tc = c1 - c0, n = tc * op->hw, at = (uint32_t)c0 * op->hw;
    int8_t *x = take(a, n), *f = take(a, n), *mx = take(a, 4 * tc), *mb = take(a, 4 * tc),
           *sh = take(a, tc);
    if (!x || !f || !mx || !mb || !sh) return;
    dma(x, 0, l2 + t->skip + at, 0, n, 1, &d->in_bytes, d);
    dma(f, 0, l2 + t->in + at, 0, n, 1, &d->in_bytes, d);
    dma(mx, 0, (const int8_t *)(op->mult_x + c0), 0, 4 * tc, 1, &d->in_bytes, d);
    dma(mb, 0, (const int8_t *)(op->mult_body + c0), 0, 4 * tc, 1, &d->in_bytes, d);
    dma(sh, 0, op->shift + c0, 0, tc, 1, &d->in_bytes, d);
    dsc->u.res = (bg_residual){(int)tc, op->hw, (const int32_t *)(void *)mx,
                             (const int32_t *)(void *)mb, sh};
    dsc->x = x;
    dsc->f = f;
    dsc->y = f;                                 /* y may alias f (section 5) */
    dsc->out_off = t->out + at;
    dsc->chunk = n;
    dsc->chunks = 1;
    dsc->stride_l2 = 0;
    dsc->ok = 1;
}

static void pool_load(const bg_step *t, const bgp_tile *p, int j, const int8_t *l2,
                      desc_t *dsc, l1_t *a, bgp_dma *d) {
    int c0, c1;
    span(j, p->channels, t->c, &c0, &c1);
    const uint32_t tc = c1 - c0, hw = (uint32_t)t->h * t->w;
    const uint32_t out = t->kind == BG_GAP ? 1u
                         : (uint32_t)((t->h - t->k) / t->stride + 1) * ((t->w - t->k) / t->stride + 1);
    int8_t *x = take(a, tc * hw), *y = take(a, tc * out), *m = 0, *sh = 0;
    if (t->kind == BG_GAP) {
        m = take(a, 4 * tc);
        sh = take(a, tc);
        if (!m || !sh) return;
        dma(m, 0, (const int8_t *)(t->mult + c0), 0, 4 * tc, 1, &d->in_bytes, d);
        dma(sh, 0, t->shift + c0, 0, tc, 1, &d->in_bytes, d);
    }
    if (!x || !y) return;
    dma(x, 0, l2 + t->in + (uint32_t)c0 * hw, 0, tc * hw, 1, &d->in_bytes, d);
    dsc->u.pool.c = (int)tc;
    dsc->u.pool.h = t->h;
    dsc->u.pool.w = t->w;
    dsc->u.pool.k = t->k;
    dsc->u.pool.stride = t->stride;
    dsc->u.pool.mult = (const int32_t *)(void *)m;
    dsc->u.pool.shift = sh;
    dsc->x = x;
    dsc->y = y;
    dsc->out_off = t->out + (uint32_t)c0 * out;
    dsc->chunk = tc * out;
    dsc->chunks = 1;
    dsc->stride_l2 = 0;
    dsc->ok = 1;
}

static void linear_load(const bg_step *t, const bgp_tile *p, int j, const int8_t *l2,
                        desc_t *dsc, l1_t *a, bgp_dma *d) {
    const bg_linear *op = (const bg_linear *)t->op;
    int o0, o1;
    span(j, p->channels, op->out, &o0, &o1);
    const uint32_t tn = o1 - o0, kp = (op->in + 3u) & ~3u, tn0 = p->channels < op->out ? p->channels : op->out;
    const uint32_t ob = op->requant ? 1u : 4u;
    int8_t *x = take(a, kp), *w = take(a, tn0 * kp), *b = take(a, 4 * tn0);
    int8_t *m = op->requant ? take(a, 4 * tn0) : 0, *sh = op->requant ? take(a, tn0) : 0;
    int8_t *y = take(a, tn0 * ob);
    if (!x || !w || !b || !y || (op->requant && (!m || !sh))) return;
    if (j == 0) dma(x, 0, l2 + t->in, 0, op->in, 1, &d->in_bytes, d);
    dma(w, 0, op->weight + o0 * kp, 0, tn * kp, 1, &d->in_bytes, d);
    dma(b, 0, (const int8_t *)(op->bias + o0), 0, 4 * tn, 1, &d->in_bytes, d);
    if (op->requant) {
        dma(m, 0, (const int8_t *)(op->mult + o0), 0, 4 * tn, 1, &d->in_bytes, d);
        dma(sh, 0, op->shift + o0, 0, tn, 1, &d->in_bytes, d);
    }
    dsc->u.lin = *op;
    dsc->u.lin.out = (int)tn;
    dsc->u.lin.weight = w;
    dsc->u.lin.bias = (const int32_t *)(void *)b;
    dsc->u.lin.mult = (const int32_t *)(void *)m;
    dsc->u.lin.shift = sh;
    dsc->x = x;
    dsc->y = y;
    dsc->out_off = t->out + o0 * ob;
    dsc->chunk = tn * ob;
    dsc->chunks = 1;
    dsc->stride_l2 = 0;
    dsc->ok = 1;
}

int bgp_tile_load(const bg_stage *s, const bgp_tile *plan, int i, int j, int8_t *l2,
                  int ncores, bgp_dma *d) {
    const bg_step *t = &s->steps[i];
    desc_t *dsc = (desc_t *)(void *)bgp_l1_arena;
    l1_t a = {BGP_DESCRIPTOR};
    dsc->kind = t->kind;
    dsc->ok = 0;
    switch (t->kind) {
    case BG_CONV: conv_load(t, &plan[i], j, l2, dsc, &a, ncores, d); break;
    case BG_RESIDUAL: res_load(t, &plan[i], j, l2, dsc, &a, d); break;
    case BG_MAXPOOL:
    case BG_GAP: pool_load(t, &plan[i], j, l2, dsc, &a, d); break;
    case BG_LINEAR:
        /* the first tile's input stays where the bump allocator puts it for every tile */
        linear_load(t, &plan[i], j, l2, dsc, &a, d);
        break;
    case BG_FLATTEN:                            /* L2 to L2, no compute */
        if (t->in != t->out) {
            dma(l2 + t->out, 0, l2 + t->in, 0, t->bytes, 1, &d->in_bytes, d);
            d->out_bytes += t->bytes;
        }
        dsc->ok = 2;
        break;
    default: break;
    }
    if (dsc->ok == 1 && a.used > BGP_L1_BYTES) dsc->ok = 0;
    if (dsc->ok && a.used > d->l1_peak) d->l1_peak = a.used;
    return dsc->ok ? 0 : i + 1;
}

void bgp_tile_compute(int core, int ncores) {
    const desc_t *dsc = (const desc_t *)(const void *)bgp_l1_arena;
    if (dsc->ok != 1) return;
    switch (dsc->kind) {
    case BG_CONV:
        bgp_conv2d_rows(&dsc->u.conv, dsc->top, dsc->x, dsc->y, core, ncores,
                        dsc->scratch + core * dsc->scratch_bytes, dsc->scratch_bytes);
        break;
    case BG_RESIDUAL: bgp_residual_add(&dsc->u.res, dsc->x, dsc->f, dsc->y, core, ncores); break;
    case BG_MAXPOOL:
        bgp_maxpool(dsc->u.pool.c, dsc->u.pool.h, dsc->u.pool.w, dsc->u.pool.k,
                    dsc->u.pool.stride, dsc->x, dsc->y, core, ncores);
        break;
    case BG_GAP:
        bgp_gap(dsc->u.pool.c, dsc->u.pool.h * dsc->u.pool.w, dsc->u.pool.mult,
                dsc->u.pool.shift, dsc->x, dsc->y, core, ncores);
        break;
    case BG_LINEAR: bgp_linear(&dsc->u.lin, dsc->x, dsc->y, core, ncores); break;
    default: break;
    }
}

void bgp_tile_store(int8_t *l2, bgp_dma *d) {
    const desc_t *dsc = (const desc_t *)(const void *)bgp_l1_arena;
    if (dsc->ok != 1) return;
    dma(l2 + dsc->out_off, dsc->stride_l2, dsc->y, dsc->chunk, dsc->chunk, dsc->chunks,
        &d->out_bytes, d);
}

int bgp_run_stage_tiled_seq(const bg_stage *s, const bgp_tile *plan, int8_t *l2, int ncores,
                            bgp_dma *d) {
    if (ncores < 1 || ncores > BG_MAX_CORES) return -1;
    for (int i = 0; i < s->n; i++) {
        const int n = bgp_tile_count(s, plan, i);
        if (n < 1) return i + 1;
        for (int j = 0; j < n; j++) {
            if (bgp_tile_load(s, plan, i, j, l2, ncores, d)) return i + 1;
            for (int c = 0; c < ncores; c++) bgp_tile_compute(c, ncores);
            bgp_tile_store(l2, d);
        }
    }
    return 0;
}
