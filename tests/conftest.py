"""Shared fixtures: a quantized random-weight split model with a fallback, as object and file;
a tiny random training file."""

import numpy as np
import pytest
import torch

from branchguard.engine import save_model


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
