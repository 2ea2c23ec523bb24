"""The EcoMapper-like AUV: a 1.6 m torpedo steered by heading and pitch, integrated kinematically.

The paper's control is u = [heading phi, pitch psi] (plus speed). The vehicle tracks them with
rate limits (a torpedo cannot turn on the spot), its surge speed follows the thrust through a
first-order drag lag, and the water moves it: the ocean current, gusts and a slight positive buoyancy
add to its velocity. Integrating this ourselves (instead of pybullet's stepSimulation) is fast and
exactly reproducible; pybullet is used for rays, object contacts and the camera only.

Conventions: ENU world (x east, y north, z up, surface z = 0); yaw 0 = east, counter-clockwise
positive; **pitch positive = nose up (climbing)**; roll positive = right side down.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from sim.ranges import MAX_DEPTH_M, at_least, positive, within


@dataclass(frozen=True)
class Control:
    """A control input held for a duration: heading (rad), pitch (rad, + climbs), speed (m/s)."""

    heading: float
    pitch: float = 0.0
    speed: float = 1.5


@dataclass(frozen=True)
class VehicleParams:
    """Order-of-magnitude EcoMapper figures (YSI EcoMapper: 1.5-1.6 m, 0.147 m diameter, ~1-2 m/s)."""

    length_m: float = field(default=1.6, metadata=positive())
    radius_m: float = field(default=0.075, metadata=positive())
    clearance_m: float = field(default=0.25, metadata=at_least(0.0))
    """Hull closer than this to the seabed counts as a collision (hull radius plus a margin)."""
    max_speed: float = field(default=2.0, metadata=positive())
    surge_tau_s: float = field(default=1.0, metadata=positive())
    """Time constant of surge speed toward the commanded speed (drag against thrust)."""
    max_yaw_rate: float = field(default=math.radians(30.0), metadata=positive())
    max_pitch_rate: float = field(default=math.radians(30.0), metadata=positive())
    max_pitch: float = field(default=math.radians(45.0), metadata=within(0.0, math.pi / 2))
    buoyancy_rise_mps: float = field(default=0.02, metadata=within(-1.0, 1.0))
    """Rise rate from slight positive buoyancy (a safety feature of real AUVs); negative sinks."""
    min_depth_m: float = field(default=0.0, metadata=within(0.0, MAX_DEPTH_M))
    """Top of the operating envelope: the depth controller keeps the vehicle at least this deep."""
    ascent_rate_mps: float = field(default=0.5, metadata=positive())
    """Vertical speed of :meth:`sim.world.OceanWorld.surface` / ``dive``."""


@dataclass(frozen=True)
class VehicleState:
    """Pose [x, y, z, roll, pitch, yaw] (the paper's s_t), surge speed through water and the
    world-frame velocity over ground of the last sub-step."""

    x: float
    y: float
    z: float
    roll: float = 0.0
    pitch: float = 0.0
    yaw: float = 0.0
    speed: float = 0.0
    vx: float = 0.0
    vy: float = 0.0
    vz: float = 0.0

    @property
    def pose(self) -> tuple[float, float, float, float, float, float]:
        return (self.x, self.y, self.z, self.roll, self.pitch, self.yaw)

    def hull_points(self, length_m: float) -> tuple[tuple[float, float, float], ...]:
        """Nose, centre and tail points on the hull axis (for seabed clearance checks)."""
        h = 0.5 * length_m
        cp = math.cos(self.pitch)
        dx, dy, dz = h * cp * math.cos(self.yaw), h * cp * math.sin(self.yaw), h * math.sin(self.pitch)
        return (
            (self.x + dx, self.y + dy, self.z + dz),
            (self.x, self.y, self.z),
            (self.x - dx, self.y - dy, self.z - dz),
        )


def wrap_angle(a: float) -> float:
    """Angle in [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def _toward(value: float, target: float, max_step: float) -> float:
    return value + max(-max_step, min(max_step, target - value))


def substep(
    s: VehicleState,
    c: Control,
    dt: float,
    prm: VehicleParams,
    water: tuple[float, float, float],
    thrust: float = 1.0,
    vertical_rate: float | None = None,
) -> VehicleState:
    """One integration step of ``dt`` seconds.

    ``water`` is the water velocity at the vehicle (current plus gusts, m/s, world frame); ``thrust``
    scales the achievable speed (1 = healthy, a thruster fault lowers it). ``vertical_rate`` switches
    to a pure vertical manoeuvre (surfacing/diving: propeller stopped, pitch levelled) ignoring the
    depth envelope.
    """
    yaw = wrap_angle(s.yaw + max(-prm.max_yaw_rate * dt, min(prm.max_yaw_rate * dt, wrap_angle(c.heading - s.yaw))))
    yaw_rate = wrap_angle(yaw - s.yaw) / dt
    if vertical_rate is None:
        target_pitch = max(-prm.max_pitch, min(prm.max_pitch, c.pitch))
        target_speed = max(0.0, min(prm.max_speed, c.speed)) * thrust
    else:
        target_pitch, target_speed = 0.0, 0.0
    pitch = _toward(s.pitch, target_pitch, prm.max_pitch_rate * dt)
    speed = s.speed + (target_speed - s.speed) * (1.0 - math.exp(-dt / prm.surge_tau_s))
    roll = max(-0.25, min(0.25, -0.3 * yaw_rate * speed))
    cp = math.cos(pitch)
    vx = speed * cp * math.cos(yaw) + water[0]
    vy = speed * cp * math.sin(yaw) + water[1]
    if vertical_rate is None:
        vz = speed * math.sin(pitch) + water[2] + prm.buoyancy_rise_mps
        top = -prm.min_depth_m
    else:
        vz, top = vertical_rate, 0.0
    z = s.z + vz * dt
    if z > top:  # never rise above the envelope; a vehicle already above it may only descend
        z = min(z, max(s.z, top), 0.0)
        vz = (z - s.z) / dt
    return VehicleState(s.x + vx * dt, s.y + vy * dt, z, roll, pitch, yaw, speed, vx, vy, vz)
