"""Faults the scenario or a test injects: the paper's three replanning situations.

* :class:`ThrusterDegradation` — the thruster loses most of its thrust: speed drops sharply
  (Situation 1, seen in the DVL velocity).
* :class:`LateralGust` — a sudden sideways surge of water (Situation 2, seen as a radical lateral
  acceleration in the IMU and a sideways drift).
* :class:`MovingObstacle` — a glider crosses the path a few metres ahead (Situation 3, seen in the
  forward laser range).

Each fault fires once, when its :class:`Trigger` is met (a time, a place, or immediately).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from sim.ranges import at_least, finite, one_of, positive, within

SIDES = ("left", "right")


@dataclass(frozen=True)
class Trigger:
    """Fires at ``time_s`` of sim time, or when the vehicle comes within ``radius_m`` of
    ``(x, y)``; with neither set it fires at once."""

    time_s: float | None = field(default=None, metadata=at_least(0.0))
    x: float | None = field(default=None, metadata=finite())
    y: float | None = field(default=None, metadata=finite())
    radius_m: float = field(default=10.0, metadata=positive())

    def met(self, t: float, x: float, y: float) -> bool:
        if self.time_s is not None and t < self.time_s:
            return False
        if self.x is not None and self.y is not None:
            return math.hypot(x - self.x, y - self.y) <= self.radius_m
        return True


@dataclass(frozen=True)
class ThrusterDegradation:
    """Thrust multiplied by ``factor`` (0.2: the speed falls to a fifth) from the trigger on."""

    factor: float = field(default=0.2, metadata=within(0.0, 1.0, open_hi=True))
    trigger: Trigger = field(default_factory=Trigger)


@dataclass(frozen=True)
class LateralGust:
    """Water pushing sideways at up to ``speed_mps``, to the vehicle's ``side`` ("left"/"right") at
    onset; ramps up in ``ramp_s`` (the radical acceleration), holds, then ramps down."""

    speed_mps: float = field(default=3.0, metadata=positive())
    side: str = field(default="left", metadata=one_of(SIDES))
    ramp_s: float = field(default=1.0, metadata=positive())
    duration_s: float = field(default=4.0, metadata=positive())
    trigger: Trigger = field(default_factory=Trigger)

    def profile(self, since_onset_s: float) -> float:
        """Gust speed fraction (0..1) ``since_onset_s`` after onset."""
        t, r, d = since_onset_s, self.ramp_s, self.duration_s
        if t < 0 or t > d + r:
            return 0.0
        return min(1.0, t / r, (d + r - t) / r)


@dataclass(frozen=True)
class MovingObstacle:
    """At onset the object ``name`` (a glider) is put ``distance_m`` ahead and ``lateral_m`` to the
    ``side``, and glides across the vehicle's path at ``speed_mps``."""

    name: str = field(default="glider", metadata={"key": "object"})
    distance_m: float = field(default=8.0, metadata=positive())
    lateral_m: float = field(default=3.0, metadata=at_least(0.0))
    side: str = field(default="left", metadata=one_of(SIDES))
    speed_mps: float = field(default=0.6, metadata=positive())
    trigger: Trigger = field(default_factory=Trigger)


Fault = ThrusterDegradation | LateralGust | MovingObstacle
FAULT_TYPES = {
    "thruster_degradation": ThrusterDegradation,
    "lateral_gust": LateralGust,
    "moving_obstacle": MovingObstacle,
}


@dataclass(frozen=True)
class ActiveFault:
    """A fault that has fired: when, and the vehicle heading then (gust/obstacle directions)."""

    fault: Fault
    onset_s: float
    heading: float
