"""Train the detection verifier (verifier.py) on simulator frames labelled from ground truth.

    python -m oceanplan.perception.train_verifier             # ~10 min on two CPU cores; writes references/verifier.*
    python -m oceanplan.perception.train_verifier --smoke     # seconds: a test that the loop runs

Candidates are what the embedded detector finds with a check that accepts every blob (colour evidence
from CANDIDATE_CONFIDENCE on), in level frames (`samples.frames`) and in both frames of sense views
(`samples.sense_views`) of the random worlds `first_world`... and of the procedural worlds
`first_procedural`... of each family (development seeds, never the search benchmark's), with frames
from random places of those whole worlds (`samples.anywhere`: bare canyons and hills, where a detector
fit on the random worlds alone saw warships); never the benchmark's worlds (200 on) nor the mission
scenarios. A candidate is positive when ground truth shows its class in that frame (at least the
detector's least area) and negative when it shows none of it; a class present only as specks or beyond
the visibility range is left out, as the benchmark leaves it. The last `val_worlds` random worlds and
the last procedural world of each family are held out: the threshold is the one that maximises
min(precision, recall) on them, the objects no candidate covered counting as misses. Writes the
weights and a JSON of the config, the loss curve and the validation figures. The defaults were chosen
on the validation worlds' loss: with half the frames, or twice the epochs, the network fitted its
training blobs and lost precision on the held-out ones.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from tqdm import tqdm

from oceanplan.config import VLMConfig
from oceanplan.errors import add_debug, cli_main
from oceanplan.perception.detector import Detector
from oceanplan.perception.references import REFERENCE_DIR, load_references
from oceanplan.perception.samples import anywhere, frames, sense_views
from oceanplan.perception.verifier import Candidate, Verifier, network


@dataclass(frozen=True)
class TrainConfig:
    first_world: int = 100
    """Seed of the first random world; the benchmark's held-out worlds start at 200."""
    worlds: int = 16
    """Random worlds the frames come from (training and validation together)."""
    val_worlds: int = 4
    """The last this many worlds are held out to choose the threshold and report figures."""
    frames: int = 3200
    """Level frames placed around objects and in random directions (as the benchmark places them)."""
    views: int = 960
    """Sense views at the cruise depth: each gives a level and a seabed frame."""
    families: str = "wreck,glider-reef"
    """Procedural families (comma list, `sim.procedural`) whose worlds add frames; empty: random worlds only."""
    first_procedural: int = 2000
    """Seed of the first procedural world of each family (development seeds, 0-9999)."""
    procedural_worlds: int = 4
    """Procedural worlds per family; the last is held out with the validation worlds."""
    procedural_frames: int = 400
    """Level frames around objects per family (as `frames` places them)."""
    procedural_views: int = 120
    """Sense views per family."""
    anywhere: int = 80
    """Frames from random places of each procedural world (`samples.anywhere`)."""
    placement_seed: int = 1
    """Seed of the camera placements (the benchmark uses 2)."""
    hidden: int = 32
    """Width of the network's two hidden layers."""
    epochs: int = 300
    """Full-batch Adam steps."""
    lr: float = 3e-3
    """Adam learning rate."""
    weight_decay: float = 1e-3
    """Adam weight decay."""
    seed: int = 0
    """Seed of the network's initial weights."""
    out: str = ""
    """Folder the weights and their JSON go to; empty: the shipped references folder the detector loads from."""


PRESETS = {
    "smoke": {
        "worlds": 2,
        "val_worlds": 1,
        "frames": 12,
        "views": 4,
        "epochs": 5,
        "families": "wreck",
        "procedural_worlds": 1,
        "procedural_frames": 3,
        "procedural_views": 2,
        "anywhere": 3,
    }
}


@dataclass(frozen=True)
class Frame:
    """One labelled frame: its world, the candidates found, the classes truly visible and those left out."""

    world: str
    """`random:<seed>` or `procedural:<family>:<seed>`: what the validation split holds out."""
    candidates: tuple[Candidate, ...]
    visible: frozenset[str]
    ignored: frozenset[str]


class Recorder:
    """A check that accepts every candidate and keeps it."""

    def __init__(self) -> None:
        self.found: list[Candidate] = []

    def __call__(self, candidate: Candidate) -> float:
        self.found.append(candidate)
        return candidate.confidence


def collect(cfg: TrainConfig) -> list[Frame]:
    """Every frame's candidates and labels (see the module docstring)."""
    config = VLMConfig()
    recorder = Recorder()
    detector = Detector(load_references(REFERENCE_DIR), config, recorder)
    rng = np.random.default_rng(cfg.placement_seed)
    out: list[Frame] = []

    def add(world: str, rgb: np.ndarray, visible: set[str], ignored: set[str]) -> None:
        recorder.found.clear()
        detector.detect(rgb)
        out.append(Frame(world, tuple(recorder.found), frozenset(visible), frozenset(ignored - visible)))

    def add_worlds(generated: str, seeds: range, n_frames: int, n_views: int) -> None:
        for seed in tqdm(seeds, desc=generated, unit="world"):
            one, world = range(seed, seed + 1), f"{generated}:{seed}"
            for _, rgb, seen, far, *_ in frames(n_frames, one, rng, scenarios=(), generated=generated):
                least = max(3, round(config.min_area * rgb.shape[0] * rgb.shape[1]))
                add(world, rgb, {v.kind for v in seen if v.pixels >= least}, {v.kind for v in seen} | far)
            for rgb, seabed, level, below in sense_views(n_views, one, rng, scenarios=(), generated=generated):
                add(world, rgb, level, set())
                add(world, seabed, below, set())
            if generated.startswith("procedural:"):
                for rgb, visible, ignored in anywhere(cfg.anywhere, generated, seed, rng):
                    add(world, rgb, visible, ignored)

    add_worlds(
        "random",
        range(cfg.first_world, cfg.first_world + cfg.worlds),
        max(1, cfg.frames // cfg.worlds),
        max(1, cfg.views // cfg.worlds),
    )
    n = max(1, cfg.procedural_worlds)
    for family in _families(cfg):
        add_worlds(
            f"procedural:{family}",
            range(cfg.first_procedural, cfg.first_procedural + n),
            max(1, cfg.procedural_frames // n),
            max(1, cfg.procedural_views // n),
        )
    return out


def _families(cfg: TrainConfig) -> list[str]:
    return [f for f in cfg.families.split(",") if f] if cfg.procedural_worlds > 0 else []


def rows(data: list[Frame], classes: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Features (over `classes`) and labels of the candidates whose class is not left out."""
    kept = [(c, c.kind in f.visible) for f in data for c in f.candidates if c.kind not in f.ignored]
    return (
        np.stack([c.features(classes) for c, _ in kept]).astype(np.float32),
        np.array([float(label) for _, label in kept], np.float32),
    )


def scores(verifier: Verifier, data: list[Frame], threshold: float) -> dict:
    """Precision and recall of the detector with this verifier at `threshold`, counted as the benchmark does."""
    tp = fp = fn = 0
    for f in data:
        accepted = set()
        if f.candidates:
            p = verifier.probabilities(np.stack([c.features(verifier.classes) for c in f.candidates]))
            accepted = {c.kind for c, q in zip(f.candidates, p) if q >= threshold}
        for kind in verifier.classes:
            if kind in f.visible:
                tp += kind in accepted
                fn += kind not in accepted
            elif kind in accepted and kind not in f.ignored:
                fp += 1
    return {
        "threshold": round(threshold, 3),
        "precision": round(tp / max(1, tp + fp), 4),
        "recall": round(tp / max(1, tp + fn), 4),
        "tp": tp,
        "fp": fp,
        "fn": fn,
    }


def train(cfg: TrainConfig) -> tuple[Verifier, dict]:
    t0 = time.perf_counter()
    data = collect(cfg)
    last = cfg.first_world + cfg.worlds
    held = {f"random:{w}" for w in range(last - cfg.val_worlds, last)}
    held |= {f"procedural:{f}:{cfg.first_procedural + cfg.procedural_worlds - 1}" for f in _families(cfg)}
    fit, val = [f for f in data if f.world not in held], [f for f in data if f.world in held]
    classes = load_references(REFERENCE_DIR).names
    x, y = rows(fit, classes)
    torch.manual_seed(cfg.seed)
    mean, scale = x.mean(axis=0), x.std(axis=0) + 1e-6
    net = network(cfg.hidden, len(classes))
    opt = torch.optim.Adam(net.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    z, t = torch.from_numpy((x - mean) / scale), torch.from_numpy(y)[:, None]
    loss_fn = torch.nn.BCEWithLogitsLoss()
    curve = []
    for epoch in tqdm(range(cfg.epochs), desc="train", unit="epoch"):
        opt.zero_grad()
        loss = loss_fn(net(z), t)
        loss.backward()
        opt.step()
        if epoch % 20 == 0 or epoch == cfg.epochs - 1:
            curve.append({"epoch": epoch, "loss": round(loss.item(), 5)})
    verifier = Verifier(net, mean, scale, 0.5, classes)
    sweep = [scores(verifier, val, th) for th in np.linspace(0.05, 0.95, 19)]
    best = max(sweep, key=lambda s: (min(s["precision"], s["recall"]), s["precision"]))
    verifier = Verifier(net, mean, scale, best["threshold"], classes)
    record = {
        "config": dataclasses.asdict(cfg),
        "candidates": {"train": len(y), "positive": int(y.sum())},
        "frames": {"train": len(fit), "validation": len(val)},
        "loss_curve": curve,
        "validation": best,
        "validation_sweep": sweep,
        "train": scores(verifier, fit, best["threshold"]),
        "wall_s": round(time.perf_counter() - t0, 1),
    }
    return verifier, record


@cli_main
def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--smoke", action="store_true", help="a tiny run (seconds), for tests")
    for f in dataclasses.fields(TrainConfig):
        ap.add_argument("--" + f.name.replace("_", "-"), type=type(f.default), default=None)
    add_debug(ap)
    args = ap.parse_args(argv)
    values: dict[str, Any] = {**(PRESETS["smoke"] if args.smoke else {})}
    values.update(
        {f.name: getattr(args, f.name) for f in dataclasses.fields(TrainConfig) if getattr(args, f.name) is not None}
    )
    cfg = TrainConfig(**values)
    verifier, record = train(cfg)
    out = Path(cfg.out) if cfg.out else REFERENCE_DIR
    out.mkdir(parents=True, exist_ok=True)
    verifier.save(out, record)
    print(json.dumps({"validation": record["validation"], "train": record["train"], "out": str(out)}, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
