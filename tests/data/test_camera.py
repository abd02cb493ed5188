"""The AI-deck camera model: its profile's sources, the lens's geometry, exposure and
clipping, noise from the sensor's figures, vignetting, motion blur and the rolling shutter."""

import math

import numpy as np
import pytest

from branchguard.data.camera import (
    AIDeckCamera,
    Exposure,
    draw_exposure,
    load_profile,
    project,
    subframe_count,
)

try:
    import tomllib
except ModuleNotFoundError:
    import tomli as tomllib


@pytest.fixture(scope="module")
def cam():
    return AIDeckCamera()


def _flat(level):
    def render(t, x0, x1, y0, y1, w, h):
        return np.full((h, w), float(level))
    return render


def _exposure(p, **kw):
    base = dict(white_dn=200.0, vignette_sigma_px=1e9, blur_sigma_px=0.0,
                row_offset=p.row_offset, noise_seed=1)
    return Exposure(**{**base, **kw})


@pytest.mark.parametrize("name", ["aideck-hm01b0", "aideck-hm01b0-v2"])
def test_every_number_of_the_profile_names_its_source(name):
    from branchguard.data.camera import PROFILE_DIR

    with open(f"{PROFILE_DIR}/{name}.toml", "rb") as f:
        doc = tomllib.load(f)
    keys = {f"{section}.{k}" for section, table in doc.items() if section != "source"
            for k in table}
    assert keys and keys <= set(doc["source"]), sorted(keys - set(doc["source"]))
    p = load_profile(name)
    assert p.full_well_e == pytest.approx(10 ** 3.87, rel=1e-9)        # SNR 38.7 dB
    assert p.read_noise_e == pytest.approx(p.full_well_e / 10 ** 3.2)  # DR 64 dB
    assert p.e_per_dn == pytest.approx(p.full_well_e / 255 / 2.0)      # 2x gain


def test_version_2_refits_only_the_lens_blur():
    """The default profile (version 2, synth-7): version 1's camera with the lens blur
    halved and its augmentation reaching both real frames' own fits (0.3-0.9 px)."""
    from dataclasses import asdict

    v1, v2 = load_profile("aideck-hm01b0"), load_profile()
    assert v2.name == "aideck-hm01b0-v2" and (v1.blur_sigma_px, v2.blur_sigma_px) == (1.2, 0.6)
    lo, hi = (v2.blur_sigma_px * k for k in v2.augment["blur_sigma_scale"])
    assert lo == pytest.approx(0.3) and hi == pytest.approx(0.9)
    same = {k for k, v in asdict(v1).items() if asdict(v2)[k] == v}
    assert set(asdict(v1)) - same == {"name", "blur_sigma_px", "augment", "sources"}
    assert {k for k, v in v1.augment.items() if v2.augment[k] != v} == {"blur_sigma_scale"}


def test_lens_is_equidistant_with_the_published_angles(cam):
    p = cam.profile
    # 96 rows span ~51 deg, a 32-row shift ~17 deg (IMAV'22), 160 columns ~85 deg
    col, row = project(p, p.row_offset, 0.0, math.tan(math.radians(25.5)), 1.0)
    assert row == pytest.approx(96.0, abs=0.3) and col == pytest.approx(80.0)
    col, row = project(p, p.row_offset, math.tan(math.radians(17.0)), 0.0, 1.0)
    assert col - 80.0 == pytest.approx(32.0, abs=0.2)
    assert math.isnan(project(p, p.row_offset, 0.0, 0.0, -1.0)[0])
    # barrel: a corner sample looks further out than a pinhole of the same centre would put it
    lens = cam.lens(p.row_offset)
    corner = math.atan(math.hypot(lens.x[0, 0], lens.y[0, 0]))
    assert corner == pytest.approx(math.hypot(80, 48) / p.focal_px, rel=0.01)
    assert math.hypot(lens.x[0, 0], lens.y[0, 0]) > math.hypot(80, 48) / p.focal_px
    # a pitch shift moves the window, not the optics
    assert project(p, p.row_offset + 10, 0.0, 0.0, 1.0)[1] == pytest.approx(38.0)


def test_exposure_clips_at_both_ends_and_noise_follows_the_sensor(cam):
    p = cam.profile
    img = cam.capture(_flat(1.0), _exposure(p))
    assert img.shape == (96, 160) and img.dtype == np.uint8
    assert abs(img.mean() - 200.0) < 1.0
    # shot + read noise, averaged over the 2x2 binned samples
    e = 200.0 * p.e_per_dn
    expected = math.sqrt(e + p.read_noise_e ** 2) / 2 / p.e_per_dn
    assert img.std() == pytest.approx(expected, rel=0.15)
    assert (cam.capture(_flat(50.0), _exposure(p)) == 255).all()      # lights and windows
    dark = cam.capture(_flat(0.0), _exposure(p))
    assert dark.mean() < 1.0 and (dark == 0).mean() > 0.5


def test_vignette_darkens_the_edges_as_a_gaussian_of_the_radius(cam):
    p = cam.profile
    img = cam.capture(_flat(1.0), _exposure(p, vignette_sigma_px=28.0)).astype(float)
    centre = img[44:52, 76:84].mean()
    edge = img[44:52, :4].mean()              # ~78 px from the optical centre
    assert centre == pytest.approx(200.0, rel=0.03)
    assert edge / centre == pytest.approx(math.exp(-0.5 * (78 / 28) ** 2), abs=0.01)


def _moving_bar(speed_per_s):
    """A bright vertical bar whose pinhole x moves at ``speed_per_s`` (tan units / s)."""
    def render(t, x0, x1, y0, y1, w, h):
        xs = x0 + (np.arange(w) + 0.5) / w * (x1 - x0)
        bar = np.abs(xs - speed_per_s * (t - 0.007)) < 0.02
        return np.tile(bar.astype(float), (h, 1))
    return render


def test_motion_smears_and_the_rolling_shutter_shears(cam):
    p = cam.profile
    ex = _exposure(p, white_dn=120.0)
    still = cam.capture(_moving_bar(0.0), ex, subframes=1).astype(float)
    moving = cam.capture(_moving_bar(3.0), ex, subframes=5).astype(float)

    def width(img):          # the support: a box smeared by a box keeps its half width
        row = img[40:56].mean(axis=0)
        return (row > row.max() / 10).sum()

    def centre(rows):
        prof = rows.mean(axis=0)
        return float((prof * np.arange(160)).sum() / prof.sum())

    assert width(moving) >= width(still) + 2      # 3 tan/s over 10 ms: ~3 px of smear
    # later rows expose later: the bar sits further right at the bottom than at the top
    shear = centre(moving[-12:]) - centre(moving[:12])
    assert shear > 1.0 and abs(centre(still[-12:]) - centre(still[:12])) < 0.2
    assert subframe_count(0.2) == 1 and subframe_count(3.0) == 4 and subframe_count(50) == 5


def test_exposure_draws_stay_in_the_profile_and_repeat_by_seed():
    p = load_profile()
    a = [draw_exposure(np.random.default_rng([7, k]), p) for k in range(200)]
    b = [draw_exposure(np.random.default_rng([7, k]), p) for k in range(200)]
    assert a == b
    lo, hi = p.white_dn
    ex_lo, ex_hi = p.augment["exposure"]
    assert all(lo * ex_lo <= e.white_dn <= hi * ex_hi for e in a)
    assert all(p.vignette_sigma_px[0] <= e.vignette_sigma_px <= p.vignette_sigma_px[1]
               for e in a)
    shifted = [e.row_offset != p.row_offset for e in a]
    assert 0.1 < np.mean(shifted) < 0.5
    assert all(0 <= e.row_offset <= p.crop_px - p.rows for e in a)
    plain = draw_exposure(np.random.default_rng([7, 0]), p, augment=False)
    assert plain.gamma == 1.0 and plain.row_offset == p.row_offset
