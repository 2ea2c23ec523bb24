"""Landscape descriptors of a view: 'a bright plain ahead', 'a dark rocky hill on the left', per third.

Each vertical third of the frame (left, front, right) gets four cues: the lower half's brightness (pale sand
lit near the surface is bright, deep grey hill rock dark), its warmth (the
reddish-brown canyon rock and pale sand against grey hill rock, measured orthogonal to the veil colour),
its texture, and how far up the third the seabed reaches (walls and slopes rise into the upper half).
A third is labelled with the nearest landscape centroid, in standardised cues, of the reference
landscape frames' thirds; the confidence is that centroid's share of the inverse distances.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from oceanplan.perception.colour import CAMERA_NOISE, WaterBasis
from oceanplan.perception.references import References
from oceanplan.types import LandscapeDescriptor

KIND_WORDS = {"plain": "bright plain", "hill": "dark rocky hill", "canyon": "narrow canyon"}
THIRDS = (("left", "on the left"), ("front", "ahead"), ("right", "on the right"))


def cues(rgb: np.ndarray, basis: WaterBasis) -> np.ndarray:
    """(3 thirds, 4 cues): brightness, warmth, texture, seabed reach."""
    x = cv2.blur(rgb, (3, 3)).astype(np.float32)
    along, p1, p2 = x @ basis.water, x @ basis.e1, x @ basis.e2
    h, w = along.shape
    warm = np.hypot(p1, p2) / (along + 8.0)
    mean = cv2.blur(along, (5, 5))
    texture = np.sqrt(np.maximum(cv2.blur(along * along, (5, 5)) - mean * mean, 0.0)) / (mean + 8.0)
    # rows whose colour has left the water's: the seabed (or a wall) is there
    seabed = warm > np.median(warm[: max(1, h // 8)]) + 0.04
    out = np.zeros((3, 4), np.float32)
    for k in range(3):
        cols = slice(k * w // 3, (k + 1) * w // 3)
        low = (slice(h // 2, h), cols)
        out[k] = (float(along[low].mean()) / 255.0, float(warm[low].mean()), float(texture[low].mean()),
                  float(seabed[:, cols].mean()))
    return out


@dataclass(frozen=True)
class LandscapeModel:
    """Centroids of the reference thirds' cues per landscape kind, and the cues' spread."""

    basis: WaterBasis
    kinds: tuple[str, ...]
    centroids: np.ndarray
    scale: np.ndarray

    @classmethod
    def from_references(cls, refs: References, basis: WaterBasis, copies: int = 2) -> LandscapeModel:
        """Learnt from `copies` seeded copies of each noise-free reference with the camera's noise."""
        kinds = tuple(dict.fromkeys(kind for kind, _ in refs.landscapes))
        samples: dict[str, list] = {kind: [] for kind in kinds}
        rng = np.random.default_rng(2)
        for kind, img in refs.landscapes:
            for _ in range(copies):
                noisy = np.clip(img + rng.normal(0.0, CAMERA_NOISE, img.shape), 0, 255).astype(np.uint8)
                samples[kind].extend(cues(noisy, basis))
        everything = np.concatenate([np.array(v) for v in samples.values()])
        scale = everything.std(axis=0) + 1e-6
        centroids = np.stack([np.mean(samples[k], axis=0) for k in kinds]) / scale
        return cls(basis, kinds, centroids, scale)

    def describe(self, rgb: np.ndarray) -> tuple[LandscapeDescriptor, ...]:
        out = []
        for (area, phrase), third in zip(THIRDS, cues(rgb, self.basis) / self.scale):
            dist = np.linalg.norm(self.centroids - third, axis=1) + 1e-6
            k = int(np.argmin(dist))
            words = KIND_WORDS[self.kinds[k]]
            share = float((1.0 / dist[k]) / np.sum(1.0 / dist))
            out.append(LandscapeDescriptor(words, area, f"a {words} {phrase}", round(share, 3)))
        return tuple(out)
