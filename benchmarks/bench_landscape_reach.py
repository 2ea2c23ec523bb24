"""How far a seen landscape goes on: the procedural worlds against the belief map's spread.

    python benchmarks/bench_landscape_reach.py [--families wreck,glider-reef] [--seeds 0-9] [--pairs 4000]

The belief map spreads what the cameras saw onto the ground around it (`map/landscape.py`), and the
knowledge prior weighs that ground by it: how far a canyon seen at the start is believed to go on
decides whether a search stays or leaves. For `--pairs` random points of each world (development seeds)
and each distance d: the share of points d away (at a random bearing) whose landscape is the same, per
landscape seen; beside it, what the belief map believes at d after one sense sweep that saw only that
landscape (a 360-degree look of 20 m, the frames saying it with 0.9), and the worlds' base rates.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from oceanplan.experiments.__main__ import seed_range
from oceanplan.map.belief import LANDSCAPE_KINDS, BeliefMap
from sim.procedural import generate
from sim.terrain import REGION_KINDS

DISTANCES_M = (25, 50, 75, 100, 150, 200, 300)


def world_reach(families: list[str], seeds: list[int], pairs: int) -> tuple[np.ndarray, np.ndarray]:
    """(kinds, distances) P(same landscape d away | this landscape here), and the (kinds,) base rates."""
    rng = np.random.default_rng(0)
    kinds = len(REGION_KINDS)
    same = np.zeros((kinds, len(DISTANCES_M)))
    counts = np.zeros(kinds)
    for family in families:
        for seed in seeds:
            terrain = generate(family, seed).terrain
            margin = max(DISTANCES_M) + 10.0
            x, y = rng.uniform(margin, terrain.size_m - margin, (2, pairs))
            here = terrain.region(x, y)
            counts += np.bincount(here, minlength=kinds)
            for j, d in enumerate(DISTANCES_M):
                a = rng.uniform(0.0, 2 * math.pi, pairs)
                there = terrain.region(x + d * np.cos(a), y + d * np.sin(a))
                same[:, j] += np.bincount(here[there == here], minlength=kinds)
    return same / np.maximum(counts, 1)[:, None], counts / counts.sum()


def map_reach() -> np.ndarray:
    """(kinds, distances) the belief map's P(that landscape d away) after one sweep that saw only it."""
    out = np.zeros((len(LANDSCAPE_KINDS), len(DISTANCES_M)))
    for k, kind in enumerate(LANDSCAPE_KINDS):
        bm = BeliefMap(2000.0)
        bm.look(1000.0, 1000.0, 0.0, 360.0, 20.0, {kind: 0.9}, 0.0)
        belief = bm.landscape_belief()
        for j, d in enumerate(DISTANCES_M):
            out[k, j] = belief[bm.cell(1000.0 + d, 1000.0)][k]
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--families", default="wreck,glider-reef")
    ap.add_argument("--seeds", default="0-9", help="development seeds, A-B or a,b,c")
    ap.add_argument("--pairs", type=int, default=4000, help="points per world")
    args = ap.parse_args()
    families, seeds = args.families.split(","), seed_range(args.seeds)
    worlds, base = world_reach(families, seeds, args.pairs)
    model = map_reach()
    print(f"{', '.join(families)}, seeds {args.seeds}, {args.pairs} points per world")
    print("d (m)".ljust(30) + "".join(f"{d:>7d}" for d in DISTANCES_M))
    for k, (region, words) in enumerate(zip(REGION_KINDS, LANDSCAPE_KINDS, strict=True)):
        print(f"{region} ({words}): base rate {base[k]:.3f}")
        print("  worlds: same landscape".ljust(30) + "".join(f"{v:7.3f}" for v in worlds[k]))
        print("  belief map after one sweep".ljust(30) + "".join(f"{v:7.3f}" for v in model[k]))


if __name__ == "__main__":
    main()
