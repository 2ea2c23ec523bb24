"""The multibeam's contacts on development worlds: how often it sees the objects, how often nothing.

Flies straight lines at cruise depth — one across each object, the rest at random — pinging every
1.5 m, folds each ping into a belief map, and counts confirmed contacts within 25 m of an object
(hits) and elsewhere (false contacts, per km^2 of swath): the rate per 5 m spot is what
`[search] contact_false_rate` stands for. Then passes each object at 0-30 m to either side: how often
a contact marks an object the swath covered is each knowledge target's `sonar_pd`. Also times a ping
and its map update.

    python benchmarks/bench_sonar.py --family wreck,glider-reef --seeds 1-4 [--json]
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np

from oceanplan.config import SearchConfig
from oceanplan.map.belief import CONTACT_RADIUS_M, BeliefMap
from oceanplan.map.swath import SonarSettings, observe_ping
from sim import OceanWorld
from sim.procedural import CRUISE_DEPTH_M, SEED_RANGES

STEP_M = 1.5
LINE_M = 300.0


def fly(family: str, seed: int, random_lines: int) -> dict:
    world = OceanWorld(f"procedural:{family}", seed)
    objects = world.ground_truth().objects
    cfg = SearchConfig()
    belief = BeliefMap(world.scenario.size_m)
    settings = SonarSettings(cfg.sonar_pd, cfg.contact_false_rate, cfg.contact_m)
    rng = np.random.default_rng(seed)
    lines = []
    for o in objects:
        a = rng.uniform(0.0, math.pi)
        lines.append((o.x - 0.5 * LINE_M * math.cos(a), o.y - 0.5 * LINE_M * math.sin(a), a))
    margin = 0.1 * world.scenario.size_m
    for _ in range(random_lines):
        x, y = rng.uniform(margin, world.scenario.size_m - margin, 2)
        lines.append((x, y, rng.uniform(-math.pi, math.pi)))
    t, ping_s, map_s, pings = 0.0, 0.0, 0.0, 0
    for x0, y0, a in lines:
        for s in np.arange(0.0, LINE_M, STEP_M):
            x, y = x0 + s * math.cos(a), y0 + s * math.sin(a)
            z = min(-CRUISE_DEPTH_M, world.heights.height_at(x, y) + 20.0)  # lower over deep seabed, as cruising
            world.set_pose(x, y, max(z, world.heights.height_at(x, y) + 3.0), a)
            t0 = time.perf_counter()
            ping = world.multibeam()
            t1 = time.perf_counter()
            observe_ping(belief, ping, x, y, world.state.z, a, t, settings)
            ping_s, map_s = ping_s + t1 - t0, map_s + time.perf_counter() - t1
            t, pings = t + 1.0, pings + 1
    world.close()
    confirmed = [c for c in belief.contacts if c.confirmed]
    hit = [c for c in confirmed if min(math.hypot(o.x - c.x, o.y - c.y) for o in objects) < 25.0]
    seen = {o.name for o in objects if any(math.hypot(o.x - c.x, o.y - c.y) < 25.0 for c in confirmed)}
    swath_km2 = float(belief.covered.sum()) * belief.cell_m**2 / 1e6
    false = len(confirmed) - len(hit)
    return {
        "family": family,
        "seed": seed,
        "track_km": round(pings * STEP_M / 1000, 2),
        "swath_km2": round(swath_km2, 3),
        "objects": len(objects),
        "objects_seen": len(seen),
        "contacts": len(confirmed),
        "false": false,
        "false_per_km2": round(false / swath_km2, 1),
        "ping_ms": round(1e3 * ping_s / pings, 3),
        "map_ms": round(1e3 * map_s / pings, 3),
        "spot_rate": false / swath_km2 * math.pi * CONTACT_RADIUS_M**2 / 1e6,
    }


def detection(family: str, seed: int, offsets: tuple[float, ...] = (0.0, 10.0, 20.0, 30.0)) -> list[dict]:
    """Pass each object at each lateral offset (either side); whether a confirmed contact lies within
    10 m of it, and whether the swath covered it at all: P(contact | the swath covered the object)."""
    world = OceanWorld(f"procedural:{family}", seed)
    cfg = SearchConfig()
    settings = SonarSettings(cfg.sonar_pd, cfg.contact_false_rate, cfg.contact_m)
    rows = []
    for o in world.ground_truth().objects:
        a = float(np.random.default_rng([seed, int(o.x)]).uniform(0.0, math.pi))
        for off in offsets:
            for side in (1.0, -1.0):
                belief = BeliefMap(world.scenario.size_m)
                ox, oy = o.x - side * off * math.sin(a), o.y + side * off * math.cos(a)
                for k, s in enumerate(np.arange(-60.0, 60.0, STEP_M)):
                    x, y = ox + s * math.cos(a), oy + s * math.sin(a)
                    world.set_pose(x, y, max(-CRUISE_DEPTH_M, world.heights.height_at(x, y) + 3.0), a)
                    observe_ping(belief, world.multibeam(), x, y, world.state.z, a, float(k), settings)
                covered = bool(belief.covered[belief.cell(o.x, o.y)])
                seen = any(c.confirmed and math.hypot(c.x - o.x, c.y - o.y) < 10.0 for c in belief.contacts)
                rows.append({"kind": o.kind, "offset_m": off, "covered": covered, "seen": seen})
    world.close()
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--family", default="wreck,glider-reef")
    ap.add_argument("--seeds", default="1-4", help="development seeds A-B")
    ap.add_argument("--random-lines", type=int, default=8)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    lo, _, hi = args.seeds.partition("-")
    seeds = range(int(lo), int(hi or lo) + 1)
    if max(seeds) > SEED_RANGES["development"][1]:
        ap.error("tune the sonar on development seeds only (0-9999)")
    rows = [fly(f, s, args.random_lines) for f in args.family.split(",") for s in seeds]
    passes = [r for f in args.family.split(",") for s in seeds for r in detection(f, s)]
    if args.json:
        print(json.dumps({"lines": rows, "passes": passes}, indent=1))
        return 0
    print(
        f"{'family':12} {'seed':>4} {'track km':>8} {'swath km2':>9} {'seen':>6} {'contacts':>8} {'false':>5} "
        f"{'false/km2':>9} {'ping ms':>7} {'map ms':>6}"
    )
    for r in rows:
        print(
            f"{r['family']:12} {r['seed']:>4} {r['track_km']:>8} {r['swath_km2']:>9} "
            f"{r['objects_seen']:>3}/{r['objects']:<2} {r['contacts']:>8} {r['false']:>5} {r['false_per_km2']:>9} "
            f"{r['ping_ms']:>7} {r['map_ms']:>6}"
        )
    rate = sum(r["false"] for r in rows) / sum(r["swath_km2"] for r in rows) * math.pi * CONTACT_RADIUS_M**2 / 1e6
    seen = sum(r["objects_seen"] for r in rows) / sum(r["objects"] for r in rows)
    print("\nP(contact | swath covered the object), by kind and lateral offset:")
    for kind in sorted({p["kind"] for p in passes}):
        cells = []
        for off in sorted({p["offset_m"] for p in passes}):
            got = [p["seen"] for p in passes if p["kind"] == kind and p["offset_m"] == off and p["covered"]]
            cells.append(f"{off:g} m: {sum(got)}/{len(got)}")
        print(f"  {kind:10} " + "  ".join(cells))
    print(
        f"objects seen {100 * seen:.0f} %; false contacts per {CONTACT_RADIUS_M:g} m spot {rate:.2g}; "
        f"(contact_false_rate is {SearchConfig().contact_false_rate:g})"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
