"""Where an object is: the paper's relative-position categories, from a box in the image.

'close' means nearer than the object's class's `close_m` (classes.py); the detector judges it with a small logistic
model per class (CloseModel) fitted on its own detections in the reference views. Otherwise the box
centre's offset (u, v) from the image centre, each in [-1, 1], picks the sector: within the central
third on both axes is 'center-far'; outside it the larger offset decides left/right or top/bottom.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from oceanplan.types import Observation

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


SEABED_MIN_CONFIDENCE = 0.6
"""Least confidence of a detection in a frame looking down at the seabed. That frame fills with close seabed
texture, where specks of reef or glider colour are commoner than in a level view: on 800 seabed frames from
9 m depth (Mission 1 worlds 101-103, Mission 2 worlds 201-203, random worlds 100-103) the three false
detections scored 0.41-0.51, while 95 % of true ones scored over 0.59 (gliders), 0.85 (wrecks), 1.0 (reefs).
That was the colour evidence of the rules detector; with the learnt verifier the confidence is its probability
and the same cut holds it to 0.6 where its acceptance threshold is lower (the benchmark's sense views measure
the two together)."""


def trusted_below(down: tuple[Observation, ...]) -> tuple[Observation, ...]:
    """The detections of a seabed frame confident enough to act on."""
    return tuple(o for o in down if o.confidence >= SEABED_MIN_CONFIDENCE)


def seen_below(level: tuple[Observation, ...], down: tuple[Observation, ...]) -> tuple[Observation, ...]:
    """A view's objects: those of its level frame, plus those only its frame looking down at the seabed
    shows (when trusted). From a cruise depth a wreck on a canyon floor lies below the level camera's field
    of view: far, it is placed 'bottom-far' whatever its place in that frame (the approach looks down for
    it); close (the close model reads its apparent size in any frame), it stays 'close'."""
    labels = {o.label for o in level}
    return level + tuple(
        o if o.position == "close" else Observation(o.label, "bottom-far", o.confidence, o.heading_deg)
        for o in trusted_below(down)
        if o.label not in labels
    )


def apparent_deg(pixels: int, frame: tuple[int, int], fov_deg: float) -> float:
    """An object's apparent size: the side of a square of its pixel area, as an angle (degrees). Unlike a
    box side it barely changes with the object's heading, and it does not shrink at the frame edge."""
    return fov_deg * math.sqrt(pixels / (frame[0] * frame[1]))


def box_deg(bbox: tuple[int, int, int, int], frame: tuple[int, int], fov_deg: float) -> float:
    """The box's height as an angle (degrees): a big object seen close shows only its edges' colours, so
    its pixel count understates it while its box does not; heights, unlike lengths, do not change with
    the object's heading (a wreck broadside spans the frame from far away)."""
    return (bbox[3] - bbox[1] + 1) * fov_deg / frame[0]


@dataclass(frozen=True)
class CloseModel:
    """Per class, a logistic model of P(nearer than its close_m) from what a detection shows: apparent size,
    box height (both log degrees), its colour's strength, brightness and contrast with its surroundings.
    Water fades colours and contrast with distance and the vehicle's lamp lights only the near few metres,
    so these tell distance where size cannot (a wreck
    broadside looks big from afar; one seen end-on looks small up close)."""

    weights: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]
    """kind -> (feature mean, feature scale, coefficients with the bias last)."""

    @staticmethod
    def features(
        pixels: int,
        bbox: tuple[int, int, int, int],
        sat: float,
        bright: float,
        contrast: float,
        frame: tuple[int, int],
        fov_deg: float,
    ) -> np.ndarray:
        return np.array(
            [
                math.log(apparent_deg(pixels, frame, fov_deg)),
                math.log(box_deg(bbox, frame, fov_deg)),
                sat,
                bright,
                contrast,
            ]
        )

    @classmethod
    def fit(cls, samples: dict[str, list[tuple[bool, np.ndarray]]], l2: float = 0.01, steps: int = 500) -> CloseModel:
        """Gradient descent on the class-balanced logistic loss over (truly close, features) samples per class:
        how many reference views happen to be close must not move the boundary."""
        weights = {}
        for kind, rows in samples.items():
            y = np.array([r[0] for r in rows], float)
            x = np.stack([r[1] for r in rows])
            mean, scale = x.mean(axis=0), x.std(axis=0) + 1e-6
            z = np.hstack([(x - mean) / scale, np.ones((len(x), 1))])
            w = np.zeros(z.shape[1])
            balance = np.where(y > 0, 0.5 / max(y.mean(), 1e-6), 0.5 / max(1.0 - y.mean(), 1e-6))
            for _ in range(steps):
                p = 1.0 / (1.0 + np.exp(-z @ w))
                w -= 0.5 * (z.T @ (balance * (p - y)) / len(y) + l2 * np.r_[w[:-1], 0.0])
            weights[kind] = (mean, scale, w)
        return cls(weights)

    def close(self, kind: str, features: np.ndarray) -> bool:
        mean, scale, w = self.weights[kind]
        return float(np.r_[(features - mean) / scale, 1.0] @ w) > 0.0


def category(close_m: float, bbox: tuple[int, int, int, int], frame: tuple[int, int], distance_m: float) -> str:
    """Ground-truth category of an object at a known distance, 'close' within its class's `close_m`
    (benchmarks, oracle)."""
    return "close" if distance_m <= close_m else sector(bbox, frame)
