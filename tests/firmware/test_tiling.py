"""The L1 tiling plan (firmware/tiling.py): every layer of the shipped model in at most
64 kB, the tiles covering the layer, and a layer that cannot tile an error, not a plan."""

import numpy as np
import pytest

from branchguard.engine import load_model
from branchguard.engine.ops import Conv, Stage
from branchguard.engine.prepare import prepare
from branchguard.errors import BranchguardError
from branchguard.firmware.tiling import L1_BYTES, plan_model, plan_stage


def test_every_layer_of_the_shipped_model_tiles_into_l1():
    model = load_model("models/mbv2-8.bgm")
    plan = plan_model(model)
    assert set(plan) == {"trunk", "head", "fallback", *(f"branch{i}" for i in range(8))}
    for stage, tiles in plan.items():
        assert tiles, stage
        for t in tiles:
            assert 0 < t.l1_bytes <= L1_BYTES, (stage, t)
            assert t.tiles >= 1 and t.channels >= 1
            assert t.dma_out > 0 and t.dma_in > 0


def _conv(cin, cout, k, h, w):
    weight = np.ones((cout, cin, k, k), np.int8)
    op = Conv(weight, np.zeros(cout, np.int32), np.full(cout, 2**30), np.full(cout, 30),
              1, k // 2, 1, -128, 127)
    return prepare(Stage((op,), (cin, h, w), (cout, h, w)))


def test_a_tile_covers_its_layer_and_more_l1_means_fewer_tiles():
    plan = _conv(16, 64, 1, 40, 60)
    small, big = plan_stage(plan.ops, 16384)[0], plan_stage(plan.ops, 65536)[0]
    for t in (small, big):
        assert -(-40 // t.rows) * -(-64 // t.channels) == t.tiles
    assert big.tiles < small.tiles and small.l1_bytes <= 16384


def test_a_layer_that_cannot_tile_is_an_error():
    plan = _conv(2048, 8, 3, 8, 8)      # one output channel's weights alone exceed 4 kB
    with pytest.raises(BranchguardError, match="no tiling"):
        plan_stage(plan.ops, 4096)
