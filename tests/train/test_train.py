"""Training recipe pieces, metrics and a short resumable run on tiny data."""

import json

import numpy as np
import pytest
import torch

from branchguard.errors import BranchguardError
from branchguard.train.metrics import facing_metrics, pose_metrics, r2_score, wrapped_r2
from branchguard.train.trainer import (
    TrainConfig,
    build_model,
    flip_batch,
    images_to_tensor,
    load_checkpoint,
    model_config_of,
    summed_l1,
    summed_l1_np,
    train,
)


def test_r2_matches_sklearn_definition():
    y = np.array([3.0, -0.5, 2.0, 7.0])
    p = np.array([2.5, 0.0, 2.0, 8.0])
    # sklearn.metrics.r2_score(y, p) == 0.9486081370449679
    assert r2_score(y, p)[0] == pytest.approx(0.9486081370449679)
    assert r2_score(y, y)[0] == 1.0
    assert r2_score(y, np.full(4, y.mean()))[0] == pytest.approx(0.0)
    m = pose_metrics(np.stack([y] * 4, 1), np.stack([p] * 4, 1))
    assert m["r2"]["x"] == m["r2"]["z"] == pytest.approx(0.9486081370449679)
    assert m["mae"]["x"] == pytest.approx(0.5) and m["n"] == 4


def test_phi_errors_are_wrapped_onto_the_circle():
    truth = np.array([[1.0, 0.0, 0.0, -3.1], [1.0, 0.0, 0.0, 3.1], [1.0, 0.0, 0.0, 0.5],
                      [1.0, 0.0, 0.0, -0.5]])
    pred = truth.copy()
    pred[:, 3] = [3.1, -3.1, 0.6, -0.4]  # each 0.1 rad or 2pi - 6.2 = 0.083 rad off
    m = pose_metrics(truth, pred)
    assert m["mae"]["phi"] == pytest.approx((2 * (2 * np.pi - 6.2) + 0.2) / 4)
    assert m["r2"]["phi"] > 0.99  # unwrapped: 6.2 rad residuals, R2 far below 0
    assert wrapped_r2(truth[:, 3], truth[:, 3] + 2 * np.pi) == pytest.approx(1.0)
    loss = summed_l1(torch.tensor(pred, dtype=torch.float32),
                     torch.tensor(truth, dtype=torch.float32))
    assert loss.item() == pytest.approx(m["mae"]["phi"], abs=1e-5)


def test_facing_metrics_count_the_backs_a_constant_never_sees():
    truth = np.array([0.1, -0.3, 2.5, -2.9, 3.1, 1.0])
    const = facing_metrics(truth, np.zeros(6))
    assert const["backs"] == 3 and const["backs_seen"] == 0.0
    assert const["half_right"] == pytest.approx(3 / 6) == const["facing_share"]
    right = facing_metrics(truth, truth + 2 * np.pi)          # wrapped: the same angles
    assert right["backs_seen"] == 1.0 and right["half_right"] == 1.0
    some = facing_metrics(truth, np.array([0.0, 0.0, -3.0, 0.2, 1.8, 2.0]))
    assert some["backs_seen"] == pytest.approx(2 / 3) and some["half_right"] == pytest.approx(4 / 6)
    assert np.isnan(facing_metrics(np.zeros(2), np.zeros(2))["backs_seen"])


def test_frames_without_the_subject_add_nothing_to_the_pose_loss():
    target = torch.zeros(4, 4)
    pred = torch.tensor([[1.0, 0, 0, 0], [1.0, 0, 0, 0], [50.0, 9, 9, 3], [70.0, 9, 9, 3]])
    visible = torch.tensor([1, 1, 0, 0], dtype=torch.uint8)
    assert summed_l1(pred, target, visible).item() == pytest.approx(1.0)
    assert summed_l1(pred, target, torch.zeros(4, dtype=torch.uint8)).item() == 0.0


def test_phi_weight_scales_phi_s_term_alone_in_training_and_validation():
    target = torch.zeros(3, 4)
    pred = torch.tensor([[1.0, 0, 0, 0.5], [1.0, 0, 0, -0.5], [1.0, 0, 0, 0.5]])
    assert summed_l1(pred, target).item() == pytest.approx(1.5)
    assert summed_l1(pred, target, phi_weight=4.0).item() == pytest.approx(3.0)
    visible = np.ones(3, np.uint8)
    assert summed_l1_np(pred.numpy(), target.numpy(), visible, 4.0) == pytest.approx(3.0)


@pytest.mark.parametrize("weight", [0.0, -1.0, float("nan")])
def test_a_phi_weight_that_is_not_positive_is_refused(tmp_path, noise_dataset, weight):
    cfg = TrainConfig(arch="frontnet", data=str(noise_dataset(8)), epochs=1,
                      out=str(tmp_path / "run"), phi_weight=weight)
    with pytest.raises(BranchguardError, match="phi_weight"):
        train(cfg, progress=False)
    assert not (tmp_path / "run").exists()                  # checked before any work


def test_flip_negates_y_and_phi_and_mirrors_the_image():
    x = torch.arange(2 * 96 * 160, dtype=torch.float32).reshape(2, 1, 96, 160)
    y = torch.tensor([[1.0, 0.5, 0.2, 1.0], [2.0, -0.3, 0.1, -2.0]])
    fx, fy = flip_batch(x, y, torch.tensor([True, False]))
    assert torch.equal(fy[0], torch.tensor([1.0, -0.5, 0.2, -1.0]))
    assert torch.equal(fy[1], y[1])
    assert torch.equal(fx[0, 0, :, 0], x[0, 0, :, -1]) and torch.equal(fx[1], x[1])


def test_input_normalisation_is_the_integer_one():
    t = images_to_tensor(np.array([[[0, 128, 255]]], np.uint8))
    assert t.flatten().tolist() == [-1.0, 0.0, 127 / 128]


def test_a_few_steps_lower_the_loss():
    torch.manual_seed(0)
    model = build_model(model_config_of(TrainConfig(arch="frontnet")))
    opt = torch.optim.Adam(model.parameters(), lr=1e-3)
    rng = np.random.default_rng(0)
    images = rng.integers(0, 256, (32, 96, 160), dtype=np.uint8)
    poses = torch.from_numpy(np.stack([images.mean((1, 2)) / 128, images[:, :, :80].mean((1, 2))
                                       / 128, np.zeros(32), np.zeros(32)], 1).astype(np.float32))
    x = images_to_tensor(images)
    model.train()
    losses = []
    for _ in range(15):
        loss = summed_l1(model(x), poses)
        opt.zero_grad()
        loss.backward()
        opt.step()
        losses.append(loss.item())
    assert losses[-1] < 0.7 * losses[0]


@pytest.mark.slow
def test_train_resume_and_checkpoints(tmp_path, noise_dataset):
    data = noise_dataset(40)
    cfg = TrainConfig(arch="frontnet", data=str(data), epochs=1, batch_size=16,
                      out=str(tmp_path / "run"))
    train(cfg, progress=False)
    cfg.epochs = 2
    train(cfg, resume=True, progress=False)
    log = (tmp_path / "run" / "log.csv").read_text().strip().splitlines()
    assert [line.split(",")[0] for line in log] == ["epoch", "1", "2"]
    assert json.loads((tmp_path / "run" / "config.json").read_text())["arch"] == "frontnet"
    model, ckpt = load_checkpoint(str(tmp_path / "run" / "best.pt"))
    assert ckpt["model_config"] == {"arch": "frontnet", "config": "160x32"}


def test_a_resumed_run_is_the_uninterrupted_run_bit_for_bit(tmp_path, noise_dataset):
    """Stopped after epoch 1 and resumed to 3: the same weights as 3 epochs in one go (each
    epoch's order and flips come from the seed and the epoch; optimizer, schedule and torch's
    generator come from last.pt)."""
    import torch

    data = noise_dataset(40)
    runs = {}
    for name, stops in (("straight", [3]), ("resumed", [1, 3])):
        cfg = TrainConfig(arch="frontnet", data=str(data), epochs=stops[0], batch_size=16,
                          out=str(tmp_path / name), threads=1)
        train(cfg, progress=False)
        for e in stops[1:]:
            cfg.epochs = e
            train(cfg, resume=True, progress=False)
        runs[name] = torch.load(tmp_path / name / "last.pt", weights_only=True)["model"]
    assert runs["straight"].keys() == runs["resumed"].keys()
    assert all(torch.equal(runs["straight"][k], runs["resumed"][k]) for k in runs["straight"])


@pytest.mark.slow
def test_warm_start_takes_the_weights_and_checks_the_architecture(tmp_path, noise_dataset):
    data = noise_dataset(40)
    first = TrainConfig(arch="frontnet", data=str(data), epochs=1, batch_size=16,
                        out=str(tmp_path / "a"))
    train(first, progress=False)
    start, _ = load_checkpoint(str(tmp_path / "a" / "best.pt"))
    # lr 0: one epoch leaves the parameters (not BN statistics) exactly the init weights
    second = TrainConfig(arch="frontnet", data=str(data), epochs=1, batch_size=16, lr=0.0,
                         out=str(tmp_path / "b"), init=str(tmp_path / "a" / "best.pt"))
    train(second, progress=False)
    after, _ = load_checkpoint(str(tmp_path / "b" / "last.pt"))
    for (name, a), b in zip(start.named_parameters(), after.parameters(), strict=True):
        assert torch.equal(a, b), name
    fresh = TrainConfig(arch="frontnet", data=str(data), epochs=1, batch_size=16, lr=0.0,
                        seed=1, out=str(tmp_path / "c"))
    train(fresh, progress=False)
    other, _ = load_checkpoint(str(tmp_path / "c" / "last.pt"))
    assert not torch.equal(next(other.parameters()), next(start.parameters()))
    wrong = TrainConfig(arch="frontnet", frontnet_config="80x32", data=str(data), epochs=1,
                        out=str(tmp_path / "d"), init=str(tmp_path / "a" / "best.pt"))
    with pytest.raises(BranchguardError, match="is not the one being trained"):
        train(wrong, progress=False)


@pytest.mark.slow
def test_a_visibility_model_trains_from_a_four_output_run(tmp_path):
    """train() end to end with the fifth output, warm-started from a 4-output run, on a file
    with frames without the subject: validation, checkpoints and metrics carry visibility."""
    from branchguard.data.loaders import save_dataset

    rng = np.random.default_rng(0)
    path = tmp_path / "v.npz"
    save_dataset(str(path), rng.integers(0, 256, (40, 96, 160), dtype=np.uint8),
                 rng.normal(size=(40, 4)).astype(np.float32), {}, np.arange(40) % 3 > 0)
    four = TrainConfig(arch="frontnet", data=str(path), epochs=1, batch_size=16,
                       out=str(tmp_path / "four"))
    train(four, progress=False)
    five = TrainConfig(arch="frontnet", data=str(path), epochs=2, batch_size=16,
                       out=str(tmp_path / "five"), visibility=True,
                       init=str(tmp_path / "four" / "best.pt"))
    metrics = train(five, progress=False)
    assert 0.0 <= metrics["visibility"]["accuracy"] <= 1.0 and metrics["visibility"]["n"] == 4
    model, ckpt = load_checkpoint(str(tmp_path / "five" / "best.pt"))
    assert ckpt["model_config"]["visibility"] is True and model.linear.out_features == 5
    assert "visibility" in ckpt["val_metrics"]
