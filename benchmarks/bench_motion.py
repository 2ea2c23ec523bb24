"""Motion-planner figures: dead-reckoning drift against ground truth, and navigate in open mission water.

    python benchmarks/bench_motion.py [--cruise-s 2400] [--out out/]

1. Drift: a winding cruise in mission1 (current on; the DVL measures over ground) with the estimator
   updated every 0.5 s from DVL + AHRS + depth; drift = |estimate - truth| in x, y against distance
   travelled, with the same-run baseline of integrating the commanded speed and heading (what a
   vehicle without a DVL would do). Writes ``dead_reckoning_drift.png``.
2. navigate executor toward each of the four areas from 4 start poses in mission1 and mission2:
   success (dead-reckoned 36 m made good within 30 control inputs), collisions, with the shipped DQN
   and the scripted fallback.
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np

from oceanplan.config import MotionConfig
from oceanplan.motion import EXECUTORS, Status, make_context
from sim import Control, OceanWorld


def drift_run(cruise_s: float) -> dict[str, np.ndarray]:
    world = OceanWorld("mission1")
    ctx = make_context(world, lambda rgb: (), "unused", MotionConfig(policy="scripted"))
    truth0 = world.ground_truth().pose
    blind = np.array(truth0[:2], float)
    travelled, last = 0.0, np.array(truth0[:2])
    rows = []
    rng = np.random.default_rng(0)
    heading = truth0[5]
    for k in range(int(cruise_s / 5.0)):
        if k % 12 == 0:
            heading += rng.uniform(-1.2, 1.2)
        control = Control(heading, 0.0, 1.5)
        ctx.drive(control, 5.0)
        here = np.array(world.ground_truth().pose[:2])
        blind += 1.5 * 5.0 * np.array([math.cos(heading), math.sin(heading)])
        travelled += float(np.linalg.norm(here - last))
        last = here
        rows.append(
            (travelled, float(np.linalg.norm(here - ctx.estimator.position[:2])), float(np.linalg.norm(here - blind)))
        )
    world.close()
    a = np.array(rows)
    return {"distance": a[:, 0], "dvl": a[:, 1], "blind": a[:, 2]}


def plot_drift(d: dict[str, np.ndarray], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.4))
    ax.plot(d["distance"], d["dvl"], label="dead reckoning (DVL + AHRS)")
    ax.plot(d["distance"], d["blind"], label="commanded speed and heading only", ls="--")
    ax.set_xlabel("distance travelled (m)")
    ax.set_ylabel("position error (m)")
    ax.set_yscale("log")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Dead-reckoning drift against ground truth, mission1 (current on)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def navigate_runs(policy: str) -> dict[str, float]:
    wins = collisions = runs = 0
    for scenario in ("mission1", "mission2"):
        for k in range(4):
            for area in ("front", "left", "right", "back"):
                world = OceanWorld(scenario)
                s = world.state
                world.set_pose(s.x + 20 * k, s.y - 15 * k, s.z, s.yaw + k * math.pi / 3)
                ctx = make_context(world, lambda rgb: (), "unused", MotionConfig(policy=policy))
                ex = EXECUTORS["navigate"](("auv", area))
                ex.start(ctx)
                while ex.step() is Status.RUNNING:
                    pass
                wins += ex.status is Status.SUCCESS
                collisions += world.collisions > 0
                runs += 1
                world.close()
    return {"success": wins / runs, "collided": collisions / runs, "runs": runs}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cruise-s", type=float, default=2400.0)
    ap.add_argument("--out", type=Path, default=Path("out"))
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    t0 = time.monotonic()
    d = drift_run(args.cruise_s)
    plot_drift(d, args.out / "dead_reckoning_drift.png")
    print(f"dead reckoning over {d['distance'][-1]:.0f} m ({time.monotonic() - t0:.0f} s wall)")
    print(f"{'distance (m)':>12} {'DR error (m)':>13} {'% of dist':>10} {'blind error (m)':>16}")
    for target in (100, 500, 1000, 2000, 3000):
        if target <= d["distance"][-1]:
            i = int(np.searchsorted(d["distance"], target))
            print(
                f"{d['distance'][i]:>12.0f} {d['dvl'][i]:>13.2f} {100 * d['dvl'][i] / d['distance'][i]:>9.2f}% "
                f"{d['blind'][i]:>16.1f}"
            )
    print("\nnavigate executor, mission1 + mission2, 4 starts x 4 areas")
    for policy in ("", "scripted"):
        t0 = time.monotonic()
        r = navigate_runs(policy)
        print(
            f"{policy or 'dqn (shipped)':<14} success {r['success']:.0%}  runs with a collision {r['collided']:.0%}"
            f"  ({r['runs']} runs, {time.monotonic() - t0:.0f} s)"
        )


if __name__ == "__main__":
    main()
