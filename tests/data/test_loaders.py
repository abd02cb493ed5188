"""Loaders: the branchguard format, PULP-Frontnet pickles, and clear errors on bad files."""

import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from branchguard.data.loaders import load_dataset, save_dataset
from branchguard.errors import BranchguardError


def sample(n=5, seed=0):
    rng = np.random.default_rng(seed)
    return (rng.integers(0, 256, (n, 96, 160), dtype=np.uint8),
            rng.normal(size=(n, 4)).astype(np.float32))


@pytest.mark.parametrize("ext", [".h5", ".npz"])
def test_roundtrip_and_same_bytes(tmp_path, ext):
    images, poses = sample()
    a, b = tmp_path / f"a{ext}", tmp_path / f"b{ext}"
    save_dataset(str(a), images, poses, {"seed": 1})
    save_dataset(str(b), images, poses, {"seed": 1})
    ds = load_dataset(str(a))
    assert np.array_equal(ds.images, images) and np.array_equal(ds.poses, poses)
    assert ds.meta == {"seed": 1}
    assert a.read_bytes() == b.read_bytes()


@pytest.mark.parametrize("ext", [".h5", ".npz"])
def test_visibility_roundtrips_and_old_files_read_as_all_visible(tmp_path, ext):
    images, poses = sample(4)
    save_dataset(str(tmp_path / f"v{ext}"), images, poses, {}, np.array([1, 0, 1, 0]))
    ds = load_dataset(str(tmp_path / f"v{ext}"))
    assert ds.visible.tolist() == [1, 0, 1, 0] and ds.subset(np.array([1, 2])).visible.tolist() \
        == [0, 1]
    save_dataset(str(tmp_path / f"old{ext}"), images, poses, {})
    assert load_dataset(str(tmp_path / f"old{ext}")).visible.tolist() == [1, 1, 1, 1]
    save_dataset(str(tmp_path / f"bad{ext}"), images, poses, {}, np.array([1, 2, 1, 0]))
    with pytest.raises(BranchguardError, match="visible must hold only 0 and 1"):
        load_dataset(str(tmp_path / f"bad{ext}"))
    save_dataset(str(tmp_path / f"short{ext}"), images, poses, {}, np.array([1, 0]))
    with pytest.raises(BranchguardError, match=r"visible must have shape \(4,\)"):
        load_dataset(str(tmp_path / f"short{ext}"))


def test_frontnet_pickle(tmp_path):
    images, poses = sample(3)
    df = pd.DataFrame({"x": [im.reshape(96, 160, 1) for im in images],
                       "y": [p for p in poses], "h": 96, "w": 160, "c": 1})
    path = tmp_path / "160x96StrangersTestset.pickle"
    df.to_pickle(path)
    ds = load_dataset(str(path))
    assert np.array_equal(ds.images, images)
    assert np.allclose(ds.poses, poses)


def test_pickle_missing_column(tmp_path):
    path = tmp_path / "bad.pickle"
    pd.DataFrame({"x": [np.zeros((96, 160, 1))], "h": 96, "w": 160, "c": 1}).to_pickle(path)
    with pytest.raises(BranchguardError, match=r"lacks column\(s\) \['y'\]"):
        load_dataset(str(path))


def test_missing_key(tmp_path):
    path = tmp_path / "x.npz"
    np.savez(path, images=np.zeros((2, 96, 160), np.uint8))
    with pytest.raises(BranchguardError, match="missing array 'poses'"):
        load_dataset(str(path))


def test_wrong_shapes(tmp_path):
    path = tmp_path / "x.npz"
    np.savez(path, images=np.zeros((2, 96, 160), np.uint8), poses=np.zeros((2, 3), np.float32))
    with pytest.raises(BranchguardError, match=r"poses must have shape \(n, 4\)"):
        load_dataset(str(path))
    np.savez(path, images=np.zeros((2, 48, 80), np.uint8), poses=np.zeros((2, 4), np.float32))
    with pytest.raises(BranchguardError, match="model expects 96x160"):
        load_dataset(str(path))
    np.savez(path, images=np.zeros((3, 96, 160), np.uint8), poses=np.zeros((2, 4), np.float32))
    with pytest.raises(BranchguardError, match="3 images but 2 poses"):
        load_dataset(str(path))


@pytest.mark.parametrize("ext", [".h5", ".npz", ".pickle"])
def test_truncated_files(tmp_path, ext):
    images, poses = sample(20)
    path = tmp_path / f"x{ext}"
    if ext == ".pickle":
        pd.DataFrame({"x": list(images), "y": list(poses), "h": 96, "w": 160, "c": 1}).to_pickle(
            path)
    else:
        save_dataset(str(path), images, poses, {})
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(BranchguardError, match="not a readable"):
        load_dataset(str(path))


def test_unknown_format_and_missing_file(tmp_path):
    with pytest.raises(BranchguardError, match="no such file"):
        load_dataset(str(tmp_path / "nope.h5"))
    p = tmp_path / "x.csv"
    p.write_text("1,2")
    with pytest.raises(BranchguardError, match="unknown dataset format '.csv'"):
        load_dataset(str(p))


def test_cli_rejects_bad_file_without_traceback(tmp_path):
    p = tmp_path / "broken.h5"
    p.write_bytes(b"not hdf5 at all")
    r = subprocess.run([sys.executable, "-m", "branchguard", "dataset", "info", str(p)],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "not a readable HDF5 file" in r.stderr
    assert "Traceback" not in r.stderr
