"""From a sense sweep to what the LLM planner reads: the scene in the vehicle's frame, and explored areas.

A sweep is a ring of camera views with world headings. Perception describes each view; this module
folds them into one `SceneDescription` relative to the vehicle's heading (front, left, right, back),
and remembers, in dead-reckoned world coordinates, where sweeps were taken so that "explored" stays
true after the vehicle has moved and turned (the LLM planner's areas are relative), and where each
landscape was seen, so that a promising landscape left behind is offered again from wherever the
vehicle is: the visibility range is 25 m, the ocean kilometres wide.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

from oceanplan.types import LandscapeDescriptor, Observation, SceneDescription, area_of

AREA_OFFSETS = {"front": 0.0, "left": math.pi / 2, "right": -math.pi / 2, "back": math.pi}
THIRD_OFFSETS = {"left": 1.0, "front": 0.0, "right": -1.0}
"""Where an image third looks, in thirds of the field of view from the view's centre (+ left)."""


def _in_vehicle_frame(obs: Observation, offset: float) -> Observation | None:
    """An object seen in a turned view, with the position category it has from the vehicle's bow."""
    area = area_of(offset)
    if obs.position == "close" or (area == "front" and abs(offset) < 1e-6):
        return obs
    if area == "back":
        return None  # behind the vehicle: no position category describes it; the next sweep will
    if area == "front":
        return replace(obs, position="left-far" if offset > 0 else "right-far")
    return replace(obs, position=f"{area}-far")


def fold(views: Sequence[tuple[float, SceneDescription]], heading_deg: float,
         fov_deg: float = 80.0) -> SceneDescription:
    """One scene from (offset, description) pairs: objects in the vehicle's frame (the most confident
    sighting of each class and area), and per area the landscape that the image thirds looking into
    it report most (each third votes with its confidence at its own direction: the view's offset plus
    a third of the field of view for the outer thirds), so no single third decides an area."""
    best: dict[tuple[str, str], Observation] = {}
    votes: dict[str, Counter] = {}
    third = math.radians(fov_deg) / 3.0
    for offset, scene in views:
        for obs in scene.objects:
            seen = _in_vehicle_frame(obs, offset)
            if seen is not None and best.get((seen.label, seen.area), seen).confidence <= seen.confidence:
                best[(seen.label, seen.area)] = seen
        for d in scene.landscapes:
            direction = offset + THIRD_OFFSETS.get(d.area, 0.0) * third
            votes.setdefault(area_of(direction), Counter())[d.kind] += d.confidence
    landscapes = tuple(LandscapeDescriptor(counter.most_common(1)[0][0], area) for area, counter in votes.items())
    return SceneDescription(tuple(best.values()), landscapes, heading_deg)


@dataclass
class ExploredMemory:
    """Dead-reckoned points where sweeps were taken; an area is explored when navigating into it
    would lead back within `radius_m` of one of them."""

    leg_m: float
    radius_m: float
    points: list[tuple[float, float]] = field(default_factory=list)

    def add(self, x: float, y: float) -> None:
        self.points.append((x, y))

    def explored(self, x: float, y: float, heading: float) -> frozenset[str]:
        """Areas whose leg ends near a sensed point; when all four do, the one ending farthest from
        any stays open, so there is always somewhere to go (a second look at the least-seen side)."""
        gaps = {}
        for area, offset in AREA_OFFSETS.items():
            tx = x + self.leg_m * math.cos(heading + offset)
            ty = y + self.leg_m * math.sin(heading + offset)
            gaps[area] = min((math.hypot(tx - px, ty - py) for px, py in self.points), default=math.inf)
        areas = {a for a, gap in gaps.items() if gap < self.radius_m}
        if len(areas) == len(AREA_OFFSETS):
            areas.discard(max(gaps, key=gaps.get))
        return frozenset(areas)

    def covers(self, x: float, y: float) -> bool:
        """Whether a sweep was taken within `radius_m` of (x, y)."""
        return any(math.hypot(x - px, y - py) < self.radius_m for px, py in self.points)


def area_towards(x: float, y: float, heading: float, tx: float, ty: float) -> str:
    """The vehicle-relative area whose leg heads most nearly towards (tx, ty)."""
    return area_of(math.atan2(ty - y, tx - x) - heading)


@dataclass(frozen=True)
class Glimpse:
    """A landscape seen in one phase, placed where a leg into its area would have ended."""

    x: float
    y: float
    kind: str
    phase: int


@dataclass
class LandscapeMemory:
    """Landscapes seen in earlier sweeps, in dead-reckoned world coordinates. Those not explored yet
    (no sweep taken near them since) come back each phase as descriptors with their distance."""

    explored: ExploredMemory
    range_m: float
    glimpses: list[Glimpse] = field(default_factory=list)

    def add(self, scene: SceneDescription, x: float, y: float, heading: float, phase: int) -> None:
        leg = self.explored.leg_m
        for d in scene.landscapes:
            if d.distance_m == 0.0:
                a = heading + AREA_OFFSETS[d.area]
                self.glimpses.append(Glimpse(x + leg * math.cos(a), y + leg * math.sin(a), d.kind, phase))

    def recall(self, x: float, y: float, heading: float) -> tuple[LandscapeDescriptor, ...]:
        """Per area and kind, the nearest unexplored glimpse within `range_m`, as a remembered descriptor."""
        # explored ground only grows: a glimpse swept over once is dropped for good
        self.glimpses = [g for g in self.glimpses if not self.explored.covers(g.x, g.y)]
        nearest: dict[tuple[str, str], tuple[float, Glimpse]] = {}
        for g in self.glimpses:
            distance = math.hypot(g.x - x, g.y - y)
            if distance > self.range_m:
                continue
            key = (area_towards(x, y, heading, g.x, g.y), g.kind)
            if key not in nearest or distance < nearest[key][0]:
                nearest[key] = (distance, g)
        return tuple(LandscapeDescriptor(g.kind, area, distance_m=round(max(distance, 1.0), 1), seen_phase=g.phase)
                     for (area, _), (distance, g) in sorted(nearest.items(), key=lambda kv: kv[1][0]))
