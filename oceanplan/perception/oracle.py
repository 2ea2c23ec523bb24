"""ORACLE perception: the simulator's ground truth in place of the pixels, for ablations only.

Objects come from `world.objects_in_view` (a segmentation render of the same view, pixels nearer than the
visibility range) and landscapes from the terrain's region map where each third of the view points. The
frame passed in only sets the image size; its pixels are never read. Every landscape text and the
backend's `source` say "ground truth", so no result can pass for the embedded detector's.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from oceanplan.config import VLMConfig
from oceanplan.perception.classes import object_classes
from oceanplan.perception.geometry import category, seen_below
from oceanplan.perception.landscape import KIND_WORDS, THIRDS
from oceanplan.types import LandscapeDescriptor, Observation, SceneDescription

LOOK_AHEAD_M = 15.0
"""How far ahead the landscape of each third is read from the region map."""
RAY_STEP_M = 0.2


def seabed_kinds(world, yaw: float, pitch: float, reach_m: float) -> tuple[str | None, ...]:
    """The region kind where the centre ray of each third (left, front, right) of a camera at `yaw`, `pitch`
    (rad, on the nose) first meets the seabed, None where it does not within `reach_m`: what a frame
    looking down at the seabed shows in each third (benchmarks, tests)."""
    from sim.render import Camera
    from sim.terrain import REGION_KINDS

    x, y, z, _, vpitch, vyaw = world.ground_truth().pose
    half = 0.5 * world.params.length_m
    eye = np.array(
        [
            x + half * math.cos(vpitch) * math.cos(vyaw),
            y + half * math.cos(vpitch) * math.sin(vyaw),
            z + half * math.sin(vpitch),
        ]
    )
    fwd, right, _ = (np.array(v) for v in Camera.frame(yaw, pitch))
    t = math.tan(math.radians(world.scenario.camera_fov_deg) / 2.0)
    out = []
    for u in (-2.0 / 3.0, 0.0, 2.0 / 3.0):  # the thirds' centre columns in normalised image coordinates
        ray = fwd + u * t * right
        ray /= np.linalg.norm(ray)
        kind = None
        for step in np.arange(RAY_STEP_M, reach_m, RAY_STEP_M):
            px, py, pz = eye + step * ray
            if pz <= world.heights.height_at(px, py):
                kind = REGION_KINDS[int(world.terrain.region(px, py))]
                break
        out.append(kind)
    return tuple(out)


class GroundTruthPerception:
    """Reads `world` (a sim.OceanWorld): ground truth, labelled as such."""

    name = "oracle"
    source = "simulator ground truth"

    def __init__(self, world, config: VLMConfig, knowledge: str = "") -> None:
        """`knowledge`: the knowledge file whose targets' close distances apply (empty: the shipped one)."""
        self.world = world
        self.config = config
        self.close_m = {c.name: c.close_m for c in object_classes(knowledge)}

    def detect(
        self, rgb: np.ndarray, heading_offset: float = 0.0, pitch_offset: float = 0.0
    ) -> tuple[Observation, ...]:
        """The objects a frame of this size taken now, turned by `heading_offset` and pitched by `pitch_offset`
        (rad) from the nose, shows, as ground truth."""
        h, w = rgb.shape[:2]
        least = max(3, round(self.config.min_area * w * h))
        seen: dict[str, Observation] = {}
        for v in self.world.objects_in_view(w, h, heading_offset, pitch_offset):  # nearest first: one per class
            if v.pixels >= least and v.kind not in seen and v.kind in self.close_m:
                seen[v.kind] = Observation(v.kind, category(self.close_m[v.kind], v.bbox, (w, h), v.distance_m), 1.0)
        return tuple(seen.values())

    def _offset(self, heading_deg: float | None) -> float:
        """A sweep's views are described after the sweep, the vehicle facing its start: the view at compass
        `heading_deg` is turned by this from the nose now (0 when None: straight ahead)."""
        if heading_deg is None:
            return 0.0
        return math.remainder(math.radians(heading_deg) - self.world.ground_truth().pose[5], 2 * math.pi)

    def landscapes(self, heading_deg: float | None = None) -> tuple[LandscapeDescriptor, ...]:
        """The region map LOOK_AHEAD_M out along each third of a view at compass `heading_deg` (a sweep's
        views all point elsewhere than the vehicle); the vehicle's own yaw when None."""
        from sim.terrain import REGION_KINDS

        x, y, _, _, _, yaw = self.world.ground_truth().pose
        if heading_deg is not None:
            yaw = math.radians(heading_deg)
        half = math.radians(self.config.fov_deg) / 3.0  # the centres of the outer thirds
        out = []
        for (area, phrase), offset in zip(THIRDS, (half, 0.0, -half)):
            a = yaw + offset
            kind = REGION_KINDS[
                int(self.world.terrain.region(x + LOOK_AHEAD_M * math.cos(a), y + LOOK_AHEAD_M * math.sin(a)))
            ]
            words = KIND_WORDS[kind]
            out.append(LandscapeDescriptor(words, area, f"a {words} {phrase} (ground truth)", 1.0))
        return tuple(out)

    def describe(
        self,
        rgb: np.ndarray,
        heading_deg: float | None = None,
        seabed: np.ndarray | None = None,
        seabed_pitch_deg: float | None = None,
    ) -> SceneDescription:
        """Ground truth of the view at `heading_deg` and, when `seabed` is given, of the same view pitched by
        `seabed_pitch_deg` below it; like `rgb`'s, the seabed frame's pixels are never read."""
        offset = self._offset(heading_deg)

        def at_heading(found: tuple[Observation, ...]) -> tuple[Observation, ...]:
            return tuple(replace(o, heading_deg=heading_deg) for o in found)

        objects = at_heading(self.detect(rgb, offset))
        if seabed is not None and seabed_pitch_deg is not None:
            objects = seen_below(objects, at_heading(self.detect(seabed, offset, math.radians(seabed_pitch_deg))))
        return SceneDescription(objects, self.landscapes(heading_deg), heading_deg)
