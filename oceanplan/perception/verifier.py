"""The learnt check on each candidate detection: is this colour blob really that object?

The colour models (colour.py) find every blob in an object's colours; on their own they also find
grey patches of plain seabed that look like a far wreck, and lose faded objects near the visibility
range when a fixed confidence threshold decides. A small network over each candidate's shape, size,
place in the frame, colour evidence and the close model's cues (geometry.py) gives the probability
that it is the object, trained on simulator frames labelled from ground truth by `train_verifier.py`
(random worlds only: neither the benchmark's worlds nor the missions' are seen). The probability
becomes the detection's confidence. It is the default (`[vlm] verifier = "learnt"`); "rules" keeps the
fixed thresholds, the perception benchmark's baseline.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from torch import nn

from oceanplan.errors import InputError
from oceanplan.perception.colour import LABELS

CLASSES = LABELS[:-1]
FEATURES = (
    "coral_reef",
    "glider",
    "warship",
    "confidence",
    "log_area",
    "fill",
    "log_aspect",
    "box_x",
    "box_y",
    "box_w",
    "box_h",
    "size",
    "log_apparent",
    "log_box",
    "saturation",
    "brightness",
    "contrast",
)
WEIGHTS, META = "verifier.pt", "verifier.json"


@dataclass(frozen=True)
class Candidate:
    """One blob the colour models found: what the verifier reads of it."""

    kind: str
    confidence: float
    """The colour evidence, scaled down for specks near the least area (detector.py)."""
    pixels: int
    bbox: tuple[int, int, int, int]
    frame: tuple[int, int]
    cues: np.ndarray
    """The close model's cues: log apparent size, log box size, saturation, brightness, contrast."""

    def features(self) -> np.ndarray:
        x0, y0, x1, y1 = self.bbox
        w, h = self.frame
        bw, bh = x1 - x0 + 1, y1 - y0 + 1
        onehot = [float(self.kind == c) for c in CLASSES]
        return np.array(
            [
                *onehot,
                self.confidence,
                math.log(self.pixels / (w * h)),
                self.pixels / (bw * bh),
                math.log(bw / bh),
                (x0 + x1 + 1) / (2 * w),
                (y0 + y1 + 1) / (2 * h),
                bw / w,
                bh / h,
                w / 128.0,
                *self.cues,
            ],
            np.float32,
        )


def network(hidden: int) -> nn.Sequential:
    return nn.Sequential(
        nn.Linear(len(FEATURES), hidden), nn.ReLU(), nn.Linear(hidden, hidden), nn.ReLU(), nn.Linear(hidden, 1)
    )


class Verifier:
    """Feature scaling + the network + the acceptance threshold chosen on validation worlds."""

    def __init__(self, net: nn.Sequential, mean: np.ndarray, scale: np.ndarray, threshold: float) -> None:
        self.net, self.threshold = net.eval(), float(threshold)
        self.mean, self.scale = mean.astype(np.float32), scale.astype(np.float32)

    def probabilities(self, rows: np.ndarray) -> np.ndarray:
        with torch.no_grad():
            z = torch.from_numpy((rows - self.mean) / self.scale)
            return torch.sigmoid(self.net(z)).numpy()[:, 0]

    def __call__(self, candidate: Candidate) -> float | None:
        """The detector's check: the candidate's probability when it reaches the threshold, else None."""
        p = float(self.probabilities(candidate.features()[None])[0])
        return p if p >= self.threshold else None

    def save(self, folder: Path, record: dict) -> None:
        """The weights and, beside them, the scaling, threshold and `record` (training config and figures)."""
        torch.save(self.net.state_dict(), folder / WEIGHTS)
        meta = {
            "features": list(FEATURES),
            "hidden": self.net[0].out_features,
            "threshold": self.threshold,
            "mean": self.mean.tolist(),
            "scale": self.scale.tolist(),
            **record,
        }
        (folder / META).write_text(json.dumps(meta, indent=2) + "\n")

    @classmethod
    def load(cls, folder: Path) -> Verifier:
        meta_path, weights = folder / META, folder / WEIGHTS
        if not meta_path.exists() or not weights.exists():
            raise InputError(
                f"no detection verifier in {folder} (expected {META} and {WEIGHTS}); train one with "
                '`python -m oceanplan.perception.train_verifier` or set vlm.verifier = "rules"',
                where="vlm.verifier",
            )
        meta = json.loads(meta_path.read_text())
        if meta.get("features") != list(FEATURES):
            raise InputError(
                f"{meta_path}: trained on features {meta.get('features')}, this version reads "
                f"{list(FEATURES)}; train it again",
                where="vlm.verifier",
            )
        net = network(int(meta["hidden"]))
        net.load_state_dict(torch.load(weights, weights_only=True))
        return cls(net, np.array(meta["mean"]), np.array(meta["scale"]), meta["threshold"])
