"""synth-6's and synth-7's mesh people (data/meshpeople.py): anny bodies for the 17
subjects, posed, reduced, dressed, and placed in the lab world; and the generators that
render them."""

import math
import sys

import numpy as np
import pytest

from branchguard.data import people as ppl
from branchguard.data.meshpeople import PARTS, joint_angles, make_body, require_anny
from branchguard.errors import BranchguardError

anny = pytest.importorskip("anny", reason="the people extra (anny) is not installed")
pytest.importorskip("pybullet", reason="the sim extra is not installed")


@pytest.fixture(scope="module")
def mesh():
    from branchguard.data.meshpeople import MeshPeople

    return MeshPeople()


def test_every_subject_gets_its_own_fixed_body():
    bodies = [make_body(p) for p in ppl.people()]
    assert bodies == [make_body(p) for p in ppl.people()]        # a fixed seed
    assert len(set(bodies)) == ppl.N_SUBJECTS
    for p, b in zip(ppl.people(), bodies, strict=True):
        assert (b.gender < 0.5) == (p.index % 2 == 1)              # odd subjects drawn female
        assert all(0.0 <= v <= 1.0 for v in (b.gender, b.age, b.muscle, b.weight, b.height,
                                              b.proportions))


def test_a_walk_swings_the_legs_and_standing_does_not():
    a, b = joint_angles("walk", 0.25, (0, 0)), joint_angles("walk", 0.75, (0, 0))
    assert not np.allclose(a["upperleg01.L"], b["upperleg01.L"])
    s, t = joint_angles("stand", 0.25, (0, 0)), joint_angles("stand", 0.75, (0, 0))
    assert all(np.allclose(s[k], t[k]) for k in s)
    g = joint_angles("gesture", 0.0, (1.5, 0.0))
    assert not np.allclose(g["upperarm01.L"], s["upperarm01.L"])


def test_a_posed_body_stands_on_the_floor_faces_forward_and_is_as_tall_as_its_subject(mesh):
    for i in (0, 9, 16):
        person = mesh.people[i]
        v, faces, head, uv = mesh.pose(i, "stand", 0.0)
        assert 2000 < len(v) < 13718 // 2                         # reduced for the renderer
        assert uv.shape == (len(v), 2)
        assert v[:, 2].min() == pytest.approx(0.0, abs=1e-9)
        assert v[:, 2].max() == pytest.approx(person.height_m, rel=0.02)
        assert person.height_m - 0.25 < head[2] < person.height_m
        assert set(faces) <= set(PARTS) and {"skin", "shirt", "pants", "shoes"} <= set(faces)
        for f in faces.values():
            assert f.min() >= 0 and f.max() < len(v)
        # the face is in front: the eyes lie ahead of the head centre (+x), left and right
        eyes = v[np.unique(faces["eye"])]
        assert eyes[:, 0].mean() > head[0] + 0.06
        assert abs(eyes[:, 1].mean() - head[1]) < 0.01
        assert eyes[:, 1].min() < head[1] - 0.02 < head[1] + 0.02 < eyes[:, 1].max()


def test_hair_follows_the_subjects_style(mesh):
    styles = {p.hair: p.index for p in mesh.people}
    if "bald" in styles:
        _, faces, _, _ = mesh.pose(styles["bald"], "stand", 0.0)
        assert "hair" not in faces
    short = next(p.index for p in mesh.people if p.hair == "short")
    _, faces, head, _ = mesh.pose(short, "stand", 0.0)
    assert len(faces["hair"]) > 100


def test_a_walking_body_moves_its_feet(mesh):
    a, faces, _, _ = mesh.pose(0, "walk", 0.25)
    b, _, _, _ = mesh.pose(0, "walk", 0.75)
    shoes = np.unique(faces["shoes"])
    assert np.abs(a[shoes, 0] - b[shoes, 0]).max() > 0.2


def test_the_lab_world_places_turns_and_removes_mesh_people():
    from branchguard.data.lab import LabWorld, PersonState

    w = LabWorld(people="mesh")
    try:
        n0 = w.p.getNumBodies(physicsClientId=w.client)
        w.set_people(PersonState(3, 1.0, 2.0, 0.0, 0.0, "stand"))
        head0 = w.head_position()
        w.set_people(PersonState(3, 1.0, 2.0, math.pi / 2, 0.0, "stand"),
                     [PersonState(5, -1.0, 0.0, 0.0, 0.3, "walk")])
        head1 = w.head_position()
        # a quarter turn about the feet: the head's forward offset turns with the body
        assert head1[2] == pytest.approx(head0[2])
        dx, dy = head0[0] - 1.0, head0[1] - 2.0
        assert head1[0] - 1.0 == pytest.approx(-dy, abs=1e-6)
        assert head1[1] - 2.0 == pytest.approx(dx, abs=1e-6)
        w.set_people(PersonState(3, 1.0, 2.0, 0.0, 0.0, "stand"))
        assert w.p.getNumBodies(physicsClientId=w.client) == n0 + len(w._mesh[3][1])
    finally:
        w.close()


def test_synth6_renders_synth5s_scenes_with_mesh_people_reproducibly():
    from branchguard.data.synth import generate

    a = next(generate(3, seed=5, version="synth-6", chunk=3))
    b = next(generate(3, seed=5, version="synth-6", chunk=3))
    c = next(generate(3, seed=5, version="synth-5", chunk=3))
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not np.array_equal(a[0], c[0])                         # other bodies in the frame
    np.testing.assert_array_equal(a[1][:, 3], c[1][:, 3])         # the same scene: the same phi
    np.testing.assert_allclose(a[1][:, :2], c[1][:, :2], atol=0.3)  # the head where a head is


def test_synth7_renders_synth6s_scenes_with_the_sharper_lens():
    """synth-7 = synth-6's scenes (the same labels, draw for draw) through camera profile
    version 2: the sharpest edges narrower in every frame; synth-6 keeps its own lens."""
    from branchguard.data.imagestats import frame_stats
    from branchguard.data.synth import generate, metadata

    six = [np.concatenate(x) for x in zip(*generate(2, seed=50, version="synth-6"), strict=True)]
    seven = [np.concatenate(x) for x in zip(*generate(2, seed=50, version="synth-7"),
                                            strict=True)]
    np.testing.assert_array_equal(six[1], seven[1])
    np.testing.assert_array_equal(six[2], seven[2])
    for a, b in zip(six[0], seven[0], strict=True):
        assert frame_stats(b)["sharp_edge_px"] < frame_stats(a)["sharp_edge_px"]
        assert abs(float(a.mean()) - float(b.mean())) < 8      # the same light
    assert metadata(2, 50, version="synth-7")["camera_intrinsics"]["profile"] == \
        "aideck-hm01b0-v2"
    assert metadata(2, 50, version="synth-6")["camera_intrinsics"]["profile"] == "aideck-hm01b0"


def test_a_scene_renders_alike_after_other_scenes_and_after_the_client_is_replaced(monkeypatch):
    """Poses' shapes are reused and a client past its shape budget is replaced: neither may
    change a scene's bytes, whatever was rendered before it."""
    from branchguard.data import lab
    from branchguard.data.synth5 import LabRanges, LabRenderer

    fresh = LabRenderer(5, LabRanges(), people="mesh")
    want = [fresh.render(i)[0] for i in (6, 7)]
    fresh.world.close()
    monkeypatch.setattr(lab, "MESH_SHAPE_BUDGET", 10)
    connects = []
    real_connect = lab.LabWorld._connect
    monkeypatch.setattr(lab.LabWorld, "_connect",
                        lambda self: (connects.append(1), real_connect(self))[1])
    r = LabRenderer(5, LabRanges(), people="mesh")
    try:
        for i in range(6):
            r.render(i)
        assert len(connects) > 1                     # the client was replaced on the way
        assert all(np.array_equal(r.render(i)[0], w) for i, w in zip((6, 7), want, strict=True))
    finally:
        r.world.close()


def test_synth6_worker_processes_retire_and_the_frames_stay_the_same(monkeypatch):
    """synth-6 renders in processes that retire after a number of frames (pybullet keeps
    mesh memory): the frames are the ones one process renders."""
    from branchguard.data import synth
    from branchguard.data.synth5 import LabRanges, LabRenderer

    monkeypatch.setattr(synth, "MESH_FRAMES_PER_PROCESS", 2)
    got = list(synth.generate(4, seed=7, workers=1, chunk=2, version="synth-6"))
    r = LabRenderer(7, LabRanges(), people="mesh")
    try:
        want = [r.render(i) for i in range(4)]
    finally:
        r.world.close()
    images = np.concatenate([g[0] for g in got])
    assert all(np.array_equal(images[i], want[i][0]) for i in range(4))
    np.testing.assert_array_equal(np.concatenate([g[1] for g in got]),
                                  np.stack([w[1] for w in want]))


def test_a_pose_is_its_key():
    from branchguard.data.meshpeople import pose_key

    assert pose_key("walk", 0.5, (0, 0)) == pose_key("walk", 0.501, (1.0, 2.0))
    assert pose_key("walk", 0.5, (0, 0)) != pose_key("walk", 0.52, (0, 0))
    assert pose_key("stand", 0.1, (0, 0)) == pose_key("stand", 0.9, (0, 0))
    assert pose_key("gesture", 0.0, (1.0, 0.5)) == pose_key("gesture", 0.3, (1.01, 0.49))
    assert pose_key("gesture", 0.0, (1.0, 0.5)) != pose_key("gesture", 0.0, (1.1, 0.5))


def test_without_anny_the_error_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "anny", None)
    with pytest.raises(BranchguardError, match="branchguard\\[people\\]"):
        require_anny()
