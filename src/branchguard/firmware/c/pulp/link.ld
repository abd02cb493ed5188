OUTPUT_ARCH(riscv)
ENTRY(_start)
SECTIONS {
  . = 0x80000000;
  .text : { *(.text.init) *(.text*) }
  .rodata : { *(.rodata*) *(.srodata*) }
  .data : { *(.data*) *(.sdata*) }
  .tohost ALIGN(64) : { *(.tohost) }
  .bss : { *(.bss*) *(.sbss*) *(COMMON) }
  _end = .;
}
