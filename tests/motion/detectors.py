"""A ground-truth detector: the simulator's segmentation render mapped to the paper's position
categories, for executor tests that must not depend on perception's accuracy."""

from __future__ import annotations

from oceanplan.types import Observation
from sim import OceanWorld

CLOSE_M = {"coral_reef": 6.0, "glider": 4.0, "warship": 10.0}


def category(kind: str, bbox: tuple[int, int, int, int], w: int, h: int, distance_m: float) -> str:
    if distance_m <= CLOSE_M[kind]:
        return "close"
    u = (bbox[0] + bbox[2] + 1) / w - 1.0
    v = (bbox[1] + bbox[3] + 1) / h - 1.0
    if max(abs(u), abs(v)) <= 1 / 3:
        return "center-far"
    if abs(u) >= abs(v):
        return "right-far" if u > 0 else "left-far"
    return "bottom-far" if v > 0 else "top-far"


class GroundTruthDetector:
    """Labels a frame with ``world.objects_in_view`` for the view the executor says it took (kind as label,
    like the shipped targets)."""

    def __init__(self, world: OceanWorld):
        self.world, self.calls = world, 0

    def __call__(self, rgb, heading_offset: float = 0.0, pitch_offset: float = 0.0):
        self.calls += 1
        h, w = rgb.shape[:2]
        return tuple(
            Observation(o.kind, category(o.kind, o.bbox, w, h, o.distance_m))
            for o in self.world.objects_in_view(w, h, heading_offset, pitch_offset)
        )
