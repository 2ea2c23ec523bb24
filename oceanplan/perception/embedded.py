"""The embedded perception backend: the OpenCV detector and the landscape model, from pixels only."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from oceanplan.config import VLMConfig
from oceanplan.perception.detector import Detector
from oceanplan.perception.geometry import seen_below
from oceanplan.perception.landscape import LandscapeModel, SeabedModel
from oceanplan.perception.references import REFERENCE_DIR, load_references
from oceanplan.perception.verifier import Verifier
from oceanplan.types import Observation, SceneDescription


class EmbeddedPerception:
    """Offline default: colour models learnt from the shipped reference images, with fixed thresholds or
    (vlm.verifier = "learnt") the detection verifier trained beside them."""

    name = "embedded"

    def __init__(self, config: VLMConfig) -> None:
        folder = Path(config.references) if config.references else REFERENCE_DIR
        refs = load_references(folder)
        self.detector = Detector(refs, config, Verifier.load(folder) if config.verifier == "learnt" else None)
        self.landscape = LandscapeModel.from_references(refs, self.detector.model.basis)
        self.seabed = SeabedModel.from_references(refs, self.detector.model.basis, self.detector.background)

    def detect(self, rgb: np.ndarray, heading_offset: float = 0.0,
               pitch_offset: float = 0.0) -> tuple[Observation, ...]:
        """Objects in `rgb`, from its pixels only (where the frame looks is not read)."""
        return self.detector.observations(rgb)

    def describe(self, rgb: np.ndarray, heading_deg: float | None = None, seabed: np.ndarray | None = None,
                 seabed_pitch_deg: float | None = None) -> SceneDescription:
        """Objects from `rgb` and, below its field of view, from `seabed` (the view's frame looking down);
        landscapes from `seabed` when there is one (a level frame shows mostly water), else from `rgb`."""
        objects = self.detector.observations(rgb, heading_deg)
        if seabed is None:
            return SceneDescription(objects, self.landscape.describe(rgb), heading_deg)
        return SceneDescription(seen_below(objects, self.detector.observations(seabed, heading_deg)),
                                self.seabed.describe(seabed), heading_deg)
