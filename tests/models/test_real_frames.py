"""The shipped integer pair on the two real AI-deck frames shipped with branchguard (a person
is in view in each; the frames are unlabelled): both the split model and its Frontnet
fallback must say the subject is in view (issue #40's acceptance), and put the subject in
front of the drone within the generator's range."""

import numpy as np
import pytest

from branchguard.cli.camera import DEFAULT_REAL, read_frames


@pytest.mark.parametrize("part", ["split", "fallback"])
def test_the_shipped_pair_sees_the_person_in_both_real_frames(part):
    from branchguard.data.loaders import PoseDataset
    from branchguard.train.evaluate import predict_any

    frames = read_frames(DEFAULT_REAL)
    assert len(frames) == 2
    ds = PoseDataset(np.stack(list(frames.values())), np.zeros((2, 4), np.float32))
    pred = np.asarray(predict_any("models/mbv2-8.bgm", ds, part))
    assert pred.shape == (2, 5)
    seen = {name: bool(p[4] > 0) for name, p in zip(frames, pred, strict=True)}
    assert all(seen.values()), seen
    assert ((pred[:, 0] > 0.5) & (pred[:, 0] < 8.0)).all(), pred[:, 0]
