#include "bg_model.h"

/* 0, or 1 + the index of the first step that is not one bg_run_stage can run (an unknown
 * kind, or an op table missing): tables from another version of the exporter */
int bg_check_stage(const bg_stage *s) {
    for (int i = 0; i < s->n; i++) {
        const bg_step *t = &s->steps[i];
        int needs_op = t->kind == BG_CONV || t->kind == BG_RESIDUAL || t->kind == BG_LINEAR;
        if (t->kind < BG_CONV || t->kind > BG_LINEAR || (needs_op && !t->op)) return i + 1;
    }
    return 0;
}

/* 0, or 1 + the index of a step it could not run (then it stops there) */
int bg_run_stage(const bg_stage *s, int8_t *arena) {
    for (int i = 0; i < s->n; i++) {
        const bg_step *t = &s->steps[i];
        int8_t *x = arena + t->in, *y = arena + t->out;
        switch (t->kind) {
        case BG_CONV: bg_conv2d((const bg_conv *)t->op, x, y); break;
        case BG_RESIDUAL:
            bg_residual_add((const bg_residual *)t->op, arena + t->skip, x, y);
            break;
        case BG_MAXPOOL: bg_maxpool(t->c, t->h, t->w, t->k, t->stride, x, y); break;
        case BG_GAP: bg_gap(t->c, t->h * t->w, t->mult, t->shift, x, y); break;
        case BG_FLATTEN:
            if (t->in != t->out)
                for (uint32_t k = 0; k < t->bytes; k++) y[k] = x[k];
            break;
        case BG_LINEAR: bg_linear_fwd((const bg_linear *)t->op, x, y); break;
        default: return i + 1;
        }
    }
    return 0;
}
