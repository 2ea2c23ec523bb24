"""The learnt check on each candidate detection: is this colour blob really that object?

The colour models (colour.py) find every blob in an object's colours; on their own they also find
grey patches of plain seabed that look like a far wreck, and lose faded objects near the visibility
range when a fixed confidence threshold decides. A small network over each candidate's shape, size,
place in the frame, colour evidence and the close model's cues (geometry.py) gives the probability
that it is the object, trained on simulator frames labelled from ground truth by `train_verifier.py`
(random worlds only: neither the benchmark's worlds nor the missions' are seen). The probability
becomes the detection's confidence. It is the default (`[vlm] verifier = "learnt"`); "rules" keeps the
fixed thresholds, the perception benchmark's baseline. The classes it was trained on are the first of
its features (a one-hot of the candidate's class), so it decides only those: a class added later (a
knowledge entry with its references) is held to the fixed thresholds until the verifier is retrained.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from oceanplan.errors import InputError, one_line

CUES = (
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
"""What a verifier reads of a candidate besides its class."""
WEIGHTS, META = "verifier.pt", "verifier.json"
MAX_HIDDEN = 1024
"""The widest hidden layer a verifier.json may ask for (the shipped one has 32): a hostile one must not
build a network too big for memory."""
MAX_FILE_BYTES = 16 * 1024 * 1024
MAX_CLASSES = 256
"""The most classes a verifier.json may name: its first layer grows with them."""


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

    def features(self, classes: tuple[str, ...]) -> np.ndarray:
        """Its class one-hot over `classes` (a verifier's), then the CUES."""
        x0, y0, x1, y1 = self.bbox
        w, h = self.frame
        bw, bh = x1 - x0 + 1, y1 - y0 + 1
        onehot = [float(self.kind == c) for c in classes]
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


def features(classes: tuple[str, ...]) -> tuple[str, ...]:
    """The input names of a verifier for `classes`."""
    return (*classes, *CUES)


def network(hidden: int, classes: int) -> nn.Sequential:
    return nn.Sequential(
        nn.Linear(classes + len(CUES), hidden), nn.ReLU(), nn.Linear(hidden, hidden), nn.ReLU(), nn.Linear(hidden, 1)
    )


class Verifier:
    """Feature scaling + the network + the acceptance threshold chosen on validation worlds, for `classes`."""

    def __init__(
        self, net: nn.Sequential, mean: np.ndarray, scale: np.ndarray, threshold: float, classes: tuple[str, ...]
    ) -> None:
        self.net, self.threshold, self.classes = net.eval(), float(threshold), classes
        self.mean, self.scale = mean.astype(np.float32), scale.astype(np.float32)

    def probabilities(self, rows: np.ndarray) -> np.ndarray:
        with torch.no_grad():
            z = torch.from_numpy((rows - self.mean) / self.scale)
            return torch.sigmoid(self.net(z)).numpy()[:, 0]

    def __call__(self, candidate: Candidate) -> float | None:
        """The detector's check: the candidate's probability when it reaches the threshold, else None."""
        p = float(self.probabilities(candidate.features(self.classes)[None])[0])
        return p if p >= self.threshold else None

    def save(self, folder: Path, record: dict) -> None:
        """The weights and, beside them, the scaling, threshold and `record` (training config and figures)."""
        torch.save(self.net.state_dict(), folder / WEIGHTS)
        meta = {
            "features": list(features(self.classes)),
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
        meta = _meta(meta_path)
        classes = tuple(meta["features"][: -len(CUES)])
        net = network(meta["hidden"], len(classes))
        try:
            if weights.stat().st_size > MAX_FILE_BYTES:
                raise ValueError(f"larger than {MAX_FILE_BYTES} bytes")
            net.load_state_dict(torch.load(weights, map_location="cpu", weights_only=True))
        except Exception as exc:  # torch raises pickle, zip, EOF and runtime errors for a file it cannot use
            # its first sentence only: the rest of a weights-only refusal suggests loading the file as code
            reason = one_line(exc).split(". ", 1)[0][:200]
            raise InputError(
                f"{weights}: not the weights of the network {META} describes ({type(exc).__name__}: {reason}); "
                "train it again",
                where="vlm.verifier",
            ) from None
        return cls(net, np.array(meta["mean"]), np.array(meta["scale"]), meta["threshold"], classes)


def _meta(path: Path) -> dict[str, Any]:
    """verifier.json, checked before a network is built from it: features that are class names then the CUES
    this version reads, a bounded width, finite scaling (no zero scale) and a threshold in [0, 1]; else an
    InputError naming the file."""

    def refuse(what: str) -> InputError:
        return InputError(f"{path}: {what}; train it again", where="vlm.verifier")

    try:
        if path.stat().st_size > MAX_FILE_BYTES:
            raise refuse(f"larger than {MAX_FILE_BYTES} bytes")
        meta = json.loads(path.read_bytes())
    except (OSError, ValueError, RecursionError) as exc:  # unreadable, not JSON or not UTF-8, nested too deeply
        raise refuse(f"not a readable verifier JSON ({one_line(exc)})") from None
    if not isinstance(meta, dict):
        raise refuse("expected a JSON object")
    names = meta.get("features")
    if not (
        isinstance(names, list)
        and len(CUES) < len(names) <= len(CUES) + MAX_CLASSES
        and names[-len(CUES) :] == list(CUES)
        and all(isinstance(n, str) and n.isidentifier() for n in names[: -len(CUES)])
        and len(set(names)) == len(names)
    ):
        raise refuse(
            f"trained on features {str(names)[:200]}, "
            f"this version reads 1 to {MAX_CLASSES} class names then {list(CUES)}"
        )
    hidden = meta.get("hidden")
    if isinstance(hidden, bool) or not isinstance(hidden, int) or not 1 <= hidden <= MAX_HIDDEN:
        raise refuse(f"'hidden' must be an integer from 1 to {MAX_HIDDEN}, got {hidden!r}")
    for key in ("mean", "scale"):
        value = meta.get(key)
        if not (
            isinstance(value, list)
            and len(value) == len(names)
            and all(isinstance(v, int | float) and not isinstance(v, bool) and -1e30 < v < 1e30 for v in value)
            and (key == "mean" or all(v != 0 for v in value))
        ):
            raise refuse(f"{key!r} must be {len(names)} numbers within ±1e30" + (", none 0" if key == "scale" else ""))
    threshold = meta.get("threshold")
    if isinstance(threshold, bool) or not isinstance(threshold, int | float) or not 0.0 <= threshold <= 1.0:
        raise refuse(f"'threshold' must be a number in [0, 1], got {threshold!r}")
    return meta
