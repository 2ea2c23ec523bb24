"""Typed sensor readings and their seeded noise.

What a planner may see: camera, IMU (with AHRS attitude), DVL, forward laser, depth/pressure and — only
at the surface — GPS. None of them carries ground-truth position underwater. Body frame is FLU
(x forward, y left, z up); the IMU reports specific force, so a vehicle at rest reads +9.81 m/s^2 on z.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import overload

import numpy as np

from sim.ranges import at_least

GRAVITY = 9.81
WATER_DENSITY = 1025.0
ATMOSPHERE_KPA = 101.325


@dataclass(frozen=True)
class NoiseSpec:
    """Standard deviations of the sensor noise (all Gaussian, seeded per world), and the compass bias."""

    camera: float = field(default=2.0, metadata=at_least(0.0))
    """Pixel noise in 0-255 units."""
    accel: float = field(default=0.02, metadata=at_least(0.0))
    gyro: float = field(default=0.002, metadata=at_least(0.0))
    attitude: float = field(default=0.003, metadata=at_least(0.0))
    dvl: float = field(default=0.01, metadata=at_least(0.0))
    laser: float = field(default=0.02, metadata=at_least(0.0))
    depth: float = field(default=0.02, metadata=at_least(0.0))
    gps: float = field(default=1.5, metadata=at_least(0.0))
    heading_bias_deg: float = field(
        default=0.0, metadata=at_least(0.0, text="a finite bias >= 0 degrees (the seed draws its sign)")
    )
    """A constant compass (IMU yaw) bias in degrees, its sign drawn from the world seed: real compasses
    carry one, so dead reckoning on the DVL and the compass drifts sideways with distance run. The
    procedural worlds set COMPASS_BIAS_DEG; the shipped scenarios keep 0 until their results are re-measured."""


COMPASS_BIAS_DEG = 0.2
"""The procedural worlds' compass bias: about 3.5 m of sideways drift per km run."""

NO_NOISE = NoiseSpec(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, heading_bias_deg=0.0)
"""For noise-free runs: ``dataclasses.replace(scenario, noise=NO_NOISE)``."""


@dataclass(frozen=True, eq=False)
class CameraImage:
    """A forward (or offset) photo: ``rgb`` uint8 (H, W, 3); ``depth`` metres along each ray or None;
    the heading/pitch it was taken at (rad, world frame, from the compass) and the vertical field of
    view (degrees; square pixels), so a pixel column maps to a bearing."""

    rgb: np.ndarray
    depth: np.ndarray | None
    heading: float
    pitch: float
    fov_deg: float


@dataclass(frozen=True)
class ImuReading:
    """Specific force (m/s^2, body FLU, averaged over the last ``window_s``), attitude rates
    (roll, pitch, yaw rates in rad/s, same window) and AHRS attitude (roll + right side down, pitch +
    nose up, yaw ENU counter-clockwise from east; rad)."""

    linear_accel: tuple[float, float, float]
    angular_rate: tuple[float, float, float]
    attitude: tuple[float, float, float]
    window_s: float


@dataclass(frozen=True)
class DvlReading:
    """Velocity over ground in the body frame (m/s) and altitude above the seabed (m)."""

    velocity: tuple[float, float, float]
    altitude_m: float

    @property
    def speed(self) -> float:
        return math.hypot(*self.velocity)


@dataclass(frozen=True)
class LaserReading:
    """Forward range finder: distance to the first surface along the hull axis, ``max_range_m`` if
    nothing is within range (then ``hit`` is False)."""

    range_m: float
    max_range_m: float
    hit: bool


@dataclass(frozen=True)
class DepthReading:
    """Depth below the surface (m, positive down) and the absolute pressure it comes from (kPa)."""

    depth_m: float
    pressure_kpa: float


@dataclass(frozen=True)
class GpsFix:
    """A surface fix in the world's local metric frame (x east, y north, m)."""

    x: float
    y: float


@dataclass(frozen=True, eq=False)
class SensorReadings:
    """Everything the vehicle senses at ``time_s``; ``gps`` is None underwater."""

    time_s: float
    camera: CameraImage
    imu: ImuReading
    dvl: DvlReading
    laser: LaserReading
    depth: DepthReading
    gps: GpsFix | None


def to_body(v: tuple[float, float, float], roll: float, pitch: float, yaw: float) -> tuple[float, float, float]:
    """World ENU vector into body FLU (pitch + nose up, roll + right side down)."""
    cy, sy = math.cos(yaw), math.sin(yaw)
    x1, y1, z1 = cy * v[0] + sy * v[1], -sy * v[0] + cy * v[1], v[2]
    cp, sp = math.cos(pitch), math.sin(pitch)
    x2, z2 = cp * x1 + sp * z1, -sp * x1 + cp * z1
    cr, sr = math.cos(roll), math.sin(roll)
    return (x2, cr * y1 + sr * z2, -sr * y1 + cr * z2)


def depth_reading(z: float, rng: np.random.Generator, noise: NoiseSpec) -> DepthReading:
    d = max(0.0, -z + float(rng.normal(0.0, noise.depth)))
    return DepthReading(d, ATMOSPHERE_KPA + WATER_DENSITY * GRAVITY * d / 1000.0)


@overload
def noisy(values: tuple[float, float], std: float, rng: np.random.Generator) -> tuple[float, float]: ...
@overload
def noisy(values: tuple[float, float, float], std: float, rng: np.random.Generator) -> tuple[float, float, float]: ...
@overload
def noisy(values: Sequence[float], std: float, rng: np.random.Generator) -> tuple[float, ...]: ...
def noisy(values: Sequence[float], std: float, rng: np.random.Generator) -> tuple[float, ...]:
    """``values`` plus Gaussian noise of ``std`` each, as a tuple of the same length (the overloads keep
    a 2- or 3-vector's type)."""
    if std == 0.0:
        return tuple(float(v) for v in values)
    return tuple(float(v) for v in np.asarray(values, float) + rng.normal(0.0, std, len(values)))
