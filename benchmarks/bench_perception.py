"""Accuracy of the embedded perception on rendered frames labelled from the simulator's ground truth.

    python benchmarks/bench_perception.py [--frames 360] [--seeds 8]

Frames come from random worlds (seeded) and the mission scenarios, the camera placed with `aim` at
random ranges, sides, heights and image offsets around each object (so every position category and
depth appears; placements within 1 m of an object, where the hull would touch it, are skipped), plus a
share of frames in random directions. Labels: `objects_in_view` (pixels nearer
than the scene's visibility range); an object counts as visible when it covers at least the detector's
least component area (0.1 % of the frame, 3 px) — smaller specks are neither required nor penalised.
Landscapes are scored as the mission uses them: on each frame's seabed frame (the vehicle levelled at the
same place and heading, the camera pitched by `motion.seabed_pitch_deg`, as the sense action takes it),
each third labelled with the ground-truth region where its centre ray first meets the seabed (thirds
whose ray meets no seabed within the far plane are not scored). Level frames' landscapes (what a backend
says without a seabed frame) are also printed, against the region map 15 m ahead in each third.
The missions cruise at a fixed depth (the navigate executor holds the launch depth), so the altitude is
what the terrain makes it: `--cruise` more seabed frames (landscapes only) come from a level vehicle at a
random depth of 3-12 m within a random region disc of the random worlds, at least 3 m above the seabed
(a plain some metres below, a canyon floor 15-20 m, a hill anywhere from 5 to 30 m), scored overall and
by altitude band. Detection is also scored on sense views as the missions take them (`--views`: level at 9 m,
with the seabed frame whose objects count too, near objects and away from them), against the objects in either
frame. The two mission starts' sense sweeps (8 views, 128 px, worlds 100-119) are a separate line;
mind that the simulator paints each terrain tile (48 m) with the landscape at the tile's centre, so near
the missions' small region discs the seabed's colour is often not its region's.
Prints detection precision and recall (overall and by distance) with, on the same frames, those of the
detector without its learnt verifier (`--verifier rules`, the earlier hand thresholds) as the baseline,
position-category accuracy, landscape accuracy per image third, the confusion tables and timing. The
frames come from `oceanplan/perception/samples.py`, which the verifier's training also draws from, but
on random worlds 100-115 and camera seed 1 only.
"""

from __future__ import annotations

import argparse
import math
import time
from collections import Counter
from pathlib import Path

import numpy as np

from oceanplan.config import VLMConfig
from oceanplan.perception.classes import close_m
from oceanplan.perception.detector import Detector
from oceanplan.perception.geometry import category, seen_below
from oceanplan.perception.landscape import KIND_WORDS, LandscapeModel, SeabedModel
from oceanplan.perception.oracle import seabed_kinds
from oceanplan.perception.references import REFERENCE_DIR, load_references
from oceanplan.perception.samples import CRUISE_MIN_ALTITUDE_M, CRUISE_Z_M, SEABED_PITCH, SIZES, frames, sense_views
from oceanplan.perception.verifier import Verifier
from oceanplan.types import POSITIONS
from sim import OceanWorld

BANDS = ("0-5 m", "5-10 m", "10-15 m", "15-20 m", "20-25 m")
ALTITUDES = ("0-5 m", "5-10 m", "10-15 m", "15-20 m", "20-25 m", "25+ m")
CRUISE_DEPTH_M = (3.0, 12.0)
MISSION_SEEDS = range(100, 120)


def cruise_frames(count: int, seeds: range, rng: np.random.Generator):
    """Yield (altitude m, seabed frame, true kinds of its thirds) for `count` seabed frames of a level
    vehicle at a cruise depth, spread over the random worlds and over each world's region discs."""
    per_world = [count // len(seeds) + (i < count % len(seeds)) for i in range(len(seeds))]
    for seed, quota in zip(seeds, per_world):
        world = OceanWorld("random", seed=seed)
        try:
            discs = world.scenario.regions
            k = 0
            while k < quota:
                disc = discs[k % len(discs)]
                r, a = disc.radius_m * math.sqrt(rng.uniform()), rng.uniform(0, 2 * math.pi)
                x, y, z = disc.x + r * math.cos(a), disc.y + r * math.sin(a), -rng.uniform(*CRUISE_DEPTH_M)
                altitude = z - float(world.heights.height_at(x, y))
                if altitude < CRUISE_MIN_ALTITUDE_M:
                    continue
                yaw = rng.uniform(-math.pi, math.pi)
                world.set_pose(x, y, z, yaw, 0.0)
                size = SIZES[k % len(SIZES)]
                yield (
                    altitude,
                    world.camera(size, size, pitch_offset=SEABED_PITCH).rgb,
                    seabed_kinds(world, yaw, SEABED_PITCH, 2.0 * world.scenario.visibility_m),
                )
                k += 1
        finally:
            world.close()


def mission_sweeps(name: str, seeds: range = MISSION_SEEDS, views: int = 8, size: int = 128):
    """Yield (seabed frame, true kinds of its thirds) of the sense sweep at a mission's start, per world."""
    for seed in seeds:
        world = OceanWorld(name, seed=seed)
        try:
            yaw = world.ground_truth().pose[5]
            for k in range(views):
                offset = math.remainder(2 * math.pi * k / views, 2 * math.pi)
                rgb = world.camera(size, size, heading_offset=offset, pitch_offset=SEABED_PITCH).rgb
                yield rgb, seabed_kinds(world, yaw + offset, SEABED_PITCH, 2.0 * world.scenario.visibility_m)
        finally:
            world.close()


def score_thirds(model: SeabedModel, rgb: np.ndarray, truth: tuple[str | None, ...], table: Counter) -> tuple[int, int]:
    """Add a seabed frame's thirds to the confusion `table`; (right, scored)."""
    right = scored = 0
    for kind, d in zip(truth, model.describe(rgb)):
        if kind is not None:
            table[KIND_WORDS[kind], d.kind] += 1
            right += KIND_WORDS[kind] == d.kind
            scored += 1
    return right, scored


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=360)
    parser.add_argument("--seeds", type=int, default=8, help="random worlds (the missions and tiny are added)")
    parser.add_argument(
        "--first-seed",
        type=int,
        default=100,
        help="seed of the first random world (the detector was tuned on worlds 0-3 and 100-107 and its "
        "verifier trained on 100-115; use 200 with --seed 2 for worlds and placements they "
        "never saw)",
    )
    parser.add_argument("--seed", type=int, default=1, help="seed of the camera placements")
    parser.add_argument("--cruise", type=int, default=360, help="seabed frames from a cruise depth")
    parser.add_argument("--views", type=int, default=360, help="sense views (level + seabed frame) at 9 m")
    parser.add_argument("--references", type=Path, default=REFERENCE_DIR, help="reference folder to compare")
    parser.add_argument(
        "--verifier",
        choices=("learnt", "rules"),
        default="learnt",
        help="the detector's check (vlm.verifier); with learnt, rules is the same-run baseline",
    )
    args = parser.parse_args(argv)
    config = VLMConfig()
    refs = load_references(args.references)
    detector = Detector(refs, config, Verifier.load(args.references) if args.verifier == "learnt" else None)
    baseline = Detector(refs, config) if args.verifier == "learnt" else None
    base = Counter()
    landscape = LandscapeModel.from_references(refs, detector.model.basis)
    seabed_model = SeabedModel.from_references(refs, detector.model.basis, detector.background)
    land_table: Counter = Counter()
    level_right = level_total = 0
    classes = refs.names
    cls_table: Counter = Counter()
    pos_table: Counter = Counter()
    tp = fp = fn = 0
    bands = [[0, 0] for _ in BANDS]
    specks = 0
    seconds, land_seconds = [], []
    n = 0
    beyond_hits = 0
    for _, rgb, seen, beyond, level, seabed, under in frames(
        args.frames, range(args.first_seed, args.first_seed + args.seeds), np.random.default_rng(args.seed)
    ):
        n += 1
        h, w = rgb.shape[:2]
        t0 = time.perf_counter()
        found = {d.label: d for d in detector.detect(rgb)}
        seconds.append((w, time.perf_counter() - t0))
        rules = {d.label for d in baseline.detect(rgb)} if baseline else set()
        t0 = time.perf_counter()
        score_thirds(seabed_model, seabed, under, land_table)
        land_seconds.append(time.perf_counter() - t0)
        for truth, d in zip(level, landscape.describe(rgb)):
            level_right += truth == d.kind
            level_total += 1
        min_px = max(3, round(config.min_area * h * w))
        visible = {}
        for v in seen:
            if v.pixels >= min_px and v.kind not in visible:
                visible[v.kind] = v
            elif v.pixels < min_px:
                specks += 1
        present = {v.kind for v in seen}
        for kind in classes:
            truth, det = visible.get(kind), found.get(kind)
            if truth is not None:
                base["tp" if kind in rules else "fn"] += 1
            elif kind in rules and kind not in present:
                base["fp"] += kind not in beyond
            if truth is not None:
                band = min(int(truth.distance_m / 5.0), len(BANDS) - 1)
                bands[band][0] += det is not None
                bands[band][1] += 1
            if truth is not None and det is not None:
                tp += 1
                cls_table[kind, kind] += 1
                pos_table[
                    category(close_m(refs.classes, kind), truth.bbox, (w, h), truth.distance_m), det.position
                ] += 1
            elif truth is not None:
                fn += 1
                cls_table[kind, "none"] += 1
            elif det is not None and kind in beyond and kind not in present:
                beyond_hits += 1
            elif det is not None and kind not in present:
                fp += 1
                cls_table["none", kind] += 1
    cruise_table: Counter = Counter()
    by_altitude = [[0, 0] for _ in ALTITUDES]
    for altitude, seabed, under in cruise_frames(
        args.cruise, range(args.first_seed, args.first_seed + args.seeds), np.random.default_rng(args.seed + 1)
    ):
        band = by_altitude[min(int(altitude / 5.0), len(ALTITUDES) - 1)]
        right, scored = score_thirds(seabed_model, seabed, under, cruise_table)
        band[0] += right
        band[1] += scored
    missions, mission_table = {}, Counter()
    for name in ("mission1", "mission2"):
        missions[name] = [0, 0]
        for seabed, under in mission_sweeps(name):
            right, scored = score_thirds(seabed_model, seabed, under, mission_table)
            missions[name][0] += right
            missions[name][1] += scored
    sense = {"level frame only": Counter(), "level + seabed frame": Counter()}
    worlds = range(args.first_seed, args.first_seed + args.seeds)
    for rgb, seabed, in_level, in_seabed in sense_views(args.views, worlds, np.random.default_rng(args.seed + 2)):
        kinds = in_level | in_seabed
        level = detector.observations(rgb)
        for counts, found in zip(sense.values(), (level, seen_below(level, detector.observations(seabed)))):
            labels = {o.label for o in found}
            counts["tp"] += len(labels & kinds)
            counts["fp"] += len(labels - kinds)
            counts["fn"] += len(kinds - labels)
    precision, recall = tp / max(1, tp + fp), tp / max(1, tp + fn)
    right = sum(c for (a, b), c in pos_table.items() if a == b)
    accuracy = right / max(1, sum(pos_table.values()))
    print(
        f"frames: {n} (random worlds {args.first_seed}..{args.first_seed + args.seeds - 1} + mission1, mission2, "
        f"tiny; sizes {SIZES}; camera seed {args.seed})"
    )
    print(f"visible objects: {tp + fn}; specks below the least area (ignored): {specks}")
    print(f"detections of objects beyond the visibility range, in view (not scored): {beyond_hits}")
    print(f"detection precision: {precision:.3f} ({tp}/{tp + fp})   target >= 0.95")
    print(f"detection recall:    {recall:.3f} ({tp}/{tp + fn})   target >= 0.95")
    if baseline:
        print(
            f"  same frames, verifier = rules (the colour evidence and size thresholds only): precision "
            f"{base['tp'] / max(1, base['tp'] + base['fp']):.3f} ({base['tp']}/{base['tp'] + base['fp']}), recall "
            f"{base['tp'] / max(1, base['tp'] + base['fn']):.3f} ({base['tp']}/{base['tp'] + base['fn']})"
        )
    print(f"position accuracy:   {accuracy:.3f} ({right}/{sum(pos_table.values())})   target >= 0.90")
    print("recall by distance: " + ", ".join(f"{b}: {f / max(1, n):.3f} ({f}/{n})" for b, (f, n) in zip(BANDS, bands)))
    land_right = sum(c for (a, b), c in land_table.items() if a == b)
    print(
        f"landscape per third, seabed frames: {land_right / max(1, sum(land_table.values())):.3f} "
        f"({land_right}/{sum(land_table.values())}; truth: the region where the third's centre ray meets the seabed)"
        "   target >= 0.90"
    )
    print(
        f"landscape per third, level frames (no seabed frame): {level_right / max(1, level_total):.3f} "
        f"({level_right}/{level_total}; truth: the region map 15 m ahead in that third)"
    )
    cruise_right, cruise_n = sum(r for r, _ in by_altitude), sum(n for _, n in by_altitude)
    both_right, both_n = land_right + cruise_right, sum(land_table.values()) + cruise_n
    print(
        f"landscape per third, cruise-depth seabed frames: {cruise_right / max(1, cruise_n):.3f} "
        f"({cruise_right}/{cruise_n}); both kinds of placement: {both_right / max(1, both_n):.3f} "
        f"({both_right}/{both_n})   target >= 0.90"
    )
    print(
        "cruise-depth landscape by altitude: "
        + ", ".join(f"{b}: {r / max(1, n):.3f} ({r}/{n})" for b, (r, n) in zip(ALTITUDES, by_altitude))
    )
    worlds = f"worlds {MISSION_SEEDS.start}-{MISSION_SEEDS.stop - 1}"
    print(
        f"mission start sweeps ({worlds}, 8 views at 128 px): "
        + ", ".join(f"{name}: {r / max(1, n):.3f} ({r}/{n})" for name, (r, n) in missions.items())
        + "   target >= 0.90"
    )
    print(f"sense views at {CRUISE_Z_M:.0f} m depth ({args.views}; truth: objects in the level or the seabed frame):")
    for what, c in sense.items():
        print(
            f"  {what}: precision {c['tp'] / max(1, c['tp'] + c['fp']):.3f} ({c['tp']}/{c['tp'] + c['fp']}), "
            f"recall {c['tp'] / max(1, c['tp'] + c['fn']):.3f} ({c['tp']}/{c['tp'] + c['fn']})"
        )
    print("\nclass confusion (rows: truth, columns: detected)")
    _table(cls_table, refs.labels)
    print("\nposition confusion of detected objects (rows: truth, columns: detected)")
    _table(pos_table, POSITIONS)
    print("\nlandscape confusion per seabed-frame third (rows: truth, columns: described)")
    _table(land_table, tuple(KIND_WORDS.values()))
    print("\nlandscape confusion per cruise-depth seabed-frame third (rows: truth, columns: described)")
    _table(cruise_table, tuple(KIND_WORDS.values()))
    print("\nlandscape confusion per mission-start seabed-frame third (rows: truth, columns: described)")
    _table(mission_table, tuple(KIND_WORDS.values()))
    for size in SIZES:
        times = [s for w, s in seconds if w == size]
        print(f"detect {size}x{size}: median {1000 * np.median(times):.2f} ms over {len(times)} frames")
    print(f"landscapes of a seabed frame: median {1000 * np.median(land_seconds):.2f} ms")
    return 0


def _table(counts: Counter, names: tuple[str, ...]) -> None:
    width = max(len(x) for x in names) + 2
    print(" " * width + "".join(f"{x:>{width}}" for x in names))
    for a in names:
        print(f"{a:<{width}}" + "".join(f"{counts[a, b]:>{width}}" for b in names))


if __name__ == "__main__":
    raise SystemExit(main())
