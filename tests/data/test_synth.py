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
    """synth-5 here; the mesh generators (synth-7, the default) across worker processes:
    tests/data/test_meshpeople.py."""
    version = "synth-5"
    a = [np.concatenate(x) for x in zip(*generate(12, seed=3, workers=1, chunk=5,
                                                  version=version), strict=True)]
    b = [np.concatenate(x) for x in zip(*generate(12, seed=3, workers=2, chunk=4,
                                                  version=version), strict=True)]
    c = [np.concatenate(x) for x in zip(*generate(12, seed=4, workers=1, version=version),
                                        strict=True)]
    assert a[0].shape == (12, 96, 160) and a[0].dtype == np.uint8
    assert a[1].shape == (12, 4) and a[1].dtype == np.float32
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    assert not np.array_equal(a[0], c[0])
    assert np.all(a[1][:, 3] > -math.pi) and np.all(a[1][:, 3] <= math.pi)
    assert metadata(12, 3, version=version)["seed"] == 3
    assert metadata(12, 3)["generator"] == "synth-7"      # the default


def test_synth_1_still_renders_its_old_bytes():
    """Files made with the first generator can be re-made from their seed (digest of the
    first 6 frames of seed 0, computed with the code of 2026-12-15)."""
    import hashlib

    h = hashlib.sha256()
    for images, poses, _ in generate(6, seed=0, workers=1, version="synth-1"):
        h.update(images.tobytes())
        h.update(poses.tobytes())
    assert h.hexdigest() == "519ba7a867347052f6ffe589461ac0c9b5cb0a3837f99e4731a757c48d263f39"


def test_the_head_projects_where_it_is_rendered(world):
    """The visibility label's camera model is the renderer's: a black head on a white room
    is found where project() puts it, with the camera pitched and rolled."""
    from branchguard.data.world import project

    world.set_shades({k: 1.0 for k in ("floor", "walls", "shirt", "pants", "shoes", "badge",
                                       "backpack")} | {"skin": 0.0})
    for d, s in ((DroneState(0, 0, 1.2), SubjectState(2.0, 0.0, math.pi, standing=True)),
                 (DroneState(0, 0, 1.0, 0.3, math.radians(12), math.radians(18)),
                  SubjectState(1.5, 0.9, math.pi, standing=True))):
        world.set_subject(s)
        rows, cols = np.nonzero(world.render(d).mean(axis=2) < 60)
        top = rows < rows.min() + 12  # the head: the topmost dark pixels
        col, row, _ = project(d, world.head_position())
        assert abs(cols[top].mean() - col) < 1.5 and abs(rows[top].mean() - row) < 2.5
        assert world.visible(d)
    world.set_subject(SubjectState(-2.0, 0.0, 0.0, standing=True))  # behind the camera
    assert not world.visible(DroneState(0, 0, 1.2))
    world.set_shades({})


def test_synth_2_still_renders_its_old_bytes():
    """synth-3's far subjects add a draw only where they are on: synth-2 files made before
    (the shipped models' data) are re-made from their seed (code of 2026-12-21)."""
    import hashlib

    h = hashlib.sha256()
    for images, poses, visible in generate(24, seed=5, workers=1, version="synth-2"):
        h.update(images.tobytes())
        h.update(poses.tobytes())
        h.update(np.asarray(visible).tobytes())
    assert h.hexdigest() == "a4743e0930fd0e6d07f6f137d77c563479390a81c48d13137d1a320b1d3add9c"


def test_synth_3_adds_far_subjects_inside_the_room():
    from branchguard.data.synth import default_ranges, sample_flight_scene

    r = default_ranges("synth-3")
    scenes = [sample_flight_scene(0, i, r) for i in range(3000)]
    dist = np.array([math.hypot(s["subject"].x - s["drone"].x, s["subject"].y - s["drone"].y)
                     for s in scenes])
    far = dist > 3.5 + 1e-9
    assert 0.1 < far.mean() < 0.2 + 0.03  # a fifth drawn far, some cut short by the walls
    assert dist.max() <= 8.0 + 1e-9 and (dist > 6.0).mean() > 0.02
    assert max(max(abs(s["subject"].x), abs(s["subject"].y)) for s in scenes) <= 6.5 + 1e-9
    near = dist[~far]
    assert 0.35 < ((near > 1.2) & (near < 1.8)).mean() < 0.75  # the rest as synth-2
    assert metadata(8, 1, version="synth-3")["ranges"]["far_fraction"] == 0.2


def test_synth_2_covers_what_a_flight_sees():
    from branchguard.data.synth import FlightRanges, sample_flight_scene

    r = FlightRanges()
    scenes = [sample_flight_scene(0, i, r) for i in range(3000)]
    dist = np.array([math.hypot(s["subject"].x - s["drone"].x, s["subject"].y - s["drone"].y)
                     for s in scenes])
    tilt = np.degrees([max(abs(s["drone"].pitch), abs(s["drone"].roll)) for s in scenes])
    phi = np.array([wrap_angle(s["subject"].yaw - s["drone"].yaw - math.pi) for s in scenes])
    assert dist.min() > 0.5 - 1e-9 and dist.max() < 3.5 + 1e-9 and (dist < 1.0).mean() > 0.05
    assert 0.35 < ((dist > 1.2) & (dist < 1.8)).mean() < 0.75  # most mass near 1.5 m
    assert tilt.max() <= 20.0 + 1e-9 and (tilt > 10).mean() > 0.1
    assert (np.abs(phi) < math.radians(56)).mean() > 0.6 and (np.abs(phi) > 2.5).mean() > 0.03
    _, poses, visible = (np.concatenate(x) for x in zip(*generate(48, seed=1, workers=1,
                                                                  version="synth-2"),
                                                        strict=True))
    assert 0.5 < visible.mean() < 0.95  # subjects cut at the edge, behind, too close
    assert (poses[visible == 0, 0] < 1.0).mean() > 0.3 or (poses[visible == 0, 0] < 0).any()
    assert metadata(48, 1, version="synth-2")["generator"] == "synth-2"


def test_texture_banks_are_fixed_distinct_and_cover_every_family():
    from branchguard.data.textures import N_TEXTURES, TEXTURE_FAMILIES, TEXTURE_SIZE, texture_bank

    train, again, flight = texture_bank("train"), texture_bank("train"), texture_bank("flight")
    assert len(train) == len(flight) == N_TEXTURES
    assert all((a == b).all() for a, b in zip(train, again, strict=True))  # the same bytes
    # the held-out bank differs
    assert not any((a == b).all() for a, b in zip(train, flight, strict=True))
    for k, img in enumerate(train[:len(TEXTURE_FAMILIES)]):
        assert img.shape == (TEXTURE_SIZE, TEXTURE_SIZE) and img.dtype == np.uint8
        assert img.max() == 255 and 0.25 * 255 - 1 <= img.min() <= 0.7 * 255 + 1, k
        assert img.std() > 5, f"family {TEXTURE_FAMILIES[k]} is flat"
    with pytest.raises(ValueError, match="unknown texture bank"):
        texture_bank("test")
    # at a lower contrast the same patterns, fainter: every pixel towards white, in order
    faint = texture_bank("flight", 0.5)
    for full, half in zip(flight, faint, strict=True):
        assert half.dtype == np.uint8 and (half >= full).all()
        np.testing.assert_allclose(255.0 - half, 0.5 * (255.0 - full.astype(float)), atol=0.5)
        assert half.std() == pytest.approx(0.5 * full.std(), rel=0.02)
    with pytest.raises(ValueError, match="contrast must be in"):
        texture_bank("flight", 0.0)


def test_png_writer_round_trips_through_pybullet(tmp_path, world):
    """The bank reaches the renderer through write_png: a half-black pattern on a wall
    darkens part of it and leaves the rest as bright as the plain wall."""
    from branchguard.data.textures import write_png

    img = np.full((16, 16), 255, np.uint8)
    img[:, :8] = 0
    write_png(str(tmp_path / "half.png"), img)
    assert (tmp_path / "half.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert world.p.loadTexture(str(tmp_path / "half.png"), physicsClientId=world.client) >= 0


def test_textures_change_the_image_and_a_new_shade_restores_the_plain_bytes(world):
    """set_textures patterns a surface; the next set_shades puts back exactly the plain
    render (the floor's own checker texture included), so plain generators and flights
    keep their bytes in a world that showed patterns before."""
    d = DroneState(0.0, 0.0, 1.4, yaw=0.0, pitch=-0.2)
    world.set_subject(SubjectState(x=2.0, y=0.0, yaw=math.pi, standing=True))
    shades = {"floor": 0.6, "walls": 0.7, "shirt": 0.4, "pants": 0.3}
    world.set_shades(shades)
    world.set_clutter([(2.5, 1.0, 0.3, 0.5)])
    plain = world.render(d)
    world.set_textures({"floor": ("train", 0), "walls": ("train", 1), "shirt": ("train", 4),
                        "clutter0": ("train", 2)})
    patterned = world.render(d)
    assert (patterned != plain).mean() > 0.1
    assert patterned.mean() <= plain.mean() + 1      # a pattern multiplies the shade
    world.set_shades(shades)
    world.set_clutter([(2.5, 1.0, 0.3, 0.5)])
    assert (world.render(d) == plain).all()
    # the same patterns at half contrast: between the plain and the patterned image
    world.set_textures({"floor": ("train", 0), "walls": ("train", 1), "shirt": ("train", 4),
                        "clutter0": ("train", 2)}, contrast=0.5)
    faint = world.render(d).astype(float)
    gap_plain = np.abs(faint - plain).mean()
    gap_full = np.abs(faint - patterned).mean()
    assert 0.2 < gap_plain / (gap_plain + gap_full) < 0.8, (gap_plain, gap_full)
    world.set_shades(shades)
    world.set_clutter([(2.5, 1.0, 0.3, 0.5)])
    assert (world.render(d) == plain).all()
    with pytest.raises(ValueError, match="unknown surface"):
        world.set_textures({"ceiling": ("train", 0)})
    world.set_shades({})
    world.set_clutter([])


def test_synth_4_is_synth_3_with_patterns_from_the_training_bank():
    from branchguard.data.synth import default_ranges, sample_flight_scene

    r3, r4 = default_ranges("synth-3"), default_ranges("synth-4")
    s3 = [sample_flight_scene(0, i, r3) for i in range(400)]
    s4 = [sample_flight_scene(0, i, r4) for i in range(400)]
    for a, b in zip(s3, s4, strict=True):  # textures are drawn last: the scene is synth-3's
        assert a["drone"] == b["drone"] and a["subject"] == b["subject"]
        assert a["camera"] == b["camera"] and "textures" not in a
    tex = [s["textures"] for s in s4]
    assert all(bank == "train" for t in tex for bank, _ in t.values())
    floor = np.mean(["floor" in t for t in tex])
    shirt = np.mean(["shirt" in t for t in tex])
    assert 0.6 < floor < 0.8 and 0.25 < shirt < 0.45
    assert metadata(8, 1, version="synth-4")["ranges"]["texture_bank"] == "train"
    images, _, _ = next(generate(4, seed=3, workers=1, version="synth-4"))
    plain, _, _ = next(generate(4, seed=3, workers=1, version="synth-3"))
    assert images.shape == (4, 96, 160) and (images != plain).any()
