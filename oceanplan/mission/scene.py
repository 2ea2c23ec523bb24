"""From a sense sweep to what the LLM planner reads: the scene in the vehicle's frame, and explored areas.

A sweep is a ring of camera views with world headings. Perception describes each view; this module
folds them into one `SceneDescription` relative to the vehicle's heading (front, left, right, back),
and remembers, in dead-reckoned world coordinates, where sweeps were taken so that "explored" stays
true after the vehicle has moved and turned (the LLM planner's areas are relative).
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

from oceanplan.types import LandscapeDescriptor, Observation, SceneDescription

AREA_OFFSETS = {"front": 0.0, "left": math.pi / 2, "right": -math.pi / 2, "back": math.pi}


def area_of(offset: float) -> str:
    """The vehicle-relative area a view offset (rad, + left) looks into."""
    deg = math.degrees(math.remainder(offset, 2 * math.pi))
    if abs(deg) <= 45.0:
        return "front"
    if abs(deg) >= 135.0:
        return "back"
    return "left" if deg > 0 else "right"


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


def fold(views: Sequence[tuple[float, SceneDescription]], heading_deg: float) -> SceneDescription:
    """One scene from (offset, description) pairs: objects in the vehicle's frame (the most confident
    sighting of each class and area), and per area the landscape most views there report."""
    best: dict[tuple[str, str], Observation] = {}
    kinds: dict[str, Counter] = {}
    for offset, scene in views:
        for obs in scene.objects:
            seen = _in_vehicle_frame(obs, offset)
            if seen is not None and best.get((seen.label, seen.area), seen).confidence <= seen.confidence:
                best[(seen.label, seen.area)] = seen
        centre = [d for d in scene.landscapes if d.area == "front"] or list(scene.landscapes)
        for d in centre:
            kinds.setdefault(area_of(offset), Counter())[d.kind] += 1
    landscapes = tuple(LandscapeDescriptor(counter.most_common(1)[0][0], area)
                       for area, counter in kinds.items())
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
