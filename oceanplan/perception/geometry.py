"""Where an object is: the paper's relative-position categories, from a box in the image.

'close' means nearer than CLOSE_M for the object's class; the detector judges it from the object's apparent
size, with a threshold per class fitted on the reference views. Otherwise the box
centre's offset (u, v) from the image centre, each in [-1, 1], picks the sector: within the central
third on both axes is 'center-far'; outside it the larger offset decides left/right or top/bottom.
"""

from __future__ import annotations

import math

import numpy as np

from oceanplan.perception.references import CLASSES, References

CLOSE_M = {"coral_reef": 6.0, "glider": 4.0, "warship": 10.0}
"""Distance (to the nearest visible surface) within which an object counts as 'close': a few vehicle
lengths, where the approach action stops and capture begins."""
CENTER = 1.0 / 3.0


def sector(bbox: tuple[int, int, int, int], frame: tuple[int, int]) -> str:
    """The far category of a box (x0, y0, x1, y1, inclusive, y down) in a frame (w, h)."""
    x0, y0, x1, y1 = bbox
    w, h = frame
    u = (x0 + x1 + 1) / w - 1.0
    v = (y0 + y1 + 1) / h - 1.0
    if max(abs(u), abs(v)) <= CENTER:
        return "center-far"
    if abs(u) >= abs(v):
        return "right-far" if u > 0 else "left-far"
    return "bottom-far" if v > 0 else "top-far"


def apparent_deg(pixels: int, frame: tuple[int, int], fov_deg: float) -> float:
    """An object's apparent size: the side of a square of its pixel area, as an angle (degrees). Unlike a
    box side it barely changes with the object's heading, and it does not shrink at the frame edge."""
    return fov_deg * math.sqrt(pixels / (frame[0] * frame[1]))


def box_deg(bbox: tuple[int, int, int, int], frame: tuple[int, int], fov_deg: float) -> float:
    """The box's height as an angle (degrees): a big object seen close shows only its edges' colours, so
    its pixel count understates it while its box does not; heights, unlike lengths, do not change with
    the object's heading (a wreck broadside spans the frame from far away)."""
    return (bbox[3] - bbox[1] + 1) * fov_deg / frame[0]


def _threshold(sizes: np.ndarray, near: np.ndarray) -> float:
    """The cut that misclassifies fewest views, at the middle of the widest such gap."""
    order = np.argsort(sizes)
    sizes, near = sizes[order], near[order]
    cuts = (sizes[:-1] + sizes[1:]) / 2
    errors = [int(np.sum((sizes >= c) != near)) for c in cuts]
    gaps = [(sizes[i + 1] - sizes[i], cuts[i]) for i, e in enumerate(errors) if e == min(errors)]
    return float(max(gaps)[1])


def close_sizes(refs: References) -> dict[str, tuple[float, float]]:
    """Per class, the (apparent size, box size) thresholds in degrees that best separate the reference
    views nearer than CLOSE_M from the others."""
    out = {}
    for kind in CLASSES:
        views = refs.of(kind)
        near = np.array([v.distance_m <= CLOSE_M[kind] for v in views])
        area = np.array([apparent_deg(int(v.mask.sum()), refs.frame, refs.fov_deg) for v in views])
        box = np.array([box_deg(v.bbox, refs.frame, refs.fov_deg) for v in views])
        out[kind] = (_threshold(area, near), _threshold(box, near))
    return out


def is_close(kind: str, pixels: int, bbox: tuple[int, int, int, int], frame: tuple[int, int], fov_deg: float,
             thresholds: dict[str, tuple[float, float]]) -> bool:
    """Close when either the apparent size or the box passes the class's threshold."""
    area, box = thresholds[kind]
    return apparent_deg(pixels, frame, fov_deg) >= area or box_deg(bbox, frame, fov_deg) >= box


def category(kind: str, bbox: tuple[int, int, int, int], frame: tuple[int, int], distance_m: float) -> str:
    """Ground-truth category of an object at a known distance (benchmarks, oracle)."""
    return "close" if distance_m <= CLOSE_M[kind] else sector(bbox, frame)
