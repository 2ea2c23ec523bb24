"""The world a scenario describes (:class:`Scenario`, its :class:`Start`) and :func:`check`, which tests that
a world is usable.

Apart from the loader :mod:`sim.scenario` (which re-exports these names) because the generators of
:mod:`sim.procedural` build on them while the loader dispatches to the generators: in one module, loader
and generators would import each other.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from sim.currents import CurrentSpec
from sim.faults import Fault
from sim.objects import LIFT_M, RADIUS_M, ObjectSpec
from sim.sensors import NoiseSpec
from sim.terrain import RegionDisc, Terrain, WorldTerrain
from sim.vehicle import VehicleParams


class ScenarioError(ValueError):
    """An invalid scenario: the message names the source, the key and what was expected."""


@dataclass(frozen=True)
class Start:
    """Initial vehicle pose: position (m), depth below the surface (m) and heading (rad, ENU).
    ``random_heading`` (``heading_deg = "random"`` in a file): the world draws the heading from its seed
    (:func:`start_heading`), so a mission cannot lean on one fixed first view; ``heading`` then holds
    the draw for the scenario's own seed."""

    x: float
    y: float
    depth_m: float
    heading: float = 0.0
    random_heading: bool = False


def start_heading(start: Start, seed: int) -> float:
    """The start heading (rad) a world with ``seed`` uses: drawn uniformly from the seed when random."""
    if not start.random_heading:
        return start.heading
    return float(np.random.default_rng([int(seed), 101]).uniform(-math.pi, math.pi))


@dataclass(frozen=True)
class Scenario:
    """A complete world description. ``terrain`` (optional) replaces the procedural seabed with a
    ready terrain object (the navigate courses build one in code)."""

    name: str
    seed: int
    size_m: float
    start: Start
    description: str = ""
    regions: tuple[RegionDisc, ...] = ()
    objects: tuple[ObjectSpec, ...] = ()
    faults: tuple[Fault, ...] = ()
    current: CurrentSpec = field(default_factory=CurrentSpec)
    vehicle: VehicleParams = field(default_factory=VehicleParams)
    noise: NoiseSpec = field(default_factory=NoiseSpec)
    visibility_m: float = 25.0
    camera_size: tuple[int, int] = (64, 64)
    camera_fov_deg: float = 80.0
    tile_m: float = 48.0
    tile_samples: int = 25
    terrain: Terrain | None = field(default=None, compare=False)


def check(scen: Scenario, clearance_m: float = 1.0, step_m: float = 2.0) -> Scenario:
    """Test that a world is usable and return it, else raise :class:`ScenarioError` listing every problem:
    the start and all objects (and their paths) inside the square, unique names, the start at least
    ``clearance_m`` above the seabed and outside every object's bounding sphere, and every object
    reachable — the straight line at cruise (start) depth from the start to the point above it stays
    ``clearance_m`` above the seabed (sampled every ``step_m``; objects on the way are not obstacles here:
    the vehicle can avoid them)."""
    terrain = scen.terrain if scen.terrain is not None else WorldTerrain(scen.seed, scen.size_m, scen.regions)
    problems: list[str] = []
    st, size, cruise_z = scen.start, scen.size_m, -scen.start.depth_m

    def outside(x: float, y: float) -> bool:
        return not (0.0 <= x <= size and 0.0 <= y <= size)

    if outside(st.x, st.y):
        problems.append(f"the start ({st.x:g}, {st.y:g}) is outside the {size:g} m world")
    names_seen = [o.name for o in scen.objects]
    if len(set(names_seen)) != len(names_seen):
        problems.append(f"object names are not unique: {names_seen}")
    ground = float(terrain.height(st.x, st.y))
    if cruise_z - ground < clearance_m:
        problems.append(
            f"the start at depth {st.depth_m:g} m is within {clearance_m:g} m of the seabed "
            f"(seabed depth {-ground:.1f} m)"
        )
    for o in scen.objects:
        if outside(o.x, o.y) or any(outside(*q) for q in o.path):
            problems.append(f"object {o.name!r} (or its path) leaves the {size:g} m world")
        z = o.z if o.z is not None else float(terrain.height(o.x, o.y)) + LIFT_M[o.kind]
        if math.dist((st.x, st.y, cruise_z), (o.x, o.y, z)) < RADIUS_M[o.kind]:
            problems.append(f"the start is inside object {o.name!r}")
        n = max(2, math.ceil(math.hypot(o.x - st.x, o.y - st.y) / step_m) + 1)
        t = np.linspace(0.0, 1.0, n)
        line = terrain.height(st.x + t * (o.x - st.x), st.y + t * (o.y - st.y))
        if (high := float(np.max(line))) > cruise_z - clearance_m:
            problems.append(
                f"object {o.name!r} is not reachable at cruise depth {st.depth_m:g} m: the seabed "
                f"rises to {-high:.1f} m depth on the straight line from the start"
            )
    if problems:
        raise ScenarioError(f"{scen.name}: " + "; ".join(problems))
    return scen
