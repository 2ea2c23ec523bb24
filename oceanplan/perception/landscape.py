"""Landscape descriptors of a view: 'a bright plain ahead', 'a dark rocky hill on the left', per third.

Two models, one per kind of frame; both label each vertical third (left, front, right):

* `SeabedModel`, for the sense action's seabed frames (looking down at the seabed, which then fills the
  frame): sixteen robust colour and texture cues per third, medians and percentiles over the pixels no
  object claims (brightness and its spread; the colour orthogonal to the veil and the red-green and
  green-blue log ratios, which tell pale sand from grey hill rock from reddish canyon rock; texture; and
  how brightness changes from the far top rows to the near bottom rows), and a multinomial logistic
  model over them fitted on the seabed reference views. Confidence: the chosen kind's probability.
* `LandscapeModel`, for a level frame when there is no seabed frame: four cues per third (the lower
  half's brightness, warmth and texture, and how far up the seabed reaches), labelled with the nearest
  landscape centroid of the level reference views; confidence is that centroid's share of the inverse
  distances. A level view a few metres above the seabed is mostly water, so this one is often wrong.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import cv2
import numpy as np

from oceanplan.perception.colour import CAMERA_NOISE, WaterBasis
from oceanplan.perception.references import References
from oceanplan.types import LandscapeDescriptor

KIND_WORDS = {"plain": "bright plain", "hill": "dark rocky hill", "canyon": "narrow canyon"}
THIRDS = (("left", "on the left"), ("front", "ahead"), ("right", "on the right"))
SEABED_EDGE = 32
"""Seabed frames are area-resized to this edge before their cues are read: any camera size gives the same
cues, and the seabed reference sheet is stored at it."""


def _split(rgb: np.ndarray, basis: WaterBasis) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per pixel: the component along the veil, the two orthogonal to it, and the relative local texture."""
    x = cv2.blur(rgb, (3, 3)).astype(np.float32)
    along = x @ basis.water
    mean = cv2.blur(along, (5, 5))
    texture = np.sqrt(np.maximum(cv2.blur(along * along, (5, 5)) - mean * mean, 0.0)) / (mean + 8.0)
    return along, x @ basis.e1, x @ basis.e2, texture


def cues(rgb: np.ndarray, basis: WaterBasis) -> np.ndarray:
    """(3 thirds, 4 cues) of a level frame: brightness, warmth, texture, seabed reach."""
    along, p1, p2, texture = _split(rgb, basis)
    h, w = along.shape
    warm = np.hypot(p1, p2) / (along + 8.0)
    # rows whose colour has left the water's: the seabed (or a wall) is there
    seabed = warm > np.median(warm[: max(1, h // 8)]) + 0.04
    out = np.zeros((3, 4), np.float32)
    for k in range(3):
        cols = slice(k * w // 3, (k + 1) * w // 3)
        low = (slice(h // 2, h), cols)
        out[k] = (
            float(along[low].mean()) / 255.0,
            float(warm[low].mean()),
            float(texture[low].mean()),
            float(seabed[:, cols].mean()),
        )
    return out


def seabed_cues(rgb: np.ndarray, basis: WaterBasis, background: np.ndarray | None = None) -> np.ndarray:
    """(3 thirds, 16 cues) of a seabed frame, read at SEABED_EDGE pixels over its `background` pixels (those
    no object's colours claim; all when None or when fewer than a third of a third's are left)."""
    keep = np.ones((SEABED_EDGE, SEABED_EDGE), bool)
    if background is not None:
        keep = cv2.resize(background.astype(np.float32), keep.shape, interpolation=cv2.INTER_AREA) >= 0.99
    if rgb.shape[:2] != keep.shape:
        rgb = cv2.resize(rgb, keep.shape, interpolation=cv2.INTER_AREA)
    along, p1, p2, texture = _split(rgb, basis)
    log = np.log(cv2.blur(rgb, (3, 3)).astype(np.float32) + 4.0)
    red_green, green_blue, green = log[..., 0] - log[..., 1], log[..., 1] - log[..., 2], log[..., 1]
    h, w = along.shape
    near_rows = (np.arange(h) >= h // 2)[:, None]
    out = np.zeros((3, 16), np.float32)
    for k in range(3):
        third = np.zeros((h, w), bool)
        third[:, k * w // 3 : (k + 1) * w // 3] = True
        sel = third & keep if np.count_nonzero(third & keep) >= np.count_nonzero(third) / 3 else third
        near, far = sel & near_rows, sel & ~near_rows
        if not near.any() or not far.any():
            near = far = sel
        a = along[sel]
        # one median call per pixel set: these medians are most of the seabed model's fit at startup
        m, chroma1, chroma2, tex, rg, gb, g = np.median(
            np.stack(
                [a, p1[sel] / (a + 8.0), p2[sel] / (a + 8.0), texture[sel], red_green[sel], green_blue[sel], green[sel]]
            ),
            axis=1,
        )
        near_along, near_rg, near_gb, near_g = np.median(
            np.stack([along[near], red_green[near], green_blue[near], green[near]]), axis=1
        )
        far_along, far_g = np.median(np.stack([along[far], green[far]]), axis=1)
        m = float(m)
        q10, q25, q75, q90 = np.percentile(a, (10, 25, 75, 90))
        out[k] = (
            m / 255.0,
            np.log(m + 8.0),
            chroma1,
            chroma2,
            tex,
            q90 / 255.0,
            q10 / 255.0,
            (near_along - far_along) / (m + 8.0),
            (q75 - q25) / (m + 8.0),
            rg,
            gb,
            near_rg,
            near_gb,
            np.percentile(red_green[sel], 75),
            g,
            near_g - far_g,
        )
    return out


def _descriptors(kinds: tuple[str, ...], picks, confidences) -> tuple[LandscapeDescriptor, ...]:
    out = []
    for (area, phrase), k, confidence in zip(THIRDS, picks, confidences):
        words = KIND_WORDS[kinds[k]]
        out.append(LandscapeDescriptor(words, area, f"a {words} {phrase}", round(float(confidence), 3)))
    return tuple(out)


def _noisy_copies(images, copies: int, noise: float, rng: np.random.Generator):
    """(kind, image with seeded camera noise): the references are noise-free, the camera is not."""
    for kind, img in images:
        for _ in range(copies):
            yield kind, np.clip(img + rng.normal(0.0, noise, img.shape), 0, 255).astype(np.uint8)


@dataclass(frozen=True)
class LandscapeModel:
    """Centroids of the level reference thirds' cues per landscape kind, and the cues' spread."""

    basis: WaterBasis
    kinds: tuple[str, ...]
    centroids: np.ndarray
    scale: np.ndarray

    @classmethod
    def from_references(cls, refs: References, basis: WaterBasis, copies: int = 2) -> LandscapeModel:
        """Learnt from `copies` seeded copies of each noise-free reference with the camera's noise."""
        kinds = tuple(dict.fromkeys(kind for kind, _ in refs.landscapes))
        samples: dict[str, list] = {kind: [] for kind in kinds}
        for kind, noisy in _noisy_copies(refs.landscapes, copies, CAMERA_NOISE, np.random.default_rng(2)):
            samples[kind].extend(cues(noisy, basis))
        everything = np.concatenate([np.array(v) for v in samples.values()])
        scale = everything.std(axis=0) + 1e-6
        centroids = np.stack([np.mean(samples[k], axis=0) for k in kinds]) / scale
        return cls(basis, kinds, centroids, scale)

    def describe(self, rgb: np.ndarray) -> tuple[LandscapeDescriptor, ...]:
        dist = np.linalg.norm(self.centroids[None] - (cues(rgb, self.basis) / self.scale)[:, None], axis=2) + 1e-6
        picks = np.argmin(dist, axis=1)
        shares = (1.0 / dist[np.arange(3), picks]) / np.sum(1.0 / dist, axis=1)
        return _descriptors(self.kinds, picks, shares)


@dataclass(frozen=True)
class SeabedModel:
    """A multinomial logistic model of the landscape kind from a seabed frame third's standardised cues."""

    basis: WaterBasis
    kinds: tuple[str, ...]
    mean: np.ndarray
    scale: np.ndarray
    weights: np.ndarray
    """(cues + bias, kinds)."""
    background: Callable[[np.ndarray], np.ndarray] | None = None
    """Frame -> pixels no object claims (the detector's): a reef or a wreck below is not the landscape."""

    @classmethod
    def from_references(
        cls,
        refs: References,
        basis: WaterBasis,
        background: Callable[[np.ndarray], np.ndarray] | None = None,
        copies: int = 2,
        l2: float = 0.001,
        steps: int = 2000,
    ) -> SeabedModel:
        """Gradient descent on the softmax loss over the seabed references' thirds, each reference in `copies`
        seeded noisy copies (the camera's noise, halved: a 64-pixel frame area-resized to SEABED_EDGE)."""
        kinds = tuple(dict.fromkeys(kind for kind, _ in refs.seabed))
        rows: list[np.ndarray] = []
        y: list[int] = []
        for kind, noisy in _noisy_copies(refs.seabed, copies, CAMERA_NOISE / 2.0, np.random.default_rng(3)):
            rows.extend(seabed_cues(noisy, basis, None if background is None else background(noisy)))
            y += [kinds.index(kind)] * 3
        x, truth = np.array(rows), np.eye(len(kinds))[y]
        mean, scale = x.mean(axis=0), x.std(axis=0) + 1e-6
        z = np.hstack([(x - mean) / scale, np.ones((len(x), 1))])
        w = np.zeros((z.shape[1], len(kinds)))
        for _ in range(steps):
            p = _softmax(z @ w)
            w -= 0.5 * (z.T @ (p - truth) / len(z) + l2 * np.vstack([w[:-1], np.zeros((1, len(kinds)))]))
        return cls(basis, kinds, mean, scale, w, background)

    def probabilities(self, rgb: np.ndarray) -> np.ndarray:
        """(3 thirds, kinds) probabilities of each kind."""
        background = None if self.background is None else self.background(rgb)
        z = (seabed_cues(rgb, self.basis, background) - self.mean) / self.scale
        return _softmax(np.hstack([z, np.ones((3, 1))]) @ self.weights)

    def describe(self, rgb: np.ndarray) -> tuple[LandscapeDescriptor, ...]:
        p = self.probabilities(rgb)
        picks = np.argmax(p, axis=1)
        return _descriptors(self.kinds, picks, p[np.arange(3), picks])


def _softmax(s: np.ndarray) -> np.ndarray:
    e = np.exp(s - s.max(axis=1, keepdims=True))
    return e / e.sum(axis=1, keepdims=True)
