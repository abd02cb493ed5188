/* Host check program: frames (H*W bytes each) on stdin; per frame on stdout: T, every
 * branch B_k, the head's int32 accumulators and the fallback's (machine byte order). */
#include <stdio.h>
#include <stdlib.h>

#include "bg_model_data.h"

static uint8_t image[BG_IMAGE_H * BG_IMAGE_W];
static int8_t t[BG_T_BYTES], b[BG_N_BRANCHES * BG_B_BYTES];
static int32_t acc[BG_POSE_N];

int main(void) {
    if (bg_model_check()) return 2;  /* tables from another exporter */
    while (fread(image, 1, sizeof image, stdin) == sizeof image) {
        bg_trunk_run(image, t);
        fwrite(t, 1, sizeof t, stdout);
        for (int k = 0; k < BG_N_BRANCHES; k++) bg_branch_run(k, t, b + k * BG_B_BYTES);
        fwrite(b, 1, sizeof b, stdout);
        bg_head_run(b, acc);
        fwrite(acc, sizeof acc[0], BG_POSE_N, stdout);
#if BG_HAS_FALLBACK
        bg_fallback_run(image, acc);
        fwrite(acc, sizeof acc[0], BG_POSE_N, stdout);
#endif
    }
    return 0;
}
