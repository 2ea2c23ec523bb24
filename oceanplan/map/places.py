"""Candidate places for the language model: few, named stably, described in words.

A place is a block of a fixed coarse grid (`BLOCK_M`, about one sense sweep across), named
`region_<i>_<j>` by its column i (east) and row j (north) from the map's south-west corner, so
`(explored region_12_7)` means the same patch of seabed in every phase. Candidates are frontier
patches (unexplored blocks at the edge of seen ground, grouped by connectivity and compass octant),
landscape patches (unexplored ground whose believed landscape is clear, beyond the frontier), the
blocks holding the most target probability anywhere (so a far, rich place can win), and sightings;
each scored by the probability a visit finds per second spent (search theory's rate):
pd * mass / (distance / speed + look_s), where mass is what the place's block holds.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace

import cv2
import numpy as np

from oceanplan.errors import InputError
from oceanplan.map.belief import CONTACT_RADIUS_M, DEPTH_TRENDS, BeliefMap, Sighting

LOOK_S = 30.0
"""What searching a place costs beyond the travel: a phase's sweep, planning and its shortest leg."""
BLOCK_M = 50.0
"""Edge of a named block (m): about the sense sweep's footprint across."""
EXPLORED_AT = 0.6
"""A block is explored once this share of its cells was covered."""
SURE = 0.55
"""A believed landscape or depth trend is put in words when it is at least this probable."""
MAX_SIGHTINGS = 3
"""Sightings take at most this many of the k places (the newest, one per label): one for each target class
of the shipped knowledge, so that a compound command's later target, seen while searching for an earlier
one, is still offered when its turn comes."""
COMPASS = ("north", "north-east", "east", "south-east", "south", "south-west", "west", "north-west")
TREND_WORDS = {"deeper seabed": "deepening seabed", "shallower seabed": "rising seabed", "level seabed": "level seabed"}
_NAME = re.compile(r"region_(\d+)_(\d+)")


@dataclass(frozen=True)
class Place:
    """A place the LLM planner may choose, as a PDDL area object with the words that describe it."""

    name: str
    x: float
    y: float
    kind: str
    """'frontier', 'landscape', 'sighting'; strategies add their own ('waypoint', 'direction')."""
    area_m2: float
    probability: float
    """Target probability mass the place's patch holds."""
    distance_m: float
    bearing_deg: float
    """Compass bearing from the vehicle (0 = north, clockwise)."""
    text: str
    score: float = 0.0
    """pd * (mass of the block a visit searches) / (travel + look seconds): probability found per second."""
    label: str = ""
    """For a sighting: the class seen there."""
    words: str = ""
    """What the place is, without where it lies, its size or its probability ('an unexplored narrow
    canyon on deepening seabed'): the same from phase to phase, so what is matched against it (the
    knowledge hints) is encoded once. Empty: `text`."""

    @property
    def about(self) -> str:
        """The place's `words`, or its `text` where it was given none."""
        return self.words or self.text


def name_of(bi: int, bj: int) -> str:
    return f"region_{bi}_{bj}"


def place(name: str, *, block_m: float = BLOCK_M, size_m: float | None = None) -> tuple[float, float]:
    """The centre (x, y) of a named block (clipped into the map when `size_m` is given)."""
    m = _NAME.fullmatch(name)
    if m is None:
        raise InputError(f"{name!r} is not a place name like 'region_12_7'", where="places")
    x, y = (int(m.group(1)) + 0.5) * block_m, (int(m.group(2)) + 0.5) * block_m
    if size_m is not None:
        if x - 0.5 * block_m >= size_m or y - 0.5 * block_m >= size_m:
            raise InputError(f"{name!r} lies outside the {size_m:g} m map", where="places")
        x, y = min(x, 0.5 * (x - 0.5 * block_m + size_m)), min(y, 0.5 * (y - 0.5 * block_m + size_m))
    return x, y


def bearing_deg(x: float, y: float, tx: float, ty: float) -> float:
    """Compass bearing (0 = north, clockwise) from (x, y) to (tx, ty)."""
    return (90.0 - math.degrees(math.atan2(ty - y, tx - x))) % 360.0


def where_words(distance_m: float, bearing: float) -> str:
    if distance_m < 15.0:
        return "here"
    far = f"{distance_m / 1000:.1f} km" if distance_m >= 995 else f"{round(distance_m, -1):.0f} m"
    return f"about {far} {COMPASS[int(((bearing + 22.5) % 360) // 45)]}"


class Blocks:
    """Per-block summaries of the map: coverage share, target mass, mean landscape and depth belief."""

    def __init__(self, bm: BeliefMap, block_m: float = BLOCK_M) -> None:
        f = block_m / bm.cell_m
        if abs(f - round(f)) > 1e-6 or f < 1:
            raise InputError(f"block {block_m!r} m is not a whole number of {bm.cell_m:g} m cells", where="places")
        self.f = f = round(f)
        self.bm, self.block_m = bm, block_m
        self.nb = nb = -(-bm.n // f)
        pad = nb * f - bm.n

        def total(a: np.ndarray) -> np.ndarray:
            """Sums over blocks (cv2's area resampling is the mean over whole f x f squares); the K planes of
            an (n, n, K) array in one call, each resampled as on its own."""
            if pad:
                a = np.pad(a, ((0, pad), (0, pad)) + ((0, 0),) * (a.ndim - 2))
            means = cv2.resize(a, (nb, nb), interpolation=cv2.INTER_AREA).reshape(nb, nb, *a.shape[2:])
            return means.astype(np.float64) * (f * f)

        self.cells = total(np.ones((bm.n, bm.n), np.float32))
        self.coverage = total(bm.covered.astype(np.float32)) / self.cells
        prob = bm.probability
        self.mass = total(prob)
        # what a visit is worth: the mass of the block and its neighbours (~150 m), the ground a search
        # there goes on to cover, so a big unexplored region beats a sliver left between two sweeps
        self.reach = cv2.boxFilter(self.mass, -1, (3, 3), normalize=False, borderType=cv2.BORDER_CONSTANT)
        self.landscape = total(bm.landscape_belief()) / self.cells[..., None]
        self.depth = total(bm.depth_belief()) / self.cells[..., None]
        self.area = self.cells * bm.cell_m**2
        span = np.minimum((np.arange(nb) + 1) * block_m, bm.size_m) + np.arange(nb) * block_m
        self.cx = 0.5 * span  # centre of each block's part inside the map, along either axis
        # where a visit goes: the centre of the block's target probability, which leaves the ground seen
        # already (a partly explored block is searched where it is not yet)
        held = np.maximum(self.mass, 1e-300)
        self.vx = np.where(self.mass > 0, total(prob * bm.centres[None, :]) / held, self.cx[None, :])
        self.vy = np.where(self.mass > 0, total(prob * bm.centres[:, None]) / held, self.cx[:, None])

    @property
    def explored(self) -> np.ndarray:
        return self.coverage >= EXPLORED_AT

    def frontier(self) -> np.ndarray:
        """Unexplored blocks partly seen, or next to explored ones."""
        grown = cv2.dilate(self.explored.astype(np.uint8), np.ones((3, 3), np.uint8)) > 0
        return ~self.explored & ((self.coverage > 0) | grown)

    def words(self, bj: int, bi: int) -> str:
        """'an unexplored narrow canyon on deepening seabed' for one block."""
        cov = self.coverage[bj, bi]
        state = "an unexplored" if cov == 0 else ("a partly explored" if cov < EXPLORED_AT else "an explored")
        land = self.landscape[bj, bi]
        noun = self.bm.kinds[int(land.argmax())] if land.max() >= SURE else "seabed"
        depth = self.depth[bj, bi]
        trend = TREND_WORDS[DEPTH_TRENDS[int(depth.argmax())]] if depth.max() >= SURE else ""
        if noun == "seabed":
            return f"{state} {trend or noun}"
        return f"{state} {noun}" + (f" on {trend}" if trend else "")


def _ha(area_m2: float) -> str:
    ha = area_m2 / 1e4
    return f"{ha:.2g} ha" if ha < 10 else f"{ha:.0f} ha"


def _make(
    blocks: Blocks, members: np.ndarray, kind: str, x: float, y: float, pd: float, speed_mps: float, look_s: float
) -> Place:
    """The place of a patch (boolean block mask): its best block to visit by rate, named by that block."""
    at = np.nonzero(members)  # the blocks in the mask's order, found once for every array indexed
    mass = blocks.mass[at]
    dist = np.hypot(blocks.vx[at] - x, blocks.vy[at] - y)
    rate = pd * blocks.reach[at] / (dist / speed_mps + look_s)
    best = int(rate.argmax())
    bj, bi = int(at[0][best]), int(at[1][best])
    px, py, d = float(blocks.vx[bj, bi]), float(blocks.vy[bj, bi]), float(dist[best])
    b = bearing_deg(x, y, px, py)
    area, held = float(blocks.area[at].sum()), float(mass.sum())
    words = blocks.words(bj, bi)
    text = f"{words} {where_words(d, b)}, {_ha(area)}, {100 * held:.2g} % of the target probability"
    return Place(name_of(bi, bj), px, py, kind, area, held, d, b, text, float(rate[best]), words=words)


def _patches(mask: np.ndarray, octant: np.ndarray, key: np.ndarray | None = None) -> list[np.ndarray]:
    """Connected patches of `mask`, split by compass octant from the vehicle (and by `key` when given)."""
    out = []
    label = octant if key is None else octant * 64 + key
    for value in np.unique(label[mask]):
        part = (mask & (label == value)).astype(np.uint8)
        count, comp = cv2.connectedComponents(part, connectivity=8)
        out += [comp == i for i in range(1, count)]
    return out


def candidates(
    belief_map: BeliefMap,
    x: float,
    y: float,
    *,
    k: int = 6,
    speed_mps: float = 1.5,
    look_s: float = LOOK_S,
    revisit: bool = False,
    block_m: float = BLOCK_M,
) -> tuple[Place, ...]:
    """Up to k places, best first by probability found per second. Explored blocks are offered only
    with `revisit` (everything seen: look again where the target is still most probable)."""
    blocks = Blocks(belief_map, block_m)
    pd, nb = belief_map.pd, blocks.nb
    bx, by = np.meshgrid(blocks.cx, blocks.cx)
    octant = (((90.0 - np.degrees(np.arctan2(by - y, bx - x))) % 360.0 + 22.5) // 45).astype(int) % 8
    frontier = blocks.frontier()
    land = blocks.landscape
    sure = ~blocks.explored & ~frontier & (land.max(axis=2) >= SURE)
    places = [_make(blocks, m, "frontier", x, y, pd, speed_mps, look_s) for m in _patches(frontier, octant)]
    places += [
        _make(blocks, m, "landscape", x, y, pd, speed_mps, look_s) for m in _patches(sure, octant, land.argmax(axis=2))
    ]
    # the richest blocks anywhere (a far, rich place can win) and the best by rate, each on its own
    taken = frontier | sure
    open_ = ~taken if revisit else ~taken & ~blocks.explored
    dist = np.hypot(blocks.vx - x, blocks.vy - y)
    rate = np.where(open_, pd * blocks.reach / (dist / speed_mps + look_s), -1.0)
    richest = np.argsort(np.where(open_, blocks.mass, -1.0), axis=None)[::-1][:k]
    for flat in dict.fromkeys([*richest.tolist(), *np.argsort(rate, axis=None)[::-1][:k].tolist()]):
        bj, bi = divmod(int(flat), nb)
        if open_[bj, bi]:
            one = np.zeros((nb, nb), bool)
            one[bj, bi] = True
            places.append(_make(blocks, one, "landscape", x, y, pd, speed_mps, look_s))
    places.sort(key=lambda p: -p.score)
    sightings = _sightings(blocks, x, y, speed_mps, look_s) + contact_places(
        belief_map, x, y, speed_mps=speed_mps, look_s=look_s, blocks=blocks
    )
    names = {p.name for p in sightings}
    chosen = sightings + [p for p in places if p.name not in names][: max(k - len(sightings), 0)]
    return tuple(sorted(chosen, key=lambda p: -p.score)[:k])


def _sightings(blocks: Blocks, x: float, y: float, speed_mps: float, look_s: float) -> list[Place]:
    """The newest sighting of each label (most confident among equals), at most MAX_SIGHTINGS, newest first."""
    bm = blocks.bm
    latest: dict[str, Sighting] = {}
    for s in sorted(bm.sightings, key=lambda s: (s.time_s, s.confidence)):
        latest[s.label] = s
    out: list[Place] = []
    for s in sorted(latest.values(), key=lambda s: -s.time_s)[:MAX_SIGHTINGS]:
        p = place_at(
            bm,
            s.x,
            s.y,
            x,
            y,
            "sighting",
            f"the {s.label.replace('_', ' ')} seen (confidence {s.confidence:.2f})",
            speed_mps=speed_mps,
            look_s=look_s,
            blocks=blocks,
        )
        if p.name not in {q.name for q in out}:
            out.append(replace(p, label=s.label))
    return out


def contact_places(
    belief_map: BeliefMap,
    x: float,
    y: float,
    *,
    speed_mps: float = 1.5,
    look_s: float = LOOK_S,
    block_m: float = BLOCK_M,
    blocks: Blocks | None = None,
) -> list[Place]:
    """The sonar contacts no camera has looked at, best first, at most MAX_SIGHTINGS, one per block. A
    contact's probability is the posterior mass on its spot, its score that mass found per second (a
    camera at the spot sees all of it, unlike a block's visit, scored by the ground around it)."""
    blocks = blocks or Blocks(belief_map, block_m)
    out: dict[str, Place] = {}
    for c in belief_map.pending():
        p = place_at(
            belief_map,
            c.x,
            c.y,
            x,
            y,
            "contact",
            f"a sonar contact standing {c.height_m:.0f} m off the seabed, not looked at yet:",
            speed_mps=speed_mps,
            look_s=look_s,
            blocks=blocks,
        )
        mass = belief_map.mass_near(c.x, c.y, CONTACT_RADIUS_M)
        p = replace(p, probability=mass, score=belief_map.pd * mass / (p.distance_m / speed_mps + look_s))
        if p.name not in out or p.score > out[p.name].score:
            out[p.name] = p
    return sorted(out.values(), key=lambda p: -p.score)[:MAX_SIGHTINGS]


def block_rate(place: Place, pd: float, speed_mps: float = 1.5, look_s: float = LOOK_S) -> float:
    """What a visit to `place` finds per second counting its own patch's mass only (no ground around it)."""
    return pd * place.probability / (place.distance_m / speed_mps + look_s)


def place_at(
    belief_map: BeliefMap,
    tx: float,
    ty: float,
    x: float,
    y: float,
    kind: str,
    text: str = "",
    *,
    speed_mps: float = 1.5,
    look_s: float = LOOK_S,
    block_m: float = BLOCK_M,
    blocks: Blocks | None = None,
) -> Place:
    """A place at a given point (a pattern's waypoint, a sighting), named by the block holding it, seen
    from the vehicle at (x, y); `text` leads its words."""
    blocks = blocks or Blocks(belief_map, block_m)
    size = belief_map.size_m
    tx, ty = min(max(tx, 0.0), size - 1e-6), min(max(ty, 0.0), size - 1e-6)
    bi, bj = int(tx // blocks.block_m), int(ty // blocks.block_m)
    d, b = math.hypot(tx - x, ty - y), bearing_deg(x, y, tx, ty)
    mass = float(blocks.mass[bj, bi])
    lead = text or blocks.words(bj, bi)
    rate = belief_map.pd * float(blocks.reach[bj, bi]) / (d / speed_mps + look_s)
    area = float(blocks.area[bj, bi])
    return Place(name_of(bi, bj), tx, ty, kind, area, mass, d, b, f"{lead} {where_words(d, b)}", rate, words=lead)


def explored_blocks(
    belief_map: BeliefMap, *, block_m: float = BLOCK_M, threshold: float = EXPLORED_AT
) -> tuple[str, ...]:
    """Names of the blocks whose coverage share reached `threshold`."""
    blocks = Blocks(belief_map, block_m)
    bj, bi = np.nonzero(blocks.coverage >= threshold)
    return tuple(name_of(int(i), int(j)) for j, i in zip(bj, bi))
