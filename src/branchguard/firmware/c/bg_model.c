#include "bg_model.h"

void bg_run_stage(const bg_stage *s, int8_t *arena) {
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
        default: break;
        }
    }
}
