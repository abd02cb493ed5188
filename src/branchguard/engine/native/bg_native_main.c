/* A stand-alone runner of one exported stage (native/crossrun.py), for CPUs this machine can
 * only emulate: built with a cross compiler (e.g. aarch64-linux-gnu-gcc -static) and run
 * under qemu-user, it proves a path's bits without a Python for that CPU.
 *
 *   bg_native_main STAGE IN OUT BATCH ISA
 *
 * STAGE: "BGNX", then little-endian u32 n_ops, nbuf, out_buf, in_elems, out_elems, out32,
 * n32, max_elems, 0 (reserved), u64 data_len; n_ops op descriptors (bg_op, pointer fields holding
 * offset + 1 into the data, 0 for none); the data. IN: BATCH samples of in_elems biased
 * bytes; OUT: BATCH x out_elems bytes, or BATCH x n32 int32 for an int32 final layer.
 * ISA: a path number (bg_native_init), -1 for the best. Exit 0, or 1 with a line on stderr. */
#include <stdio.h>
#include "bg_native.c"

static void *slurp(const char *path, long *n) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    *n = ftell(f);
    fseek(f, 0, SEEK_SET);
    void *p = malloc(*n + 64);
    if (p && fread(p, 1, *n, f) != (size_t)*n) { free(p); p = NULL; }
    fclose(f);
    return p;
}

int main(int argc, char **argv) {
    if (argc != 6) {
        fprintf(stderr, "usage: %s STAGE IN OUT BATCH ISA\n", argv[0]);
        return 1;
    }
    long n_stage, n_in;
    uint8_t *blob = slurp(argv[1], &n_stage), *xin = slurp(argv[2], &n_in);
    int batch = atoi(argv[4]), want = atoi(argv[5]);
    if (!blob || !xin || n_stage < 48 || memcmp(blob, "BGNX", 4)) {
        fprintf(stderr, "cannot read the stage or the input\n");
        return 1;
    }
    uint32_t h[9];
    uint64_t data_len;
    memcpy(h, blob + 4, sizeof h);
    memcpy(&data_len, blob + 40, 8);
    uint32_t n_ops = h[0], nbuf = h[1], out_buf = h[2], in_elems = h[3], out_elems = h[4];
    uint32_t out32 = h[5], n32 = h[6], max_elems = h[7];
    bg_op *ops = (bg_op *)(blob + 48);
    /* the data, 64-byte aligned, with slack after it */
    uint8_t *data = aligned_alloc(64, (data_len + 64 + 63) / 64 * 64);
    memcpy(data, blob + 48 + (long)n_ops * sizeof(bg_op), data_len);
    for (uint32_t i = 0; i < n_ops; i++) {
        const void **p[] = {(const void **)&ops[i].wp, (const void **)&ops[i].wd,
                            (const void **)&ops[i].bias, (const void **)&ops[i].mult,
                            (const void **)&ops[i].rnd, (const void **)&ops[i].shift,
                            (const void **)&ops[i].mult2, (const void **)&ops[i].rnd2,
                            (const void **)&ops[i].shift2, (const void **)&ops[i].mx,
                            (const void **)&ops[i].mb, (const void **)&ops[i].wp16,
                            (const void **)&ops[i].bias_v, (const void **)&ops[i].wd4,
                            (const void **)&ops[i].rnd2u};
        for (unsigned k = 0; k < sizeof p / sizeof p[0]; k++) {
            uintptr_t off = (uintptr_t)*p[k];
            *p[k] = off ? data + off - 1 : NULL;
        }
    }
    if (bg_native_init(want) < 0) {
        fprintf(stderr, "this CPU cannot run path %d\n", want);
        return 1;
    }
    if ((long)batch * in_elems > n_in) {
        fprintf(stderr, "the input holds fewer than %d samples\n", batch);
        return 1;
    }
    uint8_t **buf = malloc(nbuf * sizeof *buf);
    for (uint32_t i = 0; i < nbuf; i++) buf[i] = calloc(max_elems + 64, 1);
    uint8_t *yout = calloc((long)batch * out_elems + 64, 1);
    int32_t *y32 = out32 ? calloc((long)batch * n32 + 16, 4) : NULL;
    bg_native_run_each(ops, n_ops, batch, xin, in_elems, yout, out_elems, out_buf, buf, nbuf,
                       y32, n32, 1);
    FILE *f = fopen(argv[3], "wb");
    if (!f) return 1;
    if (out32)
        fwrite(y32, 4, (long)batch * n32, f);
    else
        fwrite(yout, 1, (long)batch * out_elems, f);
    fclose(f);
    printf("path %d\n", bg_native_isa());
    return 0;
}
