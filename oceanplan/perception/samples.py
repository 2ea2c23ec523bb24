"""Labelled camera frames rendered from the simulator: the perception benchmark scores on them, the
detection verifier (`train_verifier.py`) learns from them.

Labels come from the simulator's ground truth (`objects_in_view`: pixels nearer than the visibility
range); nothing here is seen by the perception backends at run time.
"""

from __future__ import annotations

import math

import numpy as np

from oceanplan.config import MotionConfig, VLMConfig
from oceanplan.perception.make_references import aim, target_point
from oceanplan.perception.oracle import GroundTruthPerception, seabed_kinds
from sim import OceanWorld

SIZES = (64, 96, 128)
CRUISE_MIN_ALTITUDE_M = 3.0
CRUISE_Z_M = 9.0
"""Depth of the sense views (both missions start and cruise at 9 m)."""
SEABED_PITCH = math.radians(MotionConfig().seabed_pitch_deg)
STANDOFF_M = 1.0
"""Placements with the camera nearer than this to an object are skipped: the hull would touch it."""


SCENARIOS = ("mission1", "mission2", "tiny")


def frames(
    count: int,
    seeds: range,
    rng: np.random.Generator,
    scenarios: tuple[str, ...] = SCENARIOS,
    generated: str = "random",
):
    """Yield (scenario name, rgb, ground truth in view, kinds in view beyond visibility, true landscape kinds of
    the left, front and right thirds 15 m ahead, the seabed frame, and the kinds where its thirds' centre
    rays meet the seabed (None: not within the far plane)) for `count` frames, from the `generated` worlds
    (`random` or `procedural:<family>`) of `seeds` and the named `scenarios`."""
    names = [(generated, s) for s in seeds] + [(name, None) for name in scenarios]
    per_world = [count // len(names) + (i < count % len(names)) for i in range(len(names))]
    made = 0
    for (name, seed), quota in zip(names, per_world):
        world = OceanWorld(name, seed=seed)
        try:
            objects = list(world.ground_truth().objects)
            k = here = 0
            while here < quota:
                k += 1
                size = SIZES[made % len(SIZES)]
                if k % 5 == 0:  # a random direction near a random object: often nothing in view
                    o = objects[rng.integers(len(objects))]
                    x, y = o.x + rng.uniform(-40, 40), o.y + rng.uniform(-40, 40)
                    z = min(world.heights.height_at(x, y) + rng.uniform(1.5, 8), -1.0)
                    world.set_pose(x, y, z, rng.uniform(-math.pi, math.pi), rng.uniform(-0.3, 0.2))
                else:
                    o = objects[k % len(objects)]
                    reach = world.scenario.visibility_m + 0.6 * o.radius_m
                    aim(
                        world,
                        target_point(world, o.name),
                        rng.uniform(1.5 + 0.2 * o.radius_m, reach),
                        rng.uniform(0, 360),
                        rng.uniform(-36, 36),
                        rng.uniform(-30, 30),
                        rng.uniform(0.3, 4.0),
                    )
                seen = world.objects_in_view(size, size)
                if seen and seen[0].distance_m < STANDOFF_M:
                    continue
                level = tuple(d.kind for d in GroundTruthPerception(world, VLMConfig()).landscapes())
                rgb, far = world.camera(size, size).rgb, beyond(world)
                x, y, z, _, _, yaw = world.ground_truth().pose
                world.set_pose(x, y, z, yaw, 0.0)  # the sense action holds the vehicle level
                seabed = world.camera(size, size, pitch_offset=SEABED_PITCH).rgb
                under = seabed_kinds(world, yaw, SEABED_PITCH, 2.0 * world.scenario.visibility_m)
                yield name, rgb, seen, far, level, seabed, under
                made += 1
                here += 1
        finally:
            world.close()


def sense_views(
    count: int,
    seeds: range,
    rng: np.random.Generator,
    scenarios: tuple[str, ...] = SCENARIOS[:2],
    generated: str = "random",
):
    """Yield (level frame, its seabed frame, kinds visible in each) for `count` views of a sense sweep taken
    level at the missions' cruise depth (9 m), within 25 m across of an object or, one in three, 40-120 m
    away: what the missions detect from. The mission worlds with objects on canyon floors come first."""
    names = [(name, None) for name in scenarios] + [(generated, s) for s in seeds]
    per_world = [count // len(names) + (i < count % len(names)) for i in range(len(names))]
    for (name, seed), quota in zip(names, per_world):
        world = OceanWorld(name, seed=seed)
        try:
            objects, k = list(world.ground_truth().objects), 0
            while k < quota:
                o = objects[k % len(objects)]
                r, a = (rng.uniform(0, 25) if k % 3 != 2 else rng.uniform(40, 120)), rng.uniform(-math.pi, math.pi)
                x, y = o.x + r * math.cos(a), o.y + r * math.sin(a)
                if float(world.heights.height_at(x, y)) + CRUISE_MIN_ALTITUDE_M > -CRUISE_Z_M:
                    continue
                world.set_pose(x, y, -CRUISE_Z_M, rng.uniform(-math.pi, math.pi), 0.0)
                size = SIZES[k % len(SIZES)]
                least = max(3, round(VLMConfig().min_area * size * size))
                level, below = (
                    {v.kind for v in world.objects_in_view(size, size, pitch_offset=pitch) if v.pixels >= least}
                    for pitch in (0.0, SEABED_PITCH)
                )
                rgb, seabed = world.camera(size, size).rgb, world.camera(size, size, pitch_offset=SEABED_PITCH).rgb
                yield rgb, seabed, level, below
                k += 1
        finally:
            world.close()


def anywhere(count: int, name: str, seed: int, rng: np.random.Generator):
    """Yield (rgb, kinds visible, kinds faint or too small to count) for `count` frames from random places of
    a whole world, 1.5-10 m above the seabed, level or pitched down to it: mostly bare canyons, hills and
    plains far from any object, the ground a long search crosses and a detector must not see targets in."""
    world = OceanWorld(name, seed=seed)
    try:
        size_m, k = world.scenario.size_m, 0
        while k < count:
            x, y = rng.uniform(0.05, 0.95, 2) * size_m
            z = min(float(world.heights.height_at(x, y)) + rng.uniform(1.5, 10.0), -1.0)
            world.set_pose(x, y, z, rng.uniform(-math.pi, math.pi), 0.0)
            size = SIZES[k % len(SIZES)]
            pitch = SEABED_PITCH if k % 2 else rng.uniform(-0.3, 0.1)
            seen = world.objects_in_view(size, size, pitch_offset=pitch)
            least = max(3, round(VLMConfig().min_area * size * size))
            rgb = world.camera(size, size, pitch_offset=pitch).rgb
            yield rgb, {v.kind for v in seen if v.pixels >= least}, {v.kind for v in seen} | beyond(world)
            k += 1
    finally:
        world.close()


def beyond(world: OceanWorld) -> set[str]:
    """Kinds of objects in the camera's field of view farther than the visibility range but nearer than the
    render's far plane (2x visibility): still faintly drawn, so detecting them is neither right nor wrong."""
    gt = world.ground_truth()
    x, y, z, _, pitch, yaw = gt.pose
    fov = math.radians(world.scenario.camera_fov_deg)
    kinds = set()
    for o in gt.objects:
        dx, dy, dz = o.x - x, o.y - y, o.z - z
        dist = math.sqrt(dx * dx + dy * dy + dz * dz)
        bearing = abs(math.remainder(math.atan2(dy, dx) - yaw, 2 * math.pi))
        elevation = abs(math.atan2(dz, math.hypot(dx, dy)) - pitch)
        margin = math.atan2(o.radius_m, max(dist, 1e-6))
        if (
            dist - o.radius_m < 2 * world.scenario.visibility_m
            and bearing < fov / 2 + margin
            and elevation < fov / 2 + margin
        ):
            kinds.add(o.kind)
    return kinds
