"""The mission's start-up: the seconds each stage took (the report's startup breakdown) and the search's inputs."""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager

from oceanplan.config import Config
from oceanplan.map.observe import MIN_REACH_M
from oceanplan.map.swath import SonarSettings, swath_m
from oceanplan.search import SearchSetup
from sim import OceanWorld
from sim.envs import SPEED


class Stages:
    """Seconds each named part of the set-up took."""

    def __init__(self) -> None:
        self.seconds: dict[str, float] = {}

    @contextmanager
    def __call__(self, name: str) -> Iterator[None]:
        t0 = time.perf_counter()
        yield
        self.seconds[name] = round(self.seconds.get(name, 0.0) + time.perf_counter() - t0, 3)


def search_setup(config: Config, world: OceanWorld, sonar: SonarSettings | None, target: str) -> SearchSetup:
    """What the search strategy starts from; `target` (a class or object name) is read by the oracle only,
    the lower bound and the one strategy that reads the truth."""
    cfg, start = config, world.scenario.start
    goal = None
    if cfg.search.strategy == "oracle":
        wanted = [o for o in world.ground_truth().objects if o.name == target]
        wanted = wanted or [o for o in world.ground_truth().objects if o.kind == target]
        goal = (wanted[0].x, wanted[0].y) if wanted else None
    swath = 2 * min(world.scenario.visibility_m, MIN_REACH_M)
    if sonar is not None:  # the pattern's lanes as wide as the sonar sweeps at the start's altitude
        swath = max(swath, swath_m(world.multibeam_spec.half_angle_deg, world.dvl().altitude_m))
    return SearchSetup(
        cfg.search,
        (start.x, start.y),
        start.heading,
        cfg.mission.max_sim_time_s,
        swath,
        cfg.motion.navigate_distance_m,
        SPEED,
        cfg.llm.seed,
        goal,
    )
