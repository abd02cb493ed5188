"""`edge run --source lab` / `demo --source lab`: held-out frames as the test set draws them."""

import subprocess
import sys

import numpy as np

from branchguard.data.camera import AIDeckCamera
from branchguard.data.synth5 import LabRanges, sample_lab_scene
from branchguard.sim.sources import lab_frames


def test_lab_frames_are_the_held_out_test_draws():
    frames = list(lab_frames(2, seed=5))
    assert len(frames) == 2
    for k, (image, pose) in enumerate(frames):
        assert image.shape == (96, 160) and image.dtype == np.uint8
        assert 0 < image.mean() < 255 and pose.shape == (4,)
        scene = sample_lab_scene(5, k, LabRanges(split="test"), AIDeckCamera().profile)
        assert scene["subject"].person in (14, 15, 16)        # held-out subjects only
    assert not np.array_equal(frames[0][0], frames[1][0])


def test_loop_needs_a_dataset_file():
    r = subprocess.run([sys.executable, "-m", "branchguard", "edge", "run", "--model",
                        "models/mbv2-8.bgm", "--source", "lab", "--loop"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "--source lab is endless" in r.stderr
    assert "Traceback" not in r.stderr
