"""The embedded object detector: one RGB frame -> objects with a position category, from pixels only.

Each pixel gets the label with the highest posterior under the reference colour models (colour.py) and
each class's pixel prior; a class with `smooth_px` has its scores averaged over that many neighbours
(the wreck: grey specks of far seabed look like it). Pixels of one class are dilated so a reef's separate
blobs join and split into connected components; the biggest component of each class, with the others of
comparable size, becomes that class's detection (the missions never show two objects of a class at once,
and one observation per class is what the planners use). A detection that is a part of a bigger one in
another class's colours (the class's `part_of`) is dropped. Colour evidence: 1 - exp(-mean
log-likelihood ratio over 'none'), scaled down for specks near the least area. With a verifier
(verifier.py, "learnt", the default) every blob of a class it was trained on with some evidence is a
candidate and the verifier's probability decides and becomes the confidence; without one ("rules"), and
for a class it was not trained on, the evidence must reach `min_confidence` and the detection its class's
least size and fill. The box gives the sector and the close model (geometry.py) decides 'close'. Every
per-class fact comes from the knowledge file (classes.py)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import cv2
import numpy as np

from oceanplan.config import VLMConfig
from oceanplan.errors import InputError
from oceanplan.perception.colour import CAMERA_NOISE, ColourModel, PixelFeatures
from oceanplan.perception.geometry import CloseModel, sector
from oceanplan.perception.references import References
from oceanplan.perception.verifier import Candidate, Verifier
from oceanplan.types import Observation

_KERNEL = np.ones((3, 3), np.uint8)
MERGE = 0.25
"""Components of a class at least this share of its biggest one belong to the same object."""
CANDIDATE_CONFIDENCE = 0.02
"""With a verifier, blobs from this colour evidence on are candidates; the verifier decides."""
Check = Callable[[Candidate], float | None]
"""A verifier's decision on a candidate: its confidence when accepted, None when rejected. A trained
Verifier decides the classes it was trained on; any other check decides every class."""


@dataclass(frozen=True)
class Detection:
    """One detected object: class, box (x0, y0, x1, y1, inclusive), pixels, confidence, position category."""

    label: str
    bbox: tuple[int, int, int, int]
    pixels: int
    confidence: float
    position: str

    def observation(self, heading_deg: float | None = None) -> Observation:
        return Observation(self.label, self.position, round(self.confidence, 3), heading_deg)


def _box(mask: np.ndarray) -> tuple[int, int, int, int]:
    rows, cols = np.nonzero(mask)
    return int(cols.min()), int(rows.min()), int(cols.max()), int(rows.max())


def _box_area(bbox: tuple[int, int, int, int]) -> int:
    return (bbox[2] - bbox[0] + 1) * (bbox[3] - bbox[1] + 1)


class Detector:
    """Colour-model pixel classifier + connected components; build once, call per frame."""

    def __init__(
        self,
        refs: References,
        config: VLMConfig,
        verifier: Check | None = None,
        fitted: tuple[ColourModel, CloseModel] | None = None,
    ) -> None:
        """Fits the colour and close models on `refs`, unless `fitted` brings them (perception/fitted.py
        keeps them fitted with this config and verifier)."""
        self.config = config
        self.verifier = verifier
        self.classes, self.labels = refs.classes, refs.labels
        decides = verifier.classes if isinstance(verifier, Verifier) else refs.names if verifier else ()
        self.verified = frozenset(decides)
        """The classes the verifier decides; the others are held to the rules."""
        priors = [c.prior for c in refs.classes]
        self._log_prior = np.log(np.array([*priors, 1.0 - sum(priors)], np.float32))[:, None, None]
        self._part_of = {(c.name, big): share for c in refs.classes for big, share in c.part_of}
        self.close_model: CloseModel | None = None  # calibration runs the detector before it has one
        if fitted is not None:
            self.model, self.close_model = fitted
            return
        self.model = ColourModel.from_references(refs)
        self.close_model = CloseModel.fit(self._calibration(refs))

    def _calibration(self, refs: References) -> dict[str, list]:
        """What the detector finds of each reference view's object (with the camera's noise added), and
        whether the view is truly nearer than its class's close_m: the samples the close model is fitted on."""
        rng = np.random.default_rng(1)
        samples: dict[str, list] = {c.name: [] for c in refs.classes}
        close = {c.name: c.close_m for c in refs.classes}
        for view in refs.views:
            noisy = np.clip(view.rgb + rng.normal(0.0, CAMERA_NOISE, view.rgb.shape), 0, 255).astype(np.uint8)
            for d, cues in self._found(noisy):
                if d.label == view.kind:
                    samples[d.label].append((view.distance_m <= close[d.label], cues))
        unseen = [kind for kind, rows in samples.items() if not rows]
        if unseen:
            raise InputError(
                f"the detector finds no {unseen[0]!r} in its reference views: its colours are the seabed's or "
                "another class's, or its views are too far",
                where="vlm.references",
            )
        return samples

    def _labels(self, features: PixelFeatures) -> tuple[np.ndarray, np.ndarray]:
        """Per-pixel label index into `labels` and the log-likelihood ratio of that label over 'none'."""
        scores = self.model.scores(features)
        for k, c in enumerate(self.classes):
            if c.smooth_px > 1:  # neighbours vote: lone specks of the class's colour are the seabed's
                scores[k] = cv2.blur(scores[k], (c.smooth_px, c.smooth_px))
        scores += self._log_prior
        label = np.argmax(scores, axis=0)
        ratio = np.take_along_axis(scores, label[None], axis=0)[0] - scores[-1]
        return label, ratio

    def background(self, rgb: np.ndarray) -> np.ndarray:
        """Pixels whose colours no object class claims: the landscape model reads only these."""
        label, _ = self._labels(self.model.basis.features(rgb))
        return label == len(self.labels) - 1

    def detect(self, rgb: np.ndarray) -> tuple[Detection, ...]:
        if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
            raise ValueError(f"expected an RGB uint8 image (H, W, 3), got {rgb.dtype} {rgb.shape}")
        return tuple(d for d, _ in self._found(rgb))

    def _found(self, rgb: np.ndarray) -> list[tuple[Detection, np.ndarray]]:
        """Detections with their close-model cues (positions need the fitted close model)."""
        h, w = rgb.shape[:2]
        features = self.model.basis.features(rgb)
        label, ratio = self._labels(features)
        min_px = max(3, round(self.config.min_area * h * w))
        candidates = sorted(
            (c for k in range(len(self.classes)) if (c := self._components(label == k, min_px, k))),
            key=lambda c: -c[1].sum(),
        )
        kept: list[tuple[int, np.ndarray]] = []
        found = []
        for k, core, whole in candidates:
            # a part of a bigger object in another class's colours: a wreck's rust, a reef's orange blob
            ring = (cv2.dilate(core.astype(np.uint8), _KERNEL, iterations=2) > 0) & ~core
            if any(
                np.count_nonzero(ring & other)
                > self._part_of.get((self.labels[k], self.labels[j]), 1.0) * np.count_nonzero(ring)
                for j, other in kept
            ):
                continue
            core_px = int(core.sum())
            evidence = 1.0 - math.exp(-float(ratio[core].mean()))
            confidence = min(1.0, max(0.0, evidence * min(1.0, core_px / (3.0 * min_px))))
            kind, spec = self.labels[k], self.classes[k]
            verified = self.verifier is not None and kind in self.verified
            if confidence < (CANDIDATE_CONFIDENCE if verified else self.config.min_confidence):
                continue
            bbox, pixels = _box(whole), int(whole.sum())
            cues = CloseModel.features(
                pixels,
                bbox,
                float(np.median(features.sat[core])),
                float(np.percentile(features.brightness[core], 90)),
                float(np.median(features.contrast[core])),
                (w, h),
                self.config.fov_deg,
            )
            if verified:
                assert self.verifier is not None
                confidence = self.verifier(Candidate(kind, confidence, pixels, bbox, (w, h), cues))
                if confidence is None:
                    continue
            elif core_px < spec.min_fill * _box_area(_box(core)) or core_px < spec.min_area * h * w:
                continue
            kept.append((k, whole))
            close = self.close_model is not None and self.close_model.close(kind, cues)
            found.append((Detection(kind, bbox, pixels, confidence, "close" if close else sector(bbox, (w, h))), cues))
        return found

    @staticmethod
    def _components(mask: np.ndarray, min_px: int, k: int) -> tuple[int, np.ndarray, np.ndarray] | None:
        """The class's biggest component (of its pixels dilated by one, so a reef's blobs join), and it with
        every other component at least a MERGE share of its size (a reef's far blobs), if big enough."""
        if int(mask.sum()) < min_px:
            return None
        count, comp = cv2.connectedComponents(cv2.dilate(mask.astype(np.uint8), _KERNEL), connectivity=8)
        own = np.bincount(comp[mask], minlength=count)
        own[0] = 0
        if own.max() < min_px:
            return None
        keep = own >= max(min_px, MERGE * own.max())
        return k, (comp == int(np.argmax(own))) & mask, keep[comp] & mask

    def observations(self, rgb: np.ndarray, heading_deg: float | None = None) -> tuple[Observation, ...]:
        return tuple(d.observation(heading_deg) for d in self.detect(rgb))
