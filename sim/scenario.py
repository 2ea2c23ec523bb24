"""Scenario files (TOML or JSON): seed, world size, regions, start, objects, currents, faults.

``python -m sim`` lists the shipped scenarios; ``python -m sim FILE...`` checks scenario files.

Shipped scenarios live in ``sim/scenarios/`` inside the package (found through importlib.resources,
so an installed wheel has them); :func:`names` lists them, :func:`load` takes a name or a path.
``random`` and ``procedural:<family>`` (:mod:`sim.procedural`) are generated from the seed instead of read
from a file. Every key is checked: an unknown key or a wrong type (of any list element too) as the file is
read, then every value by :func:`validate` against the rule its dataclass field declares (:mod:`sim.ranges`:
finite, in range, a known kind); either raises :class:`ScenarioError` naming the file, the key, the value
and what was expected. :func:`resolve`, through which the mission and every world take their scenario, runs
the same :func:`validate`; :func:`check` then tests that the world is usable (start and targets reachable
at cruise depth), as ``python -m sim FILE`` does.

:class:`Scenario`, :class:`Start`, :func:`check`, :func:`validate` and :func:`start_heading` live in
:mod:`sim.spec` and are re-exported here.
"""

from __future__ import annotations

import dataclasses
import json
import math
import tomllib
from dataclasses import replace
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from sim import procedural
from sim.currents import CurrentSpec
from sim.faults import FAULT_TYPES, Fault, LateralGust, MovingObstacle, ThrusterDegradation, Trigger
from sim.objects import OBJECT_KINDS, ObjectSpec
from sim.seeds import SEED_MAX
from sim.sensors import NoiseSpec
from sim.shapes import GEOMETRIES, PartSpec, ShapeSpec
from sim.spec import Scenario, ScenarioError, Start, check, start_heading, validate
from sim.tables import NUM, Table, is_number
from sim.terrain import REGION_KINDS, RegionDisc
from sim.vehicle import VehicleParams

__all__ = [
    "PROCEDURAL",
    "Scenario",
    "ScenarioError",
    "Start",
    "check",
    "is_generated",
    "load",
    "names",
    "parse",
    "random_scenario",
    "reseed",
    "resolve",
    "start_heading",
    "validate",
]


def _trigger(sec: Table) -> Trigger:
    t = Trigger(
        time_s=sec.get("time_s", NUM, None),
        x=sec.get("x", NUM, None),
        y=sec.get("y", NUM, None),
        radius_m=sec.get("radius_m", NUM, 10.0),
    )
    if (t.x is None) != (t.y is None):
        raise sec.fail("x", "both x and y for a place trigger")
    sec.done()
    return t


def _fault(sec: Table) -> Fault:
    kind = sec.get("type", str, ..., lambda v: v in FAULT_TYPES, f"one of {sorted(FAULT_TYPES)}")
    trigger = _trigger(sec.section("trigger"))
    f: Fault
    if kind == "thruster_degradation":
        f = ThrusterDegradation(factor=sec.get("factor", NUM, 0.2), trigger=trigger)
    elif kind == "lateral_gust":
        f = LateralGust(
            speed_mps=sec.get("speed_mps", NUM, 3.0),
            side=sec.get("side", str, "left"),
            ramp_s=sec.get("ramp_s", NUM, 1.0),
            duration_s=sec.get("duration_s", NUM, 4.0),
            trigger=trigger,
        )
    else:
        f = MovingObstacle(
            name=sec.get("object", str, "glider"),
            distance_m=sec.get("distance_m", NUM, 8.0),
            lateral_m=sec.get("lateral_m", NUM, 3.0),
            side=sec.get("side", str, "left"),
            speed_mps=sec.get("speed_mps", NUM, 0.6),
            trigger=trigger,
        )
    sec.done()
    return f


def _start(st: Table, size: float, seed: int) -> Start:
    heading = st.get(
        "heading_deg",
        (int, float, str),
        0.0,
        lambda v: not isinstance(v, str) or v == "random",
        'a heading in degrees or "random"',
    )
    start = Start(
        st.get("x", NUM, size / 2),
        st.get("y", NUM, size / 2),
        st.get("depth_m", NUM, 8.0),
        0.0 if heading == "random" else math.radians(st.number("heading_deg", heading)),
        heading == "random",
    )
    st.done()
    return replace(start, heading=start_heading(start, seed)) if start.random_heading else start


def _region(sec: Table) -> RegionDisc:
    region = RegionDisc(
        sec.get("kind", str, ..., expected=f"one of {list(REGION_KINDS)}"),
        sec.get("x", NUM),
        sec.get("y", NUM),
        sec.get("radius_m", NUM, ..., expected="a radius > 0 m"),
    )
    sec.done()
    return region


def _shape(sec: Table) -> ShapeSpec:
    """A ``[shapes.KIND]`` table (:mod:`sim.shapes`); the counts of each part's numbers are checked by validate."""

    def numbers(part: Table, key: str, default: Any = ...) -> tuple[float, ...]:
        value = part.get(key, list, default, expected="a list of numbers")
        if not all(is_number(v) for v in value):
            raise part.fail(key, "a list of numbers", value)
        return tuple(part.number(key, v) for v in value)

    parts = []
    for part in _tables(sec, "parts", "part"):
        geometry = part.get("geometry", str, ..., expected=f"one of {list(GEOMETRIES)}")
        size, at = numbers(part, "size"), numbers(part, "at", [0.0, 0.0, 0.0])
        rpy, rgba = numbers(part, "rpy_deg", [0.0, 0.0, 0.0]), numbers(part, "rgba", [0.8, 0.8, 0.8, 1.0])
        if len(at) != 3 or len(rpy) != 3:
            raise part.fail("at" if len(at) != 3 else "rpy_deg", "a list of three numbers")
        parts.append(PartSpec(geometry, size, at, tuple(math.radians(a) for a in rpy), rgba))
        part.done()
    shape = ShapeSpec(tuple(parts), sec.get("lift_m", NUM, 0.0))
    sec.done()
    return shape


def _object(sec: Table, k: int, shapes: dict[str, ShapeSpec]) -> ObjectSpec:
    kind = sec.get("kind", str, ..., expected=f"one of {[*OBJECT_KINDS, *shapes]}")
    spec = ObjectSpec(
        kind,
        sec.get("name", str, f"{kind}{k}"),
        sec.get("x", NUM),
        sec.get("y", NUM),
        sec.get("z", NUM, None),
        math.radians(sec.get("yaw_deg", NUM, 0.0)),
        sec.points("path"),
        sec.get("speed_mps", NUM, 0.3),
        shapes.get(kind),
    )
    sec.done()
    return spec


def _tables(top: Table, key: str, what: str) -> list[Table]:
    """The tables of a list key (``[[objects]]``), each named by its index."""
    items = top.get(key, list, [], expected=f"a list of {what} tables")
    return [Table(top.source, f"{top._key(key)}[{k}]", item) for k, item in enumerate(items)]


def parse(data: Any, source: str = "<scenario>") -> Scenario:
    """Build a :class:`Scenario` from already-decoded TOML/JSON data: every key's type is checked as it is
    read (every element of a list too) and unknown keys are refused; :func:`validate` then checks every
    value (finite, in range, a known kind), so a file meets the checks any world meets."""
    top = Table(source, "", data)
    name = top.get("name", str, Path(source).stem)
    world = top.section("world")
    size = world.get("size_m", NUM, 2000.0)
    tile_m = world.get("tile_m", NUM, 48.0)
    samples = world.get("tile_samples", int, 25)
    visibility = world.get("visibility_m", NUM, 25.0)
    world.done()
    # checked here too, not only by validate: a random start heading is drawn from it first
    seed = top.get("seed", int, 0, lambda v: 0 <= v <= SEED_MAX, f"an integer from 0 to {SEED_MAX}")
    start = _start(top.section("start"), size, seed)
    regions = tuple(_region(sec) for sec in _tables(top, "regions", "region"))
    shapes_sec = top.section("shapes")
    shapes = {kind: _shape(shapes_sec.section(kind)) for kind in list(shapes_sec.data)}
    objects = tuple(_object(sec, k, shapes) for k, sec in enumerate(_tables(top, "objects", "object")))
    names_seen = [o.name for o in objects]
    if len(set(names_seen)) != len(names_seen):
        raise ScenarioError(f"{source}: key 'objects': names must be unique, got {names_seen}")
    faults = tuple(_fault(sec) for sec in _tables(top, "faults", "fault"))
    for k, f in enumerate(faults):
        if isinstance(f, MovingObstacle) and f.name not in names_seen:
            raise ScenarioError(
                f"{source}: key 'faults[{k}].object': expected the name of an object "
                f"(one of {names_seen}), got {f.name!r}"
            )
    cur = top.section("current")
    current = CurrentSpec(cur.point("mean", [0.0, 0.0]), cur.get("eddy_mps", NUM, 0.0), cur.get("scale_m", NUM, 400.0))
    cur.done()
    veh = top.section("vehicle")
    vehicle = VehicleParams(
        min_depth_m=veh.get("min_depth_m", NUM, 0.0), buoyancy_rise_mps=veh.get("buoyancy_rise_mps", NUM, 0.02)
    )
    veh.done()
    cam = top.section("camera")
    size_px = (cam.get("width", int, 64), cam.get("height", int, 64))
    fov = cam.get("fov_deg", NUM, 80.0)
    cam.done()
    noise_sec = top.section("noise")
    noise = NoiseSpec(**{k.name: noise_sec.get(k.name, NUM, k.default) for k in dataclasses.fields(NoiseSpec)})
    noise_sec.done()
    scen = Scenario(
        name=name,
        seed=seed,
        size_m=size,
        start=start,
        description=top.get("description", str, ""),
        regions=regions,
        objects=objects,
        faults=faults,
        current=current,
        vehicle=vehicle,
        noise=noise,
        visibility_m=visibility,
        camera_size=size_px,
        camera_fov_deg=fov,
        tile_m=tile_m,
        tile_samples=samples,
    )
    top.done()
    return validate(scen, source)


def _shipped() -> dict[str, resources.abc.Traversable]:
    root = resources.files("sim") / "scenarios"
    return {f.name.rsplit(".", 1)[0]: f for f in root.iterdir() if f.name.endswith((".toml", ".json"))}


PROCEDURAL = "procedural:"
"""Prefix of the generated worlds' names: ``procedural:<family>`` (:mod:`sim.procedural`)."""


def names() -> list[str]:
    """Names :func:`load` accepts (the shipped files, ``random`` and ``procedural:<family>``)."""
    return sorted([*_shipped(), "random", *(PROCEDURAL + f for f in procedural.FAMILIES)])


def names_help() -> str:
    """The names :func:`load` accepts, as a CLI's help lists them: the shipped scenarios by name, then the
    generated forms (the families from :mod:`sim.procedural`)."""
    shipped = ", ".join(n for n in names() if not is_generated(n))
    return f"a shipped scenario ({shipped}), random, {PROCEDURAL}<family> ({', '.join(procedural.FAMILIES)})"


def is_generated(name: object) -> bool:
    """Whether ``name`` is a world generated from the seed (then the seed picks the whole world)."""
    return isinstance(name, str) and (name == "random" or name.startswith(PROCEDURAL))


def reseed(scen: Scenario, seed: int) -> Scenario:
    """``scen`` with another seed (and the start heading that seed draws, where it is random)."""
    start = replace(scen.start, heading=start_heading(scen.start, seed))
    return replace(scen, seed=int(seed), start=start)


MAX_BYTES = 1_000_000
"""The largest scenario file read (the shipped ones take a few KB): a bigger one is refused unread."""


def _read(path: Path) -> str:
    """The text of a scenario file; a missing, unreadable, oversized or binary file is a ScenarioError."""
    try:
        with path.open("rb") as stream:
            raw = stream.read(MAX_BYTES + 1)
    except FileNotFoundError:
        raise ScenarioError(f"{path}: no such scenario file (shipped scenarios: {', '.join(names())})") from None
    except IsADirectoryError:
        raise ScenarioError(f"{path}: is a folder; expected a scenario file (TOML or JSON)") from None
    except OSError as e:
        raise ScenarioError(f"{path}: cannot read the scenario file: {e.strerror or e}") from None
    if len(raw) > MAX_BYTES:
        raise ScenarioError(f"{path}: larger than {MAX_BYTES} bytes; expected a scenario file (TOML or JSON)")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise ScenarioError(
            f"{path}: not UTF-8 text (byte {e.start}); expected a scenario file (TOML or JSON)"
        ) from None


def _decode(text: str, source: str) -> Any:
    kind = "JSON" if source.endswith(".json") else "TOML"
    try:
        return json.loads(text) if kind == "JSON" else tomllib.loads(text)
    except ValueError as e:  # the decode errors, and JSON integers longer than Python converts
        raise ScenarioError(f"{source}: not valid {kind}: {e}") from None
    except RecursionError:
        raise ScenarioError(f"{source}: not valid {kind}: nested too deeply") from None


def load(name_or_path: str | Path, seed: int | None = None) -> Scenario:
    """A shipped scenario by name, ``random`` or ``procedural:<family>`` (generated from ``seed``,
    default 0), or a TOML/JSON file path. ``seed``, when given, replaces the file's seed. What it returns
    has passed :func:`validate`; anything else raises :class:`ScenarioError`."""
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= SEED_MAX):
        raise ScenarioError(f"{name_or_path}: expected a seed from 0 to {SEED_MAX}, got {seed!r}")
    if str(name_or_path) == "random":
        return validate(random_scenario(0 if seed is None else seed))
    if str(name_or_path).startswith(PROCEDURAL):
        family = str(name_or_path)[len(PROCEDURAL) :]
        if family not in procedural.FAMILIES:
            raise ScenarioError(
                f"{name_or_path}: unknown procedural family {family!r} "
                f"(allowed: {', '.join(PROCEDURAL + f for f in procedural.FAMILIES)})"
            )
        return validate(procedural.generate(family, 0 if seed is None else seed), str(name_or_path))
    shipped = _shipped()
    if str(name_or_path) in shipped:
        entry = shipped[str(name_or_path)]
        source, text = f"sim/scenarios/{entry.name}", entry.read_text()
    else:
        source, text = str(name_or_path), _read(Path(name_or_path))
    scen = parse(_decode(text, source), source)
    return scen if seed is None else reseed(scen, seed)


def resolve(scenario: Scenario | str | Path, seed: int | None = None) -> Scenario:
    """What a world built from ``scenario`` with ``seed`` runs, checked by :func:`validate` (the check the
    mission and ``python -m sim`` share): a Scenario as it is; a generated name (``random``,
    ``procedural:...``) is generated from ``seed``; a shipped name or a file loads as it is (the world's
    seed then replaces only the noise, currents and seeded draws)."""
    if isinstance(scenario, Scenario):
        return validate(scenario)
    return load(scenario, seed if is_generated(str(scenario)) else None)


def random_scenario(seed: int, size_m: float = 2000.0) -> Scenario:
    """A seeded random world: three region discs, one of each object, a mild current, no faults."""
    rng = np.random.default_rng(seed)
    c = size_m / 2

    def spot(r: float) -> tuple[float, float]:
        a, d = rng.uniform(0, 2 * math.pi), rng.uniform(0.3, 1.0) * r
        return c + d * math.cos(a), c + d * math.sin(a)

    regions = tuple(RegionDisc(k, *spot(0.4 * size_m), float(rng.uniform(120, 250))) for k in REGION_KINDS)
    objects = tuple(
        ObjectSpec(kind, kind, *spot(0.3 * size_m), yaw=float(rng.uniform(0, 2 * math.pi))) for kind in OBJECT_KINDS
    )
    current = CurrentSpec((float(rng.uniform(-0.1, 0.1)), float(rng.uniform(-0.1, 0.1))), 0.05)
    return Scenario(
        name=f"random-{seed}",
        seed=int(seed),
        size_m=size_m,
        start=Start(c, c, 8.0, float(rng.uniform(-math.pi, math.pi))),
        description="seeded random world",
        regions=regions,
        objects=objects,
        current=current,
    )
