"""Corrective controls for the replanner's flag 3: pure functions of the sensors, returning a Control.

* ``counter_lateral_acceleration`` — a push sideways (the paper's Situation 2: a leftward
  acceleration) is answered by turning into it ("turn right" for a leftward push), so the track over
  ground returns to its original direction; once the push is gone the same rule turns back.
* ``avoid_obstacle`` — something close on the forward laser (Situation 3: a glider ahead): slow
  down, turn away and climb, harder the closer it is.
* ``back_away`` — the vehicle ran into something the laser did not see (an impact in the IMU):
  climb and turn a right angle away at low speed, so the next control starts from open water.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from sim import Control
from sim.sensors import GRAVITY, DvlReading, ImuReading, LaserReading, SensorReadings

CRUISE_MPS = 1.5
MAX_CRAB_RAD = math.radians(60.0)
AVOID_TURN_RAD = math.radians(60.0)
AVOID_PITCH_RAD = math.radians(35.0)


def lateral_disturbance(imu: ImuReading, forward_speed: float) -> float:
    """Lateral specific force (m/s^2, + left) not explained by roll or the vehicle's own turn."""
    roll, pitch, _ = imu.attitude
    return imu.linear_accel[1] - GRAVITY * math.sin(roll) * math.cos(pitch) - forward_speed * imu.angular_rate[2]


def counter_lateral_acceleration(
    imu: ImuReading, dvl: DvlReading, course: float | None = None, forward_speed: float = CRUISE_MPS
) -> Control:
    """Restore the track over ground to ``course`` (default: the current heading) after a push.

    The DVL's body-frame velocity gives the track; the IMU's unexplained lateral acceleration adds
    the velocity the push is adding right now (so a fresh leftward push already turns right, before
    any drift shows). The heading swings by the sum, limited to 60 degrees either way.
    """
    yaw = imu.attitude[2]
    course = yaw if course is None else course
    track = yaw + math.atan2(dvl.velocity[1], max(dvl.velocity[0], 0.1))
    push = math.atan2(lateral_disturbance(imu, forward_speed) * imu.window_s, forward_speed)
    swing = max(-MAX_CRAB_RAD, min(MAX_CRAB_RAD, math.remainder(track - course, 2 * math.pi) + push))
    return Control(course - swing, 0.0, CRUISE_MPS)


def avoid_obstacle(laser: LaserReading, imu: ImuReading, course: float | None = None, side: str = "right") -> Control:
    """Steer away from what the laser sees ahead; with nothing in range, hold ``course`` (default: heading)."""
    yaw = imu.attitude[2]
    if not laser.hit:
        return Control(yaw if course is None else course, 0.0, CRUISE_MPS)
    near = 1.0 - min(laser.range_m, laser.max_range_m) / laser.max_range_m
    sign = -1.0 if side == "right" else 1.0
    # A moving obstacle (the gliding glider of Situation 3) may cross the way the vehicle turns:
    # climbing and nearly stopping as well lets it pass below and ahead.
    return Control(
        yaw + sign * AVOID_TURN_RAD * (0.5 + 0.5 * near),
        AVOID_PITCH_RAD * min(1.0, 2.0 * near),
        CRUISE_MPS * max(0.2, 1.0 - 1.2 * near),
    )


def back_away(imu: ImuReading, side: str = "left") -> Control:
    """After an impact: a right angle away from the bow, climbing, at low speed."""
    sign = 1.0 if side == "left" else -1.0
    return Control(imu.attitude[2] + sign * math.pi / 2, AVOID_PITCH_RAD, 0.5 * CRUISE_MPS)


CORRECTIONS: dict[str, Callable[[SensorReadings, float | None], Control]] = {
    "lateral_acceleration": lambda r, course: counter_lateral_acceleration(r.imu, r.dvl, course),
    "obstacle_ahead": lambda r, course: avoid_obstacle(r.laser, r.imu, course),
    "impact": lambda r, course: back_away(r.imu),
}
"""Flag-3 causes (the replanner's Trigger.cause names) -> control from (SensorReadings, course to keep)."""
