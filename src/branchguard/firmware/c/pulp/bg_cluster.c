/* The stage runner of the PULP build: every step divided over the cores (bg_pulp.c says
 * how), a step's slices all done before the next step starts. On the cluster each core calls
 * bgp_run_step for every step with a barrier between; on the host bgp_run_stage_seq runs
 * the slices one after another. */
#include "bg_pulp.h"

#include <string.h>

static int8_t scratch[BG_MAX_CORES][2 * BG_KMAX] __attribute__((aligned(4)));

int bgp_check_stage(const bg_stage *s) {
    if (bg_check_stage(s)) return bg_check_stage(s);
    for (int i = 0; i < s->n; i++) {
        const bg_step *t = &s->steps[i];
        if (t->kind != BG_CONV) continue;
        const bg_conv *op = (const bg_conv *)t->op;
        if (((op->cin / op->groups * op->kh * op->kw + 3) & ~3) > BG_KMAX) return i + 1;
    }
    return 0;
}

int bgp_run_step(const bg_stage *s, int i, int8_t *arena, int core, int ncores) {
    const bg_step *t = &s->steps[i];
    int8_t *x = arena + t->in, *y = arena + t->out;
    switch (t->kind) {
    case BG_CONV:
        bgp_conv2d((const bg_conv *)t->op, x, y, core, ncores, scratch[core]);
        break;
    case BG_RESIDUAL:
        bgp_residual_add((const bg_residual *)t->op, arena + t->skip, x, y, core, ncores);
        break;
    case BG_MAXPOOL: bgp_maxpool(t->c, t->h, t->w, t->k, t->stride, x, y, core, ncores); break;
    case BG_GAP: bgp_gap(t->c, t->h * t->w, t->mult, t->shift, x, y, core, ncores); break;
    case BG_FLATTEN:
        if (core == 0 && t->in != t->out)
            for (uint32_t k = 0; k < t->bytes; k++) y[k] = x[k];
        break;
    case BG_LINEAR: bgp_linear((const bg_linear *)t->op, x, y, core, ncores); break;
    default: return i + 1;
    }
    return 0;
}

int bgp_run_stage_seq(const bg_stage *s, int8_t *arena, int ncores) {
    if (ncores < 1 || ncores > BG_MAX_CORES) return -1;
    for (int i = 0; i < s->n; i++)
        for (int c = 0; c < ncores; c++)
            if (bgp_run_step(s, i, arena, c, ncores)) return i + 1;
    return 0;
}
