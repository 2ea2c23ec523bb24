"""Simulator figures, each with its same-run baseline.

1. ``OceanNavigate-v0`` steps/s with a 64x64 camera (seeded random actions, resets included), and
   the env's overhead over what it wraps: the raw pybullet render (``getCameraImage`` with the same
   matrices) plus the raw vehicle integration with collision checks (``OceanWorld.predict``), timed
   on the same states in the same run. Targets: >= 300 steps/s, <= 25 % overhead.
2. ``OceanWorld`` step cost (1 s of control + all sensors with a 64x64 camera) on the same cruise —
   loops of 150 m radius around (250 m, 250 m), 8 m above the seabed — in worlds of 0.5, 2 and
   10 km square: within 20 % of each other if terrain streaming works (a whole 10 km seabed at the
   tiles' 2 m spacing would be a 5000^2 heightfield, which TinyRenderer cannot draw interactively).
3. Memory of one 10 km x 10 km world: the process's resident set before building it, once built,
   and after a long cruise (bounded: pybullet is reset every 45 tile loads).

    python benchmarks/bench_sim.py [--steps 3000] [--cruise-s 900]
"""

from __future__ import annotations

import argparse
import math
import os
import time

import gymnasium as gym
import numpy as np

import sim  # noqa: F401  (registers the env ids)
from sim.scenario import Scenario, Start
from sim.vehicle import Control
from sim.world import OceanWorld


def rss_mb() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def bench_navigate(steps: int) -> dict:
    env = gym.make("OceanNavigate-v0").unwrapped
    rng = np.random.default_rng(0)
    env.reset(seed=0)
    t_env = t_step = t_raw = 0.0
    episodes = 0
    cam = env.world._camera(64, 64)
    for _ in range(steps):
        action = int(rng.integers(4))
        # the baseline on the same state: the raw render and the raw physics of this action
        s = env.world.state
        eye = env.world._nose(s.yaw, s.pitch)
        control, _ = env.control_for(action, env.heading_command)
        t0 = time.perf_counter()
        cam.raw(eye, s.yaw, s.pitch)
        env.world.predict(control, 2.0)
        t_raw += time.perf_counter() - t0
        t0 = time.perf_counter()
        _, _, term, trunc, _ = env.step(action)
        t1 = time.perf_counter()
        t_step += t1 - t0
        if term or trunc:
            env.reset()
            episodes += 1
        t_env += time.perf_counter() - t0
    env.close()
    return {
        "steps_per_s": steps / t_env,
        "step_only_per_s": steps / t_step,
        "raw_per_s": steps / t_raw,
        "overhead": t_step / t_raw - 1.0,
        "episodes": episodes,
    }


class Cruise:
    """One world and its autopilot: loops of 150 m radius around (250 m, 250 m), 8 m over the seabed."""

    centre, radius, speed = 250.0, 150.0, 2.0

    def __init__(self, size_m: float):
        c, r = self.centre, self.radius
        self.size_m = size_m
        self.world = OceanWorld(
            Scenario(name=f"bench-{size_m:g}", seed=1, size_m=size_m, start=Start(c + r, c, 10.0, math.pi / 2))
        )
        self.world.step(Control(self.world.state.yaw, 0.0, self.speed), 1.0)  # warm-up: tiles, camera
        self.world.sensors()
        self.seconds = 0.0
        self.steps = 0

    def step(self) -> None:
        world, s = self.world, self.world.state
        t0 = time.perf_counter()
        tangent = math.atan2(s.y - self.centre, s.x - self.centre) + math.pi / 2
        drift = math.hypot(s.x - self.centre, s.y - self.centre) - self.radius  # steer back onto the circle
        heading = tangent + max(-0.5, min(0.5, 0.05 * drift))
        ahead = max(
            world.heights.height_at(s.x + d * math.cos(heading), s.y + d * math.sin(heading))
            for d in (0.0, 5.0, 10.0, 15.0, 20.0, 25.0)
        )
        pitch = max(-0.6, min(0.6, 0.2 * (min(ahead + 8.0, -3.0) - s.z)))  # 8 m over what lies ahead
        world.step(Control(heading, pitch, self.speed), 1.0)
        world.sensors()
        self.seconds += time.perf_counter() - t0
        self.steps += 1

    def row(self) -> dict:
        traj = self.world.trajectory
        return {
            "size_km": self.size_m / 1000,
            "ms_per_step": 1000 * self.seconds / self.steps,
            "tile_loads": self.world.tiles.loads,
            "distance_km": float(np.sum(np.hypot(*np.diff(traj[:, 1:3], axis=0).T))) / 1000,
            "collisions": self.world.collisions,
            "recycles": self.world.recycles,
        }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--steps", type=int, default=3000, help="navigate env steps")
    ap.add_argument("--cruise-s", type=float, default=900.0, help="simulated seconds of cruise per world size")
    args = ap.parse_args()

    nav = bench_navigate(args.steps)
    print("OceanNavigate-v0, 64x64 camera, one process")
    print(f"  {'env steps/s (with resets)':<40}{nav['steps_per_s']:>10.0f}   target >= 300")
    print(f"  {'env.step only, steps/s':<40}{nav['step_only_per_s']:>10.0f}")
    print(f"  {'raw render + physics, steps/s':<40}{nav['raw_per_s']:>10.0f}")
    print(f"  {'env overhead over raw':<40}{100 * nav['overhead']:>9.1f}%   target <= 25%")
    print(f"  {'episodes':<40}{nav['episodes']:>10d}")
    print()
    rss0 = rss_mb()
    solo = Cruise(10000.0)
    rss_built = rss_mb()
    for _ in range(int(args.cruise_s)):
        solo.step()
    rss_cruised = rss_mb()
    solo_row = solo.row()
    solo.world.close()

    cruises = [Cruise(size) for size in (500.0, 2000.0, 10000.0)]
    for _ in range(int(args.cruise_s)):  # interleaved, so load from other processes hits all alike
        for cruise in cruises:
            cruise.step()
    rows = [cruise.row() for cruise in cruises]
    base = rows[0]["ms_per_step"]
    print("OceanWorld cruise: step(1 s) + sensors(), 64x64 camera")
    print(
        f"  {'world':>8} {'ms/step':>9} {'vs 0.5 km':>10} {'tile loads':>11} {'km cruised':>11}"
        f" {'collisions':>11} {'recycles':>9}"
    )
    for r in rows:
        print(
            f"  {r['size_km']:>6g}km {r['ms_per_step']:>9.2f} {100 * (r['ms_per_step'] / base - 1):>+9.1f}%"
            f" {r['tile_loads']:>11d} {r['distance_km']:>11.2f} {r['collisions']:>11d} {r['recycles']:>9d}"
        )
    spread = max(r["ms_per_step"] for r in rows) / min(r["ms_per_step"] for r in rows) - 1
    print(f"  spread of step cost: {100 * spread:.1f}%   target <= 20%")
    print()
    print("Memory of one 10 km x 10 km world (resident set of this process)")
    print(f"  {'before building it':<40}{rss0:>8.0f} MB")
    print(f"  {'built':<40}{rss_built:>8.0f} MB  ({rss_built - rss0:+.0f})")
    print(
        f"  {'after a ' + format(solo_row['distance_km'], '.2f') + ' km cruise':<40}{rss_cruised:>8.0f} MB  "
        f"({rss_cruised - rss_built:+.0f} over {solo_row['tile_loads']} tile loads, "
        f"{solo_row['recycles']} recycles)"
    )
    for cruise in cruises:
        cruise.world.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
