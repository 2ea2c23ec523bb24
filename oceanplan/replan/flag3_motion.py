"""Flag 3, the motion planner's: a push, an impact or an obstacle ahead; the running executor corrects.

The paper's status evaluator reads a radical lateral acceleration as a push from outside (counter it
to restore the direction of travel). A deceleration along the hull far sharper than drag alone gives
when the thrust fails is an impact (back away): measured in the simulator, about 3 m/s^2 at a
collision against under 1 m/s^2 when the thruster loses 85 % of its thrust. The environment monitor
guards navigate with the forward laser, since its policy is trained on landscapes, not objects:
something close ahead is steered away from.
"""

from __future__ import annotations

from oceanplan.config import ReplanConfig
from oceanplan.replan.feedback import Feedback
from oceanplan.replan.flags import Flag, Trigger


def impact(sample: Feedback, cfg: ReplanConfig) -> Trigger | None:
    """A collision: a deceleration along the hull sharper than thrust loss can cause."""
    if sample.longitudinal_accel > -cfg.impact_decel_mps2:
        return None
    return Trigger(
        Flag.MOTION,
        "impact",
        f"deceleration {-sample.longitudinal_accel:.1f} m/s^2 "
        f"(> {cfg.impact_decel_mps2:.1f}): the vehicle ran into something",
        sample.time_s,
    )


def lateral_push(sample: Feedback, cfg: ReplanConfig) -> Trigger | None:
    """An unexplained lateral acceleration beyond the threshold; `direction` is the push."""
    a = sample.lateral_disturbance
    if abs(a) <= cfg.lateral_accel_mps2:
        return None
    side = "left" if a > 0 else "right"  # body frame y points left
    return Trigger(
        Flag.MOTION,
        "lateral_acceleration",
        f"radical {side}ward acceleration {abs(a):.2f} m/s^2 (> {cfg.lateral_accel_mps2:.2f})",
        sample.time_s,
        direction=side,
    )


def obstacle_ahead(sample: Feedback, cfg: ReplanConfig, approaching: bool = False) -> Trigger | None:
    """A laser return closer than the threshold, unless the vehicle is approaching its target (then the
    approach controller's own laser stop is in charge)."""
    if approaching or not sample.laser_hit or sample.laser_range_m >= cfg.obstacle_range_m:
        return None
    return Trigger(
        Flag.MOTION,
        "obstacle_ahead",
        f"forward laser return at {sample.laser_range_m:.1f} m (< {cfg.obstacle_range_m:.1f} m)",
        sample.time_s,
        direction="ahead",
    )
