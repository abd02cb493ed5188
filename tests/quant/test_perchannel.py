"""Per-channel activation scales (quant/perchannel.py): closer to the float model than one
scale per tensor where channels' ranges differ, and the same integer semantics, so every
backend and the C edge give the same bytes."""

import shutil
import subprocess
import sys

import numpy as np
import pytest
import torch

from branchguard.engine import Engine, backends
from branchguard.errors import BranchguardError
from branchguard.models import Frontnet, MultiBranchMobileNetV2
from branchguard.quant import quantize_models


def _uneven(model: torch.nn.Module, seed: int) -> torch.nn.Module:
    """The BatchNorm before each depthwise convolution with its scales spread over three
    decades per channel about 1, as a trained MobileNetV2's expanded channels' ranges are (random
    initial weights give every channel about the same). A depthwise convolution reads one
    channel per output, so folding its input's per-channel scales into it loses nothing."""
    g = torch.Generator().manual_seed(seed)
    last_bn = None
    for m in model.modules():
        if isinstance(m, torch.nn.BatchNorm2d):
            last_bn = m
        elif isinstance(m, torch.nn.Conv2d) and m.groups > 1 and last_bn is not None:
            with torch.no_grad():
                u = torch.rand(last_bn.num_features, generator=g)
                last_bn.weight.mul_(10 ** (3 * (u - 0.5)))
    return model.eval()


@pytest.fixture(scope="module")
def pair():
    torch.manual_seed(0)
    split = _uneven(MultiBranchMobileNetV2(4, 3, 8), 1)
    fallback = _uneven(Frontnet("160x32"), 2)
    rng = np.random.default_rng(0)
    # smooth frames (blocks of 8 px): a conv net's activations on them are not white noise
    calib = np.kron(rng.integers(0, 256, (24, 12, 20)), np.ones((8, 8))).astype(np.uint8)
    cfg = {"split": split.config, "fallback": fallback.config}
    models = {a: quantize_models(split, fallback, calib, cfg, activations=a)
              for a in ("per-tensor", "per-channel")}
    return split, fallback, calib, models


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    """Error against the part of the float output that depends on the frame."""
    return float(np.linalg.norm(a - b) / np.linalg.norm(b - b.mean(axis=0)))


def _graph(seed: int):
    """conv 3x3 (8 channels, their ranges over three decades) -> depthwise 3x3 -> global
    pool -> linear whose weights make up for the ranges (every channel counts alike), as
    training leaves a narrow channel that matters: the case one scale per tensor loses."""
    from branchguard.quant.ptq import FConv, FGap, FLinear

    g = torch.Generator().manual_seed(seed)
    spread = 10.0 ** (-3.0 * torch.arange(8, dtype=torch.float64) / 7.0)
    w1 = torch.randn(8, 1, 3, 3, generator=g, dtype=torch.float64) * spread[:, None, None, None]
    w2 = torch.randn(8, 1, 3, 3, generator=g, dtype=torch.float64).abs()
    w3 = torch.randn(2, 8, generator=g, dtype=torch.float64) / spread[None, :]
    zeros = torch.zeros(8, dtype=torch.float64)
    return [FConv(w1, zeros, 1, 1, 1, "relu"), FConv(w2, zeros, 1, 1, 8, "relu"), FGap(),
            FLinear(w3, torch.zeros(2, dtype=torch.float64), final=True)]


def test_per_channel_scales_keep_a_narrow_channel_that_matters():
    from branchguard.engine.reference import image_to_int8, run_ops
    from branchguard.quant import perchannel
    from branchguard.quant.ptq import INPUT_SCALE, _calibration_input, _fforward, _quantize_ops

    rng = np.random.default_rng(0)
    frames = np.kron(rng.integers(0, 256, (40, 4, 4)), np.ones((4, 4))).astype(np.uint8)
    graph = _graph(0)
    with torch.no_grad():
        _fforward(graph, _calibration_input(frames[:32]), record=True, per_channel=True)
        want = _fforward(graph, _calibration_input(frames[32:]), record=False).numpy()
    err = {}
    for mode, (ops, _, extra) in (("per-tensor", _quantize_ops(graph, INPUT_SCALE)),
                                  ("per-channel", perchannel.quantize_ops(
                                      graph, perchannel.input_scales()))):
        got = run_ops(ops, image_to_int8(frames[32:])) * np.asarray(extra["out_scale"])
        err[mode] = _rel(got, want)
    assert err["per-channel"] < 0.1 and err["per-channel"] < 0.25 * err["per-tensor"], err


def test_both_modes_quantize_a_whole_pair(pair):
    """The per-channel model's poses track the float model's as the per-tensor one's do."""
    split, fallback, calib, models = pair
    x = (torch.from_numpy(calib[:8]).float()[:, None] - 128.0) / 128.0
    with torch.no_grad():
        f_split, f_fb = split(x).numpy()[:, :4], fallback(x).numpy()[:, :4]
    err = {}
    for a, qm in models.items():
        eng = Engine(qm, "fast")
        err[a] = (_rel(eng.infer(calib[:8])[:, :4], f_split),
                  _rel(qm.fallback_pose(eng.fallback(calib[:8]))[:, :4], f_fb))
    # random weights: 8 bits lose much of a deep random net's frame-dependent output in
    # either mode; a wrong fold would lose all of it
    assert err["per-channel"][0] < 1.5 * err["per-tensor"][0] and err["per-channel"][0] < 0.7
    assert err["per-channel"][1] < 1.5 * err["per-tensor"][1] and err["per-channel"][1] < 0.2


def test_residual_constants_differ_per_channel(pair):
    from branchguard.engine.ops import Residual

    qm = pair[3]["per-channel"]
    res = [op for op in qm.trunk.ops + sum((b.ops for b in qm.branches), ())
           if isinstance(op, Residual)]
    assert res and any(len(set(op.mult_x.tolist())) > 1 for op in res)


def test_every_backend_and_the_c_edge_agree_on_a_per_channel_model(pair, tmp_path):
    qm = pair[3]["per-channel"]
    frames = np.random.default_rng(1).integers(0, 256, (3, 96, 160), dtype=np.uint8)
    ref = Engine(qm, "reference")
    want = (ref.infer(frames), ref.fallback(frames))
    for name in backends.installed():
        eng = Engine(qm, name)
        got = (eng.infer(frames), eng.fallback(frames))
        assert all(np.array_equal(g, w) for g, w in zip(got, want, strict=True)), name
    if shutil.which("cc") is None:
        pytest.skip("no C compiler: the C edge is not checked")
    from branchguard.firmware.ctypes_lib import CModel, count_mismatches

    assert count_mismatches(CModel(qm, str(tmp_path)), ref, frames) == 0


def test_an_unknown_activation_mode_is_refused():
    with pytest.raises(BranchguardError, match="activations must be one of"):
        quantize_models(MultiBranchMobileNetV2(2, 3, 8).eval(), None,
                        np.zeros((2, 96, 160), np.uint8), {}, activations="per-row")
    r = subprocess.run([sys.executable, "-m", "branchguard", "quantize", "--model", "m.pt",
                        "--calib", "c.h5", "--out", "o.bgm", "--activations", "per-row"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "--activations must be one of" in r.stderr
    assert "Traceback" not in r.stderr


def test_the_cli_quantizes_per_channel_unless_told_per_tensor(pair, tmp_path, noise_dataset):
    """`branchguard quantize` defaults to per-channel and records it; --activations
    per-tensor gives the ops of the library's default (the files made before the option)."""
    from branchguard.engine import load_model

    split = pair[0]
    ckpt = tmp_path / "split.pt"
    torch.save({"model_config": split.config, "model": split.state_dict()}, ckpt)
    calib = noise_dataset(8)
    made = {}
    for extra in ([], ["--activations", "per-tensor"]):
        out = tmp_path / f"m{len(extra)}.bgm"
        r = subprocess.run([sys.executable, "-m", "branchguard", "quantize", "--model",
                            str(ckpt), "--calib", str(calib), "--out", str(out), *extra],
                           capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, r.stderr[-2000:]
        made[extra[-1] if extra else "default"] = load_model(str(out))
    assert made["default"].extra["activations"] == "per-channel"
    assert "activations" not in made["per-tensor"].extra
    from branchguard.data.loaders import load_dataset

    images = load_dataset(str(calib)).images
    lib = quantize_models(split, None, images, {"split": split.config, "fallback": None})
    frames = images[:2]
    assert np.array_equal(Engine(lib, "fast").infer(frames),
                          Engine(made["per-tensor"], "fast").infer(frames))
    assert not np.array_equal(Engine(lib, "fast").infer(frames),
                              Engine(made["default"], "fast").infer(frames))
