"""Landscapes in procedural worlds: what the seabed model calls a frame from the missions' cruise depth.

    python benchmarks/bench_landscapes.py [--baseline DIR] [--families wreck,glider-reef]
                                          [--seeds 9000-9003] [--frames 90]

The knowledge prior weighs each map cell by its believed landscape, so a plain taken for canyon rock
draws a wreck search. On the procedural continental slope a plain sinks by up to 8 m toward a canyon,
and darker water makes it look like canyon rock to a model that learnt from one-landscape worlds. Per
world of the `--families` (development seeds the references do not use): `--frames` seabed frames (the
sense action's down-looking view, 64 px) from the world's cruise depth over spots whose landscape is the
same 12 m around, as many per landscape as the world allows. Labels are the terrain's own regions. Prints
the confusion (rows: truth, columns: what the model said, per image third) and the accuracy per truth, for
the shipped perception and (same run, same frames) the one whose references folder is `--baseline`.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from oceanplan.config import MotionConfig, VLMConfig
from oceanplan.experiments.__main__ import seed_range
from oceanplan.perception.embedded import EmbeddedPerception
from oceanplan.perception.landscape import KIND_WORDS
from oceanplan.perception.make_references import one_landscape
from sim import OceanWorld
from sim.procedural import generate
from sim.terrain import REGION_KINDS

SEABED_PITCH = math.radians(MotionConfig().seabed_pitch_deg)
SUNK = 0.6
"""Plains the slope has sunk by at least this share of its 8 m (those beside a canyon) are also scored apart."""


def labelled(families: list[str], seeds: Sequence[int], count: int) -> list[tuple[np.ndarray, str, float]]:
    """(seabed frame, true landscape, how far the slope has sunk the spot (0-1 of its 8 m)): per world up to
    `count` // 3 of each landscape, at seeded spots."""
    out = []
    quota = max(1, count // len(REGION_KINDS))
    for family in families:
        for seed in seeds:
            scen = generate(family, seed)
            world = OceanWorld(dataclasses.replace(scen, objects=()), seed)
            rng, depth = np.random.default_rng([seed, 7]), -scen.start.depth_m
            taken = dict.fromkeys(REGION_KINDS, 0)
            try:
                for _ in range(200 * count):  # a world may hold too little of a landscape: give up on it
                    if min(taken.values()) >= quota:
                        break
                    x, y = rng.uniform(100.0, scen.size_m - 100.0, 2)
                    kind = one_landscape(world, x, y)
                    if kind is None or taken[kind] >= quota:
                        continue
                    if not 3.0 <= depth - world.heights.height_at(x, y) <= 25.0:
                        continue
                    world.set_pose(x, y, depth, rng.uniform(-math.pi, math.pi), 0.0)
                    sunk = float(world.terrain.slope(np.r_[x], np.r_[y])[0])
                    out.append((world.camera(64, 64, pitch_offset=SEABED_PITCH).rgb, kind, sunk))
                    taken[kind] += 1
            finally:
                world.close()
    return out


def confusion(perception: EmbeddedPerception, frames: list[tuple[np.ndarray, str, float]]) -> np.ndarray:
    words = [KIND_WORDS[k] for k in REGION_KINDS]
    table = np.zeros((len(words), len(words)), int)
    for rgb, truth, _ in frames:
        for d in perception.seabed.describe(rgb):
            table[REGION_KINDS.index(truth), words.index(d.kind)] += 1
    return table


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", type=Path, help="a references folder to compare with (e.g. an earlier one)")
    ap.add_argument("--families", default="wreck,glider-reef")
    ap.add_argument("--seeds", default="9000-9003", help="A-B or a,b,c: development seeds")
    ap.add_argument("--frames", type=int, default=90, help="seabed frames per world")
    args = ap.parse_args()
    frames = labelled(args.families.split(","), seed_range(args.seeds), args.frames)
    print(f"{len(frames)} seabed frames from cruise depth, worlds {args.families} {args.seeds}")
    rows = {"shipped": VLMConfig()}
    if args.baseline:
        rows["baseline"] = VLMConfig(references=str(args.baseline))
    sunk = [f for f in frames if f[1] == "plain" and f[2] >= SUNK]
    print(f"{len(sunk)} of the plain frames lie where the slope has sunk the plain by {SUNK:.0%} of its 8 m or more")
    for name, config in rows.items():
        perception = EmbeddedPerception(config)
        table = confusion(perception, frames)
        print(f"\n{name}: rows truth, columns said ({', '.join(REGION_KINDS)}); accuracy per truth")
        for k, (kind, row) in enumerate(zip(REGION_KINDS, table)):
            print(f"  {kind:8}" + "".join(f"{v:7d}" for v in row) + f"   {row[k] / max(1, row.sum()):.3f}")
        print(f"  overall accuracy {np.trace(table) / max(1, table.sum()):.3f}")
        deep = confusion(perception, sunk)[0] / max(1, len(sunk) * 3)
        print(f"  sunk plains: {deep[0]:.3f} said plain, {deep[2]:.3f} canyon")


if __name__ == "__main__":
    main()
