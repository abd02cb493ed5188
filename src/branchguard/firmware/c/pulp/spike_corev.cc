// The CORE-V instructions of bg_simd.h for the spike RISC-V simulator, as an extension
// library (`spike --isa=rv32imc_zicntr_xcorev --extlib=libcorev.so`). Semantics: the CV32E40P
// user manual, "CORE-V Instruction Set Extensions" (OpenHW Group); encodings: that manual's
// tables, as clang-19 assembles them (checked for each one by branchguard.firmware.pulp).
// Built with -DWRONG=1, cv.sdotsp.b reads its second operand as unsigned bytes: the negative
// control, which every check must catch.
#include "riscv/extension.h"
#include "riscv/processor.h"
#include "riscv/mmu.h"
#include <cstdint>

#ifndef WRONG
#define WRONG 0
#endif

static inline int32_t X(processor_t *p, unsigned r) { return (int32_t)p->get_state()->XPR[r]; }
static inline void W(processor_t *p, unsigned r, int32_t v) {
    p->get_state()->XPR.write(r, (reg_t)(int64_t)v);
}
static inline int32_t sb(int32_t w, int i) { return (int8_t)(w >> (8 * i)); }
static inline int32_t ub(int32_t w, int i) { return (uint8_t)(w >> (8 * i)); }

static reg_t sdotsp_b(processor_t *p, insn_t i, reg_t pc) {
    int32_t a = X(p, i.rs1()), b = X(p, i.rs2()), acc = X(p, i.rd());
    for (int k = 0; k < 4; k++) acc += sb(a, k) * (WRONG ? ub(b, k) : sb(b, k));
    W(p, i.rd(), acc);
    return pc + 4;
}
static reg_t sdotup_b(processor_t *p, insn_t i, reg_t pc) {
    int32_t a = X(p, i.rs1()), b = X(p, i.rs2()); uint32_t acc = (uint32_t)X(p, i.rd());
    for (int k = 0; k < 4; k++) acc += (uint32_t)(ub(a, k) * ub(b, k));
    W(p, i.rd(), (int32_t)acc);
    return pc + 4;
}
static reg_t sdotusp_b(processor_t *p, insn_t i, reg_t pc) {
    int32_t a = X(p, i.rs1()), b = X(p, i.rs2()), acc = X(p, i.rd());
    for (int k = 0; k < 4; k++) acc += ub(a, k) * sb(b, k);
    W(p, i.rd(), acc);
    return pc + 4;
}
template <typename T> static reg_t load_pi(processor_t *p, insn_t i, reg_t pc) {
    uint32_t base = (uint32_t)X(p, i.rs1());
    int32_t v = (int32_t)p->get_mmu()->load<T>(base);
    W(p, i.rs1(), (int32_t)(base + (int32_t)i.i_imm()));   // rd == rs1: the load wins (below)
    W(p, i.rd(), v);
    return pc + 4;
}
template <typename T> static reg_t store_pi(processor_t *p, insn_t i, reg_t pc) {
    uint32_t base = (uint32_t)X(p, i.rs1());
    p->get_mmu()->store<T>(base, (T)X(p, i.rs2()));
    W(p, i.rs1(), (int32_t)(base + (int32_t)i.s_imm()));
    return pc + 4;
}
static reg_t vmax(processor_t *p, insn_t i, reg_t pc) {
    int32_t a = X(p, i.rs1()), b = X(p, i.rs2()); W(p, i.rd(), a > b ? a : b); return pc + 4;
}
static reg_t vmin(processor_t *p, insn_t i, reg_t pc) {
    int32_t a = X(p, i.rs1()), b = X(p, i.rs2()); W(p, i.rd(), a < b ? a : b); return pc + 4;
}
static reg_t mac(processor_t *p, insn_t i, reg_t pc) {
    W(p, i.rd(), (int32_t)((uint32_t)X(p, i.rd()) + (uint32_t)X(p, i.rs1()) * (uint32_t)X(p, i.rs2())));
    return pc + 4;
}

static insn_desc_t D(uint32_t match, uint32_t mask, insn_func_t f) {
    return {match, mask, f, f, f, f, f, f, f, f};
}
#define R_MASK 0xfe00707fu
#define I_MASK 0x0000707fu
#define R(f7, f3, op) (((uint32_t)(f7) << 25) | ((uint32_t)(f3) << 12) | (op))
#define I(f3, op) (((uint32_t)(f3) << 12) | (op))

class corev_t : public extension_t {
 public:
    const char *name() const override { return "corev"; }
    std::vector<insn_desc_t> get_instructions(const processor_t &) override {
        return {D(R(0x54, 1, 0x7b), R_MASK, sdotsp_b), D(R(0x4c, 1, 0x7b), R_MASK, sdotup_b),
                D(R(0x50, 1, 0x7b), R_MASK, sdotusp_b),
                D(I(2, 0x0b), I_MASK, load_pi<int32_t>), D(I(0, 0x0b), I_MASK, load_pi<int8_t>),
                D(I(4, 0x0b), I_MASK, load_pi<uint8_t>), D(I(1, 0x0b), I_MASK, load_pi<int16_t>),
                D(I(5, 0x0b), I_MASK, load_pi<uint16_t>),
                D(I(2, 0x2b), I_MASK, store_pi<uint32_t>), D(I(0, 0x2b), I_MASK, store_pi<uint8_t>),
                D(I(1, 0x2b), I_MASK, store_pi<uint16_t>),
                D(R(0x2d, 3, 0x2b), R_MASK, vmax),
                D(R(0x2b, 3, 0x2b), R_MASK, vmin), D(R(0x48, 3, 0x2b), R_MASK, mac)};
    }
    std::vector<disasm_insn_t *> get_disasms(const processor_t *) override { return {}; }
};

REGISTER_EXTENSION(corev, []() { return new corev_t; })
