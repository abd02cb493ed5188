/* PULP-NN-style kernels for a cluster of cores (bg_pulp.c) and the stage runner that divides
 * every op over them (bg_cluster.c). The op tables are bg_kernels.h's, with the weights packed
 * as `export c --kernels pulp` writes them (rows padded with zeros to whole words). */
#ifndef BG_PULP_H
#define BG_PULP_H

#include "bg_kernels.h"
#include "bg_model.h"

#ifndef BG_MAX_CORES
#define BG_MAX_CORES 8
#endif
#ifndef BG_KMAX
#define BG_KMAX 4096            /* the longest padded K of a convolution: im2col of 2 pixels */
#endif

void bgp_conv2d(const bg_conv *op, const int8_t *x, int8_t *y, int core, int ncores,
                int8_t *scratch);                  /* scratch: 2 * BG_KMAX bytes, per core */
void bgp_residual_add(const bg_residual *op, const int8_t *x, const int8_t *f, int8_t *y,
                      int core, int ncores);
void bgp_maxpool(int c, int h, int w, int k, int stride, const int8_t *x, int8_t *y, int core,
                 int ncores);
void bgp_gap(int c, int hw, const int32_t *mult, const int8_t *shift, const int8_t *x,
             int8_t *y, int core, int ncores);
void bgp_linear(const bg_linear *op, const int8_t *x, int8_t *y, int core, int ncores);
int32_t bgp_requant(int32_t acc, int32_t m, int s, int lo, int hi);   /* section 3 */

/* 0, or 1 + the index of a step that is not runnable (an op too long for BG_KMAX) */
int bgp_check_stage(const bg_stage *s);
/* step i of s, core's slice of it */
int bgp_run_step(const bg_stage *s, int i, int8_t *arena, int core, int ncores);
/* the whole stage on one host thread, each step's slices one after another (the bytes of a
 * cluster run) */
int bgp_run_stage_seq(const bg_stage *s, int8_t *arena, int ncores);

/* L1 tiling (bg_tiled.c): per step, the output rows (convolutions) and output channels or
 * neurons of a tile, as firmware/tiling.py plans them; the DMA's bytes and transfers */
#ifndef BGP_L1_BYTES
#define BGP_L1_BYTES 65536      /* GAP8's cluster L1 (TCDM) */
#endif
typedef struct { uint16_t rows, channels; } bgp_tile;
typedef struct { uint32_t in_bytes, out_bytes, transfers, l1_peak; } bgp_dma;

void bgp_conv2d_rows(const bg_conv *op, int top, const int8_t *x, int8_t *y, int core,
                     int ncores, int8_t *scratch, int scratch_bytes);
int8_t *bgp_l1(void);
/* tiles of step i (-1: the plan has none for it) */
int bgp_tile_count(const bg_stage *s, const bgp_tile *plan, int i);
/* the DMA's work before tile j of step i (one core): its inputs from the arena l2 into L1;
 * 0, or 1 + i when the tile does not fit L1 */
int bgp_tile_load(const bg_stage *s, const bgp_tile *plan, int i, int j, int8_t *l2,
                  int ncores, bgp_dma *d);
/* every core, after the load: its slice of the tile loaded */
void bgp_tile_compute(int core, int ncores);
/* the DMA's work after the compute (one core): the output tile back to l2 */
void bgp_tile_store(int8_t *l2, bgp_dma *d);
/* the whole stage tiled, each tile's core slices one after another */
int bgp_run_stage_tiled_seq(const bg_stage *s, const bgp_tile *plan, int8_t *l2, int ncores,
                            bgp_dma *d);

#endif
