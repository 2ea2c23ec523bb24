"""Procedural worlds that obey — or, in one family, defy — the marine knowledge the planner is given.

``generate(family, seed)`` draws a whole :class:`~sim.spec.Scenario` (seabed, objects, start, current)
from ``numpy.random.default_rng([family index, seed])``, so a world is a pure function of
(family, seed). The seabed is a :class:`~sim.terrain.SlopeTerrain`: as on a real continental slope it
deepens toward canyon axes over hundreds of metres, and a reef's plain rises above its surroundings, so
depth under the vehicle (depth sensor + DVL altitude) is a cue far beyond the camera's 25 m.

Families (the target object's name in :data:`TARGETS`):

* ``wreck`` — 2-5 canyons, hills and plains; the warship lies on the floor of one canyon 200-1500 m
  from the start; a coral reef with a circling glider on a plain elsewhere.
* ``glider-reef`` — the target glider circles a coral reef on a bright plain raised 2.5 m above its
  surroundings, 200-1500 m from the start; other plains have no reef; in half the worlds a decoy glider
  lies beside a warship in a canyon within about 50 m of the start.
* ``against-knowledge`` — the warship lies on an open plain, not in a canyon, 150-600 m from the start,
  while canyons exist elsewhere: knowledge saying "wrecks lie in canyons" is wrong here.

Seeds (:data:`SEED_RANGES`): 0-9999 for development, 10000-19999 for validation, >= 100000 never used
while developing (held out for others' evaluation).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from sim.currents import CurrentSpec
from sim.objects import ObjectSpec
from sim.sensors import COMPASS_BIAS_DEG, NoiseSpec
from sim.spec import Scenario, ScenarioError, Start, check
from sim.terrain import REGION_KINDS, Canyon, RegionDisc, Rise, SlopeTerrain, axis_distance

SEED_RANGES: dict[str, tuple[int, int | None]] = {
    "development": (0, 9999),
    "validation": (10000, 19999),
    "held-out": (100000, None),
}
"""Inclusive seed ranges (None: no upper end). Tests and tuning use development seeds only; held-out
seeds (>= 100000) are never used while developing."""

CRUISE_DEPTH_M = 9.0
"""Start (and cruise) depth of every generated world."""
MAX_TARGET_ALTITUDE_M = 20.5
"""A target's seabed lies at most this far below cruise depth: the down-looking camera (60 degrees,
25 m visibility) sees it when the vehicle passes within about 15 m."""
REEF_RISE_M = 2.5
"""How much the reef's plain in ``glider-reef`` stands above the other plains (fading over 450 m)."""

TARGETS = {"wreck": "warship", "glider-reef": "glider", "against-knowledge": "warship"}
"""The name of the object each family's mission searches for."""


class _Redraw(Exception):
    """A draw broke a rule; the generator draws again from the same stream (still deterministic)."""


def _meander(rng: np.random.Generator, size: float, length: float, margin: float) -> tuple | None:
    """A meandering polyline of ``length`` m in 30 m steps, or None if it leaves the square."""
    x, y = rng.uniform(margin, size - margin, 2)
    heading, turn = rng.uniform(-math.pi, math.pi), 0.0
    pts = [(float(x), float(y))]
    for _ in range(max(2, round(length / 30.0))):
        turn = float(np.clip(0.8 * turn + rng.normal(0.0, 0.07), -0.2, 0.2))
        heading += turn
        x, y = x + 30.0 * math.cos(heading), y + 30.0 * math.sin(heading)
        if not (margin <= x <= size - margin and margin <= y <= size - margin):
            return None
        pts.append((float(x), float(y)))
    return tuple(pts)


def _canyons(rng: np.random.Generator, size: float, lo: int, hi: int, apart_m: float = 250.0) -> list[Canyon]:
    """``lo``..``hi`` canyons 300-1200 m long and 40-80 m wide, at least ``apart_m`` from each other."""
    want = int(rng.integers(lo, hi + 1))
    canyons: list[Canyon] = []
    for _ in range(300):
        if len(canyons) == want:
            break
        length, width = rng.uniform(300.0, 1200.0), rng.uniform(40.0, 80.0)
        axis = _meander(rng, size, length, 150.0)
        if axis is not None and bool((axis_distance(canyons, *np.transpose(axis)) >= apart_m).all()):
            canyons.append(Canyon(axis, float(width)))
    if len(canyons) < lo:
        raise _Redraw
    return canyons


def _on_axis(rng: np.random.Generator, canyon: Canyon) -> tuple[float, float, float]:
    """A point on a canyon's axis at least 60 m from its ends, and a yaw along the channel there."""
    pts = np.asarray(canyon.axis)
    seg = np.hypot(*np.diff(pts, axis=0).T)
    s = rng.uniform(60.0, seg.sum() - 60.0)
    k = int(np.searchsorted(np.cumsum(seg), s))
    f = (s - (np.cumsum(seg)[k] - seg[k])) / seg[k]
    (ax, ay), (bx, by) = pts[k], pts[k + 1]
    yaw = math.atan2(by - ay, bx - ax) + rng.uniform(-0.15, 0.15) + (math.pi if rng.random() < 0.5 else 0.0)
    return float(ax + f * (bx - ax)), float(ay + f * (by - ay)), float(math.remainder(yaw, 2 * math.pi))


def _spot(
    rng: np.random.Generator, size: float, margin: float, ok: Callable[[float, float], bool], tries: int = 400
) -> tuple[float, float]:
    """A uniform point at least ``margin`` inside the square for which ``ok`` holds."""
    for _ in range(tries):
        x, y = (float(v) for v in rng.uniform(margin, size - margin, 2))
        if ok(x, y):
            return x, y
    raise _Redraw


def _around(
    rng: np.random.Generator,
    cx: float,
    cy: float,
    r_lo: float,
    r_hi: float,
    size: float,
    margin: float,
    ok: Callable[[float, float], bool] = lambda x, y: True,
    tries: int = 400,
) -> tuple[float, float]:
    """A point ``r_lo``..``r_hi`` m from (cx, cy) at a uniform bearing, inside the square, ``ok``."""
    for _ in range(tries):
        r, a = rng.uniform(r_lo, r_hi), rng.uniform(-math.pi, math.pi)
        x, y = cx + r * math.cos(a), cy + r * math.sin(a)
        if margin <= x <= size - margin and margin <= y <= size - margin and ok(x, y):
            return float(x), float(y)
    raise _Redraw


def _reef_with_glider(rng: np.random.Generator, x: float, y: float, glider: str) -> tuple[ObjectSpec, ObjectSpec]:
    """A coral reef and a glider circling it on a 12 m loop of six waypoints."""
    phase = rng.uniform(0.0, 2 * math.pi)
    loop = [
        (x + 12.0 * math.cos(phase + k * math.pi / 3), y + 12.0 * math.sin(phase + k * math.pi / 3)) for k in range(6)
    ]
    yaw = math.remainder(phase + 2 * math.pi / 3, 2 * math.pi)
    return (
        ObjectSpec("coral_reef", "reef", x, y),
        ObjectSpec("glider", glider, *loop[0], yaw=yaw, path=tuple(loop[1:]), speed_mps=float(rng.uniform(0.2, 0.35))),
    )


def _off_axes(canyons: list[Canyon], x: float, y: float, distance_m: float) -> bool:
    """Whether (x, y) lies at least ``distance_m`` from every canyon axis."""
    return bool(axis_distance(canyons, x, y) >= distance_m)


def _seabed(terrain: SlopeTerrain, x: float, y: float) -> float:
    return float(terrain.height(x, y))


def _open_plain(terrain: SlopeTerrain, x: float, y: float, radius_m: float) -> bool:
    """Whether the seeded landscape is already plain at (x, y) and on a ring of ``radius_m`` around it,
    so a plain disc placed there only tidies a natural plain instead of punching one into hills."""
    a = np.linspace(0.0, 2 * math.pi, 8, endpoint=False)
    xs, ys = np.r_[x, x + radius_m * np.cos(a)], np.r_[y, y + radius_m * np.sin(a)]
    return bool((terrain.region(xs, ys) == REGION_KINDS.index("plain")).all())


def _finish(
    family: str,
    seed: int,
    rng: np.random.Generator,
    terrain: SlopeTerrain,
    start: tuple[float, float],
    objects: list[ObjectSpec],
    what: str,
) -> Scenario:
    d = {o.name: math.dist(start, (o.x, o.y)) for o in objects}
    current = CurrentSpec((float(rng.uniform(-0.05, 0.05)), float(rng.uniform(-0.05, 0.05))), 0.05)
    return Scenario(
        name=f"procedural-{family}-{seed}",
        seed=seed,
        size_m=terrain.size_m,
        start=Start(*start, CRUISE_DEPTH_M, float(rng.uniform(-math.pi, math.pi))),
        description=f"procedural {family} world, seed {seed}: {len(terrain.canyons)} canyons; "
        f"{what} (the {TARGETS[family]} {d[TARGETS[family]]:.0f} m from the start)",
        objects=tuple(objects),
        current=current,
        terrain=terrain,
        noise=NoiseSpec(heading_bias_deg=COMPASS_BIAS_DEG),
    )


def _target_seen_from_cruise(terrain: SlopeTerrain, x: float, y: float) -> None:
    if -CRUISE_DEPTH_M - _seabed(terrain, x, y) > MAX_TARGET_ALTITUDE_M:
        raise _Redraw


def _slope(rng: np.random.Generator, size: float, lo: int, hi: int) -> tuple[list[Canyon], int, SlopeTerrain]:
    """Between `lo` and `hi` canyons, the terrain seed, and the seabed of the canyons alone."""
    canyons = _canyons(rng, size, lo, hi)
    tseed = int(rng.integers(2**30))
    return canyons, tseed, SlopeTerrain(tseed, size, tuple(canyons))


def _plain_centre(
    rng: np.random.Generator, size: float, canyons: list[Canyon], base: SlopeTerrain, margin_m: float, axis_m: float
) -> tuple[float, float]:
    """The middle of an open plain at least `axis_m` from every canyon axis."""
    return _spot(rng, size, margin_m, lambda x, y: _off_axes(canyons, x, y, axis_m) and _open_plain(base, x, y, 150.0))


def _reef_spot(
    rng: np.random.Generator,
    size: float,
    canyons: list[Canyon],
    base: SlopeTerrain,
    wreck: tuple[float, float],
    start: tuple[float, float],
    apart_m: float,
) -> tuple[float, float]:
    """Where the reef with its glider goes: on an open plain well off every canyon axis, at least
    `apart_m` from the wreck and 100 m from the start."""
    return _spot(
        rng,
        size,
        250.0,
        lambda x, y: (
            _off_axes(canyons, x, y, 350.0)
            and math.dist((x, y), wreck) >= apart_m
            and math.dist((x, y), start) >= 100.0
            and _open_plain(base, x, y, 100.0)
        ),
    )


def _wreck(rng: np.random.Generator, seed: int, size: float) -> Scenario:
    canyons, tseed, base = _slope(rng, size, 2, 5)
    wx, wy, yaw = _on_axis(rng, canyons[int(rng.integers(len(canyons)))])
    start = _around(rng, wx, wy, 200.0, 1500.0, size, 200.0)
    reef = _reef_spot(rng, size, canyons, base, (wx, wy), start, 300.0)
    terrain = SlopeTerrain(tseed, size, tuple(canyons), (RegionDisc("plain", *reef, 120.0),))
    _target_seen_from_cruise(terrain, wx, wy)
    objects = [ObjectSpec("warship", "warship", wx, wy, yaw=yaw), *_reef_with_glider(rng, *reef, "glider")]
    return _finish("wreck", seed, rng, terrain, start, objects, "the warship lies on a canyon floor")


def _glider_reef(rng: np.random.Generator, seed: int, size: float) -> Scenario:
    canyons, tseed, base = _slope(rng, size, 1, 3)
    centre = _plain_centre(rng, size, canyons, base, 450.0, 700.0)
    plains = [RegionDisc("plain", *centre, float(rng.uniform(200.0, 300.0)))]
    for _ in range(int(rng.integers(1, 4))):  # other plains, without reefs
        r = float(rng.uniform(150.0, 250.0))

        def apart(x: float, y: float, r: float = r) -> bool:
            return (
                math.dist((x, y), centre) >= 800.0
                and _off_axes(canyons, x, y, r + 100.0)
                and _open_plain(base, x, y, 0.6 * r)
            )

        spot = _spot(rng, size, 200.0, apart)
        plains.append(RegionDisc("plain", *spot, r))
    terrain = SlopeTerrain(tseed, size, tuple(canyons), tuple(plains), (Rise(*centre, 450.0, REEF_RISE_M),))
    # the reef sits on the raised plain, low enough that its coral stays below cruise depth
    reef = _around(rng, *centre, 0.0, 120.0, size, 250.0, lambda x, y: _seabed(terrain, x, y) <= -12.0)
    objects = list(_reef_with_glider(rng, *reef, "glider"))
    if rng.random() < 0.5:  # a decoy: a glider beside a wreck in a canyon near the start
        for _ in range(50):
            wx, wy, yaw = _on_axis(rng, canyons[int(rng.integers(len(canyons)))])
            try:
                start = _around(
                    rng,
                    wx,
                    wy,
                    25.0,
                    45.0,
                    size,
                    200.0,
                    lambda x, y: 215.0 <= math.dist((x, y), reef) <= 1485.0,
                    tries=20,
                )
                break
            except _Redraw:
                continue
        else:
            raise _Redraw
        side = 1.0 if rng.random() < 0.5 else -1.0
        gx, gy = wx - side * 9.0 * math.sin(yaw), wy + side * 9.0 * math.cos(yaw)
        objects += [
            ObjectSpec("warship", "warship", wx, wy, yaw=yaw),
            ObjectSpec("glider", "decoy_glider", gx, gy, yaw=float(rng.uniform(-math.pi, math.pi))),
        ]
        what = "the glider circles a reef on a raised plain; a decoy glider lies by a wreck near the start"
    else:
        start = _around(rng, *reef, 215.0, 1485.0, size, 200.0)  # the glider's 12 m loop stays in 200-1500 m
        what = "the glider circles a reef on a raised plain"
    return _finish("glider-reef", seed, rng, terrain, start, objects, what)


def _against_knowledge(rng: np.random.Generator, seed: int, size: float) -> Scenario:
    canyons, tseed, base = _slope(rng, size, 2, 4)
    centre = _plain_centre(rng, size, canyons, base, 400.0, 600.0)
    wx, wy = _around(rng, *centre, 0.0, 60.0, size, 300.0)
    start = _around(rng, wx, wy, 150.0, 600.0, size, 200.0)
    reef = _reef_spot(rng, size, canyons, base, (wx, wy), start, 400.0)
    plains = (RegionDisc("plain", *centre, float(rng.uniform(200.0, 300.0))), RegionDisc("plain", *reef, 120.0))
    terrain = SlopeTerrain(tseed, size, tuple(canyons), plains)
    _target_seen_from_cruise(terrain, wx, wy)
    objects = [
        ObjectSpec("warship", "warship", wx, wy, yaw=float(rng.uniform(-math.pi, math.pi))),
        *_reef_with_glider(rng, *reef, "glider"),
    ]
    return _finish(
        "against-knowledge", seed, rng, terrain, start, objects, "the warship lies on an open plain, not in a canyon"
    )


FAMILIES: dict[str, Callable[[np.random.Generator, int, float], Scenario]] = {
    "wreck": _wreck,
    "glider-reef": _glider_reef,
    "against-knowledge": _against_knowledge,
}
"""Family name -> generator ``(rng, seed, size_m) -> Scenario``; the order fixes each family's index."""


def generate(family: str, seed: int, size_m: float = 3000.0) -> Scenario:
    """The world of ``family`` for ``seed`` (see the module docstring), checked by :func:`sim.spec.check`.
    A draw that breaks a rule is redrawn from the same stream, so the result stays a function of
    (family, seed)."""
    if family not in FAMILIES:
        raise ScenarioError(f"unknown procedural family {family!r} (allowed: {', '.join(FAMILIES)})")
    if int(seed) < 0 or size_m < 1500.0:
        raise ScenarioError(
            f"procedural:{family}: expected a seed >= 0 and a size >= 1500 m, got seed {seed!r}, size {size_m!r}"
        )
    rng = np.random.default_rng([list(FAMILIES).index(family), int(seed)])
    for _ in range(100):
        try:
            return check(FAMILIES[family](rng, int(seed), float(size_m)))
        except (_Redraw, ScenarioError):
            continue
    raise ScenarioError(f"procedural:{family}: no valid world found for seed {seed}")
