"""The PULP kernels on the target instruction set: each golden vector compiled bare-metal
for RV32IMC + CORE-V (clang-19) and run on 8 harts of spike with the extension library of
c/pulp/spike_corev.cc, every output byte equal to the engine's; the same build against a
library whose cv.sdotsp.b is wrong must fail. Skipped, with the reason, where the tools are
not installed (docs/firmware.md says how)."""

import pytest

from branchguard.engine.golden import cases, load
from branchguard.engine.prepare import prepare
from branchguard.errors import BranchguardError
from branchguard.firmware import pulp

from .test_golden_c import GOLDEN

try:
    TOOLS = pulp.find_tools()
    WHY = ""
except BranchguardError as exc:
    TOOLS, WHY = None, str(exc)
pytestmark = pytest.mark.skipif(TOOLS is None, reason=WHY)
USES_SDOT = {"conv3x3_s1", "conv5x5_s2_relu", "pointwise_relu6", "grouped_pointwise",
             "residual_block", "gap_linear_final", "maxpool_flatten_linear",
             "depthwise_wide_relu"}


@pytest.fixture(scope="module")
def extensions(tmp_path_factory):
    d = str(tmp_path_factory.mktemp("ext"))
    return pulp.build_extension(d, TOOLS), pulp.build_extension(d, TOOLS, wrong=True)


@pytest.mark.parametrize("name", sorted(cases()))
def test_golden_vector_on_8_harts_of_spike(name, tmp_path, extensions):
    good, wrong = extensions
    stage, x, expected = load(GOLDEN, name)
    elf = pulp.build_stage(prepare(stage), x, expected, str(tmp_path), TOOLS, cores=8)
    run = pulp.run_spike(elf, good, TOOLS, harts=8)
    assert run.mismatches == 0 and run.returncode == 0, name
    assert run.counts.shape[1] == 8 and run.counts.sum() > 0
    if name in USES_SDOT:                 # the negative control: the check can fail
        bad = pulp.run_spike(elf, wrong, TOOLS, harts=8)
        assert bad.mismatches > 0 and bad.returncode != 0, name


def test_one_hart_gives_the_same_bytes_as_eight(tmp_path, extensions):
    stage, x, expected = load(GOLDEN, "residual_block")
    elf = pulp.build_stage(prepare(stage), x, expected, str(tmp_path), TOOLS, cores=1)
    run = pulp.run_spike(elf, extensions[0], TOOLS, harts=1)
    assert run.mismatches == 0 and run.counts.shape[1] == 1


@pytest.mark.parametrize("name", ["residual_block", "depthwise_wide_relu", "conv3x3_s1",
                                  "maxpool_flatten_linear"])
def test_tiled_from_4_kb_of_l1_on_8_harts(name, tmp_path, extensions):
    """Every step from L1 tiles planned for 4 kB (several tiles a layer), hart 0 doing the
    DMA's copies: the same bytes; the copies counted apart, the compute's critical path
    (each tile's busiest hart) at least the busiest hart's own sum."""
    stage, x, expected = load(GOLDEN, name)
    elf = pulp.build_stage(prepare(stage), x, expected, str(tmp_path), TOOLS, cores=8,
                           tiled=True, l1_bytes=4096)
    run = pulp.run_spike(elf, extensions[0], TOOLS, harts=8)
    assert run.mismatches == 0 and run.returncode == 0, name
    assert run.dma is not None and len(run.dma) == len(run.kinds)
    assert (run.dma[:, 0] > 0).all() and (run.dma[:, 2] > len(x)).any()
    assert 0 < run.l1_peak <= 4096
    assert (run.dma[:, 4] >= run.counts.max(axis=1)).all()
