"""Object shapes given as data: a kind of object the simulator does not build in code (a mooring buoy, a
lost instrument frame) is a list of coloured pybullet primitives, written in a scenario file:

    [shapes.mooring_buoy]
    lift_m = 0.0                     # its origin's height above the seabed when an object leaves z out
    parts = [
      { geometry = "cylinder", size = [0.5, 2.0], at = [0, 0, 1.0], rgba = [1.0, 0.4, 0.05, 1] },
      { geometry = "sphere", size = [0.7], at = [0, 0, 2.4], rgba = [0.95, 0.95, 0.9, 1] },
    ]

    [[objects]]
    kind = "mooring_buoy"
    x = 120
    y = 100

`size` is a box's half extents (3 numbers), a sphere's radius (1) or a cylinder's radius and length (2,
along its local z); `at` is the part's offset from the object's origin (m) and `rpy_deg` its roll, pitch
and yaw (degrees); `rgba` its colour, each 0-1 (alpha optional). The bounding sphere, which the world's
checks and the oracle read, is the parts' own.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from sim.ranges import finite, one_of, within

GEOMETRIES = {"box": 3, "sphere": 1, "cylinder": 2}
"""Each primitive and how many numbers its `size` has."""


@dataclass(frozen=True)
class PartSpec:
    """One primitive of a shape (see the module docstring); `rpy` in radians."""

    geometry: str = field(metadata=one_of(tuple(GEOMETRIES)))
    size: tuple[float, ...] = field(metadata=within(0.01, 200.0))
    at: tuple[float, ...] = field(default=(0.0, 0.0, 0.0), metadata=within(-200.0, 200.0))
    rpy: tuple[float, ...] = field(default=(0.0, 0.0, 0.0), metadata=finite(key="rpy_deg"))
    rgba: tuple[float, ...] = field(default=(0.8, 0.8, 0.8, 1.0), metadata=within(0.0, 1.0))

    @property
    def reach_m(self) -> float:
        """How far from the object's origin the part reaches, at most."""
        s = self.size
        extent = {"box": math.hypot(*s), "sphere": s[0], "cylinder": math.hypot(s[0], s[-1] / 2)}[self.geometry]
        return math.hypot(*self.at) + extent


@dataclass(frozen=True)
class ShapeSpec:
    """A kind's shape as data: its parts and its origin's lift above the seabed."""

    parts: tuple[PartSpec, ...]
    lift_m: float = field(default=0.0, metadata=within(-50.0, 50.0))

    @property
    def radius_m(self) -> float:
        """The bounding sphere's radius around the origin."""
        return max(p.reach_m for p in self.parts)
