"""The shipped reference images, loaded once: object sheets with masks, landscape and seabed sheets, records.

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

from oceanplan.errors import InputError, one_line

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
    seabed: tuple[tuple[str, np.ndarray], ...]
    """Bare seabed views looking down as the sense action's seabed frames do (smaller than `frame`)."""
    frame: tuple[int, int]
    fov_deg: float

    def of(self, kind: str) -> tuple[ReferenceView, ...]:
        return tuple(v for v in self.views if v.kind == kind)


def _read(path: Path, flags: int) -> np.ndarray:
    image = cv2.imread(str(path), flags)
    if image is None:
        raise InputError(
            "missing or unreadable reference image; run python -m oceanplan.perception.make_references", where=str(path)
        )
    return image


@functools.cache
def load_references(folder: Path = REFERENCE_DIR) -> References:
    """Read `<class>.png`, `landscapes.png`, `seabed.png` and `references.json` from `folder` (cached). A
    missing, corrupt or inconsistent file (a view outside its sheet, a key missing) is an InputError naming
    the folder."""
    try:
        record = json.loads((folder / "references.json").read_bytes())
    except (OSError, ValueError, RecursionError) as exc:  # missing, not JSON or not UTF-8, nested too deeply
        raise InputError(f"no valid references.json ({one_line(exc)})", where=str(folder)) from None
    try:
        return _references(folder, record)
    except (KeyError, TypeError, ValueError, IndexError, ZeroDivisionError, AttributeError) as exc:
        raise InputError(
            f"references.json does not describe its images ({type(exc).__name__}: {one_line(exc)}); "
            "run python -m oceanplan.perception.make_references",
            where=str(folder),
        ) from None


def _references(folder: Path, record: dict) -> References:
    w, h = (int(v) for v in record["frame"])
    if not (8 <= w <= 1024 and 8 <= h <= 1024):
        raise ValueError(f"frame {w}x{h} is not 8 to 1024 pixels a side")
    views = []
    for kind in CLASSES:
        sheet = cv2.cvtColor(_read(folder / f"{kind}.png", cv2.IMREAD_UNCHANGED), cv2.COLOR_BGRA2RGBA)
        for item in (o for o in record["objects"] if o["kind"] == kind):
            row, col = int(item["row"]), int(item["col"])
            cell = sheet[row * h : (row + 1) * h, col * w : (col + 1) * w]
            if row < 0 or col < 0 or cell.shape[:2] != (h, w):
                raise ValueError(f"the {kind} view at row {row}, column {col} lies outside {kind}.png")
            views.append(
                ReferenceView(
                    kind,
                    item["landscape"],
                    np.ascontiguousarray(cell[..., :3]),
                    cell[..., 3] > 0,
                    float(item["distance_m"]),
                    tuple(item["bbox"]),
                )
            )
    landscapes = _cells(_read(folder / "landscapes.png", cv2.IMREAD_COLOR), record["landscapes"])
    seabed = _cells(_read(folder / "seabed.png", cv2.IMREAD_COLOR), record["landscapes"])
    return References(tuple(views), landscapes, seabed, (w, h), float(record["fov_deg"]))


def _cells(bgr: np.ndarray, kinds: list[str]) -> tuple[tuple[str, np.ndarray], ...]:
    """(kind, RGB cell) of a sheet with one row of square cells per kind."""
    sheet = cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
    if not kinds or not all(isinstance(k, str) for k in kinds):
        raise ValueError(f"expected a list of landscape names, got {kinds!r}")
    e = sheet.shape[0] // len(kinds)
    if e < 1:
        raise ValueError(f"a sheet of {sheet.shape[0]} rows cannot hold {len(kinds)} landscapes")
    return tuple(
        (kind, np.ascontiguousarray(sheet[r * e : (r + 1) * e, c * e : (c + 1) * e]))
        for r, kind in enumerate(kinds)
        for c in range(sheet.shape[1] // e)
    )
