"""The rendered world: image shapes, label conventions, determinism by seed."""

import math

import numpy as np
import pytest

from branchguard.data.synth import generate, metadata
from branchguard.data.world import DroneState, SubjectState, World, wrap_angle


@pytest.fixture(scope="module")
def world():
    w = World()
    yield w
    w.close()


def test_subject_straight_ahead_at_two_metres(world):
    world.set_subject(SubjectState(x=2.0, y=0.0, yaw=math.pi, phase=0.0, standing=True))
    x, y, z, phi = world.label(DroneState(0.0, 0.0, 1.0, yaw=0.0))
    assert x == pytest.approx(2.0, abs=0.1)
    assert y == pytest.approx(0.0, abs=0.05)
    assert phi == pytest.approx(0.0, abs=1e-6)  # facing the drone
    image = world.render(DroneState(0.0, 0.0, 1.0))
    assert image.shape == (96, 160, 3) and image.dtype == np.uint8


def test_subject_to_the_left_has_positive_y_and_appears_left(world):
    d = DroneState(0.0, 0.0, 1.2)
    world.set_subject(SubjectState(x=2.0, y=0.7, yaw=math.pi, standing=True))
    assert world.label(d)[1] == pytest.approx(0.7, abs=0.05)
    world.set_shades({"walls": 1.0, "floor": 1.0, "shirt": 0.0, "pants": 0.0})
    dark = world.render(d).mean(axis=2) < 60
    cols = np.nonzero(dark.any(axis=0))[0]
    assert cols.mean() < 80  # the subject is in the left half of the image


def test_turning_changes_phi_not_x(world):
    d = DroneState(0.5, -0.2, 1.0, yaw=0.3)
    labels = []
    for yaw in (0.0, 1.0, 2.0):
        world.set_subject(SubjectState(x=2.5, y=0.5, yaw=yaw, standing=True))
        labels.append(world.label(d))
    xs, phis = [lab[0] for lab in labels], [lab[3] for lab in labels]
    assert max(xs) - min(xs) < 0.05
    assert wrap_angle(float(phis[1] - phis[0])) == pytest.approx(1.0, abs=1e-5)
    assert wrap_angle(float(phis[2] - phis[1])) == pytest.approx(1.0, abs=1e-5)


def test_front_and_back_look_different(world):
    d = DroneState(0.0, 0.0, 1.2)
    world.set_shades({})
    world.set_subject(SubjectState(x=2.0, yaw=math.pi, standing=True))
    front = world.render(d).astype(int)
    world.set_subject(SubjectState(x=2.0, yaw=0.0, standing=True))
    back = world.render(d).astype(int)
    assert np.abs(front - back).sum() > 1000


def test_wrap_angle():
    assert wrap_angle(math.pi) == pytest.approx(math.pi)
    assert wrap_angle(-math.pi) == pytest.approx(math.pi)
    assert wrap_angle(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    a = np.array([0.0, 2 * math.pi, -3 * math.pi / 2])
    assert np.allclose(wrap_angle(a), [0.0, 0.0, math.pi / 2])


def test_same_seed_same_frames_any_worker_count():
    a = [np.concatenate(x) for x in zip(*generate(12, seed=3, workers=1, chunk=5), strict=True)]
    b = [np.concatenate(x) for x in zip(*generate(12, seed=3, workers=2, chunk=4), strict=True)]
    c = [np.concatenate(x) for x in zip(*generate(12, seed=4, workers=1), strict=True)]
    assert a[0].shape == (12, 96, 160) and a[0].dtype == np.uint8
    assert a[1].shape == (12, 4) and a[1].dtype == np.float32
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    assert not np.array_equal(a[0], c[0])
    assert np.all(a[1][:, 3] > -math.pi) and np.all(a[1][:, 3] <= math.pi)
    assert metadata(12, 3)["seed"] == 3
