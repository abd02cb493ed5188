"""benchmarks/textures.py: the same scenes in the three sets, the scores on them, and its
one-line errors."""

import subprocess
import sys

import numpy as np

from tests.benchmark_tools import ROOT, load_tool, tool_path

TOOL = tool_path("textures")


def _tool():
    return load_tool("textures")


def test_the_three_sets_are_the_same_scenes_with_different_surfaces():
    frames = _tool().render(6, seed=3)
    flat, train, flight = (frames[s] for s in ("flat", "train bank", "flight bank"))
    for images, poses, visible in (train, flight):
        assert (poses == flat[1]).all() and (visible == flat[2]).all()   # same labels
        assert images.shape == flat[0].shape and (images != flat[0]).any()
    assert (train[0] != flight[0]).any()


def test_scores_are_errors_on_the_frames_in_view_and_near(monkeypatch):
    """A model that is 0.1 m long on x everywhere: x MAE 0.1, spread 0, the rest 0."""
    tool = _tool()
    frames = tool.render(8, seed=3)
    import branchguard.train.trainer as trainer

    truth = {id(f[0]): f[1] for f in frames.values()}
    monkeypatch.setattr(trainer, "load_checkpoint", lambda path: (None, {}))
    monkeypatch.setattr(trainer, "predict",
                        lambda model, images: truth[id(images)] + np.float32([0.1, 0, 0, 0]))
    result = tool.score("any.pt", frames)
    for s in tool.SETS:
        assert np.allclose(result[s]["mae"], [0.1, 0.0, 0.0, 0.0], atol=1e-3)
        assert result[s]["robust_sd_x"] <= 1e-3
        assert result[s]["frames"] == int((frames[s][2] & (frames[s][1][:, 0] < 3.5)).sum()) > 0


def test_bad_arguments_get_one_line_and_status_2(tmp_path):
    for args, why in ((["--model", str(tmp_path / "none.pt")], "no such checkpoint"),
                      (["--n", "0"], "--n must be in")):
        r = subprocess.run([sys.executable, TOOL, *args], capture_output=True, text=True,
                           timeout=120, cwd=ROOT)
        assert r.returncode == 2 and why in r.stderr and "Traceback" not in r.stderr
