"""L1 tiling of every layer, planned as DORY plans it (Burrello et al., "DORY: Automatic
End-to-End Deployment of Real-World DNNs on Low-Cost IoT MCUs", arXiv:2008.07127): each layer
computed from GAP8's 64 kB L1 in tiles of output channels x output rows, the input, weight
and output tiles double-buffered (the DMA fills one while the cores compute on the other),
plus what the PULP kernels keep per core (an im2col column pair, or a depthwise channel's
zero-bordered buffer). Among the tilings that fit, the one that leaves the busiest core the
least work as the kernels divide each tile over the 8 cores (a tile of 6 rows keeps 2 cores
idle; DORY's objective likewise weighs its kernels' parallelisation), then the fewest tiles
(fewest DMA transfers), then the most L1 used, as DORY's objective maximises L1 use. A layer
with no tiling that fits is an error at export, never a wrong answer.

``branchguard export c --kernels pulp`` prints the plan and writes it beside each stage;
c/pulp/bg_tiled.c computes every layer from L1 in these tiles, the DMA's copies counted apart
(docs/firmware.md)."""

from __future__ import annotations

from dataclasses import dataclass

from branchguard.engine.prepare import (
    ConvPlan,
    FlattenPlan,
    GapPlan,
    LinearPlan,
    MaxPoolPlan,
    ResidualPlan,
)
from branchguard.errors import BranchguardError

L1_BYTES = 65536          # GAP8 cluster TCDM (GreenWaves GAP8 datasheet)
CORES = 8
PER_CHANNEL = 4 + 4 + 1   # bias, multiplier, shift of an output channel
DESCRIPTOR = 256          # the tile's descriptor at the start of L1 (bg_tiled.c asserts it)


@dataclass(frozen=True)
class Tile:
    layer: str            # what it is, for the report
    rows: int             # output rows per tile
    channels: int         # output channels per tile
    tiles: int
    l1_bytes: int         # double-buffered tiles + per-core buffers
    dma_in: int           # bytes copied L2 -> L1 for the layer (inputs and weights)
    dma_out: int          # bytes copied L1 -> L2


TILE_OVERHEAD = 1000      # a tile's own instructions on the busiest core (its call, the split)


def _shapes(n_rows: int, rows: int, n_ch: int, ch: int) -> list[tuple[int, int, int]]:
    """(how many, rows, channels) of the distinct tiles of a rows x ch tiling."""
    r_full, r_last = divmod(n_rows, rows)
    c_full, c_last = divmod(n_ch, ch)
    rs = [(r_full, rows)] + ([(1, r_last)] if r_last else [])
    cs = [(c_full, ch)] + ([(1, c_last)] if c_last else [])
    return [(nr * nc, r, c) for nr, r in rs for nc, c in cs if nr * nc]


def _conv_cost(p: ConvPlan, rows: int, channels: int) -> float:
    """The busiest core's instructions for a tile, as bgp_conv2d_rows divides it over the
    cores and estimates it (c/pulp/bg_pulp.c: the split by pixel pairs or by blocks of 4 outputs,
    whichever gives the busiest core less): the planner picks tiles the cores share well,
    as DORY's objective weighs its kernels' parallelisation besides L1 use."""
    op = p.op
    _, cg, kh, kw = op.weight.shape
    wo = p.out_shape[2]
    kp = -(-cg * kh * kw // 4) * 4
    nb = -(-channels // 4)
    col, blk = 5 * kp, 4 * kp + 100
    pairs = -(-rows * wo // 2)
    by_pixels = 2 * -(-pairs // CORES) * (col + nb * blk / 2)
    by_blocks = rows * wo * (col + -(-nb // CORES) * blk / 2)
    return min(by_pixels, by_blocks)


def _depthwise_cost(p: ConvPlan, rows: int, channels: int) -> float:
    """A depthwise tile: each core its channels (bg_pulp.c's depthwise), per channel the copy
    into the zero-bordered buffer and ~30 instructions an output (nine loads and MACs, the
    requantization, the store; as measured under spike), the buffer cleared once per tile."""
    op = p.op
    _, h, w = p.in_shape
    wo = p.out_shape[2]
    in_rows = min(h, (rows - 1) * op.stride + op.weight.shape[2])
    pw = (4 + w + op.padding + 3) // 4 * 4
    clear = 3 * pw * (in_rows + 2 * op.padding) // 4       # ~3 instructions a word
    per_channel = 5 * in_rows * w // 4 + 30 * rows * wo    # ~5 a word copied, ~30 an output
    return clear + -(-channels // CORES) * per_channel


def _conv_tile(p: ConvPlan, l1: int) -> Tile:
    op = p.op
    cout, cg, kh, kw = op.weight.shape
    cin, h, w = p.in_shape
    _, ho, wo = p.out_shape
    depthwise = cg == 1 and op.groups == cout
    kp = -(-cg * kh * kw // 4) * 4
    best = None
    # a grouped convolution's tiles hold every output channel (its input channels follow
    # its groups, so a block of outputs would need a slice of the input)
    steps = range(1, cout + 1) if depthwise else \
        (range(4, cout + 4, 4) if op.groups == 1 else [cout])
    step_cost = _depthwise_cost if depthwise else _conv_cost
    for tc in (min(c, cout) for c in steps):
        for th in range(1, ho + 1):
            in_rows = min(h, (th - 1) * op.stride + kh)
            in_ch = tc if depthwise else cin
            x = in_ch * in_rows * w
            wt = tc * kp + tc * PER_CHANNEL
            y = tc * th * wo
            if depthwise:        # a zero-bordered channel buffer per core
                core = ((4 + w + op.padding + 3) // 4 * 4) * (in_rows + 2 * op.padding)
            else:                # an im2col column pair per core
                core = 2 * kp
            need = 2 * (x + wt + y) + CORES * core + DESCRIPTOR
            if need > l1:
                continue
            tiles = -(-ho // th) * -(-cout // tc)
            work = sum(n * (step_cost(p, r, c) + TILE_OVERHEAD)
                       for n, r, c in _shapes(ho, th, cout, tc))
            # each tile brings its input rows (with the halo) and its weights: an upper
            # bound (the last tiles are smaller)
            cand = (work, tiles, -need, th, tc, tiles * (x + wt))
            if best is None or cand[:3] < best[:3]:
                best = cand
    if best is None:
        raise BranchguardError(f"a convolution {cin}x{h}x{w} -> {cout}x{ho}x{wo} (k {kh}) has "
                               f"no tiling into {l1:,} bytes of L1")
    _, tiles, neg, th, tc, dma_in = best
    kind = "depthwise" if depthwise else ("pointwise" if (kh, kw) == (1, 1) else "conv")
    return Tile(f"{kind} {cin}->{cout} {ho}x{wo}", th, tc, tiles, -neg, dma_in,
                cout * ho * wo)


def _elementwise_tile(name: str, in_bytes: int, out_bytes: int, channels: int,
                      l1: int) -> Tile:
    """Pools, residual adds, flatten: tiles of whole channels, input and output."""
    per = -(-(in_bytes + out_bytes) // max(channels, 1))
    room = l1 - DESCRIPTOR
    most = max(1, min(channels, (room // 2) // max(per, 1)))
    if 2 * most * per > room:
        raise BranchguardError(f"{name}: one channel ({per:,} bytes) does not fit L1")
    # the cores share a tile's channels: the fewest channels on the busiest core over all
    # tiles, then the fewest tiles
    tc = min(range(1, most + 1), key=lambda c: (
        sum(n * -(-k // CORES) for n, _, k in _shapes(1, 1, channels, c)), -(-channels // c)))
    return Tile(name, 0, tc, -(-channels // tc), 2 * tc * per + DESCRIPTOR, in_bytes,
                out_bytes)


def plan_stage(plans, l1: int = L1_BYTES) -> list[Tile]:
    """A tile per layer of a prepared stage's plans (a residual's body, then its add)."""
    out: list[Tile] = []
    for p in plans:
        if isinstance(p, ConvPlan):
            out.append(_conv_tile(p, l1))
        elif isinstance(p, ResidualPlan):
            out += plan_stage(p.body, l1)
            c, hh, ww = p.out_shape
            out.append(_elementwise_tile(f"add {c}x{hh}x{ww}", 2 * c * hh * ww, c * hh * ww,
                                         c, l1))
        elif isinstance(p, (MaxPoolPlan, GapPlan)):
            c = p.in_shape[0]
            n_in = c * p.in_shape[1] * p.in_shape[2]
            n_out = c * (p.out_shape[1] * p.out_shape[2] if len(p.out_shape) == 3 else 1)
            out.append(_elementwise_tile(f"{type(p).__name__[:-4].lower()} {c}", n_in, n_out,
                                         c, l1))
        elif isinstance(p, LinearPlan):
            n_out, n_in = p.op.weight.shape
            kp = -(-n_in // 4) * 4
            per = kp + PER_CHANNEL + 4
            tn = max(1, min(n_out, (l1 - DESCRIPTOR - 2 * kp) // (2 * per)))
            if 2 * kp + 2 * tn * per + DESCRIPTOR > l1:
                raise BranchguardError(f"linear {n_in}->{n_out}: no tiling into L1")
            out.append(Tile(f"linear {n_in}->{n_out}", 0, tn, -(-n_out // tn),
                            2 * kp + 2 * tn * per + DESCRIPTOR, n_in + n_out * per,
                            4 * n_out))
        elif isinstance(p, FlattenPlan):
            continue
        else:
            raise BranchguardError(f"no L1 tiling for a {type(p).__name__}")
    return out


def plan_model(model, l1: int = L1_BYTES) -> dict[str, list[Tile]]:
    """Every stage of an integer model."""
    names = ["trunk", *(f"branch{i}" for i in range(model.num_branches)), "head"]
    if model.fallback is not None:
        names.append("fallback")
    return {n: plan_stage(model.plans[n].ops, l1) for n in names}
