"""A picture of the belief map for the report: what was seen, what is believed, where the target may be.

Two panels side by side, north up, `scale(belief_map)` pixels per cell: the landscape belief (a colour
per kind, dimmed where no frame looked) and the target posterior (heat), each with the covered ground
outlined, the dead-reckoned track (white), the candidate places (cyan), the chosen one (red), the
sightings (yellow), the sonar's contacts (magenta; filled once a camera looked) and, for evaluation
pictures, the ground truth (green: the true track and objects).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from oceanplan.map.belief import BeliefMap
from oceanplan.map.places import Place, place

KIND_BGR = {"bright plain": (150, 215, 235), "dark rocky hill": (70, 90, 120), "narrow canyon": (130, 60, 20)}
OTHER_BGR = ((90, 160, 60), (160, 90, 160), (60, 140, 200), (180, 180, 80))
UNSEEN_DIM = 0.45
"""Brightness of the landscape colour where it is only predicted."""
TARGET_PX = 600
"""About this many pixels per panel edge."""
WHITE, CYAN, RED, YELLOW, GREEN = (255, 255, 255), (255, 230, 0), (40, 40, 255), (0, 230, 255), (60, 220, 60)
MAGENTA = (255, 60, 255)


@dataclass(frozen=True)
class Truth:
    """The ground truth to overlay on an evaluation picture (never what the vehicle knew)."""

    track: tuple[tuple[float, float], ...] = ()
    objects: tuple[tuple[str, float, float], ...] = ()
    """(label, x, y) of each true object."""


def scale(belief_map: BeliefMap) -> int:
    """Pixels per cell: the picture is 2 * n * scale wide and n * scale high."""
    return max(1, TARGET_PX // belief_map.n)


def kind_colours(kinds: Sequence[str]) -> np.ndarray:
    others = iter(OTHER_BGR * (1 + len(kinds)))
    return np.array([KIND_BGR.get(k) or next(others) for k in kinds], np.float32)


def _grid(a: np.ndarray, s: int) -> np.ndarray:
    """Cell rows are north-increasing; image rows go down: flip, then blow up to s pixels per cell."""
    a = np.ascontiguousarray(a[::-1])
    return cv2.resize(a, (a.shape[1] * s, a.shape[0] * s), interpolation=cv2.INTER_NEAREST)


def _landscape_panel(bm: BeliefMap, s: int) -> np.ndarray:
    rgb = bm.landscape_belief() @ kind_colours(bm.kinds)
    rgb *= np.where(bm.covered, 1.0, UNSEEN_DIM)[..., None]
    return _grid(np.clip(rgb, 0, 255).astype(np.uint8), s)


def _heat_panel(bm: BeliefMap, s: int) -> np.ndarray:
    p = bm.probability
    v = np.sqrt(p / p.max()) if p.max() > 0 else np.zeros_like(p)
    return _grid(cv2.applyColorMap((255 * v).astype(np.uint8), cv2.COLORMAP_INFERNO), s)


def _outline(img: np.ndarray, covered: np.ndarray, s: int, dx: int) -> None:
    mask = _grid(covered.astype(np.uint8), s)
    contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    cv2.drawContours(img, contours, -1, (200, 200, 200), 1, offset=(dx, 0))


def save_picture(
    belief_map: BeliefMap,
    path: str | Path,
    *,
    track: Iterable[tuple[float, float]] | None = None,
    places: Sequence[Place] = (),
    chosen: Place | str | None = None,
    truth: Truth | None = None,
) -> Path:
    """Write the picture as a PNG; `track` defaults to the map's own dead-reckoned track. Returns the path."""
    bm, s = belief_map, scale(belief_map)
    side = bm.n * s
    img = np.concatenate([_landscape_panel(bm, s), _heat_panel(bm, s)], axis=1)
    px_per_m = s / bm.cell_m

    def pix(x: float, y: float, dx: int) -> tuple[int, int]:
        return round(x * px_per_m) + dx, round(side - y * px_per_m)

    def line(points: Sequence[tuple[float, float]], colour: tuple[int, int, int]) -> None:
        if len(points) < 2:
            return
        for dx in (0, side):
            pts = np.array([pix(x, y, dx) for x, y in points], np.int32)
            cv2.polylines(img, [pts], False, colour, 1, cv2.LINE_AA)

    def mark(x: float, y: float, colour: tuple[int, int, int], radius: int, label: str = "", thick: int = 1) -> None:
        for dx in (0, side):
            centre = pix(x, y, dx)
            cv2.circle(img, centre, radius, colour, thick, cv2.LINE_AA)
            if label:
                cv2.putText(
                    img,
                    label,
                    (centre[0] + radius + 2, centre[1] + 4),
                    cv2.FONT_HERSHEY_SIMPLEX,
                    0.35,
                    colour,
                    1,
                    cv2.LINE_AA,
                )

    for dx in (0, side):
        _outline(img, bm.covered, s, dx)
    if truth is not None:
        line(list(truth.track), GREEN)
    points = list(bm.track if track is None else track)
    line(points, WHITE)
    if points:
        mark(*points[-1], WHITE, 4, thick=2)
    for p in places:
        mark(p.x, p.y, CYAN, 5, p.name.removeprefix("region_"))
    if chosen is not None:
        if isinstance(chosen, str):
            named = next((p for p in places if p.name == chosen), None)
            xy = (named.x, named.y) if named else place(chosen, size_m=bm.size_m)
        else:
            xy = (chosen.x, chosen.y)
        mark(*xy, RED, 8, thick=2)
    for sighting in bm.sightings:
        mark(sighting.x, sighting.y, YELLOW, 3, sighting.label.replace("_", " "))
    for contact in bm.contacts:
        if contact.confirmed:  # filled: a camera looked at it since; hollow: still a lead
            mark(contact.x, contact.y, MAGENTA, 3, thick=-1 if bm.inspected(contact) else 1)
    if truth is not None:
        for label, x, y in truth.objects:
            for dx in (0, side):
                cv2.drawMarker(img, pix(x, y, dx), GREEN, cv2.MARKER_CROSS, 10, 2)
            mark(x, y, GREEN, 0, label.replace("_", " "))
    for i, (kind, colour) in enumerate(zip(bm.kinds, kind_colours(bm.kinds))):
        y0 = 6 + 14 * i
        cv2.rectangle(img, (6, y0), (16, y0 + 10), tuple(int(c) for c in colour), -1)
        cv2.putText(img, kind, (20, y0 + 9), cv2.FONT_HERSHEY_SIMPLEX, 0.35, WHITE, 1, cv2.LINE_AA)
    cv2.line(img, (side, 0), (side, side - 1), WHITE, 1)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(path), img):
        raise OSError(f"could not write the belief-map picture to {path}")
    return path
