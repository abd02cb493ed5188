/* The few SIMD and addressing instructions a PULP-NN-style kernel is written on, each a
 * portable C function on the host and one CORE-V instruction when built with BG_COREV
 * (clang-19, -march=rv32imc_zicsr, the extensions switched on inside each asm block only,
 * so that the compiler itself never emits one: every CORE-V instruction in the binary is
 * one of these, and the simulator's extension library implements exactly these).
 *
 * Semantics: the CV32E40P user manual, "CORE-V Instruction Set Extensions" (OpenHW Group):
 *   cv.sdotsp.b rD, rs1, rs2   rD += sum_i sext(rs1.b[i]) * sext(rs2.b[i])   (i = 0..3)
 *   cv.lw rD, (rs1), imm       rD = Mem32(rs1); rs1 += imm     (post-increment)
 *   cv.lb rD, (rs1), imm       rD = sext(Mem8(rs1)); rs1 += imm
 *   cv.mac rD, rs1, rs2        rD += rs1 * rs2 (low 32 bits)
 *   cv.max / cv.min rD, rs1, rs2   signed maximum / minimum
 * GAP8's Xpulpv2 has the same operations under other opcodes (pv.sdotsp.b, p.lw, p.mac,
 * p.max, p.min): instruction counts carry over, binaries do not. With BG_GAP8 (the GAP SDK's
 * PULP GCC, `make gap8` in an exported folder) the dot product is that compiler's builtin. */
#ifndef BG_SIMD_H
#define BG_SIMD_H

#include <stdint.h>
#include <string.h>

#ifdef BG_COREV
#define BG_CV(ext, insn) ".option push\n.option arch, +" ext "\n" insn "\n.option pop"

/* pure operations: no volatile, so the compiler schedules them like its own; the loads name
 * the bytes they read as a memory operand (instead of clobbering all memory), so values the
 * compiler holds in registers stay there */
typedef struct { int8_t b[4]; } bg_word;

static inline int32_t bg_sdot4(int32_t acc, uint32_t a, uint32_t b) {
    __asm__(BG_CV("xcvsimd", "cv.sdotsp.b %0, %1, %2") : "+r"(acc) : "r"(a), "r"(b));
    return acc;
}
static inline uint32_t bg_lw_inc(const int8_t **p) {      /* p word aligned */
    uint32_t v;
    __asm__(BG_CV("xcvmem", "cv.lw %0, (%1), 4")
            : "=r"(v), "+r"(*p) : "m"(*(const bg_word *)*p));
    return v;
}
static inline int32_t bg_lb_inc(const int8_t **p) {
    int32_t v;
    __asm__(BG_CV("xcvmem", "cv.lb %0, (%1), 1") : "=r"(v), "+r"(*p) : "m"(**p));
    return v;
}
static inline int32_t bg_mac(int32_t acc, int32_t a, int32_t b) {
    __asm__(BG_CV("xcvmac", "cv.mac %0, %1, %2") : "+r"(acc) : "r"(a), "r"(b));
    return acc;
}
static inline int32_t bg_max(int32_t a, int32_t b) {
    int32_t v;
    __asm__(BG_CV("xcvalu", "cv.max %0, %1, %2") : "=r"(v) : "r"(a), "r"(b));
    return v;
}
static inline int32_t bg_min(int32_t a, int32_t b) {
    int32_t v;
    __asm__(BG_CV("xcvalu", "cv.min %0, %1, %2") : "=r"(v) : "r"(a), "r"(b));
    return v;
}
#else
#ifdef BG_GAP8
/* GAP8 with the GAP SDK's PULP GCC (-march=rv32imcxgap8): the dot product is the compiler's
 * builtin, as PULP-NN writes it (its SumDotp is __builtin_pulp_sdotsp4); from the plain C
 * below that compiler itself emits the post-increment loads, p.mac, p.min, p.max and the
 * hardware loops. */
typedef signed char bg_v4s __attribute__((vector_size(4)));
static inline int32_t bg_sdot4(int32_t acc, uint32_t a, uint32_t b) {
    bg_v4s va, vb;
    memcpy(&va, &a, 4);
    memcpy(&vb, &b, 4);
    return __builtin_pulp_sdotsp4(va, vb, acc);
}
#else
static inline int32_t bg_sdot4(int32_t acc, uint32_t a, uint32_t b) {
    uint32_t s = (uint32_t)acc;           /* int32 sums wrap (never here: spec section 4) */
    for (int i = 0; i < 4; i++)
        s += (uint32_t)((int32_t)(int8_t)(a >> (8 * i)) * (int32_t)(int8_t)(b >> (8 * i)));
    return (int32_t)s;
}
#endif
static inline uint32_t bg_lw_inc(const int8_t **p) {
    uint32_t v;
    memcpy(&v, *p, 4);                    /* little-endian, as RISC-V */
    *p += 4;
    return v;
}
static inline int32_t bg_lb_inc(const int8_t **p) { return *(*p)++; }
static inline int32_t bg_mac(int32_t acc, int32_t a, int32_t b) {
    return (int32_t)((uint32_t)acc + (uint32_t)a * (uint32_t)b);
}
static inline int32_t bg_max(int32_t a, int32_t b) { return a > b ? a : b; }
static inline int32_t bg_min(int32_t a, int32_t b) { return a < b ? a : b; }
#endif

#endif
