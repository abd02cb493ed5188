/* Bare-metal start for spike: every hart gets its own 4 KiB stack and calls bg_hart(id). */
    .section .text.init
    .globl _start
_start:
    csrr  t0, mhartid
    la    sp, bg_stacks_end
    slli  t1, t0, 12
    sub   sp, sp, t1
    mv    a0, t0
    call  bg_hart
1:  j 1b
    .bss
    .align 4
bg_stacks: .space 4096 * 8
bg_stacks_end:
