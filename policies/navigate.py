"""The trained navigate policy as an object with ``predict(obs) -> action``, saved without pickles.

A policy is two files: ``NAME.pt`` (a plain ``state_dict``, loaded with ``weights_only=True``) and
``NAME.json`` beside it (the network's constructor parameters under ``"network"``, plus whatever
the training script recorded: config, wall time, evaluation figures). Both may come from elsewhere, so a
missing, oversized, corrupt or mismatched file is a :class:`PolicyError` naming it, and the constructor
parameters are bounded before a network is built from them.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import torch

from policies.networks import QNetwork
from sim.exits import BadInput, one_line

MAX_WEIGHTS_BYTES = 64 * 1024 * 1024
"""The largest weights file read (the shipped one takes 0.6 MB)."""
MAX_META_BYTES = 1024 * 1024
NETWORK_BOUNDS = {"image_size": (2, 8, 512), "channels": (3, 1, 256)}
"""Each list parameter of ``"network"``: (length, least, greatest element)."""
MAX_FEATURES = 4096
N_ACTIONS = 4


class PolicyError(BadInput):
    """A policy file that is missing, corrupt or not a navigate policy; the message names it (a CLI exits 2)."""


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


def _torch_reason(exc: BaseException) -> str:
    """Why torch could not read a file, in a few words: its first sentence (the rest of a weights-only refusal
    suggests loading the file as code, which is what must not happen)."""
    first = one_line(exc).split(". ", 1)[0].split(" | ", 1)[0]
    return f"{type(exc).__name__}: {first[:200]}"


def _read(path: Path, limit: int) -> bytes:
    if not path.is_file():
        raise PolicyError(f"navigate policy file not found: {path}")
    if path.stat().st_size > limit:
        raise PolicyError(f"{path}: larger than {limit} bytes; not a navigate policy file")
    try:
        return path.read_bytes()
    except OSError as exc:
        raise PolicyError(f"{path}: cannot read the policy file: {exc.strerror or exc}") from None


def _network(meta: Any, meta_path: Path) -> dict[str, Any]:
    """The sidecar's ``"network"`` parameters, each of the right type and bounded (a hostile sidecar must not
    build a network too big for memory)."""
    n = meta.get("network") if isinstance(meta, dict) else None
    if not isinstance(n, dict):
        raise PolicyError(f'{meta_path}: expected a JSON object with a "network" table of constructor parameters')

    def whole(value: Any, lo: int, hi: int) -> bool:
        return isinstance(value, int) and not isinstance(value, bool) and lo <= value <= hi

    for key, (length, lo, hi) in NETWORK_BOUNDS.items():
        value = n.get(key)
        if not (isinstance(value, list) and len(value) == length and all(whole(v, lo, hi) for v in value)):
            raise PolicyError(
                f"{meta_path}: network.{key}: expected {length} integers from {lo} to {hi}, got {value!r}"
            )
    if not whole(n.get("features_dim"), 1, MAX_FEATURES):
        raise PolicyError(f"{meta_path}: network.features_dim: expected an integer from 1 to {MAX_FEATURES}")
    if n.get("n_actions") != N_ACTIONS:
        raise PolicyError(f"{meta_path}: network.n_actions: expected {N_ACTIONS} (the navigate actions)")
    return n


def load_navigate_policy(path: Path | str | None = None) -> NavigatePolicy:
    """Load a saved policy (default: the shipped one). The weights are read as data only (``weights_only``:
    a pickle that would run code is refused); anything wrong with either file raises :class:`PolicyError`."""
    path = Path(path) if path is not None else SHIPPED
    meta_path = path.with_suffix(".json")
    _read(path, MAX_WEIGHTS_BYTES)
    try:
        meta = json.loads(_read(meta_path, MAX_META_BYTES))
    except (ValueError, RecursionError) as exc:  # not JSON, not UTF-8, nested too deeply
        raise PolicyError(f"{meta_path}: not a valid policy sidecar (JSON): {one_line(exc)}") from None
    n = _network(meta, meta_path)
    net = QNetwork(tuple(n["image_size"]), tuple(n["channels"]), n["features_dim"], n["n_actions"])
    try:
        state = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # torch raises pickle, zip, EOF and runtime errors for a file it cannot read
        raise PolicyError(f"{path}: not a saved policy state_dict ({_torch_reason(exc)})") from None
    if not isinstance(state, dict):
        raise PolicyError(f"{path}: expected a state_dict of tensors, got {type(state).__name__}")
    try:
        net.load_state_dict(state)
    except (RuntimeError, TypeError, ValueError, AttributeError) as exc:  # missing, extra or misshapen weights
        raise PolicyError(
            f"{path}: its weights do not fit the network {meta_path} describes: {one_line(exc)}"
        ) from None
    return NavigatePolicy(net, meta)
