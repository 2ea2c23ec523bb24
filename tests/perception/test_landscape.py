"""Landscape descriptors on frames over a plain, a hill and a canyon (one landscape per world)."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

from oceanplan.perception.landscape import KIND_WORDS
from sim import OceanWorld
from sim.scenario import Scenario, Start
from sim.terrain import RegionDisc


def _frames(kind: str, seed: int = 32, count: int = 8):
    world = OceanWorld(Scenario(name=f"only-{kind}", seed=seed, size_m=600.0, start=Start(300.0, 300.0, 1.0),
                                regions=(RegionDisc(kind, 300.0, 300.0, 500.0),)))
    rng = np.random.default_rng(seed)
    try:
        for _ in range(count):
            x, y = rng.uniform(150, 450, 2)
            z = min(world.heights.height_at(x, y) + rng.uniform(1.5, 8), -1.0)
            world.set_pose(x, y, z, rng.uniform(-3, 3), rng.uniform(-0.4, 0.1))
            yield world.camera(64, 64).rgb
    finally:
        world.close()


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
    assert [d.text for d in scene.landscapes] == ["a bright plain on the left", "a bright plain ahead",
                                                  "a bright plain on the right"]
    assert all(0.0 < d.confidence <= 1.0 for d in scene.landscapes)
