"""The embedded perception backend: the OpenCV detector and the landscape model, from pixels only."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from oceanplan.config import VLMConfig
from oceanplan.perception.detector import Detector
from oceanplan.perception.landscape import LandscapeModel, SeabedModel
from oceanplan.perception.references import REFERENCE_DIR, load_references
from oceanplan.types import Observation, SceneDescription


class EmbeddedPerception:
    """Offline default: colour models and size thresholds learnt from the shipped reference images."""

    name = "embedded"

    def __init__(self, config: VLMConfig) -> None:
        refs = load_references(Path(config.references) if config.references else REFERENCE_DIR)
        self.detector = Detector(refs, config)
        self.landscape = LandscapeModel.from_references(refs, self.detector.model.basis)
        self.seabed = SeabedModel.from_references(refs, self.detector.model.basis, self.detector.background)

    def detect(self, rgb: np.ndarray) -> tuple[Observation, ...]:
        return self.detector.observations(rgb)

    def describe(self, rgb: np.ndarray, heading_deg: float | None = None,
                 seabed: np.ndarray | None = None) -> SceneDescription:
        """Objects from `rgb`; landscapes from `seabed`, the view's frame looking down, when there is one (a
        level frame shows mostly water), else from `rgb`."""
        landscapes = self.seabed.describe(seabed) if seabed is not None else self.landscape.describe(rgb)
        return SceneDescription(self.detector.observations(rgb, heading_deg), landscapes, heading_deg)
