/* Bare-metal runner for the spike simulator: one exported stage (bg_stage_data.c, PULP
 * kernels) on BG_CORES harts, every step divided over them with a barrier between steps, on
 * the samples of bg_case.h; each hart counts its retired instructions per step (minstret,
 * around its own slice only: the barrier's waiting is not counted). Hart 0 compares every
 * output byte with the expected bytes and prints, through spike's HTIF, one line per step
 *   step I KIND n0 n1 ... (the instructions of each hart, all samples)
 * then `mismatches N`, and exits with status 0 when N is 0 (1 otherwise). Built with
 * BG_TILED, every step runs from L1 in the stage's tiles (bg_tiled.c): hart 0 does the DMA's
 * copies between barriers, and the counts are the compute alone; per step one more line
 *   dma I IN OUT TRANSFERS INSNS CRITICAL (bytes L2 -> L1, L1 -> L2, 2-D transfers, hart
 *   0's copying instructions: what the DMA would do instead; the sum over tiles of each
 *   tile's busiest hart, since a barrier follows every tile), all samples
 * and `l1 PEAK` (the most L1 a tile used). */
#include <stdint.h>
#include <string.h>

#include "bg_case.h"
#include "bg_pulp.h"

#ifndef BG_CORES
#define BG_CORES 8
#endif
#define BG_MAX_STEPS 512

volatile uint64_t tohost __attribute__((section(".tohost"), aligned(64)));
volatile uint64_t fromhost __attribute__((section(".tohost"), aligned(64)));

const bg_stage *bg_stage_table(void);
int8_t *bg_stage_arena(void);
#ifdef BG_TILED
const bgp_tile *bg_stage_tiles(void);
static bgp_dma dmas[BG_MAX_STEPS];
static uint32_t dma_insns[BG_MAX_STEPS], critical[BG_MAX_STEPS];
static volatile uint32_t tile_count[BG_CORES];
#endif

static volatile int flags[BG_CORES], sense;
static uint32_t counts[BG_MAX_STEPS][BG_CORES];
static volatile int mismatches, failed;

/* the freestanding build's memcpy, memmove and memset (the compiler calls them) */
void *memcpy(void *d, const void *s, size_t n) {
    uint8_t *dd = d;
    const uint8_t *ss = s;
    while (n--) *dd++ = *ss++;
    return d;
}
void *memmove(void *d, const void *s, size_t n) {
    uint8_t *dd = d;
    const uint8_t *ss = s;
    if (dd < ss)
        while (n--) *dd++ = *ss++;
    else
        while (n--) dd[n] = ss[n];
    return d;
}
void *memset(void *d, int v, size_t n) {
    uint8_t *dd = d;
    while (n--) *dd++ = (uint8_t)v;
    return d;
}

static inline uint32_t instret(void) {
    uint32_t v;
    __asm__ volatile("csrr %0, minstret" : "=r"(v));
    return v;
}

/* sense-reversing barrier on plain loads and stores (each hart writes only its own flag) */
static void barrier(int id) {
    const int s = !sense;
    if (id == 0) {
        for (int i = 1; i < BG_CORES; i++)
            while (flags[i] != s) {}
        sense = s;
    } else {
        flags[id] = s;
        while (sense != s) {}
    }
}

static void put(const char *s, int n) {          /* HTIF: the frontend's write(1, s, n) */
    static volatile uint64_t magic[8] __attribute__((aligned(64)));
    magic[0] = 64;
    magic[1] = 1;
    magic[2] = (uintptr_t)s;
    magic[3] = (uint64_t)n;
    __sync_synchronize();
    tohost = (uintptr_t)magic;
    while (fromhost == 0) {}
    fromhost = 0;
}

static int num(char *b, uint32_t v) {
    char t[12];
    int n = 0, k = 0;
    do t[n++] = (char)('0' + v % 10); while (v /= 10);
    while (n) b[k++] = t[--n];
    return k;
}

static void report(const bg_stage *s) {
    static char line[32 + 12 * BG_CORES];
    for (int i = 0; i < s->n; i++) {
        int n = 0;
        const char *w = "step ";
        while (*w) line[n++] = *w++;
        n += num(line + n, (uint32_t)i);
        line[n++] = ' ';
        n += num(line + n, s->steps[i].kind);
        for (int c = 0; c < BG_CORES; c++) {
            line[n++] = ' ';
            n += num(line + n, counts[i][c]);
        }
        line[n++] = '\n';
        put(line, n);
    }
#ifdef BG_TILED
    uint32_t peak = 0;
    for (int i = 0; i < s->n; i++) {
        const uint32_t v[5] = {dmas[i].in_bytes, dmas[i].out_bytes, dmas[i].transfers,
                               dma_insns[i], critical[i]};
        int n = 0;
        const char *w = "dma ";
        while (*w) line[n++] = *w++;
        n += num(line + n, (uint32_t)i);
        for (int c = 0; c < 5; c++) {
            line[n++] = ' ';
            n += num(line + n, v[c]);
        }
        line[n++] = '\n';
        put(line, n);
        if (dmas[i].l1_peak > peak) peak = dmas[i].l1_peak;
    }
    {
        int n = 0;
        const char *w = "l1 ";
        while (*w) line[n++] = *w++;
        n += num(line + n, peak);
        line[n++] = '\n';
        put(line, n);
    }
#endif
    int n = 0;
    const char *w = "mismatches ";
    while (*w) line[n++] = *w++;
    n += num(line + n, (uint32_t)(mismatches + failed));
    line[n++] = '\n';
    put(line, n);
}

void bg_hart(int id) {
    if (id >= BG_CORES) for (;;) {}
    const bg_stage *s = bg_stage_table();
    int8_t *arena = bg_stage_arena();
    if (id == 0 && (bgp_check_stage(s) || s->n > BG_MAX_STEPS)) failed = 1;
    barrier(id);
    for (int k = 0; k < BG_CASE_SAMPLES && !failed; k++) {
        if (id == 0) memcpy(arena + s->in, bg_case_x + (long)k * BG_CASE_IN_BYTES, s->in_bytes);
        barrier(id);
        for (int i = 0; i < s->n; i++) {
#ifdef BG_TILED
            const bgp_tile *plan = bg_stage_tiles();
            const int tiles = bgp_tile_count(s, plan, i);
            if (tiles < 1) failed = 1;
            for (int j = 0; j < tiles && !failed; j++) {
                if (id == 0) {
                    const uint32_t d0 = instret();
                    if (bgp_tile_load(s, plan, i, j, arena, BG_CORES, &dmas[i])) failed = 1;
                    dma_insns[i] += instret() - d0;
                }
                barrier(id);
                const uint32_t t0 = instret();
                bgp_tile_compute(id, BG_CORES);
                const uint32_t used = instret() - t0;
                counts[i][id] += used;
                tile_count[id] = used;
                barrier(id);
                if (id == 0) {
                    uint32_t most = 0;          /* the barrier waits for this tile's busiest */
                    for (int c = 0; c < BG_CORES; c++)
                        if (tile_count[c] > most) most = tile_count[c];
                    critical[i] += most;
                    const uint32_t d0 = instret();
                    bgp_tile_store(arena, &dmas[i]);
                    dma_insns[i] += instret() - d0;
                }
            }
#else
            const uint32_t t0 = instret();
            if (bgp_run_step(s, i, arena, id, BG_CORES)) failed = 1;
            counts[i][id] += instret() - t0;
#endif
            barrier(id);
        }
        if (id == 0) {
            const uint8_t *got = (const uint8_t *)arena + s->out;
            const uint8_t *want = bg_case_y + (long)k * BG_CASE_OUT_BYTES;
            for (uint32_t b = 0; b < s->out_bytes; b++) mismatches += got[b] != want[b];
        }
        barrier(id);
    }
    if (id != 0) for (;;) {}
    report(s);
    tohost = (mismatches || failed) ? 3 : 1;      /* HTIF exit: (status << 1) | 1 */
    for (;;) {}
}
