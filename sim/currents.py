"""A seeded, spatially varying, divergence-free ocean current.

The horizontal current is a uniform mean plus eddies from a noise stream function psi:
(u, v) = (d psi/dy, -d psi/dx), so water is neither created nor destroyed. Eddies are
``scale_m`` wide; the world samples the field once per control step (it varies over hundreds of
metres, a step covers a few).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sim.ranges import positive, within
from sim.terrain import fbm

MAX_CURRENT_MPS = 3.0
"""The strongest current a scenario may set, east, north or in its eddies: beyond the strongest tidal races,
and half again the vehicle's top speed."""


@dataclass(frozen=True)
class CurrentSpec:
    """Mean current (m/s, east and north), eddy speed amplitude (m/s) and eddy size (m)."""

    mean: tuple[float, float] = field(default=(0.0, 0.0), metadata=within(-MAX_CURRENT_MPS, MAX_CURRENT_MPS))
    eddy_mps: float = field(default=0.0, metadata=within(0.0, MAX_CURRENT_MPS))
    scale_m: float = field(default=400.0, metadata=positive())


class CurrentField:
    def __init__(self, spec: CurrentSpec, seed: int):
        self.spec = spec
        self.seed = int(seed) + 104729

    def at(self, x: float, y: float) -> tuple[float, float, float]:
        """Water velocity (m/s, world frame) at (x, y)."""
        mx, my = self.spec.mean
        if self.spec.eddy_mps == 0.0:
            return (mx, my, 0.0)
        h = 0.01 * self.spec.scale_m
        xs = np.array([x, x, x + h, x - h])
        ys = np.array([y + h, y - h, y, y])
        psi = fbm(xs, ys, self.spec.scale_m, self.seed, 2) * self.spec.scale_m * self.spec.eddy_mps
        u = (psi[0] - psi[1]) / (2 * h)
        v = -(psi[2] - psi[3]) / (2 * h)
        return (mx + float(u), my + float(v), 0.0)
