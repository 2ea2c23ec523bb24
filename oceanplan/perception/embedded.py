"""The embedded perception backend: the OpenCV detector and the landscape model, from pixels only."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from oceanplan.config import VLMConfig
from oceanplan.perception.classes import object_classes
from oceanplan.perception.detector import Detector
from oceanplan.perception.fitted import load_or_fit
from oceanplan.perception.geometry import seen_below
from oceanplan.perception.references import REFERENCE_DIR, load_references
from oceanplan.perception.verifier import Verifier
from oceanplan.types import Observation, SceneDescription


class EmbeddedPerception:
    """Offline default: colour models learnt from the reference images of the classes of the knowledge file
    at `knowledge` (empty: the shipped one), fitted once per machine (fitted.py), with fixed thresholds or
    (vlm.verifier = "learnt") the detection verifier trained beside them."""

    name = "embedded"

    def __init__(self, config: VLMConfig, knowledge: str = "") -> None:
        folder = Path(config.references) if config.references else REFERENCE_DIR
        refs = load_references(folder, object_classes(knowledge))  # a folder without its images fails here
        verifier = Verifier.load(folder) if config.verifier == "learnt" else None
        fitted = load_or_fit(folder, refs, config, verifier)
        self.detector = Detector(refs, config, verifier, fitted=(fitted.colour, fitted.close))
        self.landscape = fitted.landscape
        self.seabed = dataclasses.replace(fitted.seabed, background=self.detector.background)

    def detect(
        self, rgb: np.ndarray, heading_offset: float = 0.0, pitch_offset: float = 0.0
    ) -> tuple[Observation, ...]:
        """Objects in `rgb`, from its pixels only (where the frame looks is not read)."""
        return self.detector.observations(rgb)

    def describe(
        self,
        rgb: np.ndarray,
        heading_deg: float | None = None,
        seabed: np.ndarray | None = None,
        seabed_pitch_deg: float | None = None,
    ) -> SceneDescription:
        """Objects from `rgb` and, below its field of view, from `seabed` (the view's frame looking down);
        landscapes from `seabed` when there is one (a level frame shows mostly water), else from `rgb`."""
        objects = self.detector.observations(rgb, heading_deg)
        if seabed is None:
            return SceneDescription(objects, self.landscape.describe(rgb), heading_deg)
        return SceneDescription(
            seen_below(objects, self.detector.observations(seabed, heading_deg)),
            self.seabed.describe(seabed),
            heading_deg,
        )
