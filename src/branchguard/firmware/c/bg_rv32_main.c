/* The stages on a bare RV32IMC core under qemu-riscv32 (docs/firmware.md): no libc, Linux
 * system calls by ecall for stdin/stdout only. Frames (H*W bytes) on stdin; per frame on
 * stdout, as bg_run_frames: T, every B_k, head int32, fallback int32. bg_mark() is called
 * between stages so an instruction-counting QEMU plugin (bg_insn_plugin.c) can split the
 * count per stage. */
#include "bg_model_data.h"

static long sys3(long n, long a, long b, long c) {
    register long a0 __asm__("a0") = a, a1 __asm__("a1") = b, a2 __asm__("a2") = c;
    register long a7 __asm__("a7") = n;
    __asm__ volatile("ecall" : "+r"(a0) : "r"(a1), "r"(a2), "r"(a7) : "memory");
    return a0;
}

/* what the compiler may call for struct copies and the exported code's memcpy */
void *memcpy(void *d, const void *s, size_t n) {
    unsigned char *dd = d;
    const unsigned char *ss = s;
    while (n--) *dd++ = *ss++;
    return d;
}
void *memmove(void *d, const void *s, size_t n) {
    unsigned char *dd = d;
    const unsigned char *ss = s;
    if (dd < ss) while (n--) *dd++ = *ss++;
    else while (n--) dd[n] = ss[n];
    return d;
}
void *memset(void *d, int v, size_t n) {
    unsigned char *dd = d;
    while (n--) *dd++ = (unsigned char)v;
    return d;
}
int memcmp(const void *a, const void *b, size_t n) {
    const unsigned char *x = a, *y = b;
    for (; n--; x++, y++) if (*x != *y) return *x - *y;
    return 0;
}

__attribute__((noinline)) void bg_mark(int stage) { __asm__ volatile("" ::"r"(stage)); }

static int read_all(void *buf, long n) {
    char *p = buf;
    while (n > 0) {
        long r = sys3(63, 0, (long)p, n);      /* read */
        if (r <= 0) return 0;
        p += r;
        n -= r;
    }
    return 1;
}

static void write_all(const void *buf, long n) {
    const char *p = buf;
    while (n > 0) {
        long r = sys3(64, 1, (long)p, n);      /* write */
        if (r <= 0) return;
        p += r;
        n -= r;
    }
}

static uint8_t image[BG_IMAGE_H * BG_IMAGE_W];
static int8_t t[BG_T_BYTES], b[BG_N_BRANCHES * BG_B_BYTES];
static int32_t acc[BG_POSE_N];

int main(void) {
    if (bg_model_check()) return 2;  /* tables from another exporter */
    while (read_all(image, sizeof image)) {
        bg_mark(0);
        bg_trunk_run(image, t);
        bg_mark(1);
        for (int k = 0; k < BG_N_BRANCHES; k++) {
            bg_branch_run(k, t, b + k * BG_B_BYTES);
            bg_mark(2 + k);
        }
        bg_head_run(b, acc);
        bg_mark(2 + BG_N_BRANCHES);
        write_all(t, sizeof t);
        write_all(b, sizeof b);
        write_all(acc, sizeof acc);
#if BG_HAS_FALLBACK
        bg_mark(3 + BG_N_BRANCHES);
        bg_fallback_run(image, acc);
        bg_mark(4 + BG_N_BRANCHES);
        write_all(acc, sizeof acc);
#endif
    }
    return 0;
}

__attribute__((naked, section(".text.start"))) void _start(void) {
    __asm__ volatile(
        ".option push\n.option norelax\nla gp, __global_pointer$\n.option pop\n"
        "call main\n"
        "li a7, 93\n"                           /* exit(main's result) */
        "ecall\n");
}
