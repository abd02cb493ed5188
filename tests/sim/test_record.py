"""`fly --record`: an MCAP that the mcap reader opens, with Foxglove's schemas and one message
per frame / row as flight.json says; and the flight's H.264 MP4."""

import json
import subprocess
import sys

import pytest

pytest.importorskip("foxglove")
pytest.importorskip("pybullet")
imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")

from mcap.reader import make_reader  # noqa: E402

from branchguard.sim.record import log_messages  # noqa: E402


def _fly(tmp_path, *extra):
    return subprocess.run([sys.executable, "-m", "branchguard", "fly", "--predictor", "mocap",
                           "--duration", "3", "--out", str(tmp_path / "run"), *extra],
                          capture_output=True, text=True, timeout=600)


def test_fly_record_writes_an_mcap_matching_flight_json_and_an_h264_mp4(tmp_path):
    rec = tmp_path / "f.mcap"
    out = _fly(tmp_path, "--record", str(rec))
    assert out.returncode == 0, out.stderr[-2000:]
    flight = json.loads((tmp_path / "run" / "flight.json").read_text())
    frames, rows = flight["frames"], flight["rows"]
    with open(rec, "rb") as f:
        summary = make_reader(f).get_summary()
        counts = {c.topic: summary.statistics.channel_message_counts.get(cid, 0)
                  for cid, c in summary.channels.items()}
        schemas = {c.topic: summary.schemas[c.schema_id].name
                   for c in summary.channels.values()}
        f.seek(0)
        times = [m.log_time for _, _, m in make_reader(f).iter_messages(topics=["/camera"])]
    assert counts == {
        "/camera": len(frames),
        "/pose/truth": sum(fr["truth"] is not None for fr in frames),
        "/pose/predicted": sum(fr["pose"] is not None for fr in frames),
        "/trust": len(frames),
        "/log": len(log_messages(frames)),
        "/tf/drone": len(rows),
        "/tf/subject": len(rows),
        "/setpoint": len(rows),
        "/scene": 1,
    }
    assert schemas["/camera"] == "foxglove.RawImage"
    assert schemas["/tf/drone"] == "foxglove.FrameTransform"
    assert schemas["/pose/predicted"] == "foxglove.PoseInFrame"
    assert schemas["/log"] == "foxglove.Log" and schemas["/scene"] == "foxglove.SceneUpdate"
    assert schemas["/trust"] == "branchguard.Trust"
    # simulated time: the camera's messages at the frames' capture times
    assert times == [round(fr["t_capture"] * 1e9) for fr in frames]
    s = json.loads((tmp_path / "run" / "summary.json").read_text())
    meta = next(imageio_ffmpeg.read_frames(s["mp4"]["path"]))
    assert meta["codec"] == "h264"
    n, _ = imageio_ffmpeg.count_frames_and_secs(s["mp4"]["path"])
    assert n == s["mp4"]["frames"] > 0
    assert abs(meta["fps"] - s["mp4"]["fps"]) < 0.05


@pytest.mark.parametrize("where, why", [("nodir/f.mcap", "no folder"),
                                        ("f.txt", "must end in .mcap")])
def test_fly_record_on_a_bad_path_is_one_line_before_the_flight(tmp_path, where, why):
    out = _fly(tmp_path, "--record", str(tmp_path / where))
    assert out.returncode == 2 and why in out.stderr
    assert out.stderr.strip().count("\n") == 0
    assert not (tmp_path / "run").exists()  # nothing flown


def test_edge_run_record_has_one_camera_and_trust_message_per_frame(tmp_path, tiny_model_file,
                                                                    start_fog):
    model = tiny_model_file()
    fog = start_fog(model, "--backend", "native")
    rec, report = tmp_path / "run.mcap", tmp_path / "run.json"
    out = subprocess.run([sys.executable, "-m", "branchguard", "edge", "run", "--model",
                          str(model), "--fog", f"127.0.0.1:{fog.port}", "--frames", "12",
                          "--backend", "native", "--deadline-ms", "2000", "--record", str(rec),
                          "--json", str(report)], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    frames = json.loads(report.read_text())["frames"]
    with open(rec, "rb") as f:
        summary = make_reader(f).get_summary()
        counts = {c.topic: summary.statistics.channel_message_counts.get(cid, 0)
                  for cid, c in summary.channels.items()}
    assert counts["/camera"] == counts["/trust"] == len(frames) == 12
    assert counts["/pose/predicted"] == sum(fr["pose"] is not None for fr in frames)
    assert counts["/log"] >= 1  # the first frame's source and state
