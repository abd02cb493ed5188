"""The fifth output, "subject in view", through the stack: float models, training loss and
warm start, quantization, the .bgm (version 2), every backend, the Python edge against a
real fog, and the exported C (library and edge)."""

import dataclasses
import json
import shutil
import subprocess

import numpy as np
import pytest
import torch

from branchguard.engine import Engine, IntegerModel, load_model, save_model
from branchguard.engine.ops import Stage
from branchguard.errors import BranchguardError
from branchguard.models.config import ModelConfig


@pytest.fixture(scope="session")  # quantized once per worker, not per visit of the module
def vis_model():
    from branchguard.models import Frontnet, MultiBranchMobileNetV2
    from branchguard.quant import quantize_models

    torch.manual_seed(1)
    split = MultiBranchMobileNetV2(8, 3, 8, visibility=True).eval()
    fallback = Frontnet("160x32", visibility=True).eval()
    calib = np.random.default_rng(1).integers(0, 256, (8, 96, 160), dtype=np.uint8)
    return quantize_models(split, fallback, calib,
                           {"split": split.config, "fallback": fallback.config})


def forced(model: IntegerModel, subject: bool) -> IntegerModel:
    """``model`` with the visibility row of both final layers replaced by a constant: the
    subject always (or never) in view."""
    def stage(s: Stage) -> Stage:
        last = s.ops[-1]
        w, b = last.weight.copy(), last.bias.copy()
        w[4], b[4] = 0, (1 if subject else -1) * 2**29
        return dataclasses.replace(s, ops=(*s.ops[:-1], dataclasses.replace(last, weight=w,
                                                                           bias=b)))
    return IntegerModel(model.config, model.trunk, model.branches, stage(model.head),
                        model.head_scale, stage(model.fallback), model.fallback_scale)


def test_config_adds_the_key_only_for_five_outputs():
    four = ModelConfig("mbv2").as_dict()
    assert "visibility" not in four  # old checkpoints and fingerprints keep their bytes
    five = ModelConfig("frontnet", visibility=True)
    assert five.outputs == 5 and ModelConfig.from_dict(five.as_dict()) == five
    from branchguard.models import build_model

    assert build_model(five)(torch.zeros(1, 1, 96, 160)).shape == (1, 5)
    with pytest.raises(BranchguardError, match="visibility must be true or false"):
        ModelConfig.from_dict({"arch": "frontnet", "visibility": "yes"})


def test_loss_and_warm_start_from_a_four_output_checkpoint(tmp_path):
    from branchguard.train.trainer import (
        TrainConfig,
        _warm_start,
        build_model,
        model_config_of,
        training_loss,
    )

    pred = torch.tensor([[0.0, 0, 0, 0, 20.0], [0.0, 0, 0, 0, -20.0]])
    target = torch.zeros(2, 4)
    assert training_loss(pred, target, torch.tensor([1, 0])).item() < 1e-6
    assert training_loss(pred, target, torch.tensor([0, 1])).item() > 19  # both wrong
    four = TrainConfig(arch="frontnet")
    old = build_model(model_config_of(four))
    torch.save({"model_config": model_config_of(four), "model": old.state_dict()},
               tmp_path / "old.pt")
    cfg = dataclasses.replace(four, visibility=True, init=str(tmp_path / "old.pt"))
    new = build_model(model_config_of(cfg))
    _warm_start(new, cfg)
    assert torch.equal(new.linear.weight[:4], old.linear.weight)
    assert torch.equal(new.linear.bias[:4], old.linear.bias)


def test_bgm_version_2_and_its_checks(vis_model, int_model, tmp_path):
    path = tmp_path / "v.bgm"
    save_model(vis_model, str(path))
    assert path.read_bytes()[8:12] == (2).to_bytes(4, "little")
    back = load_model(str(path))
    assert back.visibility and back.fingerprint == vis_model.fingerprint
    back.check_split()
    save_model(int_model, str(tmp_path / "four.bgm"))  # a 4-output model stays version 1
    assert (tmp_path / "four.bgm").read_bytes()[8:12] == (1).to_bytes(4, "little")
    mixed = IntegerModel(vis_model.config, vis_model.trunk, vis_model.branches, vis_model.head,
                         vis_model.head_scale, int_model.fallback, int_model.fallback_scale)
    with pytest.raises(BranchguardError, match="the head has 5 outputs and the fallback 4"):
        mixed.check_split()
    blob = bytearray((tmp_path / "four.bgm").read_bytes())
    blob[8:12] = (2).to_bytes(4, "little")  # says version 2, its header says 1
    (tmp_path / "liar.bgm").write_bytes(bytes(blob))
    with pytest.raises(BranchguardError, match="the file says version 2, its header 1"):
        load_model(str(tmp_path / "liar.bgm"))


def test_every_backend_gives_the_same_five_outputs(vis_model):
    from branchguard.engine import choose

    images = np.random.default_rng(3).integers(0, 256, (4, 96, 160), dtype=np.uint8)
    ref = Engine(vis_model, "fast")
    want = ref.head(ref.branches(ref.trunk(images))), ref.fallback(images)
    assert want[0].shape == (4, 5) and want[1].shape == (4, 5)
    for backend in choose.installed():
        e = Engine(vis_model, backend)
        got = e.head(e.branches(e.trunk(images))), e.fallback(images)
        assert all(np.array_equal(a, b) for a, b in zip(want, got, strict=True)), backend


def test_read_decides_on_the_integer(vis_model, int_model):
    out = np.array([10, 20, 30, 40, 0], np.int32)
    assert vis_model.read(out) == (None, False)  # acc[4] = 0 is not > 0
    pose, seen = vis_model.read(np.array([10, 20, 30, 40, 1], np.int32))
    assert seen and np.allclose(pose, out[:4] * vis_model.head_scale[:4])
    pose, seen = int_model.read(np.array([1, 2, 3, 4], np.int32))
    assert seen and len(pose) == 4  # a 4-output model always sees the subject


@pytest.mark.parametrize("subject", [True, False])
def test_the_python_edge_reports_no_subject_as_no_pose(vis_model, tmp_path, start_fog,
                                                       subject):
    from branchguard.runtime.edge import EdgeConfig, EdgeRuntime

    model = forced(vis_model, subject)
    save_model(model, str(tmp_path / "m.bgm"))
    fog = start_fog(tmp_path / "m.bgm", "--backend", "native", "--budget-ms", "5000")
    edge = EdgeRuntime(model, EdgeConfig("127.0.0.1", fog.port, deadline_ms=5000, verify=2))
    edge.connect()
    recs = [edge.step(im) for im in np.zeros((3, 96, 160), np.uint8)]
    edge.close()
    assert all(r.source == "fog" and r.match is True for r in recs)
    assert all(r.subject is subject and (r.pose is not None) is subject for r in recs)
    assert all(len(r.pose) == 4 for r in recs if subject)


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("gcc") is None or shutil.which("make") is None,
                    reason="needs gcc and make")
def test_the_c_edge_and_library_on_a_five_output_model(vis_model, tmp_path):
    from branchguard.firmware.ctypes_lib import CModel, count_mismatches
    from branchguard.firmware.export import export_c
    from branchguard.sim.launch import fog_process

    images = np.random.default_rng(4).integers(0, 256, (3, 96, 160), dtype=np.uint8)
    assert count_mismatches(CModel(vis_model, str(tmp_path / "lib")), Engine(vis_model, "fast"),
                            images) == 0
    model = forced(vis_model, False)
    save_model(model, str(tmp_path / "m.bgm"))
    out = tmp_path / "c"
    export_c(model, str(out))
    subprocess.run(["make", "-s", "-j2", "-C", str(out), "bg_edge",
                    "CFLAGS=-std=c99 -O2 -Wall -Wextra -Werror"], check=True)
    images.tofile(tmp_path / "frames.u8")
    with fog_process(str(tmp_path / "m.bgm"), str(tmp_path), "--backend", "native") as fog:
        r = subprocess.run([str(out / "bg_edge"), "--fog", f"127.0.0.1:{fog.port}", "--frames",
                            str(tmp_path / "frames.u8"), "--json", str(tmp_path / "r.json")],
                           capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    recs = json.loads((tmp_path / "r.json").read_text())["records"]
    assert len(recs) == 3
    assert all(rec["source"] == "fog" and rec["subject"] is False and rec["pose"] is None
               and rec["acc"][4] == -2**29 for rec in recs)


def test_evaluate_reports_visibility_and_wrapped_phi(vis_model, tmp_path):
    import sys

    from branchguard.data.loaders import save_dataset

    save_model(vis_model, str(tmp_path / "v.bgm"))
    rng = np.random.default_rng(0)
    save_dataset(str(tmp_path / "d.npz"), rng.integers(0, 256, (6, 96, 160), dtype=np.uint8),
                 rng.normal(size=(6, 4)).astype(np.float32), {}, np.array([1, 1, 1, 1, 0, 0]))
    r = subprocess.run([sys.executable, "-m", "branchguard", "evaluate", "--model",
                        str(tmp_path / "v.bgm"), "--data", str(tmp_path / "d.npz"), "--json",
                        str(tmp_path / "m.json")], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    m = json.loads((tmp_path / "m.json").read_text())
    assert m["n"] == 4 and m["frames_without_subject"] == 2
    assert m["visibility"]["n"] == 6 and m["visibility"]["in_view"] == 4
    assert "visibility accuracy" in r.stdout and "wrapped" in r.stdout
    assert "subject seen on" in r.stdout and 0.0 <= m["seen_share"] <= 1.0
    assert set(m["facing"]) == {"half_right", "facing_share", "backs", "backs_seen"}
    assert "backs (|phi| > 2.3) seen as turned away" in r.stdout
