"""Short navigate courses (48 m square): the paper's "navigate through a canyon, hill, plain" task.

Each seed draws one layout; the vehicle starts 5 m in, heading +x, 3 m above the local floor, and
must cross the goal plane x = 41 m. The operating envelope has a ceiling 9 m above the floor (a
minimum depth), so a tall obstacle cannot be climbed over — and the layouts are chosen so that no
blind policy works on most seeds:

======================  ======  =================================================  ==========
layout                  kind    what blocks the way                                 what works
======================  ======  =================================================  ==========
``open``                plain   low boulders only                                   forward
``ridge``               plain / a low ridge across the whole course                   climb
                        hill
``hill_left/right``     hill    a hill taller than the ceiling, a pass on one side  turn
``canyon_left/right``   canyon  canyon walls; the channel bends to one side         turn, follow
======================  ======  =================================================  ==========

Floors lie at plain -16..-10 m, hill -34..-24 m, canyon -42..-32 m, so the landscapes also differ
in light. Side and back walls keep the vehicle on the course.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim.terrain import GridTerrain, fbm

SAMPLES = 41
SPACING_M = 1.2
SIZE_M = (SAMPLES - 1) * SPACING_M
START_X, START_Y, START_ALTITUDE = 5.0, 24.0, 3.0
GOAL_X = 41.0
CEILING_ALTITUDE = 9.0
WALL_M = 14.0

LAYOUTS = ("open", "ridge", "hill_left", "hill_right", "canyon_left", "canyon_right")
_WEIGHTS = (0.15, 0.20, 0.15, 0.15, 0.175, 0.175)
_FLOORS = {"plain": (-16.0, -10.0), "hill": (-34.0, -24.0), "canyon": (-42.0, -32.0)}


@dataclass(frozen=True, eq=False)
class Course:
    """One navigate episode's terrain and geometry (z values absolute, m)."""

    seed: int
    layout: str
    kind: str
    terrain: GridTerrain
    start: tuple[float, float, float]
    goal_x: float
    ceiling_z: float


def _smooth(t):
    t = np.clip(t, 0.0, 1.0)
    return t * t * (3 - 2 * t)


def make_course(seed: int) -> Course:
    """The course of ``seed`` (deterministic)."""
    rng = np.random.default_rng([int(seed), 2024])
    layout = LAYOUTS[int(rng.choice(len(LAYOUTS), p=_WEIGHTS))]
    if layout == "open":
        kind = "plain"
    elif layout == "ridge":
        kind = ("plain", "hill")[int(rng.integers(2))]
    else:
        kind = layout.split("_")[0]
    floor = float(rng.uniform(*_FLOORS[kind]))
    axis = np.arange(SAMPLES) * SPACING_M
    X, Y = np.meshgrid(axis, axis)
    noise_seed = int(rng.integers(1 << 30))
    h = 0.35 * fbm(X, Y, 6.0, noise_seed, 3)
    y0 = START_Y + float(rng.uniform(-1.5, 1.5))
    side = 1.0 if layout.endswith("left") else -1.0

    if layout == "open":
        for _ in range(6):
            bx, by = rng.uniform(12, 44), rng.uniform(6, 42)
            r, top = rng.uniform(1.5, 3.0), rng.uniform(0.5, 1.4)
            h = np.maximum(h, top * np.exp(-((X - bx) ** 2 + (Y - by) ** 2) / r**2))
    elif layout == "ridge":
        xr, w, top = rng.uniform(15, 26), rng.uniform(1.5, 2.5), rng.uniform(4.5, 5.8)
        crest = top + 0.4 * fbm(X, Y, 8.0, noise_seed + 1, 2)
        h = np.maximum(h, crest * np.sqrt(np.clip(1 - ((X - xr) / w) ** 2, 0, 1)))
    elif layout.startswith("hill"):
        xh, rx = rng.uniform(22, 28), rng.uniform(6, 8)
        yc, ry = START_Y - side * rng.uniform(3, 5), rng.uniform(14, 17)
        r2 = ((X - xh) / rx) ** 2 + ((Y - yc) / ry) ** 2
        dome = WALL_M * np.sqrt(np.clip(1 - r2, 0, 1)) ** 0.7
        dome = dome + (dome > 0.5) * 0.8 * fbm(X, Y, 4.0, noise_seed + 2, 2)
        h = np.maximum(h, dome)
    else:
        xb, length = rng.uniform(12, 20), rng.uniform(8, 12)
        shift, half = rng.uniform(9, 12), rng.uniform(4.0, 5.0)
        centre = y0 + side * shift * _smooth((X - xb) / length)
        walls = WALL_M * _smooth((np.abs(Y - centre) - half) / 2.0)
        walls = walls + (walls > 1.0) * 1.0 * fbm(X, Y, 5.0, noise_seed + 3, 2)
        h = np.maximum(h, walls)

    fence = np.maximum(_smooth((3.0 - Y) / 2.0), _smooth((Y - (SIZE_M - 3.0)) / 2.0))
    fence = np.maximum(fence, _smooth((1.5 - X) / 1.5))
    h = np.maximum(h, WALL_M * fence)
    terrain = GridTerrain(floor + h, SPACING_M, kind)
    return Course(
        int(seed), layout, kind, terrain, (START_X, y0, floor + START_ALTITUDE), GOAL_X, floor + CEILING_ALTITUDE
    )
