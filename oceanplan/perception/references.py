"""The reference images, loaded once: object sheets with masks, landscape and seabed sheets, records.

`make_references` renders them from the simulator; everything here reads only the PNGs and the JSON, so
the embedded detector learns its colour and size models from pictures, never from the simulator. The
references folder holds the landscapes, the seabed and the shipped classes; a class whose knowledge entry
names its own folder (classes.py) has its sheet and records there, in the same format: `<name>.png`, a
sheet of frame-sized RGBA cells whose alpha is the object's mask, and `references.json` with the frame size
and, per cell, `kind`, `landscape`, `row`, `col`, `distance_m` and `bbox`.
"""

from __future__ import annotations

import functools
import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TypeVar

import cv2
import numpy as np

from oceanplan.errors import InputError, one_line
from oceanplan.perception.classes import ObjectClass, object_classes

REFERENCE_DIR = Path(__file__).parent / "references"
T = TypeVar("T")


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
    classes: tuple[ObjectClass, ...]
    """The classes the views show, in name order."""

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.classes)

    @property
    def labels(self) -> tuple[str, ...]:
        """What a pixel may be labelled: each class, then 'none' (the rows of the colour models)."""
        return (*self.names, "none")

    def of(self, kind: str) -> tuple[ReferenceView, ...]:
        return tuple(v for v in self.views if v.kind == kind)


def _read(path: Path, flags: int) -> np.ndarray:
    image = cv2.imread(str(path), flags)
    if image is None:
        raise InputError(
            "missing or unreadable reference image; run python -m oceanplan.perception.make_references", where=str(path)
        )
    return image


def folders(refs: References, folder: Path) -> tuple[Path, ...]:
    """Every folder `refs` were read from: `folder` and the classes' own."""
    return tuple(dict.fromkeys([folder, *(c.references for c in refs.classes if c.references)]))


@functools.cache
def load_references(folder: Path = REFERENCE_DIR, classes: tuple[ObjectClass, ...] | None = None) -> References:
    """Read `landscapes.png`, `seabed.png` and `references.json` from `folder` and each of `classes` (default:
    the shipped knowledge file's) from its own folder or `folder` (cached). A missing, corrupt or inconsistent
    file (a view outside its sheet, a key missing, a class without views) is an InputError naming the folder."""
    classes = object_classes() if classes is None else classes
    record = _record(folder)
    frame = _guarded(folder, lambda: _frame(record["frame"]))
    views: list[ReferenceView] = []
    for c in classes:
        where = c.references or folder
        own = record if where == folder else _record(where)
        views += _guarded(where, functools.partial(_views, where, own, c.name, frame))
        if not any(v.kind == c.name for v in views):
            raise InputError(
                f"no reference views of {c.name!r}; give its knowledge entry <perception references=FOLDER>",
                where=str(where),
            )
    return _guarded(folder, lambda: _references(folder, record, tuple(views), classes))


def _record(folder: Path) -> dict:
    try:
        return json.loads((folder / "references.json").read_bytes())
    except (OSError, ValueError, RecursionError) as exc:  # missing, not JSON or not UTF-8, nested too deeply
        raise InputError(f"no valid references.json ({one_line(exc)})", where=str(folder)) from None


def _guarded(folder: Path, read: Callable[[], T]) -> T:
    """`read()`, with what a folder that its references.json does not describe raises as an InputError."""
    try:
        return read()
    except (KeyError, TypeError, ValueError, IndexError, ZeroDivisionError, AttributeError) as exc:
        raise InputError(
            f"references.json does not describe its images ({type(exc).__name__}: {one_line(exc)}); "
            "run python -m oceanplan.perception.make_references",
            where=str(folder),
        ) from None


def _frame(frame: list) -> tuple[int, int]:
    w, h = (int(v) for v in frame)
    if not (8 <= w <= 1024 and 8 <= h <= 1024):
        raise ValueError(f"frame {w}x{h} is not 8 to 1024 pixels a side")
    return w, h


def _views(folder: Path, record: dict, kind: str, frame: tuple[int, int]) -> list[ReferenceView]:
    """The views of `kind` that `record` lists, cut from `<kind>.png` in `folder` (of `frame` size)."""
    w, h = frame
    if _frame(record["frame"]) != frame:
        raise ValueError(f"frame {record['frame']} differs from the references folder's {list(frame)}")
    views = []
    items = [o for o in record["objects"] if o["kind"] == kind]
    if items:
        sheet = cv2.cvtColor(_read(folder / f"{kind}.png", cv2.IMREAD_UNCHANGED), cv2.COLOR_BGRA2RGBA)
        for item in items:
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
    return views


def _references(
    folder: Path, record: dict, views: tuple[ReferenceView, ...], classes: tuple[ObjectClass, ...]
) -> References:
    landscapes = _cells(_read(folder / "landscapes.png", cv2.IMREAD_COLOR), record["landscapes"])
    seabed = _cells(_read(folder / "seabed.png", cv2.IMREAD_COLOR), record["landscapes"])
    return References(views, landscapes, seabed, _frame(record["frame"]), float(record["fov_deg"]), classes)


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
