/* A process that sees a CPU without some instruction-set extensions: an LD_PRELOAD library
 * for benchmarks/hide_isa.py, so that every library in a benchmark (ONNX Runtime's MLAS,
 * PyTorch, branchguard's native engine) picks the kernels it would pick on an older CPU.
 *
 * Linux's CPUID faulting (arch_prctl(ARCH_SET_CPUID, 0); the CPU flag cpuid_fault, which
 * Intel CPUs since Ivy Bridge have, and KVM gives its guests) makes every CPUID instruction
 * of this thread and of the threads it starts raise SIGSEGV. The handler runs the real CPUID
 * with faulting briefly off, clears the bits named by BG_HIDE_ISA (comma-separated: "vnni"
 * for AVX512-VNNI and AVX-VNNI, "avx512" for every AVX-512 extension), and steps over the
 * instruction. Any other SIGSEGV gets the default action. An exec resets faulting; the
 * new program loads this library again (LD_PRELOAD is inherited) and sets it again.
 * x86-64 Linux only. Only detection changes: an instruction that the real CPU has still
 * runs if a program uses it without asking. */
#define _GNU_SOURCE
#include <asm/prctl.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/syscall.h>
#include <ucontext.h>
#include <unistd.h>

/* Bits to clear per (leaf, subleaf, register): EAX 0, EBX 1, ECX 2, EDX 3. */
typedef struct { uint32_t leaf, sub; int reg; uint32_t mask; } hide_t;

static hide_t hides[8];
static int n_hides = 0;

static void add(uint32_t leaf, uint32_t sub, int reg, uint32_t mask) {
    if (n_hides < (int)(sizeof hides / sizeof hides[0]))
        hides[n_hides++] = (hide_t){leaf, sub, reg, mask};
}

static void on_segv(int sig, siginfo_t *si, void *ctx) {
    (void)sig; (void)si;
    ucontext_t *uc = ctx;
    greg_t *g = uc->uc_mcontext.gregs;
    const uint8_t *ip = (const uint8_t *)g[REG_RIP];
    if (ip[0] != 0x0f || ip[1] != 0xa2) {  /* not CPUID: a real fault */
        signal(SIGSEGV, SIG_DFL);
        return;
    }
    uint32_t r[4], leaf = (uint32_t)g[REG_RAX], sub = (uint32_t)g[REG_RCX];
    syscall(SYS_arch_prctl, ARCH_SET_CPUID, 1);
    __asm__ volatile("cpuid" : "=a"(r[0]), "=b"(r[1]), "=c"(r[2]), "=d"(r[3])
                     : "a"(leaf), "c"(sub));
    syscall(SYS_arch_prctl, ARCH_SET_CPUID, 0);
    for (int i = 0; i < n_hides; i++)
        if (hides[i].leaf == leaf && hides[i].sub == sub) r[hides[i].reg] &= ~hides[i].mask;
    g[REG_RAX] = r[0]; g[REG_RBX] = r[1]; g[REG_RCX] = r[2]; g[REG_RDX] = r[3];
    g[REG_RIP] += 2;
}

__attribute__((constructor)) static void hide_isa_init(void) {
    const char *what = getenv("BG_HIDE_ISA");
    if (what == NULL || *what == '\0') what = "vnni";
    if (strstr(what, "vnni")) {
        add(7, 0, 2, 1u << 11);  /* AVX512_VNNI */
        add(7, 1, 0, 1u << 4);   /* AVX-VNNI */
    }
    if (strstr(what, "avx512")) {
        /* F 16, DQ 17, IFMA 21, PF 26, ER 27, CD 28, BW 30, VL 31 */
        add(7, 0, 1, (1u << 16) | (1u << 17) | (1u << 21) | (7u << 26) | (3u << 30));
        /* VBMI 1, VBMI2 6, VNNI 11, BITALG 12, VPOPCNTDQ 14 */
        add(7, 0, 2, (1u << 1) | (1u << 6) | (1u << 11) | (1u << 12) | (1u << 14));
        add(7, 0, 3, (1u << 2) | (1u << 3) | (1u << 8) | (1u << 23));  /* 4VNNIW .. FP16 */
        add(7, 1, 0, 1u << 5);   /* AVX512_BF16 */
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_sigaction = on_segv;
    sa.sa_flags = SA_SIGINFO | SA_NODEFER;
    sigaction(SIGSEGV, &sa, NULL);
    if (syscall(SYS_arch_prctl, ARCH_SET_CPUID, 0) != 0) {
        perror("hide_isa: arch_prctl(ARCH_SET_CPUID) (this CPU or kernel has no CPUID faulting)");
        _exit(2);
    }
}
