"""The trained navigate policy as an object with ``predict(obs) -> action``, saved without pickles.

A policy is two files: ``NAME.pt`` (a plain ``state_dict``, loaded with ``weights_only=True``) and
``NAME.json`` beside it (the network's constructor parameters under ``"network"``, plus whatever
the training script recorded: config, wall time, evaluation figures).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import torch

from policies.networks import QNetwork

SHIPPED = Path(__file__).resolve().parent / "navigate_dqn.pt"
"""The policy selected on validation seeds by ``python -m policies.train_navigate --ship``."""


class NavigatePolicy:
    """Greedy actions of a :class:`QNetwork` on single images (H, W, 3) or batches (N, H, W, 3)."""

    def __init__(self, net: QNetwork, meta: dict):
        self.net = net.eval()
        self.meta = meta
        self.image_size = tuple(meta["network"]["image_size"])

    def q_values(self, obs: np.ndarray) -> np.ndarray:
        batch = np.asarray(obs)[None] if np.ndim(obs) == 3 else np.asarray(obs)
        with torch.no_grad():
            return self.net(torch.as_tensor(batch)).numpy()

    def predict(self, obs: np.ndarray) -> int | np.ndarray:
        actions = self.q_values(obs).argmax(axis=1)
        return int(actions[0]) if np.ndim(obs) == 3 else actions


def network_params(image_size: tuple[int, int], channels: tuple[int, int, int], features_dim: int) -> dict:
    return {"image_size": list(image_size), "channels": list(channels), "features_dim": features_dim, "n_actions": 4}


def save_policy(path: Path | str, state_dict: dict, meta: dict) -> Path:
    """Write ``path`` (.pt state_dict) and its .json; ``meta["network"]`` must hold the constructor params."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    torch.save({k: v.detach().cpu().clone() for k, v in state_dict.items()}, path)
    path.with_suffix(".json").write_text(json.dumps(meta, indent=2, sort_keys=True) + "\n")
    return path


def load_navigate_policy(path: Path | str | None = None) -> NavigatePolicy:
    """Load a saved policy (default: the shipped one); raises FileNotFoundError naming the missing file."""
    path = Path(path) if path is not None else SHIPPED
    meta_path = path.with_suffix(".json")
    for p in (path, meta_path):
        if not p.is_file():
            raise FileNotFoundError(f"navigate policy file not found: {p}")
    meta = json.loads(meta_path.read_text())
    n = meta["network"]
    net = QNetwork(tuple(n["image_size"]), tuple(n["channels"]), int(n["features_dim"]), int(n["n_actions"]))
    net.load_state_dict(torch.load(path, map_location="cpu", weights_only=True))
    return NavigatePolicy(net, meta)
