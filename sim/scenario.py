"""Scenario files (TOML or JSON): seed, world size, regions, start, objects, currents, faults.

``python -m sim`` lists the shipped scenarios; ``python -m sim FILE...`` checks scenario files.

Shipped scenarios live in ``sim/scenarios/`` inside the package (found through importlib.resources,
so an installed wheel has them); :func:`names` lists them, :func:`load` takes a name or a path.
``random`` and ``procedural:<family>`` (:mod:`sim.procedural`) are generated from the seed instead of read
from a file. Every key is checked: an unknown key, a wrong type or an out-of-range value raises
:class:`ScenarioError` naming the file, the key and what was expected; :func:`check` then tests that the
world is usable (start and targets reachable at cruise depth).

:class:`Scenario`, :class:`Start`, :func:`check` and :func:`start_heading` live in :mod:`sim.spec` and are
re-exported here.
"""

from __future__ import annotations

import json
import math
import tomllib
from collections.abc import Callable
from dataclasses import replace
from importlib import resources
from pathlib import Path
from typing import Any, TypedDict

import numpy as np

from sim import procedural
from sim.currents import CurrentSpec
from sim.faults import FAULT_TYPES, Fault, MovingObstacle, Trigger
from sim.objects import OBJECT_KINDS, ObjectSpec
from sim.sensors import NoiseSpec
from sim.spec import Scenario, ScenarioError, Start, check, start_heading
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
]

_NUM = (int, float)


class _Rule(TypedDict):
    """A check and what it expects, shared by several keys: ``get(key, types, **rule)``."""

    check: Callable[[Any], bool]
    expected: str


class _Section:
    """Typed access to one table of a scenario file; every read key is ticked off so leftovers can
    be reported as unknown."""

    def __init__(self, source: str, path: str, data):
        if not isinstance(data, dict):
            raise ScenarioError(f"{source}: '{path}' must be a table, got {type(data).__name__}")
        self.source, self.path, self.data = source, path, data
        self.used: set[str] = set()

    def _key(self, key: str) -> str:
        return f"{self.path}.{key}" if self.path else key

    def fail(self, key: str, expected: str, got=None) -> ScenarioError:
        tail = "" if got is None else f", got {got!r}"
        return ScenarioError(f"{self.source}: key '{self._key(key)}': expected {expected}{tail}")

    def get(self, key: str, types, default=..., check=None, expected: str = ""):
        self.used.add(key)
        if key not in self.data:
            if default is ...:
                raise ScenarioError(f"{self.source}: missing key '{self._key(key)}' ({expected or 'required'})")
            return default
        value = self.data[key]
        if isinstance(value, bool) and bool not in (types if isinstance(types, tuple) else (types,)):
            raise self.fail(key, expected or str(types), value)
        if not isinstance(value, types) or (check is not None and not check(value)):
            raise self.fail(key, expected or getattr(types, "__name__", str(types)), value)
        return float(value) if types is _NUM else value

    def section(self, key: str) -> _Section:
        self.used.add(key)
        return _Section(self.source, self._key(key), self.data.get(key, {}))

    def point(self, key: str, default=...) -> tuple[float, float]:
        value = self.get(
            key,
            list,
            default,
            lambda v: len(v) == 2 and all(isinstance(a, _NUM) for a in v),
            "a list of two numbers [x, y]",
        )
        x, y = value
        return float(x), float(y)

    def done(self) -> None:
        extra = sorted(set(self.data) - self.used)
        if extra:
            raise ScenarioError(
                f"{self.source}: unknown key '{self._key(extra[0])}' (allowed: {', '.join(sorted(self.used))})"
            )


def _positive(v) -> bool:
    return v > 0


def _trigger(sec: _Section) -> Trigger:
    t = Trigger(
        time_s=sec.get("time_s", _NUM, None, lambda v: v >= 0, "a time >= 0 s"),
        x=sec.get("x", _NUM, None),
        y=sec.get("y", _NUM, None),
        radius_m=sec.get("radius_m", _NUM, 10.0, _positive, "a radius > 0 m"),
    )
    if (t.x is None) != (t.y is None):
        raise sec.fail("x", "both x and y for a place trigger")
    sec.done()
    return t


def _fault(sec: _Section) -> Fault:
    kind = sec.get("type", str, ..., lambda v: v in FAULT_TYPES, f"one of {sorted(FAULT_TYPES)}")
    trigger = _trigger(sec.section("trigger"))
    side = _Rule(check=lambda v: v in ("left", "right"), expected='"left" or "right"')
    if kind == "thruster_degradation":
        f = FAULT_TYPES[kind](
            factor=sec.get("factor", _NUM, 0.2, lambda v: 0 <= v < 1, "a factor in [0, 1)"), trigger=trigger
        )
    elif kind == "lateral_gust":
        f = FAULT_TYPES[kind](
            speed_mps=sec.get("speed_mps", _NUM, 3.0, _positive, "a speed > 0 m/s"),
            side=sec.get("side", str, "left", **side),
            ramp_s=sec.get("ramp_s", _NUM, 1.0, _positive, "a time > 0 s"),
            duration_s=sec.get("duration_s", _NUM, 4.0, _positive, "a time > 0 s"),
            trigger=trigger,
        )
    else:
        f = FAULT_TYPES[kind](
            name=sec.get("object", str, "glider"),
            distance_m=sec.get("distance_m", _NUM, 8.0, _positive, "a distance > 0 m"),
            lateral_m=sec.get("lateral_m", _NUM, 3.0, lambda v: v >= 0, "a distance >= 0 m"),
            side=sec.get("side", str, "left", **side),
            speed_mps=sec.get("speed_mps", _NUM, 0.6, _positive, "a speed > 0 m/s"),
            trigger=trigger,
        )
    sec.done()
    return f


def parse(data: dict, source: str = "<scenario>") -> Scenario:
    """Build a :class:`Scenario` from already-decoded TOML/JSON data."""
    top = _Section(source, "", data)
    name = top.get("name", str, Path(source).stem)
    world = top.section("world")
    size = world.get("size_m", _NUM, 2000.0, lambda v: 100 <= v <= 100_000, "a size in [100, 100000] m")
    tile_m = world.get("tile_m", _NUM, 48.0, lambda v: 8 <= v <= 512, "a tile size in [8, 512] m")
    samples = world.get("tile_samples", int, 25, lambda v: 5 <= v <= 129, "an integer in [5, 129]")
    visibility = world.get("visibility_m", _NUM, 25.0, lambda v: v >= 15, "a visibility >= 15 m")
    world.done()
    seed = top.get("seed", int, 0)
    st = top.section("start")
    inside = _Rule(check=lambda v: 0 <= v <= size, expected=f"a coordinate inside the {size:g} m world [0, {size:g}]")
    heading = st.get(
        "heading_deg",
        (int, float, str),
        0.0,
        lambda v: not isinstance(v, str) or v == "random",
        'a heading in degrees or "random"',
    )
    start = Start(
        st.get("x", _NUM, size / 2, **inside),
        st.get("y", _NUM, size / 2, **inside),
        st.get("depth_m", _NUM, 8.0, lambda v: v >= 0, "a depth >= 0 m"),
        0.0 if heading == "random" else math.radians(heading),
        heading == "random",
    )
    start = replace(start, heading=start_heading(start, seed)) if start.random_heading else start
    st.done()
    regions = []
    for k, r in enumerate(top.get("regions", list, [], expected="a list of region tables")):
        sec = _Section(source, f"regions[{k}]", r)
        kind = sec.get("kind", str, ..., lambda v: v in REGION_KINDS, f"one of {list(REGION_KINDS)}")
        regions.append(
            RegionDisc(
                kind,
                sec.get("x", _NUM),
                sec.get("y", _NUM),
                sec.get("radius_m", _NUM, ..., _positive, "a radius > 0 m"),
            )
        )
        sec.done()
    objects = []
    for k, o in enumerate(top.get("objects", list, [], expected="a list of object tables")):
        sec = _Section(source, f"objects[{k}]", o)
        kind = sec.get("kind", str, ..., lambda v: v in OBJECT_KINDS, f"one of {list(OBJECT_KINDS)}")
        path = sec.get(
            "path",
            list,
            [],
            lambda v: all(isinstance(q, list) and len(q) == 2 for q in v),
            "a list of [x, y] waypoints",
        )
        objects.append(
            ObjectSpec(
                kind,
                sec.get("name", str, f"{kind}{k}"),
                sec.get("x", _NUM, **inside),
                sec.get("y", _NUM, **inside),
                sec.get("z", _NUM, None),
                math.radians(sec.get("yaw_deg", _NUM, 0.0)),
                tuple((float(a), float(b)) for a, b in path),
                sec.get("speed_mps", _NUM, 0.3, lambda v: v >= 0, "a speed >= 0 m/s"),
            )
        )
        sec.done()
    names_seen = [o.name for o in objects]
    if len(set(names_seen)) != len(names_seen):
        raise ScenarioError(f"{source}: key 'objects': names must be unique, got {names_seen}")
    faults = tuple(
        _fault(_Section(source, f"faults[{k}]", f))
        for k, f in enumerate(top.get("faults", list, [], expected="a list of fault tables"))
    )
    for k, f in enumerate(faults):
        if isinstance(f, MovingObstacle) and f.name not in names_seen:
            raise ScenarioError(
                f"{source}: key 'faults[{k}].object': expected the name of an object "
                f"(one of {names_seen}), got {f.name!r}"
            )
    cur = top.section("current")
    current = CurrentSpec(
        cur.point("mean", (0.0, 0.0)),
        cur.get("eddy_mps", _NUM, 0.0, lambda v: 0 <= v <= 3, "a speed in [0, 3] m/s"),
        cur.get("scale_m", _NUM, 400.0, _positive, "a length > 0 m"),
    )
    cur.done()
    veh = top.section("vehicle")
    vehicle = VehicleParams(
        min_depth_m=veh.get("min_depth_m", _NUM, 0.0, lambda v: v >= 0, "a depth >= 0 m"),
        buoyancy_rise_mps=veh.get("buoyancy_rise_mps", _NUM, 0.02),
    )
    veh.done()
    cam = top.section("camera")
    size_px = (
        cam.get("width", int, 64, lambda v: 8 <= v <= 1024, "an integer in [8, 1024]"),
        cam.get("height", int, 64, lambda v: 8 <= v <= 1024, "an integer in [8, 1024]"),
    )
    fov = cam.get("fov_deg", _NUM, 80.0, lambda v: 20 <= v <= 150, "a field of view in [20, 150] degrees")
    cam.done()
    noise_sec = top.section("noise")
    # every noise key is a magnitude: standard deviations, and the compass bias whose sign the seed draws
    noise = NoiseSpec(
        **{
            k: noise_sec.get(
                k,
                _NUM,
                getattr(NoiseSpec(), k),
                lambda v: v >= 0,
                "a bias >= 0 degrees (the seed draws its sign)" if k == "heading_bias_deg" else "a std >= 0",
            )
            for k in NoiseSpec.__dataclass_fields__
        }
    )
    noise_sec.done()
    scen = Scenario(
        name=name,
        seed=seed,
        size_m=size,
        start=start,
        description=top.get("description", str, ""),
        regions=tuple(regions),
        objects=tuple(objects),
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
    return scen


def _shipped() -> dict[str, resources.abc.Traversable]:
    root = resources.files("sim") / "scenarios"
    return {f.name.rsplit(".", 1)[0]: f for f in root.iterdir() if f.name.endswith((".toml", ".json"))}


PROCEDURAL = "procedural:"
"""Prefix of the generated worlds' names: ``procedural:<family>`` (:mod:`sim.procedural`)."""


def names() -> list[str]:
    """Names :func:`load` accepts (the shipped files, ``random`` and ``procedural:<family>``)."""
    return sorted([*_shipped(), "random", *(PROCEDURAL + f for f in procedural.FAMILIES)])


def is_generated(name: object) -> bool:
    """Whether ``name`` is a world generated from the seed (then the seed picks the whole world)."""
    return isinstance(name, str) and (name == "random" or name.startswith(PROCEDURAL))


def reseed(scen: Scenario, seed: int) -> Scenario:
    """``scen`` with another seed (and the start heading that seed draws, where it is random)."""
    start = replace(scen.start, heading=start_heading(scen.start, seed))
    return replace(scen, seed=int(seed), start=start)


def load(name_or_path: str | Path, seed: int | None = None) -> Scenario:
    """A shipped scenario by name, ``random`` or ``procedural:<family>`` (generated from ``seed``,
    default 0), or a TOML/JSON file path. ``seed``, when given, replaces the file's seed."""
    if str(name_or_path) == "random":
        return random_scenario(0 if seed is None else seed)
    if str(name_or_path).startswith(PROCEDURAL):
        family = str(name_or_path)[len(PROCEDURAL) :]
        if family not in procedural.FAMILIES:
            raise ScenarioError(
                f"{name_or_path}: unknown procedural family {family!r} "
                f"(allowed: {', '.join(PROCEDURAL + f for f in procedural.FAMILIES)})"
            )
        return procedural.generate(family, 0 if seed is None else seed)
    shipped = _shipped()
    if str(name_or_path) in shipped:
        entry = shipped[str(name_or_path)]
        source, text = f"sim/scenarios/{entry.name}", entry.read_text()
    else:
        path = Path(name_or_path)
        if not path.is_file():
            raise ScenarioError(f"{path}: no such scenario file (shipped scenarios: {', '.join(names())})")
        source, text = str(path), path.read_text()
    try:
        data = json.loads(text) if source.endswith(".json") else tomllib.loads(text)
    except (tomllib.TOMLDecodeError, json.JSONDecodeError) as e:
        raise ScenarioError(f"{source}: not valid {'JSON' if source.endswith('.json') else 'TOML'}: {e}") from e
    scen = parse(data, source)
    return scen if seed is None else reseed(scen, seed)


def resolve(scenario: Scenario | str | Path, seed: int | None = None) -> Scenario:
    """What a world built from ``scenario`` with ``seed`` runs: a Scenario as it is; a generated name
    (``random``, ``procedural:...``) is generated from ``seed``; a shipped name or a file loads as it is (the world's
    seed then replaces only the noise, currents and seeded draws)."""
    if isinstance(scenario, Scenario):
        return scenario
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
