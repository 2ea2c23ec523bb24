"""The environment monitor: mission progress against the heuristic, and obstacles in the forward laser.

navigate's policy is trained on landscapes, not objects, so the forward laser guards it: something
close ahead is flag 3 (steer away). When the current heuristic's plan has run out and the mission is
not done, flag 1 sends the LLM planner back to the scene; when it is done, flag 0.
"""

from __future__ import annotations

from oceanplan.config import ReplanConfig
from oceanplan.replan.feedback import Feedback
from oceanplan.replan.flags import Flag, Trigger


def obstacle_ahead(sample: Feedback, cfg: ReplanConfig, approaching: bool = False) -> Trigger | None:
    """Flag 3 for a laser return closer than the threshold, unless the vehicle is approaching its target
    (then the approach controller's own laser stop is in charge)."""
    if approaching or not sample.laser_hit or sample.laser_range_m >= cfg.obstacle_range_m:
        return None
    return Trigger(Flag.MOTION, "obstacle_ahead",
                   f"forward laser return at {sample.laser_range_m:.1f} m (< {cfg.obstacle_range_m:.1f} m)",
                   sample.time_s, direction="ahead")


def mission_progress(mission_done: bool, heuristic_exhausted: bool, time_s: float = 0.0) -> Trigger | None:
    """Flag 0 when done; flag 1 when the heuristic's plan is exhausted without reaching the goal."""
    if mission_done:
        return Trigger(Flag.DONE, "mission_done", "the goal holds", time_s)
    if heuristic_exhausted:
        return Trigger(Flag.LLM, "heuristic_exhausted",
                       "the plan of the current heuristic ended and the mission is not done", time_s)
    return None
