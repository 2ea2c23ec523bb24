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


def feedback_from(readings, commanded_speed_mps: float) -> Feedback:
    """Feedback from a simulator `SensorReadings` (body frame FLU, specific force, attitude roll/pitch/yaw).

    Lateral specific force in a banked turn is g·sin(roll)·cos(pitch) + v·ω_z; what remains is the
    disturbance (a gust). The velocity is the DVL's over ground, forward and lateral together.
    """
    f_y = readings.imu.linear_accel[1]
    roll, pitch, _ = readings.imu.attitude
    v_x = readings.dvl.velocity[0]
    omega_z = readings.imu.angular_rate[2]
    disturbance = f_y - GRAVITY * math.sin(roll) * math.cos(pitch) - v_x * omega_z
    return Feedback(
        time_s=readings.time_s,
        speed_mps=readings.dvl.speed,
        commanded_speed_mps=commanded_speed_mps,
        lateral_disturbance=disturbance,
        laser_range_m=readings.laser.range_m,
        laser_hit=readings.laser.hit,
    )
