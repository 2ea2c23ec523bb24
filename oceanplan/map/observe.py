"""The map update: what a sense sweep and the dead-reckoned track tell the belief map.

Each sense view is one camera footprint on the seabed (a sector of the camera's field of view, out to
what the seabed frame sees from this altitude within the visibility), carrying perception's landscape
descriptors for it; each object perception reports becomes a sighting at an estimated position along
the view's bearing. Depth and DVL altitude along the track are the seabed's depth: the slope beyond
the camera's reach.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from oceanplan.map.belief import BeliefMap
from oceanplan.types import SceneDescription

SEABED_FAR_PITCH_DEG = 20.0
"""The far edge of the seabed frame (pitched 60 degrees down, 80 degrees field of view) looks this far down."""
MIN_REACH_M = 20.0
"""A level frame shows what stands on the seabed this far, however low the vehicle is (within the visibility)."""
CLEAR_VIEW_M = 10.0
"""Within this of the visibility limit the seabed is seen worse: detection falls linearly to 0 at the limit."""
CLOSE_RANGE_M = 4.0
"""Estimated range of a sighting perception calls 'close'; the others lie at about half the footprint."""
THIRD_RAD = {"left-far": 1.0, "right-far": -1.0}
"""Where in the view a sighting lies, in thirds of the field of view from its centre (+ left)."""


def reach_m(altitude_m: float, visibility_m: float) -> float:
    """Horizontal reach of a view's footprint: the seabed within the visibility, as far as the seabed frame
    looks from this altitude (or the level frame's, close to the bottom)."""
    within = math.sqrt(max(visibility_m**2 - altitude_m**2, 0.0))
    return min(within, max(altitude_m / math.tan(math.radians(SEABED_FAR_PITCH_DEG)), MIN_REACH_M))


def detection(pd: float, altitude_m: float, visibility_m: float) -> float:
    """The chance one look detects a target on the seabed below: `pd` in clear view, less as the seabed
    nears the visibility limit, nothing beyond it (the camera sees water)."""
    return pd * min(max((visibility_m - altitude_m) / CLEAR_VIEW_M, 0.0), 1.0)


def landscape_evidence(scene: SceneDescription, kinds: Sequence[str]) -> dict[str, float] | None:
    """Perception's landscape descriptors of one view as class probabilities over the map's kinds."""
    weights = {k: 0.0 for k in kinds}
    for d in scene.landscapes:
        if d.kind in weights and d.distance_m == 0.0:
            weights[d.kind] += d.confidence
    total = sum(weights.values())
    return None if total <= 0 else {k: w / total for k, w in weights.items()}


def observe_views(
    belief: BeliefMap,
    views: Sequence,
    x: float,
    y: float,
    altitude_m: float,
    visibility_m: float,
    fov_deg: float,
    time_s: float,
) -> None:
    """Fold one sense sweep into the map: footprints, landscape evidence and sightings."""
    reach = reach_m(altitude_m, visibility_m) or MIN_REACH_M  # beyond the visibility: looked at, seen nothing
    pd = detection(belief.pd, altitude_m, visibility_m)
    third = math.radians(fov_deg) / 3
    for view in views:
        belief.look(
            x,
            y,
            view.heading,
            fov_deg,
            reach,
            landscape_evidence(view.scene, belief.kinds),
            time_s,
            sweep=time_s,
            pd=pd,
        )  # overlapping views of one sweep are one look per cell
        for obs in view.scene.objects:
            r = CLOSE_RANGE_M if obs.position == "close" else 0.5 * reach
            bearing = view.heading + THIRD_RAD.get(obs.position, 0.0) * third
            belief.sight(obs.label, x + r * math.cos(bearing), y + r * math.sin(bearing), obs.confidence, time_s)
