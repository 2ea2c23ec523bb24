"""Pixel colour features that undo the water's cast, and per-class colour models learnt from references.

Seawater mixes every pixel toward one veil colour: pixel = (1 - t) * veil + t * lit albedo, and the veil's
chromaticity is fixed (only its brightness changes with depth and elevation). Two views of a pixel:

* its own colour, split into the component along the veil direction and the part orthogonal to it; the
  veil drops out of the orthogonal part, so its angle (a hue relative to the water) and its size over
  the brightness (a saturation relative to the water) describe the albedo at any depth;
* its difference from the local background (a median over a window a third of the frame wide, taken on
  a quarter-size image): a faded object far away still differs from the water or sand around it in a
  direction typical of its class, while texture and the slow changes of veil and seabed cancel.

Each gives a smoothed 3-D histogram per label over the masked reference pixels (the background label
'none' from every unmasked pixel and the bare landscapes); the two log-likelihoods are added.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from oceanplan.perception.references import References

BINS = (24, 12, 8)
CAMERA_NOISE = 2.0
"""Standard deviation (0-255 units) of the pixel noise of the camera the models are for."""


@dataclass(frozen=True)
class PixelFeatures:
    """What the colour models and the close model read of each pixel."""

    own: np.ndarray
    diff: np.ndarray
    texture: np.ndarray
    sat: np.ndarray
    brightness: np.ndarray
    """Relative to the frame's bright water."""
    contrast: np.ndarray
    """Difference from the local background over its brightness: fades as exp(-distance / range)."""

    @property
    def bins(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self.own, self.diff, self.texture


@dataclass(frozen=True)
class WaterBasis:
    """The veil's unit colour direction and two unit vectors orthogonal to it."""

    water: np.ndarray
    e1: np.ndarray
    e2: np.ndarray

    @classmethod
    def from_pixels(cls, rgb: np.ndarray) -> WaterBasis:
        """The median chromaticity of open-water pixels (reference frames' top rows)."""
        x = rgb.reshape(-1, 3).astype(np.float64) + 1.0
        water = np.median(x / np.linalg.norm(x, axis=1, keepdims=True), axis=0)
        water /= np.linalg.norm(water)
        e1 = np.cross(water, (0.0, 0.0, 1.0))
        e1 /= np.linalg.norm(e1)
        return cls(water.astype(np.float32), e1.astype(np.float32), np.cross(water, e1).astype(np.float32))

    def _split(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return x @ self.water, x @ self.e1, x @ self.e2

    def features(self, rgb: np.ndarray) -> PixelFeatures:
        """Per pixel: histogram bins of the own colour, the difference from the background and the texture,
        and the saturation and brightness (the close model reads those)."""
        x = cv2.blur(rgb, (3, 3)).astype(np.float32)  # pixel noise on dark water has random hues
        h, w = rgb.shape[:2]
        small = cv2.resize(rgb, (max(8, w // 4), max(8, h // 4)), interpolation=cv2.INTER_AREA)
        k = max(3, (small.shape[1] // 3) | 1)
        background = cv2.resize(cv2.medianBlur(small, k), (w, h), interpolation=cv2.INTER_LINEAR).astype(np.float32)
        along, p1, p2 = self._split(x)
        flat = along[::2, ::2].ravel()
        bright = float(np.partition(flat, int(0.9 * (flat.size - 1)))[int(0.9 * (flat.size - 1))]) + 1.0
        hue, sat = np.arctan2(p2, p1), np.hypot(p1, p2) / (along + 8.0)
        own = _index(hue, sat, along / bright, 1.2, 1.5)
        mean = cv2.blur(along, (5, 5))
        spread = np.sqrt(np.maximum(cv2.blur(along * along, (5, 5)) - mean * mean, 0.0)) / (mean + 8.0)
        texture = _index(hue, sat, spread, 1.2, 0.16)
        d_along, d1, d2 = self._split(x - background)
        b_along = background @ self.water
        contrast = np.sqrt(d_along**2 + d1**2 + d2**2) / (b_along + 8.0)
        diff = _index(
            np.arctan2(d2, d1), np.arctan2(d_along, np.hypot(d1, d2) + 1.0) / math.pi + 0.5, contrast, 1.0, 0.8
        )
        return PixelFeatures(own, diff, texture, sat, along / bright, contrast)


def _index(angle: np.ndarray, second: np.ndarray, third: np.ndarray, second_max: float, third_max: float) -> np.ndarray:
    a = np.minimum(((angle + math.pi) * (BINS[0] / (2 * math.pi))).astype(np.int32), BINS[0] - 1)
    # square-root scales: faint colours and contrasts, those of far objects, get finer bins
    s = np.clip((np.sqrt(np.maximum(second, 0.0) / second_max) * BINS[1]).astype(np.int32), 0, BINS[1] - 1)
    t = np.clip((np.sqrt(np.maximum(third, 0.0) / third_max) * BINS[2]).astype(np.int32), 0, BINS[2] - 1)
    return (a * BINS[1] + s) * BINS[2] + t


@dataclass(frozen=True)
class ColourModel:
    """Log-likelihood of each histogram bin under each label of the references (rows: `References.labels`),
    for the three features."""

    basis: WaterBasis
    tables: np.ndarray
    """(feature, label, bin) log-likelihoods."""

    @classmethod
    def from_references(
        cls, refs: References, floor: float = 1e-5, noise: float = CAMERA_NOISE, copies: int = 2
    ) -> ColourModel:
        """`floor` is added to every bin's probability, the same for all labels, so a colour no reference
        showed is decided by the priors (that is, 'none') rather than by which class has fewer pixels.
        The references are noise-free; each is learnt from `copies` seeded copies with the camera's noise."""
        tops = np.concatenate([v.rgb[:3] for v in refs.views] + [img[:3] for _, img in refs.landscapes])
        basis = WaterBasis.from_pixels(tops)
        size = int(np.prod(BINS))
        labels = refs.labels
        counts = np.zeros((3, len(labels), size))
        rng = np.random.default_rng(0)

        def noisy(rgb: np.ndarray):
            for _ in range(copies):
                yield np.clip(rgb + rng.normal(0.0, noise, rgb.shape), 0, 255).astype(np.uint8)

        for view in refs.views:
            for rgb in noisy(view.rgb):
                for f, b in enumerate(basis.features(rgb).bins):
                    counts[f, labels.index(view.kind)] += np.bincount(b[view.mask], minlength=size)
                    counts[f, -1] += np.bincount(b[~view.mask], minlength=size)
        for _, img in refs.landscapes:
            for rgb in noisy(img):
                for f, b in enumerate(basis.features(rgb).bins):
                    counts[f, -1] += np.bincount(b.ravel(), minlength=size)
        return cls(basis, np.log(counts / counts.sum(axis=2, keepdims=True) + floor).astype(np.float32))

    def scores(self, features: PixelFeatures) -> np.ndarray:
        """Per-pixel log-likelihood of each label, shape (labels, H, W)."""
        own, diff, texture = features.bins
        return self.tables[0][:, own] + self.tables[1][:, diff] + self.tables[2][:, texture]
