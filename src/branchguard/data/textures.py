"""Procedural grey patterns for surfaces and clothes, and the PNG files pybullet loads them
from (docs/data.md, synth-4).

Real rooms and clothes are not flat grey. Each bank holds N_TEXTURES procedural grey
patterns; the training generator draws from "train" and flights from "flight", a bank no
training frame shows (the paper's test rooms and subjects were never seen in training
either)."""

from __future__ import annotations

import math
import struct
import zlib

import numpy as np

TEXTURE_BANKS = {"train": 0x7E47, "flight": 0xF7E4}
N_TEXTURES = 32
TEXTURE_SIZE = 128
TEXTURE_FAMILIES = ("tiles", "planks", "blotches", "speckle", "stripes")


def texture_image(rng: np.random.Generator, family: str, size: int = TEXTURE_SIZE) -> np.ndarray:
    """One procedural grey pattern (uint8, size x size) in [low, 255]: it multiplies the
    surface's shade, so the shade still sets the brightness and the pattern adds edges.
    tiles: a checkerboard with grout; planks: boards of random length; blotches: smooth
    low-frequency noise (carpet, stains); speckle: fine noise (concrete, fabric); stripes:
    bands at a random angle (clothes, blinds)."""
    yy, xx = np.mgrid[0:size, 0:size].astype(np.float64)
    if family == "tiles":
        period = int(rng.integers(8, 33))
        img = ((xx // period + yy // period) % 2) * rng.uniform(0.3, 1.0)
        grout = (xx % period < 1) | (yy % period < 1)
        img = np.where(grout, 0.0, 0.2 + 0.8 * img)
    elif family == "planks":
        width = int(rng.integers(6, 20))
        row = (yy // width).astype(int)
        length = int(rng.integers(24, 96))
        offsets = rng.integers(0, length, size=size // width + 2)
        shade = rng.uniform(0.3, 1.0, size=size // width + 2)
        joint = ((xx + offsets[row]) % length < 1.5) | (yy % width < 1)
        img = np.where(joint, 0.0, shade[row])
    elif family == "blotches":
        cells = int(rng.integers(4, 17))
        coarse = rng.uniform(0.0, 1.0, (cells + 1, cells + 1))
        u, v = xx / size * cells, yy / size * cells
        i, j = u.astype(int), v.astype(int)
        fu, fv = u - i, v - j
        img = ((1 - fv) * ((1 - fu) * coarse[j, i] + fu * coarse[j, i + 1])
               + fv * ((1 - fu) * coarse[j + 1, i] + fu * coarse[j + 1, i + 1]))
    elif family == "speckle":
        img = rng.uniform(0.0, 1.0, (size, size))
        img = 0.5 * img + 0.125 * (np.roll(img, 1, 0) + np.roll(img, -1, 0)
                                   + np.roll(img, 1, 1) + np.roll(img, -1, 1))
    elif family == "stripes":
        period = float(rng.uniform(5.0, 24.0))
        angle = float(rng.uniform(0.0, math.pi))
        phase = (xx * math.cos(angle) + yy * math.sin(angle)) / period
        img = (phase % 1.0 < rng.uniform(0.3, 0.7)).astype(np.float64)
    else:
        raise ValueError(f"unknown texture family {family!r}")
    low = float(rng.uniform(0.25, 0.7))               # the pattern's contrast
    span = float(img.max() - img.min()) or 1.0
    img = low + (1.0 - low) * (img - img.min()) / span
    return np.rint(255.0 * img).astype(np.uint8)


def texture_bank(bank: str, contrast: float = 1.0) -> list[np.ndarray]:
    """The N_TEXTURES patterns of a bank: family k % 5, drawn from [bank seed, k]. With
    ``contrast`` c < 1 each pattern is pulled towards white, 255 - c (255 - p): the same
    pattern, fainter (c = 0 would be a flat surface; the pattern multiplies its shade)."""
    if bank not in TEXTURE_BANKS:
        raise ValueError(f"unknown texture bank {bank!r}; one of {', '.join(TEXTURE_BANKS)}")
    if not 0.0 < contrast <= 1.0:
        raise ValueError(f"texture contrast must be in (0, 1], got {contrast}")
    imgs = [texture_image(np.random.default_rng([TEXTURE_BANKS[bank], k]),
                          TEXTURE_FAMILIES[k % len(TEXTURE_FAMILIES)])
            for k in range(N_TEXTURES)]
    if contrast == 1.0:
        return imgs
    return [np.rint(255.0 - contrast * (255.0 - img.astype(np.float64))).astype(np.uint8)
            for img in imgs]


def write_png(path: str, gray: np.ndarray) -> None:
    """An 8-bit greyscale PNG (the format pybullet's loadTexture reads)."""
    h, w = gray.shape
    raw = b"".join(b"\x00" + np.ascontiguousarray(gray[i], np.uint8).tobytes() for i in range(h))

    def chunk(kind: bytes, data: bytes) -> bytes:
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
