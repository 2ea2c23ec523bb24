"""The world a scenario describes (:class:`Scenario`, its :class:`Start`), :func:`validate`, which checks every
value of one against the rule its field declares (:mod:`sim.ranges`), and :func:`check`, which tests that a
world is usable.

Apart from the loader :mod:`sim.scenario` (which re-exports these names) because the generators of
:mod:`sim.procedural` build on them while the loader dispatches to the generators: in one module, loader
and generators would import each other.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from sim.currents import CurrentSpec
from sim.exits import BadInput
from sim.faults import Fault
from sim.objects import OBJECT_KINDS, ObjectSpec, lift_m, radius_m
from sim.ranges import MAX_DEPTH_M, Rule, at_least, finite, inside, integer, within
from sim.seeds import SEED_MAX
from sim.sensors import NoiseSpec
from sim.shapes import GEOMETRIES
from sim.terrain import RegionDisc, Terrain, WorldTerrain
from sim.vehicle import VehicleParams


class ScenarioError(BadInput):
    """An invalid scenario: the message names the source, the key and what was expected (a CLI exits 2)."""


def shown(value: Any) -> str:
    """``repr(value)`` for a message, cut to 80 characters: a file's value may be a megabyte long."""
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


@dataclass(frozen=True)
class Start:
    """Initial vehicle pose: position (m), depth below the surface (m) and heading (rad, ENU).
    ``random_heading`` (``heading_deg = "random"`` in a file): the world draws the heading from its seed
    (:func:`start_heading`), so a mission cannot lean on one fixed first view; ``heading`` then holds
    the draw for the scenario's own seed."""

    x: float = field(metadata=inside())
    y: float = field(metadata=inside())
    depth_m: float = field(metadata=within(0.0, MAX_DEPTH_M))
    heading: float = field(default=0.0, metadata=finite(key="heading_deg"))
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
    seed: int = field(metadata=integer(0, SEED_MAX))
    size_m: float = field(metadata=within(10.0, 100_000.0, key="world.size_m"))
    start: Start
    description: str = ""
    regions: tuple[RegionDisc, ...] = ()
    objects: tuple[ObjectSpec, ...] = ()
    faults: tuple[Fault, ...] = ()
    current: CurrentSpec = field(default_factory=CurrentSpec)
    vehicle: VehicleParams = field(default_factory=VehicleParams)
    noise: NoiseSpec = field(default_factory=NoiseSpec)
    visibility_m: float = field(default=25.0, metadata=at_least(15.0, key="world.visibility_m"))
    camera_size: tuple[int, int] = field(
        default=(64, 64), metadata=integer(8, 1024, key=("camera.width", "camera.height"))
    )
    camera_fov_deg: float = field(default=80.0, metadata=within(20.0, 150.0, key="camera.fov_deg"))
    tile_m: float = field(default=48.0, metadata=within(8.0, 512.0, key="world.tile_m"))
    tile_samples: int = field(default=25, metadata=integer(5, 129, key="world.tile_samples"))
    terrain: Terrain | None = field(default=None, compare=False)


def validate(scen: Scenario, source: str | None = None) -> Scenario:
    """Check every value of ``scen`` against the rule its field declares and return it, else raise
    :class:`ScenarioError` for the first that breaks one, naming ``source`` (default: the scenario's name),
    the key as a scenario file writes it (``objects[2].z``, ``world.size_m``), the value and what was
    expected: NaN, infinity, a number out of range, a wrong type or an unknown kind (an object's kind is one
    built in, or any name its ``shape`` gives parts to). Files, generated worlds and worlds built in code all
    pass here before a world is built from them."""
    _check_fields(scen, source or scen.name, "", scen.size_m)
    for k, o in enumerate(scen.objects):
        _check_kind(o, source or scen.name, f"objects[{k}]", scen.size_m)
    return scen


def _check_kind(o: ObjectSpec, source: str, key: str, size_m: float) -> None:
    """A built-in kind, or a shape of at least one part, each with as many sizes as its geometry takes and
    every value within its rule."""
    if o.shape is None:
        if o.kind not in OBJECT_KINDS:
            raise ScenarioError(
                f"{source}: key '{key}.kind': expected one of {list(OBJECT_KINDS)} "
                f"or a kind of the scenario's [shapes], got {shown(o.kind)}"
            )
        return
    if not o.shape.parts:
        raise ScenarioError(f"{source}: key 'shapes.{o.kind}.parts': expected at least one part")
    _check_fields(o.shape, source, f"shapes.{o.kind}", size_m)
    for j, q in enumerate(o.shape.parts):
        where = f"{source}: key 'shapes.{o.kind}.parts[{j}]"
        if len(q.size) != GEOMETRIES[q.geometry]:
            raise ScenarioError(f"{where}.size': expected {GEOMETRIES[q.geometry]} numbers for a {q.geometry}")
        if len(q.rgba) not in (3, 4):
            raise ScenarioError(f"{where}.rgba': expected 3 or 4 numbers from 0 to 1")


def _check_fields(obj: Any, source: str, path: str, size_m: float) -> None:
    """The fields of one dataclass, in declaration order (so the world size is checked before the
    coordinates measured against it), tables and lists of tables recursively."""
    for f in dataclasses.fields(obj):
        value, name = getattr(obj, f.name), f.metadata.get("key", f.name)
        key = name if not path or isinstance(name, tuple) else f"{path}.{name}"
        if f.metadata.get("apart"):
            continue  # checked under a key of its own (an object's shape: shapes.KIND)
        if dataclasses.is_dataclass(value):
            _check_fields(value, source, key, size_m)
        elif isinstance(value, tuple) and value and all(dataclasses.is_dataclass(v) for v in value):
            for k, item in enumerate(value):
                _check_fields(item, source, f"{key}[{k}]", size_m)
        elif "rule" in f.metadata and not (value is None and f.default is None):
            _check_value(f.metadata["rule"], value, source, key, size_m)


def _check_value(rule: Rule, value: Any, source: str, key: str | tuple[str, ...], size_m: float) -> None:
    """One value, or each element of a tuple of them (``key`` a tuple: one name per element)."""
    if isinstance(value, tuple | list) and not rule.choices:
        for k, item in enumerate(value):
            _check_value(rule, item, source, key[k] if isinstance(key, tuple) else f"{key}[{k}]", size_m)
    elif not rule.holds(value, size_m):
        raise ScenarioError(f"{source}: key '{key}': expected {rule.expected(size_m)}, got {shown(value)}")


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
        z = o.z if o.z is not None else float(terrain.height(o.x, o.y)) + lift_m(o)
        if math.dist((st.x, st.y, cruise_z), (o.x, o.y, z)) < radius_m(o):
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
