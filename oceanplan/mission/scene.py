"""From a sense sweep to what the LLM planner reads: the scene in the vehicle's frame.

A sweep is a ring of camera views with world headings. Perception describes each view; this module
folds them into one `SceneDescription` relative to the vehicle's heading (front, left, right, back):
what is in view now, in the paper's words. Where things are in the world, and what ground has been
covered, is the belief map's (oceanplan/map).
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import replace

from oceanplan.types import LandscapeDescriptor, Observation, SceneDescription, area_of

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


def fold(
    views: Sequence[tuple[float, SceneDescription]], heading_deg: float, fov_deg: float = 80.0
) -> SceneDescription:
    """One scene from (offset, description) pairs: objects in the vehicle's frame (the most confident
    sighting of each class and area), and per area the landscape that the image thirds looking into
    it report most (each third votes with its confidence at its own direction: the view's offset plus
    a third of the field of view for the outer thirds), so no single third decides an area."""
    best: dict[tuple[str, str], Observation] = {}
    votes: dict[str, defaultdict[str, float]] = {}  # area -> landscape kind -> summed confidence
    third = math.radians(fov_deg) / 3.0
    for offset, scene in views:
        for obs in scene.objects:
            seen = _in_vehicle_frame(obs, offset)
            if seen is not None and best.get((seen.label, seen.area), seen).confidence <= seen.confidence:
                best[(seen.label, seen.area)] = seen
        for d in scene.landscapes:
            direction = offset + THIRD_OFFSETS.get(d.area, 0.0) * third
            votes.setdefault(area_of(direction), defaultdict(float))[d.kind] += d.confidence
    landscapes = tuple(LandscapeDescriptor(max(kinds, key=kinds.__getitem__), area) for area, kinds in votes.items())
    return SceneDescription(tuple(best.values()), landscapes, heading_deg)
