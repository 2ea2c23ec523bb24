"""False sightings in procedural worlds: what a long search sees where there is nothing to see.

    python benchmarks/bench_false_sightings.py [--baseline DIR] [--families wreck,glider-reef]
                                               [--seeds 9000-9003] [--frames 120]

A search crosses kilometres of bare canyon, hill and plain; every target the detector reports there
sends the vehicle after a phantom, and one that survives approach and capture is reported to the pilot
as found. Per world of the procedural `--families` (development seeds the verifier never trained on):
`--frames` frames from random places of the whole world (`samples.anywhere`: 1.5-10 m above the seabed,
level or pitched down) and half as many around its objects (`samples.frames`). Labels are the
simulator's ground truth, as in bench_perception.py. Prints, for the shipped perception and (same run,
same frames) the one whose references folder is `--baseline`:

- false sightings per 100 frames from random places (a class reported that ground truth does not show),
  and the share of those frames with any;
- precision and recall on the frames around objects.
"""

from __future__ import annotations

import argparse
from collections import Counter
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from oceanplan.config import VLMConfig
from oceanplan.experiments.__main__ import seed_range
from oceanplan.perception.embedded import EmbeddedPerception
from oceanplan.perception.samples import anywhere, frames

Labelled = tuple[np.ndarray, set[str], set[str]]


def labelled(families: list[str], seeds: Sequence[int], count: int) -> tuple[list[Labelled], list[Labelled]]:
    """(frames from random places, frames around objects), each with visible and ignored kinds."""
    rng = np.random.default_rng(3)
    bare: list[Labelled] = []
    near: list[Labelled] = []
    least = VLMConfig().min_area
    for family in families:
        name = f"procedural:{family}"
        for seed in seeds:
            bare.extend(anywhere(count, name, seed, rng))
            for _, rgb, seen, far, *_ in frames(count // 2, range(seed, seed + 1), rng, (), name):
                n = max(3, round(least * rgb.shape[0] * rgb.shape[1]))
                near.append((rgb, {v.kind for v in seen if v.pixels >= n}, {v.kind for v in seen} | far))
    return bare, near


def score(perception: EmbeddedPerception, bare: list[Labelled], near: list[Labelled]) -> dict[str, float]:
    false, with_any = Counter(), 0
    for rgb, visible, ignored in bare:
        wrong = {o.label for o in perception.detect(rgb)} - visible - ignored
        false.update(wrong)
        with_any += bool(wrong)
    tp = fp = fn = 0
    for rgb, visible, ignored in near:
        found = {o.label for o in perception.detect(rgb)}
        tp += len(found & visible)
        fn += len(visible - found)
        fp += len(found - visible - ignored)
    return {
        "false_per_100": 100 * sum(false.values()) / max(1, len(bare)),
        "frames_with_false": with_any / max(1, len(bare)),
        **{f"false_{k}": 100 * v / max(1, len(bare)) for k, v in sorted(false.items())},
        "precision": tp / max(1, tp + fp),
        "recall": tp / max(1, tp + fn),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", type=Path, help="a references folder to compare with (e.g. an earlier verifier)")
    ap.add_argument("--families", default="wreck,glider-reef")
    ap.add_argument("--seeds", default="9000-9003", help="A-B or a,b,c: development seeds")
    ap.add_argument("--frames", type=int, default=120, help="frames from random places per world")
    args = ap.parse_args()
    bare, near = labelled(args.families.split(","), seed_range(args.seeds), args.frames)
    print(f"{len(bare)} frames from random places, {len(near)} around objects, worlds {args.seeds}")
    rows = {"shipped": score(EmbeddedPerception(VLMConfig()), bare, near)}
    if args.baseline:
        rows["baseline"] = score(EmbeddedPerception(VLMConfig(references=str(args.baseline))), bare, near)
    keys = sorted({k for r in rows.values() for k in r}, key=lambda k: (not k.startswith("false"), k))
    print(f"{'':24}" + "".join(f"{name:>12}" for name in rows))
    for key in keys:
        print(f"{key:24}" + "".join(f"{r.get(key, 0.0):12.3f}" for r in rows.values()))


if __name__ == "__main__":
    main()
