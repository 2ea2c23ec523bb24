"""What a mission leaves beside its event log: strict-JSON reports, pictures that cost only themselves
when they cannot be written, and video frames reused from the sensors' renders."""

from __future__ import annotations

import itertools
import json
import logging
import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from oceanplan.mission import report as report_module
from oceanplan.mission.outputs import FrameRecorder, strict, video_frame, write_report
from sim import OceanWorld


def _strict_load(text: str):
    def refuse(name: str):
        raise ValueError(f"{name} is not JSON")

    return json.loads(text, parse_constant=refuse)


def test_non_finite_numbers_are_written_as_null_with_a_warning(tmp_path, caplog):
    report = {"budget_s": math.nan, "search": {"oracle_s": math.inf, "belief": [1.5, -math.inf]}, "ok": 2.0}
    with caplog.at_level(logging.WARNING, "oceanplan.mission"):
        written = write_report(tmp_path / "report.json", report)
    loaded = _strict_load((tmp_path / "report.json").read_text())
    assert loaded == written == {"budget_s": None, "search": {"oracle_s": None, "belief": [1.5, None]}, "ok": 2.0}
    assert "budget_s, search.oracle_s, search.belief[1] not a finite number" in caplog.text
    assert math.isnan(report["budget_s"])  # the caller's report is left as it was
    caplog.clear()
    assert strict({"a": 1.0}) == {"a": 1.0} and not caplog.text


def _drawn(text: str):
    return lambda path: Path(path).write_text(text)


def _disk_full(path: Path) -> None:
    Path(path).write_text("half a gif")
    raise OSError(28, "No space left on device")


def test_a_failed_picture_is_a_warning_listed_in_the_report(tmp_path, monkeypatch, caplog):
    (tmp_path / "photos").mkdir()
    mission = SimpleNamespace(
        out_dir=tmp_path, context=SimpleNamespace(unwritten=[tmp_path / "photos" / "glider_1.png"])
    )
    media = {"map.png": _drawn("map"), "camera.gif": _disk_full}
    monkeypatch.setattr(report_module, "_media", lambda m: media)
    with caplog.at_level(logging.WARNING, "oceanplan.mission"):
        written = report_module.write_media(mission, {"success": True, "budget_s": math.nan})
    assert written["missing_media"] == ["photos/glider_1.png", "camera.gif"] and written["success"]
    assert "camera.gif not written" in caplog.text and "No space left on device" in caplog.text
    assert _strict_load((tmp_path / "report.json").read_text()) == written
    assert sorted(p.name for p in tmp_path.iterdir()) == ["map.png", "photos", "report.html", "report.json"]  # no gif


def test_video_reuses_the_last_forward_frame_and_renders_when_stale() -> None:
    world = OceanWorld("tiny", seed=3)
    try:
        rng = np.random.default_rng(0)
        assert world.last_forward is None
        own = video_frame(world, 96, rng)  # nothing rendered yet: a render of its own
        assert own.shape == (96, 96, 3)
        assert world.last_forward is None  # the video's render is not a sensor frame
        seen = world.camera(64, 64).rgb
        reused = video_frame(world, 64, rng)
        assert reused is seen
        assert video_frame(world, 96, rng).shape == (96, 96, 3)
        world.camera(64, 64, heading_offset=1.0)  # a look to the side is not the forward view
        assert world.last_forward is not None and world.last_forward[1] is seen
        world.time += 5.0
        assert video_frame(world, 64, rng) is not seen  # stale: rendered afresh
    finally:
        world.close()


def test_recorder_keeps_evenly_spaced_frames_within_its_limit() -> None:
    recorder = FrameRecorder(4)
    for i in range(20):
        recorder.offer(lambda i=i: np.full((2, 2, 3), i, np.uint8))
    assert 2 <= len(recorder.frames) <= 4
    firsts = [int(f[0, 0, 0]) for f in recorder.frames]
    assert firsts == sorted(firsts) and firsts[0] == 0
    assert len({b - a for a, b in itertools.pairwise(firsts)}) == 1
