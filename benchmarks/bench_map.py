"""Belief-map figures, with the same-run baseline of rendering one camera frame.

    python benchmarks/bench_map.py [--sweeps 60] [--size-m 3000] [--json]

A 3000 m mission square at 5 m cells (600 x 600) and a seeded search track: sense sweeps of 8 views
(each a level frame, 23.7 m horizontal reach at 8 m altitude, and a seabed frame carrying a landscape,
22 m), 40 m legs between them in 1 s dead-reckoning steps (move + sound each step), the prior set and
the candidates drawn after every sweep. Reported: the median ms of one ``look()`` (target <= 2 ms),
one ``move()``/``sound()`` step, ``set_prior()`` right after a sweep (landscape spread and depth trend
recomputed), ``candidates()`` after it, ``state()``, and one ``save_picture()``; beside them the median
render of one 128x128 frame from ``sim.OceanWorld("tiny")`` (``world.camera(128, 128)``) in the same run.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from oceanplan.map import BeliefMap, candidates, save_picture

LOOK_TARGET_MS = 2.0
WEIGHTS = {
    "narrow canyon": 1.0,
    "dark rocky hill": 0.4,
    "bright plain": 0.1,
    "deeper seabed": 1.0,
    "level seabed": 0.4,
    "shallower seabed": 0.1,
}


def _ms(seconds: list[float]) -> float:
    return round(1e3 * statistics.median(seconds), 4)


def bench_map(size_m: float, sweeps: int, seed: int) -> dict:
    rng = np.random.default_rng(seed)
    bm = BeliefMap(size_m)
    x, y, t, heading = 0.5 * size_m, 0.5 * size_m, 0.0, 0.0
    looks, steps, priors, cands, states = [], [], [], [], []
    for k in range(sweeps):
        kind = bm.kinds[int(x // 300) % len(bm.kinds)]
        for v in range(8):
            h = heading + 2 * math.pi * v / 8
            t0 = time.perf_counter()
            bm.look(x, y, h, 80.0, 23.7, None, t, sweep=k)
            bm.look(x, y, h, 80.0, 22.0, {kind: 0.7}, t, sweep=k)
            looks.append(0.5 * (time.perf_counter() - t0))
            t += 1.0
        t0 = time.perf_counter()
        bm.set_prior(WEIGHTS)
        t1 = time.perf_counter()
        found = candidates(bm, x, y)
        t2 = time.perf_counter()
        bm.state()
        t3 = time.perf_counter()
        priors.append(t1 - t0)
        cands.append(t2 - t1)
        states.append(t3 - t2)
        heading += rng.uniform(-1.0, 1.0)
        for _ in range(27):  # a 40 m leg at 1.5 m/s
            nx = min(max(x + 1.5 * math.cos(heading), 1.0), size_m - 1.0)
            ny = min(max(y + 1.5 * math.sin(heading), 1.0), size_m - 1.0)
            t0 = time.perf_counter()
            bm.move(x, y, nx, ny, t + 1.0)
            bm.sound(nx, ny, -60.0 - 0.02 * nx - 0.01 * ny)
            steps.append(time.perf_counter() - t0)
            x, y, t = nx, ny, t + 1.0
    pictures = []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(3):
            t0 = time.perf_counter()
            save_picture(bm, Path(tmp) / f"map{i}.png", places=found, chosen=found[0] if found else None)
            pictures.append(time.perf_counter() - t0)
    return {
        "cells": bm.n * bm.n,
        "sweeps": sweeps,
        "looks": len(looks) * 2,
        "look_ms": _ms(looks),
        "look_p95_ms": round(1e3 * float(np.percentile(looks, 95)), 4),
        "step_ms": _ms(steps),
        "set_prior_ms": _ms(priors),
        "candidates_ms": _ms(cands),
        "state_ms": _ms(states),
        "picture_ms": _ms(pictures),
        "state": bm.state(),
    }


def bench_render(frames: int) -> dict:
    from sim import OceanWorld

    with OceanWorld("tiny") as world:
        world.camera(128, 128)  # warm-up: tiles, camera
        seconds = []
        for _ in range(frames):
            t0 = time.perf_counter()
            world.camera(128, 128)
            seconds.append(time.perf_counter() - t0)
    return {"render_128_ms": _ms(seconds), "frames": frames}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size-m", type=float, default=3000.0)
    parser.add_argument("--sweeps", type=int, default=60)
    parser.add_argument("--frames", type=int, default=30, help="128x128 frames rendered for the baseline")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", action="store_true", help="print the figures as one JSON object")
    args = parser.parse_args(argv)
    result = {**bench_map(args.size_m, args.sweeps, args.seed), **bench_render(args.frames)}
    result["look_target_ms"] = LOOK_TARGET_MS
    result["look_within_target"] = result["look_ms"] <= LOOK_TARGET_MS
    if args.json:
        print(json.dumps(result, sort_keys=True))
        return 0
    print(f"belief map {args.size_m:g} m, {result['cells']} cells, {result['sweeps']} sweeps, {result['looks']} looks")
    print(
        f"  look()            {result['look_ms']:.3f} ms median (p95 {result['look_p95_ms']:.3f}; target "
        f"<= {LOOK_TARGET_MS} ms: {'ok' if result['look_within_target'] else 'MISSED'})"
    )
    print(f"  move()+sound()    {result['step_ms']:.3f} ms per 1 s step")
    print(f"  set_prior()       {result['set_prior_ms']:.2f} ms after a sweep")
    print(f"  candidates()      {result['candidates_ms']:.2f} ms")
    print(f"  state()           {result['state_ms']:.2f} ms")
    print(f"  save_picture()    {result['picture_ms']:.1f} ms")
    print(f"  baseline: one 128x128 camera frame of sim.OceanWorld('tiny'): {result['render_128_ms']:.2f} ms")
    print(f"  final state: {result['state']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
