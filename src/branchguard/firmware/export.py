"""`branchguard export c`: a .bgm as C99 (docs/firmware.md).

Writes DIR/bg_kernels.[ch] and DIR/bg_model.[ch] (the hand-written kernels and stage
interpreter, copied from the package) and DIR/bg_model_data.[ch]: every weight and constant
as a ``static const`` array, each stage as a table of steps over one static arena whose
offsets come from a liveness-based memory plan, the model fingerprint, and the edge API:

    void bg_trunk_run(const uint8_t *image, int8_t *t);          image (H*W) -> T
    void bg_branch_run(int k, const int8_t *t, int8_t *b);       T -> B_k
    void bg_head_run(const int8_t *b_all, int32_t *acc);         B_1..B_N -> int32 (pose)
    void bg_fallback_run(const uint8_t *image, int32_t *acc);    image -> int32 (pose)
    int bg_model_check(void);    0, or which stage's tables hold a step bg_run_stage cannot
                                 run (call once at start; every main here does)

pose = acc * bg_head_scale (or bg_fallback_scale), the only float step, off the verified path.
"""

from __future__ import annotations

import math
import os
import re
import shutil
from dataclasses import dataclass, field

import numpy as np

from branchguard.engine.prepare import visit
from branchguard.errors import BranchguardError
from branchguard.firmware.c_arrays import STRING_DATA_PRAGMA, c_array, packed_rows
from branchguard.firmware.pulp_files import PULP_DIR, PULP_FILES, pulp_makefile, tiles_c
from branchguard.firmware.tiling import L1_BYTES

C_DIR = os.path.join(os.path.dirname(__file__), "c")
HAND_WRITTEN = ("bg_kernels.h", "bg_kernels.c", "bg_model.h", "bg_model.c", "bg_protocol.h",
                "bg_protocol.c", "bg_crypto.h", "bg_crypto.c", "bg_cpx.h", "bg_cpx.c",
                "bg_edge.c", "bg_run_frames.c", "bg_vectors.c", "Makefile", "bg_rv32_main.c",
                "bg_insn_plugin.c")
VENDORED = ("hacl",)      # HACL* (c/hacl/README.md), copied as it is
ALIGN = 4
GAP8 = (("L1", 64 * 1024), ("L2", 512 * 1024), ("HyperRAM", 8 * 1024 * 1024))


@dataclass
class _Tensor:
    size: int
    birth: int
    death: int = -1
    offset: int = 0


@dataclass
class _Stage:
    name: str
    code: list[str] = field(default_factory=list)
    steps: list[str] = field(default_factory=list)
    tensors: list[_Tensor] = field(default_factory=list)
    weight_bytes: int = 0
    n: int = 0
    pack: bool = False          # weights as the PULP kernels read them (c_arrays.packed_rows)

    def tensor(self, shape, dtype_bytes: int = 1) -> int:
        self.tensors.append(_Tensor(math.prod(shape) * dtype_bytes, len(self.steps)))
        return len(self.tensors) - 1

    def use(self, t: int) -> None:
        self.tensors[t].death = max(self.tensors[t].death, len(self.steps))

    def const(self, ctype: str, values, words: bool = False) -> str:
        self.n += 1
        name = f"bg_{self.name}_c{self.n}"
        arr = np.asarray(values)
        self.code.append(c_array(ctype, name, arr, words))
        self.weight_bytes += arr.size * {"int8_t": 1, "int32_t": 4}[ctype]
        return name


def _weights(st: _Stage, weight: np.ndarray) -> str:
    return st.const("int8_t", packed_rows(weight), words=True) if st.pack else \
        st.const("int8_t", weight)


def _mult(values) -> np.ndarray:
    m = np.asarray(values, dtype=np.int64)
    if (m < 0).any() or (m >= 2**31).any():
        raise BranchguardError("a multiplier outside [0, 2^31)")
    return m


def _emit(st: _Stage, plans, cur: int) -> int:
    for p in plans:
        cur = visit(p, _Steps, st, cur)
    return cur


class _Steps:
    """The C of each plan kind (prepare.visit): constants into ``st.code``, one step into
    ``st.steps``; each returns the tensor holding the plan's output."""

    @staticmethod
    def _step(st: _Stage, kind: str, src: int, p, arg: str = "0", extra: str = "",
              aux: int | None = None, dtype_bytes: int = 1) -> int:
        out = st.tensor(p.out_shape, dtype_bytes)
        for t in (src, aux):
            if t is not None:
                st.use(t)
        st.steps.append((kind, src, out, aux, arg, extra))
        return out

    @staticmethod
    def conv(p, st: _Stage, cur: int) -> int:
        op = p.op
        cout, _, kh, kw = op.weight.shape
        cin, h, w = p.in_shape
        _, ho, wo = p.out_shape
        name = f"bg_{st.name}_op{len(st.steps)}"
        st.code.append(
            f"static const bg_conv {name} = {{{cin}, {h}, {w}, {cout}, {kh}, {kw}, "
            f"{op.stride}, {op.padding}, {op.groups}, {ho}, {wo}, "
            f"{_weights(st, op.weight)}, {st.const('int32_t', op.bias)}, "
            f"{st.const('int32_t', _mult(op.mult))}, {st.const('int8_t', op.shift)}, "
            f"{op.lo}, {op.hi}}};\n")
        return _Steps._step(st, "BG_CONV", cur, p, f"&{name}")

    @staticmethod
    def residual(p, st: _Stage, cur: int) -> int:
        body = _emit(st, p.body, cur)
        op = p.op
        name = f"bg_{st.name}_op{len(st.steps)}"
        st.code.append(
            f"static const bg_residual {name} = {{{p.out_shape[0]}, "
            f"{math.prod(p.out_shape[1:])}, {st.const('int32_t', _mult(op.mult_x))}, "
            f"{st.const('int32_t', _mult(op.mult_body))}, "
            f"{st.const('int8_t', op.shift)}}};\n")
        return _Steps._step(st, "BG_RESIDUAL", body, p, f"&{name}", aux=cur)

    @staticmethod
    def maxpool(p, st: _Stage, cur: int) -> int:
        c, h, w = p.in_shape
        return _Steps._step(st, "BG_MAXPOOL", cur, p, extra=f".c = {c}, .h = {h}, .w = {w}, "
                            f".k = {p.op.kernel}, .stride = {p.op.stride}")

    @staticmethod
    def gap(p, st: _Stage, cur: int) -> int:
        c, h, w = p.in_shape
        mult = st.const("int32_t", _mult(p.op.mult))
        shift = st.const("int8_t", p.op.shift)
        return _Steps._step(st, "BG_GAP", cur, p, extra=f".c = {c}, .h = {h}, .w = {w}, "
                            f".mult = {mult}, .shift = {shift}")

    @staticmethod
    def flatten(p, st: _Stage, cur: int) -> int:
        return cur                               # C-order memory is already flat

    @staticmethod
    def linear(p, st: _Stage, cur: int) -> int:
        op = p.op
        n_out, n_in = op.weight.shape
        if op.requant:
            mult, shift = st.const("int32_t", _mult(op.mult)), st.const("int8_t", op.shift)
        else:
            mult = shift = "0"
        name = f"bg_{st.name}_op{len(st.steps)}"
        st.code.append(
            f"static const bg_linear {name} = {{{n_in}, {n_out}, {int(op.requant)}, "
            f"{_weights(st, op.weight)}, {st.const('int32_t', op.bias)}, {mult}, "
            f"{shift}, {op.lo}, {op.hi}}};\n")
        return _Steps._step(st, "BG_LINEAR", cur, p, f"&{name}",
                            dtype_bytes=1 if op.requant else 4)


def _plan_memory(st: _Stage, output: int) -> int:
    """Offsets by first fit, largest tensors first, among tensors whose lifetimes overlap;
    the stage's output lives to the end. Returns the arena bytes the stage needs."""
    st.tensors[output].death = len(st.steps)
    placed: list[_Tensor] = []
    for t in sorted(st.tensors, key=lambda t: -t.size):
        live = sorted((o for o in placed if not (o.death < t.birth or t.death < o.birth)),
                      key=lambda o: o.offset)
        offset = 0
        for o in live:
            if offset + t.size <= o.offset:
                break
            offset = max(offset, -(-(o.offset + o.size) // ALIGN) * ALIGN)
        t.offset = offset
        placed.append(t)
    return max((t.offset + t.size for t in st.tensors), default=0)


def _stage_c(st: _Stage, inp: int, out: int) -> str:
    rows = []
    for kind, i, o, skip, op, extra in st.steps:
        t_in, t_out = st.tensors[i], st.tensors[o]
        fields = [f".kind = {kind}", f".in = {t_in.offset}", f".out = {t_out.offset}",
                  f".op = {op}"]
        if skip is not None:
            fields.append(f".skip = {st.tensors[skip].offset}")
        if extra:
            fields.append(extra)
        rows.append("  {" + ", ".join(fields) + "}")
    ti, to = st.tensors[inp], st.tensors[out]
    return (f"static const bg_step bg_{st.name}_steps[{len(rows)}] = {{\n" + ",\n".join(rows)
            + "\n};\n"
            + f"static const bg_stage bg_{st.name} = {{bg_{st.name}_steps, {len(rows)}, "
            f"{ti.offset}, {to.offset}, {ti.size}, {to.size}}};\n")


def export_stage_c(plan, out_dir: str, kernels: str = "c", l1_bytes: int = L1_BYTES) -> None:
    """One prepared stage (engine/prepare.py) as C in ``out_dir``: bg_stage_data.c with
    ``int bg_stage_run(const int8_t *x, void *y)`` (0, or why the stage did not run) over its
    own arena, beside the kernels and the interpreter. The per-op tests run the golden
    vectors (tests/engine/golden) through it as through every backend. ``kernels="pulp"``:
    the PULP-NN-style kernels of c/pulp/ with their packed weights, and
    ``bg_stage_run_cores(x, y, ncores)``, the stage's steps divided over ``ncores`` cores
    (run one slice after another here: the cluster's bytes), and ``bg_stage_run_tiled``, the
    same from ``l1_bytes`` of L1 in the tiles firmware/tiling.py plans (bg_tiled.c)."""
    if kernels not in ("c", "pulp"):
        raise BranchguardError(f"kernels must be c or pulp, got {kernels!r}")
    st = _Stage("one", pack=kernels == "pulp")
    out = _emit(st, plan.ops, st.tensor(plan.in_shape))
    arena = _plan_memory(st, out)
    os.makedirs(out_dir, exist_ok=True)
    for f in ("bg_kernels.h", "bg_kernels.c", "bg_model.h", "bg_model.c"):
        shutil.copyfile(os.path.join(C_DIR, f), os.path.join(out_dir, f))
    if st.pack:
        for f in PULP_FILES:
            shutil.copyfile(os.path.join(PULP_DIR, f), os.path.join(out_dir, f))
    run = f"""
static int8_t bg_arena[{max(arena, ALIGN)}] __attribute__((aligned({ALIGN})));
""" + ("""
int bg_stage_run_cores(const int8_t *x, void *y, int ncores) {
    if (bgp_check_stage(&bg_one)) return -1;
    memcpy(bg_arena + bg_one.in, x, bg_one.in_bytes);
    int r = bgp_run_stage_seq(&bg_one, bg_arena, ncores);
    memcpy(y, bg_arena + bg_one.out, bg_one.out_bytes);
    return r;
}

int bg_stage_run(const int8_t *x, void *y) { return bg_stage_run_cores(x, y, 1); }

/* the same from L1 tiles (bg_tiled.c), the DMA's bytes added to *d */
int bg_stage_run_tiled(const int8_t *x, void *y, int ncores, bgp_dma *d) {
    if (bgp_check_stage(&bg_one)) return -1;
    memcpy(bg_arena + bg_one.in, x, bg_one.in_bytes);
    int r = bgp_run_stage_tiled_seq(&bg_one, bg_one_tiles, bg_arena, ncores, d);
    memcpy(y, bg_arena + bg_one.out, bg_one.out_bytes);
    return r;
}

const bg_stage *bg_stage_table(void) { return &bg_one; }
const bgp_tile *bg_stage_tiles(void) { return bg_one_tiles; }
int8_t *bg_stage_arena(void) { return bg_arena; }
""" if st.pack else """
int bg_stage_run(const int8_t *x, void *y) {
    if (bg_check_stage(&bg_one)) return -1;
    memcpy(bg_arena + bg_one.in, x, bg_one.in_bytes);
    int r = bg_run_stage(&bg_one, bg_arena);
    memcpy(y, bg_arena + bg_one.out, bg_one.out_bytes);
    return r;
}
""")
    header = '#include "bg_pulp.h"\n' if st.pack else '#include "bg_model.h"\n'
    with open(os.path.join(out_dir, "bg_stage_data.c"), "w") as f:
        f.write(header + '\n#include <string.h>\n\n' + STRING_DATA_PRAGMA
                + "".join(st.code) + _stage_c(st, 0, out)
                + (tiles_c(st.name, len(st.steps), plan.ops, l1_bytes) if st.pack else "") + run)


def _where(nbytes: int) -> str:
    return next(name for name, cap in GAP8 if nbytes <= cap) if nbytes <= GAP8[-1][1] \
        else "does not fit"


def export_c(model, out_dir: str, kernels: str = "c") -> dict:
    """Write the C files; return the memory report (per stage: weight bytes, peak activation
    bytes, the GAP8 memory each would have to live in). ``kernels="pulp"``: the stages run
    on the PULP kernels of c/pulp (packed weights, each step's slices for BG_PULP_CORES
    cores one after another: the cluster's bytes, on one host thread), every layer from a
    64 kB L1 in the tiles firmware/tiling.py plans (c/pulp/bg_tiled.c)."""
    if kernels not in ("c", "pulp"):
        raise BranchguardError(f"kernels must be c or pulp, got {kernels!r}")
    model.check_split()
    names = ["trunk", *(f"branch{i}" for i in range(model.num_branches)), "head"]
    if model.fallback is not None:
        names.append("fallback")
    parts, report, arena = [], [], 0
    for name in names:
        st = _Stage(name, pack=kernels == "pulp")
        plan = model.plans[name]
        inp = st.tensor(plan.in_shape)
        out = _emit(st, plan.ops, inp)
        need = _plan_memory(st, out)
        arena = max(arena, need)
        parts.append("".join(st.code) + _stage_c(st, inp, out)
                     + (tiles_c(st.name, len(st.steps), plan.ops, L1_BYTES) if st.pack else ""))
        report.append({"stage": name, "weight_bytes": st.weight_bytes,
                       "peak_activation_bytes": need, "weights_in": _where(st.weight_bytes),
                       "activations_in": _where(need), "steps": len(st.steps)})
    os.makedirs(out_dir, exist_ok=True)
    for f in HAND_WRITTEN:
        shutil.copyfile(os.path.join(C_DIR, f), os.path.join(out_dir, f))
    for d in VENDORED:
        shutil.copytree(os.path.join(C_DIR, d), os.path.join(out_dir, d), dirs_exist_ok=True)
    api, pulp_include = _api_c(model), ""
    if kernels == "pulp":
        for f in PULP_FILES:
            shutil.copyfile(os.path.join(PULP_DIR, f), os.path.join(out_dir, f))
        pulp_makefile(os.path.join(out_dir, "Makefile"))
        # every stage from L1 in its planned tiles (c/pulp/bg_tiled.c), the DMA's bytes
        # counted in bg_dma (bg_dma_stats)
        api = re.sub(r"bg_run_stage\(&(bg_\w+), bg_arena\);",
                     r"bgp_run_stage_tiled_seq(&\1, \1_tiles, bg_arena, BG_PULP_CORES, "
                     r"&bg_dma);", api)
        api = api.replace("bg_run_stage(s, bg_arena);",
                          "bgp_run_stage_tiled_seq(s, bg_branch_tiles[k], bg_arena, "
                          "BG_PULP_CORES, &bg_dma);")
        api = api.replace("bg_check_stage(", "bgp_check_stage(")
        api = ("static bgp_dma bg_dma;\nconst bgp_dma *bg_dma_stats(void) { return &bg_dma; }"
               "\nstatic const bgp_tile *const bg_branch_tiles[BG_N_BRANCHES] = {"
               + ", ".join(f"bg_branch{i}_tiles" for i in range(model.num_branches))
               + "};\n" + api)
        pulp_include = ('#include "bg_pulp.h"\n#ifndef BG_PULP_CORES\n#define BG_PULP_CORES 8'
                        "\n#endif\n")
    with open(os.path.join(out_dir, "bg_model_data.h"), "w") as f:
        f.write(_data_header(model, arena))
    with open(os.path.join(out_dir, "bg_model_data.c"), "w") as f:
        f.write(f"/* generated by branchguard export c: model {model.fingerprint} */\n"
                '#include "bg_model_data.h"\n' + pulp_include + '\n#include <string.h>\n\n'
                + STRING_DATA_PRAGMA + "\n".join(parts) + api)
    return {"fingerprint": model.fingerprint, "arena_bytes": arena, "stages": report}


def _data_header(model, arena: int) -> str:
    """bg_model_data.h: the model's sizes and the edge API."""
    n = model.num_branches
    t_bytes = math.prod(model.trunk.out_shape)
    b_bytes = math.prod(model.branches[0].out_shape)
    _, h, w = model.trunk.in_shape
    header = f"""/* generated by branchguard export c: model {model.fingerprint} */
#ifndef BG_MODEL_DATA_H
#define BG_MODEL_DATA_H
#include "bg_model.h"

#define BG_FINGERPRINT "{model.fingerprint}"
#define BG_N_BRANCHES {n}
#define BG_IMAGE_H {h}
#define BG_IMAGE_W {w}
#define BG_T_BYTES {t_bytes}
#define BG_T_SHAPE {{{", ".join(map(str, model.trunk.out_shape))}}}
#define BG_B_SHAPE {{{", ".join(map(str, model.branches[0].out_shape))}}}
#define BG_B_BYTES {b_bytes}
#define BG_POSE_N {len(model.head.out_shape) and model.head.out_shape[0]}
#define BG_HAS_FALLBACK {int(model.fallback is not None)}
#define BG_ARENA_BYTES {arena}

extern const double bg_head_scale[BG_POSE_N];      /* pose = acc * scale: not verified */
extern const double bg_fallback_scale[BG_POSE_N];
void bg_trunk_run(const uint8_t *image, int8_t *t);
void bg_branch_run(int k, const int8_t *t, int8_t *b);
void bg_head_run(const int8_t *b_all, int32_t *acc);
void bg_fallback_run(const uint8_t *image, int32_t *acc);
/* 0 when every stage's tables are runnable; else 1 + the trunk (0), branch k (1 + k), head
 * (1 + N) or fallback (2 + N) that is not: call once at start */
int bg_model_check(void);

#endif
"""
    return header


def _api_c(model) -> str:
    """The edge API's definitions over the stage tables and the one arena."""
    n = model.num_branches
    fb_scale = model.fallback_scale if model.fallback_scale is not None else \
        np.zeros(len(model.head_scale))
    fb_check = ("    if (bg_check_stage(&bg_fallback)) return 3 + BG_N_BRANCHES;"
                if model.fallback is not None else "")
    api = f"""
static int8_t bg_arena[BG_ARENA_BYTES] __attribute__((aligned({ALIGN})));
const double bg_head_scale[BG_POSE_N] = {{{", ".join(repr(float(v)) for v in model.head_scale)}}};
const double bg_fallback_scale[BG_POSE_N] = {{{", ".join(repr(float(v)) for v in fb_scale)}}};
static const bg_stage *const bg_branches[BG_N_BRANCHES] = {{
  {", ".join(f"&bg_branch{i}" for i in range(n))}}};

static void bg_copy(void *dst, const int8_t *src, uint32_t n) {{
    memcpy(dst, src, n);
}}

void bg_trunk_run(const uint8_t *image, int8_t *t) {{
    bg_input(image, BG_IMAGE_H * BG_IMAGE_W, bg_arena + bg_trunk.in);
    bg_run_stage(&bg_trunk, bg_arena);
    bg_copy(t, bg_arena + bg_trunk.out, bg_trunk.out_bytes);
}}

void bg_branch_run(int k, const int8_t *t, int8_t *b) {{
    const bg_stage *s = bg_branches[k];
    bg_copy(bg_arena + s->in, t, s->in_bytes);
    bg_run_stage(s, bg_arena);
    bg_copy(b, bg_arena + s->out, s->out_bytes);
}}

void bg_head_run(const int8_t *b_all, int32_t *acc) {{
    bg_copy(bg_arena + bg_head.in, b_all, bg_head.in_bytes);
    bg_run_stage(&bg_head, bg_arena);
    bg_copy(acc, bg_arena + bg_head.out, bg_head.out_bytes);
}}

int bg_model_check(void) {{
    if (bg_check_stage(&bg_trunk)) return 1;
    for (int k = 0; k < BG_N_BRANCHES; k++)
        if (bg_check_stage(bg_branches[k])) return 2 + k;
    if (bg_check_stage(&bg_head)) return 2 + BG_N_BRANCHES;
{fb_check}
    return 0;
}}
"""
    if model.fallback is not None:
        api += """
void bg_fallback_run(const uint8_t *image, int32_t *acc) {
    bg_input(image, BG_IMAGE_H * BG_IMAGE_W, bg_arena + bg_fallback.in);
    bg_run_stage(&bg_fallback, bg_arena);
    bg_copy(acc, bg_arena + bg_fallback.out, bg_fallback.out_bytes);
}
"""
    return api
