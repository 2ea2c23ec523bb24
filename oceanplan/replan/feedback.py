"""The three sensors the replanner reads (IMU, forward laser, velocity), reduced to what it decides on."""

from __future__ import annotations

import math
from dataclasses import dataclass

GRAVITY = 9.81


@dataclass(frozen=True)
class Feedback:
    """One sample of feedback. `lateral_disturbance` is the IMU's lateral acceleration that neither
    gravity (through roll) nor the commanded turn explains: a push from outside."""

    time_s: float
    speed_mps: float
    commanded_speed_mps: float
    lateral_disturbance: float
    laser_range_m: float
    laser_hit: bool
    longitudinal_accel: float = 0.0
    """Acceleration along the hull (gravity removed); a collision shows as a sharp negative spike."""


def feedback(time_s: float, imu, dvl, laser, commanded_speed_mps: float) -> Feedback:
    """Feedback from the simulator's IMU, DVL and laser readings (body frame FLU, specific force).

    Lateral specific force in a banked turn is g·sin(roll)·cos(pitch) + v·ω_z; what remains is the
    disturbance (a gust). The velocity is the DVL's over ground, forward and lateral together.
    """
    roll, pitch, _ = imu.attitude
    banked_turn = GRAVITY * math.sin(roll) * math.cos(pitch) + dvl.velocity[0] * imu.angular_rate[2]
    disturbance = imu.linear_accel[1] - banked_turn
    along = imu.linear_accel[0] - GRAVITY * math.sin(pitch)
    return Feedback(time_s, dvl.speed, commanded_speed_mps, disturbance, laser.range_m, laser.hit, along)


def feedback_from(readings, commanded_speed_mps: float) -> Feedback:
    """Feedback from a whole `SensorReadings` sample."""
    return feedback(readings.time_s, readings.imu, readings.dvl, readings.laser, commanded_speed_mps)
