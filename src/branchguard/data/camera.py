"""The AI-deck camera as a model: an equidistant lens, vignetting, optical and motion blur,
a rolling shutter, fixed exposure and gain, shot and read noise, 2x2 binning, 8-bit output.

Every number comes from a profile file (profiles/aideck-hm01b0.toml) that names its source.
A world renders pinhole radiance; this module resamples it through the lens at the sensor's
resolution, integrates it over each row's exposure and reads it out as the drone sees it.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

PROFILE_DIR = os.path.join(os.path.dirname(__file__), "profiles")
# version 2 (synth-7): the lens blur refitted, the default; version 1 stays synth-5's and
# synth-6's (docs/camera.md)
PROFILE_V1, PROFILE_V2 = "aideck-hm01b0", "aideck-hm01b0-v2"
DEFAULT_PROFILE = PROFILE_V2
# Sub-frame renders over one exposure: enough that the image moves about a pixel between
# two of them, at most this many (docs/data.md, the camera).
MAX_SUBFRAMES = 5


@dataclass(frozen=True)
class CameraProfile:
    """The camera's fixed facts (the profile file) in the units the model uses."""

    name: str
    sensor_px: int
    bits: int
    full_well_e: float
    read_noise_e: float
    row_time_s: float
    binning: int
    crop_px: int
    rows: int
    row_offset: int
    exposure_s: float
    analog_gain: float
    focal_px: float
    blur_sigma_px: float
    vignette_sigma_px: tuple[float, float]
    white_dn: tuple[float, float]
    light_panel: tuple[float, float]
    window: tuple[float, float]
    augment: dict = field(default_factory=dict)
    sources: dict = field(default_factory=dict)

    @property
    def width(self) -> int:
        return self.crop_px

    @property
    def e_per_dn(self) -> float:
        """Electrons per output step: full well spans the 8-bit range at 1x gain."""
        return self.full_well_e / (2 ** self.bits - 1) / self.analog_gain


def load_profile(name_or_path: str = DEFAULT_PROFILE) -> CameraProfile:
    """A profile by name (profiles/NAME.toml) or by path."""
    path = name_or_path if name_or_path.endswith(".toml") else os.path.join(
        PROFILE_DIR, f"{name_or_path}.toml")
    with open(path, "rb") as f:
        doc = tomllib.load(f)
    s, c, lens, scene = doc["sensor"], doc["capture"], doc["lens"], doc["scene"]
    if lens["projection"] != "equidistant":
        raise ValueError(f"{path}: lens projection {lens['projection']!r}: only 'equidistant'")
    full_well = 10.0 ** (s["snr_max_db"] / 10.0)          # SNR = sqrt(full well)
    return CameraProfile(
        name=os.path.splitext(os.path.basename(path))[0], sensor_px=int(s["active_px"]),
        bits=int(s["bits"]), full_well_e=full_well,
        read_noise_e=full_well / 10.0 ** (s["dynamic_range_db"] / 20.0),
        row_time_s=s["row_time_us"] * 1e-6, binning=int(c["binning"]),
        crop_px=int(c["crop_px"]), rows=int(c["rows"]), row_offset=int(c["row_offset"]),
        exposure_s=c["exposure_ms"] * 1e-3, analog_gain=float(c["analog_gain"]),
        focal_px=float(lens["focal_px"]), blur_sigma_px=float(lens["blur_sigma_px"]),
        vignette_sigma_px=tuple(lens["vignette_sigma_px"]), white_dn=tuple(scene["white_dn"]),
        light_panel=tuple(scene["light_panel"]), window=tuple(scene["window"]),
        augment=dict(doc.get("augment", {})), sources=dict(doc.get("source", {})))


@dataclass(frozen=True)
class Exposure:
    """What varies from frame to frame: the room's light (white_dn), the unit's vignette
    and focus, the crop row, and (training only) the augmentations on top."""

    white_dn: float
    vignette_sigma_px: float
    blur_sigma_px: float
    row_offset: int
    gamma: float = 1.0
    noise_scale: float = 1.0
    noise_seed: int = 0

    @staticmethod
    def nominal(profile: CameraProfile, white_dn: float | None = None,
                noise_seed: int = 0) -> Exposure:
        """The profile's centre values (a flight's camera unless it draws its own)."""
        lo, hi = profile.white_dn
        return Exposure(white_dn if white_dn is not None else math.sqrt(lo * hi),
                        float(np.mean(profile.vignette_sigma_px)), profile.blur_sigma_px,
                        profile.row_offset, noise_seed=noise_seed)


def draw_exposure(rng: np.random.Generator, profile: CameraProfile,
                  augment: bool = True) -> Exposure:
    """A frame's camera state: the room's light log-uniform in the profile's span, a
    vignette inside the measured span; with ``augment`` the training augmentations too.
    A fixed number of draws whatever ``augment`` says, so the rest of a stream keeps."""
    lo, hi = profile.white_dn
    white = math.exp(rng.uniform(math.log(lo), math.log(hi)))
    vig = float(rng.uniform(*profile.vignette_sigma_px))
    a = profile.augment
    exposure = float(rng.uniform(*a.get("exposure", (1.0, 1.0))))
    gamma = float(rng.uniform(*a.get("gamma", (1.0, 1.0))))
    noise = float(rng.uniform(*a.get("noise_scale", (1.0, 1.0))))
    blur = float(rng.uniform(*a.get("blur_sigma_scale", (1.0, 1.0))))
    shift_on = rng.random() < a.get("pitch_shift_probability", 0.0)
    lo_s, hi_s = a.get("pitch_shift_rows", (0, 0))
    shift = int(rng.integers(lo_s, hi_s + 1))
    seed = int(rng.integers(2**31))
    if not augment:
        return Exposure(white, vig, profile.blur_sigma_px, profile.row_offset, noise_seed=seed)
    offset = profile.row_offset + (shift if shift_on else 0)
    offset = int(np.clip(offset, 0, profile.crop_px - profile.rows))
    return Exposure(white * exposure, vig, profile.blur_sigma_px * blur, offset, gamma, noise,
                    seed)


class Lens:
    """Where each sensor sample looks: unit rays in the camera frame (forward, right, down)
    for every sample of the kept rows, at the sensor's resolution (``binning`` samples per
    output pixel and axis)."""

    def __init__(self, profile: CameraProfile, row_offset: int):
        self.profile, self.row_offset = profile, row_offset
        b, f = profile.binning, profile.focal_px
        centre = profile.crop_px / 2.0                  # the optical centre of the crop
        cols = (np.arange(profile.crop_px * b) + 0.5) / b - centre
        rows = (np.arange(profile.rows * b) + 0.5) / b + row_offset - centre
        du, dv = np.meshgrid(cols, rows)
        rho = np.hypot(du, dv)
        theta = rho / f
        with np.errstate(invalid="ignore", divide="ignore"):
            k = np.where(rho > 0, np.tan(theta) / rho, 1.0 / f)
        self.x, self.y = du * k, dv * k                 # pinhole coordinates (tan of angle)
        self.radius_px = rho                            # from the optical centre, output px

    def frustum(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max) of the pinhole window every sample needs."""
        return (float(self.x.min()), float(self.x.max()), float(self.y.min()),
                float(self.y.max()))


def project(profile: CameraProfile, row_offset: int, right: float, down: float,
            forward: float) -> tuple[float, float]:
    """(column, row) in the output image of a direction in the camera frame (pixel c spans
    [c, c + 1)); NaN behind the camera."""
    if forward <= 0.0 and right == 0.0 and down == 0.0:
        return math.nan, math.nan
    lateral = math.hypot(right, down)
    theta = math.atan2(lateral, forward)
    if theta >= math.pi / 2:
        return math.nan, math.nan
    rho = profile.focal_px * theta
    centre = profile.crop_px / 2.0
    if lateral == 0.0:
        return centre, centre - row_offset
    return centre + rho * right / lateral, centre + rho * down / lateral - row_offset


def _hat_weights(times: np.ndarray, start: np.ndarray, length: float) -> np.ndarray:
    """(rows, K) weights of K sub-frames at ``times`` for exposure windows [start, start +
    length): the window's integral of the piecewise-linear interpolation between sub-frames."""
    k = len(times)
    if k == 1:
        return np.ones((len(start), 1))
    samples = start[:, None] + (np.arange(16) + 0.5)[None, :] / 16 * length   # (rows, 16)
    pos = np.interp(samples, times, np.arange(k))
    lo = np.clip(np.floor(pos).astype(int), 0, k - 2)
    frac = pos - lo
    w = np.zeros((len(start), k))
    for j in range(16):
        np.add.at(w, (np.arange(len(start)), lo[:, j]), 1.0 - frac[:, j])
        np.add.at(w, (np.arange(len(start)), lo[:, j] + 1), frac[:, j])
    return w / w.sum(axis=1, keepdims=True)


def subframe_count(image_motion_px: float) -> int:
    """Sub-frames for a frame whose content moves ``image_motion_px`` output pixels over
    the readout (exposure plus rolling shutter): about one pixel apart."""
    return int(np.clip(math.ceil(image_motion_px) + 1, 1, MAX_SUBFRAMES)) if \
        image_motion_px > 0.5 else 1


class AIDeckCamera:
    """Captures one 160x96 uint8 frame from a radiance renderer.

    ``render(t, x_min, x_max, y_min, y_max, width, height)`` must return the scene's
    radiance, float (height, width) in units of "a fully lit white surface", through a
    pinhole looking along the camera at time ``t`` seconds after the first row starts its
    exposure, over that window of pinhole coordinates (x right, y down, row 0 at y_min).
    """

    def __init__(self, profile: CameraProfile | None = None):
        self.profile = profile or load_profile()
        self._lenses: dict[int, Lens] = {}

    def lens(self, row_offset: int) -> Lens:
        if row_offset not in self._lenses:
            self._lenses[row_offset] = Lens(self.profile, row_offset)
        return self._lenses[row_offset]

    def readout_span_s(self) -> float:
        """From the first row's exposure start to the last row's exposure end."""
        p = self.profile
        return p.exposure_s + (p.rows - 1) * p.row_time_s

    def capture(self, render: Callable[..., np.ndarray], exposure: Exposure,
                subframes: int = 1) -> np.ndarray:
        """One frame: ``subframes`` renders spread over the readout, each row integrating
        the ones inside its own exposure window (motion blur and rolling shutter)."""
        from scipy import ndimage

        p, lens = self.profile, self.lens(exposure.row_offset)
        x0, x1, y0, y1 = lens.frustum()
        density = p.focal_px * p.binning               # pinhole samples per unit at the centre
        w = int(math.ceil((x1 - x0) * density)) + 2
        h = int(math.ceil((y1 - y0) * density)) + 2
        # the window grows by one sample each side so every ray samples inside it
        sx, sy = (x1 - x0) / (w - 2), (y1 - y0) / (h - 2)
        x0, x1, y0, y1 = x0 - sx, x1 + sx, y0 - sy, y1 + sy
        coords = np.stack([(lens.y - y0) / (y1 - y0) * h - 0.5,
                           (lens.x - x0) / (x1 - x0) * w - 0.5])
        span = self.readout_span_s()
        times = np.linspace(0.0, span, subframes) if subframes > 1 else np.array([span / 2])
        starts = np.arange(p.rows) * p.row_time_s
        weights = _hat_weights(times, starts, p.exposure_s)          # (rows, K)
        b = p.binning
        radiance = np.zeros((p.rows * b, p.crop_px * b))
        for k, t in enumerate(times):
            pinhole = np.asarray(render(float(t), x0, x1, y0, y1, w, h), np.float64)
            sampled = ndimage.map_coordinates(pinhole, coords, order=1, mode="nearest")
            radiance += np.repeat(weights[:, k], b)[:, None] * sampled
        return self.read_out(radiance, lens, exposure)

    def read_out(self, radiance: np.ndarray, lens: Lens, exposure: Exposure) -> np.ndarray:
        """Lens blur and vignette, electrons with shot and read noise, 2x2 binning, gain,
        8-bit clipping (sensor-resolution radiance in, uint8 (rows, 160) out)."""
        from scipy import ndimage

        p, b = self.profile, self.profile.binning
        if exposure.blur_sigma_px > 0:
            radiance = ndimage.gaussian_filter(radiance, exposure.blur_sigma_px * b,
                                               mode="nearest")
        vignette = np.exp(-0.5 * (lens.radius_px / exposure.vignette_sigma_px) ** 2)
        electrons = np.maximum(radiance * vignette, 0.0) * exposure.white_dn * p.e_per_dn
        rng = np.random.default_rng(exposure.noise_seed)
        sd = np.sqrt(electrons + p.read_noise_e ** 2) * exposure.noise_scale
        electrons = electrons + sd * rng.standard_normal(electrons.shape)
        binned = electrons.reshape(p.rows, b, p.crop_px, b).mean(axis=(1, 3))
        dn = binned / p.e_per_dn
        if exposure.gamma != 1.0:                      # an augmentation, not the sensor
            top = 2 ** p.bits - 1
            dn = top * np.clip(dn / top, 0.0, 1.0) ** exposure.gamma
        return np.clip(np.rint(dn), 0, 2 ** p.bits - 1).astype(np.uint8)
