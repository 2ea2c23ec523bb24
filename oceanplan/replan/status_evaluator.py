"""The AUV status evaluator: abnormal vehicle behaviour from the velocity sensor and the IMU.

A significant, sustained drop in speed means the vehicle's mobility degenerated: flag 2, the task
planner replaces the plan with `rescue`. A radical lateral acceleration means a push from outside:
flag 3, the motion planner counters it to restore the direction of travel.
"""

from __future__ import annotations

from collections.abc import Sequence

from oceanplan.config import ReplanConfig
from oceanplan.replan.feedback import Feedback
from oceanplan.replan.flags import Flag, Trigger


def speed_drop(history: Sequence[Feedback], cfg: ReplanConfig) -> Trigger | None:
    """Flag 2 when every sample of the last `speed_drop_sustain_s` is below the ratio of its command."""
    if not history:
        return None
    now = history[-1].time_s
    window = [f for f in history if f.time_s >= now - cfg.speed_drop_sustain_s]
    if now - history[0].time_s < cfg.speed_drop_sustain_s or not window:
        return None
    slow = all(f.commanded_speed_mps > 0 and f.speed_mps < cfg.speed_drop_ratio * f.commanded_speed_mps
               for f in window)
    if not slow:
        return None
    last = window[-1]
    return Trigger(Flag.TASK, "speed_drop",
                   f"speed {last.speed_mps:.2f} m/s < {cfg.speed_drop_ratio:.0%} of the commanded "
                   f"{last.commanded_speed_mps:.2f} m/s for {cfg.speed_drop_sustain_s:.0f} s", now)


def lateral_push(sample: Feedback, cfg: ReplanConfig) -> Trigger | None:
    """Flag 3 when the unexplained lateral acceleration exceeds the threshold; `direction` is the push."""
    a = sample.lateral_disturbance
    if abs(a) <= cfg.lateral_accel_mps2:
        return None
    side = "left" if a > 0 else "right"  # body frame y points left
    return Trigger(Flag.MOTION, "lateral_acceleration",
                   f"radical {side}ward acceleration {abs(a):.2f} m/s^2 (> {cfg.lateral_accel_mps2:.2f})",
                   sample.time_s, direction=side)

