"""The exported C cross-compiled for RV32IMC, run under qemu-riscv32: the same bytes as the
engine, and instruction counts per stage (docs/firmware.md)."""

import numpy as np
import pytest

from branchguard.engine import Engine, load_model
from branchguard.firmware import riscv
from branchguard.firmware.export import export_c

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(bool(riscv.available()),
                                 reason=f"needs {riscv.available()} (apt install {riscv.APT})")]


def test_rv32imc_build_matches_the_engine_and_counts_instructions(tmp_path):
    model = load_model("models/mbv2-8.bgm")
    export_c(model, str(tmp_path))
    exe, plugin, mark = riscv.build(str(tmp_path))
    image = np.random.default_rng(2).integers(0, 256, (1, 96, 160), dtype=np.uint8)
    out, marks, total = riscv.run(exe, plugin, mark, image)
    e = Engine(model, "fast")
    t = e.trunk(image)
    expect = t.tobytes() + b"".join(e.branch(t, k).tobytes() for k in range(8))
    expect += e.head(e.branches(t)).astype("<i4").tobytes()
    expect += e.fallback(image).astype("<i4").tobytes()
    assert out == expect                              # RV32 is little-endian, as the spec
    (row,) = riscv.stage_counts(model, marks)
    assert set(row) == {"trunk", "head", "fallback", *(f"branch{k}" for k in range(8))}
    assert all(v > 0 for v in row.values()) and sum(row.values()) < total
    # the work is in the MACs: the trunk (25.7 MMAC) costs more than a branch (8.0 MMAC)
    assert row["trunk"] > 2 * row["branch0"] > 100 * row["head"]
