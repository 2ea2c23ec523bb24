"""The video's frames: reused from the sensors' renders when fresh, rendered on their own otherwise."""

from __future__ import annotations

import itertools

import numpy as np

from oceanplan.mission.outputs import FrameRecorder, video_frame
from sim import OceanWorld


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
