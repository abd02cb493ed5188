"""What the PULP build adds to an exported folder (firmware/export.py, `--kernels pulp`): the
kernel files, each stage's L1 tiles (firmware/tiling.py) as C, the Makefile's PULP objects
and its `make gap8` target (docs/firmware.md)."""

from __future__ import annotations

import os

from branchguard.errors import BranchguardError

C_DIR = os.path.join(os.path.dirname(__file__), "c")
PULP_DIR = os.path.join(C_DIR, "pulp")
PULP_FILES = ("bg_simd.h", "bg_pulp.h", "bg_pulp.c", "bg_cluster.c", "bg_tiled.c")


def tiles_c(name: str, steps: int, plans, l1_bytes: int) -> str:
    """The stage's L1 tile per step (firmware/tiling.py; one per step, in step order), and a
    check that the kernels are built for the L1 the tiles are planned for."""
    from branchguard.firmware.tiling import plan_stage

    tiles = plan_stage(plans, l1_bytes)
    if len(tiles) != steps:
        raise BranchguardError(f"the tiling plan has {len(tiles)} layers for "
                               f"{steps} steps")
    rows = ", ".join(f"{{{t.rows}, {t.channels}}}" for t in tiles)
    return (f"#if BGP_L1_BYTES != {l1_bytes}\n#error the tiles are planned for {l1_bytes} "
            f"bytes of L1: build with -DBGP_L1_BYTES={l1_bytes}\n#endif\n"
            f"static const bgp_tile bg_{name}_tiles[{len(tiles)}] = {{{rows}}};\n")


# `make gap8`: the kernels and the model's stages for GAP8's cluster with the GAP SDK's PULP
# GCC (its -march and core-count flags as the SDK's own Makefiles pass them), as a library an
# application links beside the SDK's runtime (docs/firmware.md, "A GAP8 build")
GAP8_TARGET = """
GAP8_CC ?= riscv32-unknown-elf-gcc
GAP8_AR ?= riscv32-unknown-elf-ar
GAP8_CFLAGS ?= -march=rv32imcxgap8 -mPE=8 -mFC=1 -D__riscv__ -std=gnu11 -O3 \\
	-fno-strict-aliasing -Wall -Wextra -DBG_GAP8 -DBG_PULP_CORES=8
GAP8_SRCS = bg_kernels.c bg_model.c bg_model_data.c bg_pulp.c bg_cluster.c bg_tiled.c

gap8: libbg_gap8.a
libbg_gap8.a: $(GAP8_SRCS)
\t@command -v $(GAP8_CC) >/dev/null 2>&1 || { echo "make gap8: needs the GAP SDK's PULP \\
GCC ($(GAP8_CC) on PATH: source the SDK's configs/ai_deck.sh), or GAP8_CC=..."; exit 2; }
\tmkdir -p gap8
\tfor f in $(GAP8_SRCS); do $(GAP8_CC) $(GAP8_CFLAGS) -c -o gap8/$${f%.c}.o $$f || exit 1; done
\t$(GAP8_AR) rcs $@ $(GAP8_SRCS:%.c=gap8/%.o)

.PHONY: gap8
"""


def pulp_makefile(path: str) -> None:
    """The exported Makefile with the PULP kernels among the objects every program links
    (their own flags: GNU C for the asm of a CORE-V build, and buffers of int8 filled a word
    at a time)."""
    with open(path) as f:
        text = f.read()
    old = "KERNELS = bg_kernels.o bg_model.o bg_model_data.o\n"
    if old not in text:
        raise BranchguardError("the exported Makefile has no KERNELS line to extend")
    goal = "all: bg_edge bg_run_frames bg_vectors\n"
    if goal not in text:
        raise BranchguardError("the exported Makefile has no 'all' goal line")
    text = text.replace(old, old.rstrip("\n") + " bg_pulp.o bg_cluster.o bg_tiled.o\n"
                        "PULP_CFLAGS ?= -std=gnu11 -O3 -fno-strict-aliasing -Wall -Wextra\n")
    text = text.replace(goal, goal + "\nbg_pulp.o bg_cluster.o bg_tiled.o: %.o: %.c\n"
                        "\t$(CC) $(PULP_CFLAGS) -c -o $@ $<\n")
    text = text.replace("$(KERNELS): %.o: %.c",
                        "$(filter-out bg_pulp.o bg_cluster.o bg_tiled.o,$(KERNELS)): %.o: %.c")
    text += GAP8_TARGET
    with open(path, "w") as f:
        f.write(text)
