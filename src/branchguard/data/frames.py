"""Real camera frames from files: 160x96 8-bit frames as raw bytes (.u8/.raw), binary PGM
or greyscale PNG, and their labels from CSV or JSON, for `branchguard evaluate --images`."""

from __future__ import annotations

import csv
import json
import math
import os

import numpy as np

from branchguard.errors import BranchguardError

HEIGHT, WIDTH = 96, 160
FRAME_BYTES = HEIGHT * WIDTH
RAW = (".u8", ".raw")
IMAGE_EXTS = (*RAW, ".pgm", ".png")


def _pgm(path: str, data: bytes) -> np.ndarray:
    fields, pos = [], 2
    if not data.startswith(b"P5"):
        raise BranchguardError(f"{path}: not a binary PGM (P5)")
    while len(fields) < 3:
        while pos < len(data) and data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        end = pos
        while end < len(data) and not data[end:end + 1].isspace():
            end += 1
        fields.append(int(data[pos:end]))
        pos = end
    w, h, maxval = fields
    if maxval > 255:
        raise BranchguardError(f"{path}: 16-bit PGM; 8-bit frames only")
    pixels = data[pos + 1:pos + 1 + w * h]
    if len(pixels) != w * h:
        raise BranchguardError(f"{path}: PGM holds {len(pixels)} of {w * h} pixel bytes")
    return np.frombuffer(pixels, np.uint8).reshape(h, w)


def read_frame(path: str) -> np.ndarray:
    """One frame, uint8 (96, 160); any other size is an error naming the file."""
    ext = os.path.splitext(path)[1].lower()
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as exc:
        raise BranchguardError(f"{path}: {exc.strerror}") from None
    if ext in RAW:
        if len(data) != FRAME_BYTES:
            raise BranchguardError(f"{path}: {len(data)} bytes, a raw 160x96 frame has "
                                   f"{FRAME_BYTES}")
        img = np.frombuffer(data, np.uint8).reshape(HEIGHT, WIDTH)
    elif ext == ".pgm":
        img = _pgm(path, data)
    elif ext == ".png":
        from PIL import Image

        with Image.open(path) as im:
            if im.mode not in ("L", "P", "I;16"):
                im = im.convert("L")
            img = np.asarray(im.convert("L"), np.uint8)
    else:
        raise BranchguardError(f"{path}: not a frame file ({', '.join(IMAGE_EXTS)})")
    if img.shape != (HEIGHT, WIDTH):
        raise BranchguardError(f"{path}: a {img.shape[1]}x{img.shape[0]} image, "
                               f"expected {WIDTH}x{HEIGHT}")
    return np.array(img)


def _label_rows(path: str) -> list[dict]:
    try:
        if path.endswith(".json"):
            with open(path) as f:
                doc = json.load(f)
            if isinstance(doc, dict):
                doc = [dict(v, file=k) for k, v in doc.items()]
            if not isinstance(doc, list) or not all(isinstance(r, dict) for r in doc):
                raise BranchguardError(f"--labels {path}: JSON must be a list of objects or "
                                       "an object of file -> {x, y, z[, phi]}")
            return doc
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError as exc:
        raise BranchguardError(f"--labels {path}: {exc.strerror}") from None
    except json.JSONDecodeError as exc:
        raise BranchguardError(f"--labels {path}: not JSON ({exc.msg}, line {exc.lineno})") \
            from None


def _number(row: dict, key: str, path: str, k: int) -> float:
    v = row.get(key)
    if v is None or v == "":
        return math.nan
    try:
        return float(v)
    except (TypeError, ValueError):
        raise BranchguardError(f"--labels {path}: row {k + 1}: {key} = {v!r} is not a number") \
            from None


def load_labelled_frames(images: str, labels: str):
    """A PoseDataset of real frames: ``images`` a folder of frame files (matched to the
    labels' ``file`` column by name or stem) or one raw file of N frames (labels in order);
    ``labels`` a CSV with a header or a JSON file with x, y, z and optionally phi and
    visible (default 1). phi missing everywhere is NaN, and left out of the metrics."""
    from branchguard.data.loaders import PoseDataset

    rows = _label_rows(labels)
    if not rows:
        raise BranchguardError(f"--labels {labels}: no rows")
    missing = [k for k in ("x", "y", "z") if k not in rows[0]]
    if missing:
        raise BranchguardError(f"--labels {labels}: no column {', '.join(missing)} "
                               f"(columns: {', '.join(rows[0])})")
    if os.path.isdir(images):
        names = {n: n for n in os.listdir(images)
                 if os.path.splitext(n)[1].lower() in IMAGE_EXTS}
        names.update({os.path.splitext(n)[0]: n for n in list(names)})
        frames = []
        for k, row in enumerate(rows):
            key = str(row.get("file") or row.get("image") or "")
            if not key:
                raise BranchguardError(f"--labels {labels}: row {k + 1} names no file "
                                       "(a 'file' column)")
            name = names.get(key) or names.get(os.path.splitext(os.path.basename(key))[0])
            if name is None:
                raise BranchguardError(f"--images {images}: no frame {key!r} (row {k + 1})")
            frames.append(read_frame(os.path.join(images, name)))
        imgs = np.stack(frames)
    elif os.path.isfile(images) and images.lower().endswith(RAW):
        size = os.path.getsize(images)
        if size % FRAME_BYTES or size // FRAME_BYTES != len(rows):
            raise BranchguardError(f"--images {images}: {size} bytes is not {len(rows)} raw "
                                   f"160x96 frames (one per label row)")
        imgs = np.fromfile(images, np.uint8).reshape(-1, HEIGHT, WIDTH)
    else:
        raise BranchguardError(f"--images {images}: not a folder of frames or a raw .u8 file")
    poses = np.array([[_number(r, key, labels, k) for key in ("x", "y", "z", "phi")]
                      for k, r in enumerate(rows)], np.float32)
    if np.isnan(poses[:, :3]).any():
        k = int(np.argwhere(np.isnan(poses[:, :3]))[0, 0])
        raise BranchguardError(f"--labels {labels}: row {k + 1} lacks x, y or z")
    vis = np.array([_number(r, "visible", labels, k) for k, r in enumerate(rows)])
    vis = np.where(np.isnan(vis), 1.0, vis).astype(np.uint8)
    return PoseDataset(imgs, poses, {"source": images, "labels": labels}, vis)
