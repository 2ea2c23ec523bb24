"""Landscape descriptors on frames over a plain, a hill and a canyon (one landscape per world): seabed frames
(looking down, as the sense action takes them) and level frames (no seabed frame)."""

from __future__ import annotations

import dataclasses
import math
from collections import Counter

import numpy as np
import pytest

from oceanplan.config import MotionConfig
from oceanplan.perception.landscape import KIND_WORDS
from oceanplan.perception.make_references import one_landscape
from sim import OceanWorld
from sim.procedural import generate
from sim.scenario import Scenario, Start
from sim.terrain import RegionDisc


def _frames(kind: str, seed: int = 32, count: int = 8):
    """Level-ish frames at random pitches."""
    world = _world(kind, seed)
    rng = np.random.default_rng(seed)
    try:
        for _ in range(count):
            x, y = rng.uniform(150, 450, 2)
            z = min(world.heights.height_at(x, y) + rng.uniform(1.5, 8), -1.0)
            world.set_pose(x, y, z, rng.uniform(-3, 3), rng.uniform(-0.4, 0.1))
            yield world.camera(64, 64).rgb
    finally:
        world.close()


SEABED_PITCH = math.radians(MotionConfig().seabed_pitch_deg)


def _world(kind: str, seed: int) -> OceanWorld:
    return OceanWorld(
        Scenario(
            name=f"only-{kind}",
            seed=seed,
            size_m=600.0,
            start=Start(300.0, 300.0, 1.0),
            regions=(RegionDisc(kind, 300.0, 300.0, 500.0),),
        )
    )


def _seabed_frames(kind: str, seed: int = 32, count: int = 12):
    """(level frame, seabed frame) pairs from a level vehicle 1.5-10 m above the seabed, as sense takes them."""
    world = _world(kind, seed)
    rng = np.random.default_rng(seed)
    try:
        for k in range(count):
            x, y = rng.uniform(150, 450, 2)
            z = min(world.heights.height_at(x, y) + rng.uniform(1.5, 10.0), -1.0)
            world.set_pose(x, y, z, rng.uniform(-3, 3), 0.0)
            size = (64, 96, 128)[k % 3]
            yield world.camera(size, size).rgb, world.camera(size, size, pitch_offset=SEABED_PITCH).rgb
    finally:
        world.close()


def _cruise_frames(kind: str, seed: int = 33, count: int = 12, depth_m: float = 9.0):
    """Seabed frames from a level vehicle holding a cruise depth, as the missions do: the altitude is what
    the terrain makes it (spots less than 3 m above the seabed are skipped, and those over 25 m, a canyon's
    cut, where the frame's centre ray meets no seabed within the render's far plane)."""
    world = _world(kind, seed)
    rng = np.random.default_rng(seed)
    try:
        k = 0
        while k < count:
            x, y = rng.uniform(150, 450, 2)
            if not 3.0 <= -depth_m - world.heights.height_at(x, y) <= 25.0:
                continue
            world.set_pose(x, y, -depth_m, rng.uniform(-3, 3), 0.0)
            size = (64, 96, 128)[k % 3]
            yield world.camera(size, size, pitch_offset=SEABED_PITCH).rgb
            k += 1
    finally:
        world.close()


@pytest.mark.parametrize("kind", ["plain", "hill", "canyon"])
def test_seabed_frames_name_the_landscape_in_nearly_every_third(embedded, kind):
    said = [d.kind for _, seabed in _seabed_frames(kind) for d in embedded.seabed.describe(seabed)]
    assert said.count(KIND_WORDS[kind]) >= 0.9 * len(said), Counter(said)


@pytest.mark.parametrize("depth_m", [5.0, 9.0])
@pytest.mark.parametrize("kind", ["plain", "hill", "canyon"])
def test_seabed_frames_from_a_cruise_depth_name_the_landscape(embedded, kind, depth_m):
    """At 9 m (the missions' depth) a plain lies 5 m below and a canyon floor 17 m below in fog; at 5 m the
    canyon floor is 21 m below (models learnt from near-seabed views only call it a hill)."""
    said = [d.kind for seabed in _cruise_frames(kind, depth_m=depth_m) for d in embedded.seabed.describe(seabed)]
    assert said.count(KIND_WORDS[kind]) >= 0.9 * len(said), Counter(said)


def test_describe_reads_the_landscapes_from_the_seabed_frame_when_given(embedded):
    level, canyon_floor = next(_seabed_frames("canyon"))
    _, sand = next(_seabed_frames("plain"))
    alone = embedded.describe(level, heading_deg=30.0)
    assert alone.landscapes == embedded.landscape.describe(level)  # no seabed frame: as before
    scene = embedded.describe(level, heading_deg=30.0, seabed=sand)
    assert [d.text for d in scene.landscapes] == [
        "a bright plain on the left",
        "a bright plain ahead",
        "a bright plain on the right",
    ]
    assert scene.objects == alone.objects and scene.heading_deg == 30.0
    assert all(0.5 < d.confidence <= 1.0 for d in scene.landscapes)
    assert embedded.describe(level, seabed=canyon_floor).landscapes[1].kind == "narrow canyon"


@pytest.mark.parametrize("kind", ["plain", "hill", "canyon"])
def test_most_thirds_name_the_landscape_under_the_vehicle(embedded, kind):
    votes = Counter(d.kind for rgb in _frames(kind) for d in embedded.landscape.describe(rgb))
    assert votes.most_common(1)[0][0] == KIND_WORDS[kind], votes


def test_a_plain_is_bright_everywhere(embedded):
    for rgb in _frames("plain", count=3):
        assert [d.kind for d in embedded.landscape.describe(rgb)] == ["bright plain"] * 3


def test_descriptors_cover_left_front_right_with_the_papers_phrasing(embedded, tiny):
    tiny.set_pose(100.0, 100.0, -9.0, 0.0)
    scene = embedded.describe(tiny.camera().rgb, heading_deg=0.0)
    assert [d.area for d in scene.landscapes] == ["left", "front", "right"]
    assert [d.text for d in scene.landscapes] == [
        "a bright plain on the left",
        "a bright plain ahead",
        "a bright plain on the right",
    ]
    assert all(0.0 < d.confidence <= 1.0 for d in scene.landscapes)


def _procedural_cruise_frames(kind: str, slope_at_least: float, seed: int = 2003, count: int = 12):
    """Seabed frames from the missions' 9 m cruise depth over one landscape of a procedural wreck world (a
    development seed the references do not use), at spots the terrain's slope toward a canyon axis has
    sunk by at least `slope_at_least` of its 8 m, and whose landscape is the same 12 m around."""
    scen = generate("wreck", seed)
    world = OceanWorld(dataclasses.replace(scen, objects=()), seed)
    rng = np.random.default_rng(seed)
    try:
        k = 0
        while k < count:
            x, y = rng.uniform(100, scen.size_m - 100, 2)
            if one_landscape(world, x, y) != kind or world.terrain.slope(np.r_[x], np.r_[y])[0] < slope_at_least:
                continue
            if not 3.0 <= -9.0 - world.heights.height_at(x, y) <= 25.0:
                continue
            world.set_pose(x, y, -9.0, rng.uniform(-3, 3), 0.0)
            yield world.camera(64, 64, pitch_offset=SEABED_PITCH).rgb
            k += 1
    finally:
        world.close()


@pytest.mark.parametrize(("kind", "slope"), [("plain", 0.7), ("canyon", 0.0)])
def test_a_plain_sunk_beside_a_canyon_is_still_a_plain(embedded, kind, slope):
    """On the procedural continental slope a plain 100-300 m from a canyon axis lies 6-8 m deeper and darker
    than elsewhere; the seabed references include such worlds, so it is not taken for canyon rock."""
    said = [d.kind for rgb in _procedural_cruise_frames(kind, slope) for d in embedded.seabed.describe(rgb)]
    assert said.count(KIND_WORDS[kind]) >= 0.8 * len(said), Counter(said)
