"""Pose datasets from files, with one interface: images uint8 (n, 96, 160), poses float32 (n, 4).

Formats (docs/data.md):
- branchguard poses: HDF5 (``.h5``/``.hdf5``) or NumPy (``.npz``) with ``images`` and ``poses``;
  the synthetic generator writes it, and users convert their own data to it;
- PULP-Frontnet pandas pickles (``.pickle``/``.pkl``): columns ``x`` (image), ``y`` (x, y, z,
  phi), ``h``, ``w``, ``c``. Pickles execute code when loaded: open only files you trust.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field

import numpy as np

from branchguard.errors import BranchguardError

IMAGE_SHAPE = (96, 160)


@dataclass
class PoseDataset:
    images: np.ndarray  # uint8 (n, H, W)
    poses: np.ndarray  # float32 (n, 4): x, y, z, phi
    meta: dict = field(default_factory=dict)
    visible: np.ndarray | None = None  # uint8 (n,): 1 where the subject's head is in view

    def __post_init__(self) -> None:
        if self.visible is None:  # files without the array: every frame shows the subject
            self.visible = np.ones(len(self.poses), np.uint8)

    def __len__(self) -> int:
        return len(self.poses)

    def subset(self, indices: np.ndarray) -> PoseDataset:
        return PoseDataset(self.images[indices], self.poses[indices], self.meta,
                           self.visible[indices])


def _validate(images: np.ndarray, poses: np.ndarray, path: str,
              visible: np.ndarray | None = None) -> PoseDataset:
    if images.ndim == 4 and images.shape[-1] == 1:
        images = images[..., 0]
    if images.ndim == 4 and images.shape[1] == 1:
        images = images[:, 0]
    if images.ndim != 3:
        raise BranchguardError(
            f"{path}: images must have shape (n, H, W) or (n, H, W, 1), got {images.shape}")
    if poses.ndim != 2 or poses.shape[1] != 4:
        raise BranchguardError(f"{path}: poses must have shape (n, 4), got {poses.shape}")
    if len(images) != len(poses):
        raise BranchguardError(
            f"{path}: {len(images)} images but {len(poses)} poses; counts must match")
    if images.dtype != np.uint8:
        lo, hi = float(np.min(images, initial=0)), float(np.max(images, initial=0))
        if lo < 0 or hi > 255:
            raise BranchguardError(
                f"{path}: images must be uint8 or values in 0..255, found {lo:g}..{hi:g}")
        images = np.rint(images).astype(np.uint8)
    if not np.all(np.isfinite(poses)):
        raise BranchguardError(f"{path}: poses contain NaN or infinite values")
    if visible is not None:
        visible = np.asarray(visible)
        if visible.shape != (len(poses),):
            raise BranchguardError(f"{path}: visible must have shape ({len(poses)},), got "
                                   f"{visible.shape}")
        if not np.isin(visible, (0, 1)).all():
            raise BranchguardError(f"{path}: visible must hold only 0 and 1")
        visible = visible.astype(np.uint8)
    return PoseDataset(np.ascontiguousarray(images), poses.astype(np.float32), {}, visible)


def _meta(text, path: str) -> dict:
    """The ``meta`` attribute: a JSON object (docs/data.md)."""
    if isinstance(text, bytes):
        text = text.decode("utf-8", "replace")
    try:
        meta = json.loads(text)
    except (TypeError, ValueError):
        raise BranchguardError(f"{path}: the 'meta' attribute is not JSON "
                               f"({str(text)[:40]!r}...)") from None
    if not isinstance(meta, dict):
        raise BranchguardError(f"{path}: the 'meta' attribute must be a JSON object, got "
                               f"{type(meta).__name__}")
    return meta


def _load_h5(path: str) -> PoseDataset:
    import h5py

    try:
        with h5py.File(path, "r") as f:
            for key in ("images", "poses"):
                if key not in f:
                    raise BranchguardError(f"{path}: missing dataset {key!r} "
                                           f"(found: {', '.join(f.keys()) or 'nothing'})")
            ds = _validate(f["images"][()], f["poses"][()], path,
                           f["visible"][()] if "visible" in f else None)
            ds.meta = _meta(f.attrs.get("meta", "{}"), path)
    except OSError as exc:
        raise BranchguardError(f"{path}: not a readable HDF5 file ({exc})") from None
    return ds


def _load_npz(path: str) -> PoseDataset:
    import zipfile

    try:
        with np.load(path, allow_pickle=False) as f:
            for key in ("images", "poses"):
                if key not in f.files:
                    raise BranchguardError(f"{path}: missing array {key!r} "
                                           f"(found: {', '.join(f.files) or 'nothing'})")
            ds = _validate(f["images"], f["poses"], path,
                           f["visible"] if "visible" in f.files else None)
            if "meta" in f.files:
                ds.meta = _meta(str(f["meta"]), path)
    except BranchguardError:
        raise
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as exc:
        raise BranchguardError(f"{path}: not a readable .npz file ({exc})") from None
    return ds


def _load_frontnet_pickle(path: str) -> PoseDataset:
    import pickle

    import pandas as pd

    try:
        df = pd.read_pickle(path)
    except (pickle.UnpicklingError, EOFError, AttributeError, ValueError, ImportError) as exc:
        raise BranchguardError(f"{path}: not a readable pandas pickle ({exc})") from None
    if not isinstance(df, pd.DataFrame):
        raise BranchguardError(f"{path}: expected a pandas DataFrame, got {type(df).__name__}")
    missing = [c for c in ("x", "y", "h", "w", "c") if c not in df.columns]
    if missing:
        raise BranchguardError(f"{path}: PULP-Frontnet pickle lacks column(s) {missing}")
    if len(df) == 0:
        raise BranchguardError(f"{path}: the pickle holds no rows")
    h, w, c = (int(df[k].iloc[0]) for k in ("h", "w", "c"))
    try:
        images = np.stack([np.asarray(v) for v in df["x"]]).reshape(-1, h, w, c)
        poses = np.stack([np.asarray(v, dtype=np.float64).reshape(4) for v in df["y"]])
    except ValueError as exc:
        raise BranchguardError(f"{path}: images or poses do not fit h={h}, w={w}, c={c} "
                               f"and 4 pose values ({exc})") from None
    if c != 1:
        raise BranchguardError(f"{path}: expected grayscale images (c=1), got c={c}")
    ds = _validate(images, poses, path)
    ds.meta = {"format": "pulp-frontnet-pickle"}
    return ds


_LOADERS = {".h5": _load_h5, ".hdf5": _load_h5, ".npz": _load_npz,
            ".pickle": _load_frontnet_pickle, ".pkl": _load_frontnet_pickle}


def load_dataset(path: str, image_shape: tuple[int, int] | None = IMAGE_SHAPE) -> PoseDataset:
    """Load any supported file; ``image_shape`` (None to skip) is checked against the images."""
    if not os.path.exists(path):
        raise BranchguardError(f"{path}: no such file")
    ext = os.path.splitext(path)[1].lower()
    if ext not in _LOADERS:
        raise BranchguardError(f"{path}: unknown dataset format {ext!r}: use one of "
                               f"{', '.join(sorted(_LOADERS))}")
    ds = _LOADERS[ext](path)
    if image_shape is not None and ds.images.shape[1:] != tuple(image_shape):
        raise BranchguardError(f"{path}: images are {ds.images.shape[1]}x{ds.images.shape[2]} "
                               f"(HxW) but the model expects {image_shape[0]}x{image_shape[1]}")
    return ds


def save_dataset(path: str, images: np.ndarray, poses: np.ndarray, meta: dict,
                 visible: np.ndarray | None = None) -> None:
    """Write the branchguard poses format; the bytes depend only on the arrays and ``meta``.
    ``visible`` (0/1 per frame) is written when given; a file without it reads as all 1."""
    extra = {} if visible is None else {"visible": np.asarray(visible, np.uint8)}
    ext = os.path.splitext(path)[1].lower()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = path + ".partial"
    if ext in (".h5", ".hdf5"):
        import h5py

        with h5py.File(tmp, "w", track_order=False) as f:
            f.create_dataset("images", data=images,
                             chunks=(min(64, len(images)), *images.shape[1:]),
                             compression="gzip", compression_opts=4, track_times=False)
            f.create_dataset("poses", data=poses.astype(np.float32), track_times=False)
            for key, value in extra.items():
                f.create_dataset(key, data=value, track_times=False)
            f.attrs["meta"] = json.dumps(meta, sort_keys=True)
    elif ext == ".npz":
        with open(tmp, "wb") as fh:
            np.savez_compressed(fh, images=images, poses=poses.astype(np.float32),
                                meta=json.dumps(meta, sort_keys=True), **extra)
    else:
        raise BranchguardError(f"{path}: write .h5 or .npz, not {ext!r}")
    os.replace(tmp, path)  # never leave a half-written file under the real name
