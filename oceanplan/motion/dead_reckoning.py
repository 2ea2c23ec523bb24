"""Dead reckoning: where the vehicle (and what it found) is, without GPS under water.

The DVL gives velocity over ground in the body frame; the IMU's AHRS gives roll, pitch and the
compass heading; rotated into the world frame and integrated (trapezoid between readings) they give
x, y. Depth comes from the pressure sensor, so z never drifts. A GPS fix at the surface replaces
the estimate and records the drift it corrected. Targets are stored as estimates in the same frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from sim.sensors import DepthReading, DvlReading, GpsFix, ImuReading


def body_to_world(v: tuple[float, float, float], roll: float, pitch: float, yaw: float) -> tuple[float, float, float]:
    """Body FLU vector into world ENU (the inverse of ``sim.sensors.to_body``)."""
    x2, y1, z2 = v[0], v[1], v[2]
    cr, sr = math.cos(roll), math.sin(roll)
    y1, z2 = cr * y1 - sr * z2, sr * y1 + cr * z2
    cp, sp = math.cos(pitch), math.sin(pitch)
    x1, z1 = cp * x2 - sp * z2, sp * x2 + cp * z2
    cy, sy = math.cos(yaw), math.sin(yaw)
    return (cy * x1 - sy * y1, sy * x1 + cy * y1, z1)


@dataclass(frozen=True)
class Fix:
    """A GPS reset: when, where, and how far the dead-reckoned estimate had drifted from it (m)."""

    time_s: float
    x: float
    y: float
    drift_m: float


@dataclass
class DeadReckoner:
    """Position estimate from DVL + attitude; ``update`` after every control chunk, ``fix`` at the surface."""

    x: float
    y: float
    z: float = 0.0
    time_s: float = 0.0
    fixes: list[Fix] = field(default_factory=list)
    targets: dict[str, tuple[float, float, float]] = field(default_factory=dict)
    _velocity: tuple[float, float, float] | None = None

    @property
    def position(self) -> tuple[float, float, float]:
        return (self.x, self.y, self.z)

    def update(self, time_s: float, dvl: DvlReading, imu: ImuReading, depth: DepthReading) -> None:
        """Integrate from the last update to ``time_s`` with the mean of the last and this velocity."""
        v = body_to_world(dvl.velocity, *imu.attitude)
        last = v if self._velocity is None else self._velocity
        if time_s > self.time_s:
            dt = time_s - self.time_s
            self.x += 0.5 * (last[0] + v[0]) * dt
            self.y += 0.5 * (last[1] + v[1]) * dt
        self._velocity, self.time_s, self.z = v, time_s, -depth.depth_m

    def fix(self, time_s: float, gps: GpsFix) -> Fix:
        """Replace x, y by a surface GPS fix; returns (and keeps) the drift it corrected."""
        f = Fix(time_s, gps.x, gps.y, math.hypot(self.x - gps.x, self.y - gps.y))
        self.fixes.append(f)
        self.x, self.y = gps.x, gps.y
        return f

    def mark_target(self, name: str, range_m: float, heading: float, pitch: float = 0.0) -> tuple[float, float, float]:
        """Store a target ``range_m`` ahead along (heading, pitch) from the current estimate."""
        h = range_m * math.cos(pitch)
        pos = (self.x + h * math.cos(heading), self.y + h * math.sin(heading), self.z + range_m * math.sin(pitch))
        self.targets[name] = pos
        return pos
