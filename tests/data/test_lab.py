"""synth-5: the procedural people, the lab rooms and the generator's splits."""

import dataclasses
import math

import numpy as np
import pytest

from branchguard.data import people as ppl
from branchguard.data.camera import load_profile
from branchguard.data.lab import LAYOUTS, TEST_LAYOUT, TRAIN_LAYOUTS, PersonState
from branchguard.data.synth5 import LabRanges, LabRenderer, sample_lab_scene
from branchguard.data.world import DroneState


@pytest.fixture(scope="module")
def renderer():
    r = LabRenderer(3)
    yield r
    r.world.close()


def test_seventeen_distinct_people_split_fourteen_and_three():
    people = ppl.people()
    assert len(people) == ppl.N_SUBJECTS == 17
    assert set(ppl.TRAIN_SUBJECTS) | set(ppl.TEST_SUBJECTS) == set(range(17))
    assert not set(ppl.TRAIN_SUBJECTS) & set(ppl.TEST_SUBJECTS)
    looks = {dataclasses.astuple(dataclasses.replace(p, index=0)) for p in people}
    assert len(looks) == 17
    heights = [p.height_m for p in people]
    assert min(heights) >= 1.5 and max(heights) <= 1.95 and np.std(heights) > 0.05
    assert len({p.hair for p in people}) >= 3 and len({p.legwear for p in people}) >= 2
    assert ppl.people() == people                       # fixed: the same every run


def test_splits_keep_their_rooms_and_people():
    prof = load_profile()
    for split, layouts, pool in (("train", set(TRAIN_LAYOUTS), set(ppl.TRAIN_SUBJECTS)),
                                 ("test", {TEST_LAYOUT}, set(ppl.TEST_SUBJECTS))):
        scenes = [sample_lab_scene(0, i, LabRanges(split=split), prof) for i in range(60)]
        assert {s["room"]["layout"] for s in scenes} == layouts
        shown = {s["subject"].person for s in scenes} | {
            b.person for s in scenes for b in s["bystanders"]}
        assert shown <= pool
        assert any(s["bystanders"] for s in scenes)
        for s in scenes:                                  # everyone inside the room
            lay = LAYOUTS[s["room"]["layout"]]
            for x, y in ((s["drone"].x, s["drone"].y), (s["subject"].x, s["subject"].y)):
                assert abs(x) < lay.size_m[0] / 2 and abs(y) < lay.size_m[1] / 2
    with pytest.raises(ValueError, match="unknown split"):
        sample_lab_scene(0, 0, LabRanges(split="val"), prof)


def test_same_index_same_bytes_and_labels_in_the_drone_frame(renderer):
    a, la, va = renderer.render(5)
    b, lb, vb = renderer.render(5)
    assert np.array_equal(a, b) and np.array_equal(la, lb) and va == vb
    assert a.shape == (96, 160) and a.dtype == np.uint8
    other = LabRenderer(4)
    try:
        assert not np.array_equal(other.render(5)[0], a)
    finally:
        other.world.close()


def test_a_person_straight_ahead_is_seen_and_labelled(renderer):
    w, cam = renderer.world, renderer.camera
    sc = renderer.scene(0)
    w.set_room(sc["room"])
    d = DroneState(-1.0, 0.0, 1.4, 0.0)
    ex = dataclasses.replace(sc["exposure"], row_offset=cam.profile.row_offset, gamma=1.0)

    def frame(person_x):
        w.set_people(PersonState(14, person_x, 0.0, math.pi, 0.0, "stand"))
        return cam.capture(lambda t, *win: w.radiance(d, *win), ex).astype(float)

    w.set_people(PersonState(14, 0.5, 0.0, math.pi, 0.0, "stand"))
    x, y, z, phi = w.label(d)
    assert x == pytest.approx(1.5, abs=0.15) and abs(y) < 0.05 and abs(phi) < 1e-6
    assert z == pytest.approx(ppl.make_person(14).height_m - 0.12 - 1.4, abs=0.12)
    from branchguard.data.synth5 import head_in_image

    assert head_in_image(cam, ex, d, w.head_position())
    near, away = frame(0.5), frame(-30.0)          # the same room without the person
    assert np.abs(near[20:76, 60:100] - away[20:76, 60:100]).mean() > 5.0
    # facing away: the label turns by pi, and the back of the head (hair) looks different
    w.set_people(PersonState(14, 0.5, 0.0, 0.0, 0.0, "stand"))
    assert abs(w.label(d)[3]) == pytest.approx(math.pi, abs=1e-6)


def test_gestures_move_the_arms(renderer):
    w = renderer.world
    w.set_room(renderer.scene(0)["room"])
    wrists = []
    for arms in ((0.0, 0.0), (2.4, 2.4)):
        w.set_people(PersonState(2, 0.0, 0.0, 0.0, 0.0, "gesture", arms))
        wrists.append(np.array(w.p.getLinkState(w.bodies[2], 5,
                                                physicsClientId=w.client)[4]))
    assert wrists[1][2] - wrists[0][2] > 0.4             # the right hand raised
