/* A stage as a table of steps over one static arena (offsets from the exported memory plan),
 * run by bg_run_stage(). The tables and the arena come from `branchguard export c`. */
#ifndef BG_MODEL_H
#define BG_MODEL_H

#include "bg_kernels.h"

enum { BG_CONV = 1, BG_RESIDUAL = 2, BG_MAXPOOL = 3, BG_GAP = 4, BG_FLATTEN = 5,
       BG_LINEAR = 6 };

typedef struct {
    uint8_t kind;
    uint32_t in, out;          /* arena offsets of the input and the output */
    uint32_t skip;             /* BG_RESIDUAL: offset of the block's input x (in = body out) */
    const void *op;            /* bg_conv, bg_residual or bg_linear */
    int c, h, w, k, stride;    /* BG_MAXPOOL, BG_GAP (c, hw = h * w) */
    const int32_t *mult;       /* BG_GAP */
    const int8_t *shift;
    uint32_t bytes;            /* BG_FLATTEN: bytes moved (in != out) */
} bg_step;

typedef struct {
    const bg_step *steps;
    int n;
    uint32_t in, out;          /* arena offsets of the stage's input and output */
    uint32_t in_bytes, out_bytes;
} bg_stage;

int bg_check_stage(const bg_stage *s);            /* 0: every step is runnable */
int bg_run_stage(const bg_stage *s, int8_t *arena); /* 0, or 1 + the step it stopped at */

#endif
