"""Real frames from files (raw, PGM, PNG) and their labels (CSV, JSON)."""

import json

import numpy as np
import pytest

from branchguard.data.frames import load_labelled_frames, read_frame
from branchguard.errors import BranchguardError


def _frames(n=3):
    return np.random.default_rng(0).integers(0, 256, (n, 96, 160), dtype=np.uint8)


def _write_all(folder, imgs):
    from PIL import Image

    (folder / "a.u8").write_bytes(imgs[0].tobytes())
    (folder / "b.pgm").write_bytes(b"P5\n# a comment\n160 96\n255\n" + imgs[1].tobytes())
    Image.fromarray(imgs[2], mode="L").save(folder / "c.png")


def test_each_format_reads_the_same_pixels(tmp_path):
    imgs = _frames()
    _write_all(tmp_path, imgs)
    for name, img in zip(("a.u8", "b.pgm", "c.png"), imgs, strict=True):
        assert np.array_equal(read_frame(str(tmp_path / name)), img)
    (tmp_path / "short.u8").write_bytes(b"\0" * 100)
    with pytest.raises(BranchguardError, match="100 bytes"):
        read_frame(str(tmp_path / "short.u8"))
    (tmp_path / "big.pgm").write_bytes(b"P5 160 100 255\n" + bytes(16000))
    with pytest.raises(BranchguardError, match="160x100 image"):
        read_frame(str(tmp_path / "big.pgm"))


def test_labels_from_csv_and_json_match_frames_by_name(tmp_path):
    imgs = _frames()
    _write_all(tmp_path, imgs)
    csv = tmp_path / "labels.csv"
    csv.write_text("file,x,y,z\nc.png,2.5,0.1,-0.2\na,1.5,-0.3,0.0\nb.pgm,3.0,0.0,0.1\n")
    ds = load_labelled_frames(str(tmp_path), str(csv))
    assert np.array_equal(ds.images[0], imgs[2]) and np.array_equal(ds.images[1], imgs[0])
    assert ds.poses[0, :3].tolist() == pytest.approx([2.5, 0.1, -0.2])
    assert np.isnan(ds.poses[:, 3]).all() and ds.visible.tolist() == [1, 1, 1]
    js = tmp_path / "labels.json"
    js.write_text(json.dumps({"a.u8": {"x": 1, "y": 0, "z": 0, "phi": 0.5, "visible": 0}}))
    ds = load_labelled_frames(str(tmp_path), str(js))
    assert ds.poses[0].tolist() == pytest.approx([1, 0, 0, 0.5]) and ds.visible[0] == 0
    raw = tmp_path / "all.raw"
    raw.write_bytes(imgs.tobytes())
    ordered = tmp_path / "ordered.csv"
    ordered.write_text("x,y,z\n1,0,0\n2,0,0\n3,0,0\n")
    assert np.array_equal(load_labelled_frames(str(raw), str(ordered)).images, imgs)


@pytest.mark.parametrize("labels, message", [
    ("file,x,y\na.u8,1,2\n", "no column z"),
    ("file,x,y,z\nnope.u8,1,2,3\n", "no frame 'nope.u8'"),
    ("file,x,y,z\na.u8,1,two,3\n", "y = 'two' is not a number"),
    ("file,x,y,z\na.u8,1,,3\n", "lacks x, y or z"),
    ("file,x,y,z\n", "no rows"),
])
def test_bad_labels_name_the_problem(tmp_path, labels, message):
    _write_all(tmp_path, _frames())
    (tmp_path / "l.csv").write_text(labels)
    with pytest.raises(BranchguardError, match=message):
        load_labelled_frames(str(tmp_path), str(tmp_path / "l.csv"))
