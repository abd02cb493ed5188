"""Shared fixtures: a quantized random-weight split model with a fallback, as object and file;
a tiny random training file."""

import os

os.environ.setdefault("SCIPY_ARRAY_API", "1")  # before SciPy: drone-controllers needs it

import numpy as np  # noqa: E402
import pytest  # noqa: E402
import torch  # noqa: E402

from branchguard.engine import save_model  # noqa: E402


@pytest.fixture(scope="session")
def int_model():
    from branchguard.models import Frontnet, MultiBranchMobileNetV2
    from branchguard.quant import quantize_models

    torch.manual_seed(0)
    split, fallback = MultiBranchMobileNetV2(8, 3, 8).eval(), Frontnet("160x32").eval()
    calib = np.random.default_rng(0).integers(0, 256, (16, 96, 160), dtype=np.uint8)
    return quantize_models(split, fallback, calib,
                           {"split": split.config, "fallback": fallback.config})


@pytest.fixture(scope="session")
def model_file(int_model, tmp_path_factory):
    path = tmp_path_factory.mktemp("models") / "random.bgm"
    save_model(int_model, str(path))
    return path


@pytest.fixture
def noise_dataset(tmp_path):
    """``make(n)`` -> path of an .npz training file of n random frames and poses."""
    from branchguard.data.loaders import save_dataset

    def make(n: int = 40):
        rng = np.random.default_rng(0)
        path = tmp_path / f"noise-{n}.npz"
        save_dataset(str(path), rng.integers(0, 256, (n, 96, 160), dtype=np.uint8),
                     rng.normal(size=(n, 4)).astype(np.float32), {})
        return path
    return make


def _tiny_conv(rng, cin, cout, k, stride, groups=1, lo=-128):
    from branchguard.engine.ops import Conv

    w = rng.integers(-127, 128, (cout, cin // groups, k, k)).astype(np.int8)
    return Conv(w, rng.integers(-999, 999, cout).astype(np.int32),
                rng.integers(2**29, 2**31, cout, dtype=np.int64),
                rng.integers(24, 30, cout, dtype=np.int64), stride, k // 2, groups, lo, 127)


def make_tiny_model(branches: int = 2, seed: int = 0):
    """A split model of a few hundred weights on the real 96x160 input: trunk, N branches,
    head and fallback, each one or two layers, so a frame costs well under a millisecond."""
    from branchguard.engine import IntegerModel
    from branchguard.engine.ops import GlobalAvgPool, Linear, Stage

    rng = np.random.default_rng(seed)

    def rq(c):
        return (rng.integers(2**29, 2**31, c, dtype=np.int64),
                rng.integers(24, 30, c, dtype=np.int64))

    def final(cin):
        return Linear(rng.integers(-127, 128, (4, cin)).astype(np.int8),
                      rng.integers(-999, 999, 4).astype(np.int32), requant=False)

    trunk = Stage((_tiny_conv(rng, 1, 2, 3, 8, lo=0),), (1, 96, 160), (2, 12, 20))
    branch = [Stage((_tiny_conv(rng, 2, 2, 3, 4),), (2, 12, 20), (2, 3, 5))
              for _ in range(branches)]
    head = Stage((GlobalAvgPool(*rq(2 * branches)), final(2 * branches)),
                 (2 * branches, 3, 5), (4,), "int32")
    fallback = Stage((_tiny_conv(rng, 1, 2, 3, 8, lo=0), GlobalAvgPool(*rq(2)), final(2)),
                     (1, 96, 160), (4,), "int32")
    return IntegerModel({"tiny": branches}, trunk, branch, head, np.full(4, 1e-3), fallback,
                        np.full(4, 1e-3), extra={"seed": seed})


@pytest.fixture(scope="session")
def tiny_model_file(tmp_path_factory):
    """``make(branches=2, seed=0)`` -> path of a tiny split model file (see make_tiny_model)."""
    folder = tmp_path_factory.mktemp("tiny")

    def make(branches: int = 2, seed: int = 0):
        path = folder / f"tiny-{branches}-{seed}.bgm"
        if not path.exists():
            save_model(make_tiny_model(branches, seed), str(path))
        return path
    return make


@pytest.fixture
def start_fog(tmp_path):
    """``start(model, *args, port=0)``: a fog server process (sim.launch.ServerProcess),
    stopped after the test."""
    from branchguard.sim.launch import fog_process

    fogs = []

    def start(model, *args, port=0):
        fogs.append(fog_process(model, tmp_path, *args, port=port))
        return fogs[-1]
    yield start
    for f in fogs:
        f.stop()
