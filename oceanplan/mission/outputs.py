"""What a mission leaves in its output folder besides the event log: report.json, map, video.

report.json is strict JSON (RFC 8259): a NaN or an infinity in the report is written as null, with a
warning naming its key, so that every JSON reader reads it.
"""

from __future__ import annotations

import importlib.metadata
import json
import logging
import math
import platform
from collections.abc import Callable
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from oceanplan.files import write_text

LOG = logging.getLogger("oceanplan.mission")

VERSIONED = (
    "oceanplan",
    "unified-planning",
    "up-pyperplan",
    "pybullet",
    "torch",
    "gymnasium",
    "stable-baselines3",
    "opencv-python-headless",
    "sentence-transformers",
    "numpy",
)


class FrameRecorder:
    """Keeps at most `limit` evenly spaced frames of a run of unknown length: when full, it drops every
    other frame and doubles its stride. Frames are only rendered when they will be kept."""

    def __init__(self, limit: int) -> None:
        self.limit = limit
        self.frames: list[np.ndarray] = []
        self.stride = 1
        self._offered = 0

    def offer(self, render: Callable[[], np.ndarray]) -> None:
        self._offered += 1
        if self.limit <= 0 or (self._offered - 1) % self.stride:
            return
        self.frames.append(render())
        if len(self.frames) > self.limit:
            self.frames = self.frames[::2]
            self.stride *= 2


def video_frame(world, size: int, rng: np.random.Generator, stale_s: float = 1.0) -> np.ndarray:
    """A video frame: the forward frame the sensors rendered within `stale_s`, resized (free), else a
    render of its own with the video's noise stream. Rendering is most of a mission's cost."""
    seen = world.last_forward
    if seen is not None and world.time - seen[0] <= stale_s:
        rgb = seen[1]
        return rgb if rgb.shape[:2] == (size, size) else cv2.resize(rgb, (size, size), interpolation=cv2.INTER_LINEAR)
    return world.camera(size, size, rng=rng).rgb


def versions() -> dict[str, str]:
    found = {"python": platform.python_version()}
    for name in VERSIONED:
        try:
            found[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            continue
    return found


def strict(report: dict) -> dict:
    """`report` with every non-finite float as None, each one warned about by its key."""
    replaced: list[str] = []
    clean = _finite(report, "", replaced)
    if replaced:
        LOG.warning("report: %s not a finite number, written as null", ", ".join(replaced))
    return clean


def _finite(value: Any, key: str, replaced: list[str]) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        replaced.append(key)
        return None
    if isinstance(value, dict):
        return {k: _finite(v, f"{key}.{k}" if key else str(k), replaced) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(v, f"{key}[{i}]", replaced) for i, v in enumerate(value)]
    return value


def write_report(path: Path, report: dict) -> dict:
    """Write `strict(report)`, whole or not at all; returns what was written."""
    clean = strict(report)
    write_text(path, json.dumps(clean, indent=2, sort_keys=True, allow_nan=False) + "\n")
    return clean
