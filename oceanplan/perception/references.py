"""The shipped reference images, loaded once: object sheets with masks, landscape sheets, view records.

`make_references` renders them from the simulator; everything here reads only the PNGs and the JSON, so
the embedded detector learns its colour and size models from pictures, never from the simulator.
"""

from __future__ import annotations

import functools
import json
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from oceanplan.errors import InputError

REFERENCE_DIR = Path(__file__).parent / "references"
CLASSES = ("coral_reef", "glider", "warship")


@dataclass(frozen=True)
class ReferenceView:
    """One reference frame of an object: RGB, its mask, the landscape under it and its true distance."""

    kind: str
    landscape: str
    rgb: np.ndarray
    mask: np.ndarray
    distance_m: float
    bbox: tuple[int, int, int, int]


@dataclass(frozen=True)
class References:
    """All reference frames; `frame` is their size (w, h) and `fov_deg` the camera's horizontal field."""

    views: tuple[ReferenceView, ...]
    landscapes: tuple[tuple[str, np.ndarray], ...]
    frame: tuple[int, int]
    fov_deg: float

    def of(self, kind: str) -> tuple[ReferenceView, ...]:
        return tuple(v for v in self.views if v.kind == kind)


def _read(path: Path, flags: int) -> np.ndarray:
    image = cv2.imread(str(path), flags)
    if image is None:
        raise InputError("missing or unreadable reference image; run python -m oceanplan.perception.make_references",
                         where=str(path))
    return image


@functools.cache
def load_references(folder: Path = REFERENCE_DIR) -> References:
    """Read `<class>.png`, `landscapes.png` and `references.json` from `folder` (cached per folder)."""
    try:
        record = json.loads((folder / "references.json").read_text())
    except (FileNotFoundError, json.JSONDecodeError) as exc:
        raise InputError(f"no valid references.json ({exc})", where=str(folder)) from None
    w, h = record["frame"]
    views = []
    for kind in CLASSES:
        sheet = cv2.cvtColor(_read(folder / f"{kind}.png", cv2.IMREAD_UNCHANGED), cv2.COLOR_BGRA2RGBA)
        for item in (o for o in record["objects"] if o["kind"] == kind):
            cell = sheet[item["row"] * h:(item["row"] + 1) * h, item["col"] * w:(item["col"] + 1) * w]
            views.append(ReferenceView(kind, item["landscape"], np.ascontiguousarray(cell[..., :3]), cell[..., 3] > 0,
                                       float(item["distance_m"]), tuple(item["bbox"])))
    sheet = cv2.cvtColor(_read(folder / "landscapes.png", cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)
    landscapes = tuple((kind, np.ascontiguousarray(sheet[r * h:(r + 1) * h, c * w:(c + 1) * w]))
                       for r, kind in enumerate(record["landscapes"]) for c in range(sheet.shape[1] // w))
    return References(tuple(views), landscapes, (w, h), float(record["fov_deg"]))
