"""The AUV status evaluator: abnormal vehicle behaviour from the velocity sensor and the IMU.

A significant, sustained drop in speed means the vehicle's mobility degenerated: flag 2, the task
planner replaces the plan with `rescue`. A radical lateral acceleration means a push from outside:
flag 3, the motion planner counters it to restore the direction of travel.

A vehicle that stopped because it ran into something also shows a sustained low speed, but it
stopped with an impact: a deceleration along the hull far sharper than drag alone gives when the
thrust fails (measured in the simulator: about 3 m/s^2 at a collision against under 1 m/s^2 when
the thruster loses 85 % of its thrust). That is flag 3 (back away), not a rescue.
"""

from __future__ import annotations

from collections.abc import Sequence

from oceanplan.config import ReplanConfig
from oceanplan.replan.feedback import Feedback
from oceanplan.replan.flags import Flag, Trigger


def _slow(f: Feedback, cfg: ReplanConfig) -> bool:
    return f.commanded_speed_mps > 0 and f.speed_mps < cfg.speed_drop_ratio * f.commanded_speed_mps


def impact(sample: Feedback, cfg: ReplanConfig) -> Trigger | None:
    """Flag 3 for a collision: a deceleration along the hull sharper than thrust loss can cause."""
    if sample.longitudinal_accel > -cfg.impact_decel_mps2:
        return None
    return Trigger(Flag.MOTION, "impact", f"deceleration {-sample.longitudinal_accel:.1f} m/s^2 "
                   f"(> {cfg.impact_decel_mps2:.1f}): the vehicle ran into something", sample.time_s)


def speed_drop(history: Sequence[Feedback], cfg: ReplanConfig) -> Trigger | None:
    """Flag 2 when every sample of the last `speed_drop_sustain_s` is below the ratio of its command,
    and the slowdown did not start with an impact."""
    if not history:
        return None
    now = history[-1].time_s
    window = [f for f in history if f.time_s >= now - cfg.speed_drop_sustain_s]
    if now - history[0].time_s < cfg.speed_drop_sustain_s or not window:
        return None
    if not all(_slow(f, cfg) for f in window):
        return None
    onset = len(history) - len(window)
    while onset > 0 and _slow(history[onset - 1], cfg):
        onset -= 1
    if any(impact(f, cfg) for f in list(history)[max(0, onset - 2):]):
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

