"""sense and approach: the two actions that look through the detector.

* ``sense(auv, target)`` — a sweep of ``sense_views`` camera frames evenly around the vehicle (one
  per step, the vehicle holding still), each with a second frame at the same heading looking down at
  the seabed (``seabed_pitch_deg``), and both handed to perception once with the view's compass
  heading: the landscape descriptors come from the seabed frame, and what only it shows counts as
  seen, 'bottom-far'.
  SUCCESS when the named target was seen in some view (the domain's optimistic effect, checked);
  FAILURE otherwise, so the LLM planner replans. Either way ``result`` holds every view.
* ``approach(target)`` — visual servoing on the paper's position categories: left/right-far turn,
  top/bottom-far pitch, center-far advance, close stop (SUCCESS). The forward laser stops the
  vehicle short of anything ahead (SUCCESS when that is the centred target; otherwise it levels
  out); when the target is out of view the executor looks around with the camera, level and then
  down at the seabed, and turns to where it is (diving when it lies below). FAILURE when it is not
  seen in ``approach_search_steps`` looks in a row, or the step budget runs out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from oceanplan.motion.executor import Executor, Status
from oceanplan.perception.geometry import trusted_below
from oceanplan.types import Observation, SceneDescription
from sim import Control

TURN_STEP_RAD = math.radians(12.0)
PITCH_STEP_RAD = math.radians(8.0)
MAX_PITCH_RAD = math.radians(30.0)
MIN_ALTITUDE_M = 1.5
SEARCH_OFFSETS_DEG = (45, -45, 90, -90, 135, -135, 180)
ADVANCE_MPS, TURN_MPS = 1.0, 0.3
DEFAULT_CLOSE_M = 4.0
"""Target range recorded at 'close' when the laser does not see it."""
NOSE_M = 0.9
"""The laser and camera sit this far ahead of the vehicle's centre."""


@dataclass(frozen=True, eq=False)
class View:
    heading: float
    """World heading of the frame (rad, compass)."""
    rgb: np.ndarray
    seabed: np.ndarray
    """The same heading looking down by ``seabed_pitch_deg``: what perception describes the landscapes from."""
    scene: SceneDescription
    """What perception made of both frames, once: the sweep's success and the LLM planner read the same."""

    @property
    def observations(self) -> tuple[Observation, ...]:
        return self.scene.objects


@dataclass(frozen=True, eq=False)
class SenseResult:
    views: tuple[View, ...]

    @property
    def observations(self) -> tuple[Observation, ...]:
        return tuple(o for v in self.views for o in v.observations)

    def seen(self, label: str) -> tuple[Observation, ...]:
        return tuple(o for o in self.observations if o.label == label)


class SenseExecutor(Executor):
    action = "sense"

    def _begin(self) -> None:
        self.heading0 = self.ctx.heading()
        self.views: list[View] = []
        self.ctx.drive(Control(self.heading0, 0.0, 0.0), self.ctx.config.dr_step_s)  # hold still

    def _tick(self) -> Status:
        n = self.ctx.config.sense_views
        offset = 2 * math.pi * len(self.views) / n
        offset = math.remainder(offset, 2 * math.pi)
        heading = math.remainder(self.heading0 + offset, 2 * math.pi)
        rgb, seabed, scene = self.ctx.describe_view(offset, math.degrees(heading))
        self.views.append(View(heading, rgb, seabed, scene))
        self.result = SenseResult(tuple(self.views))
        if len(self.views) < n:
            return Status.RUNNING
        wanted = self.args[-1] if len(self.args) > 1 else None
        return Status.SUCCESS if wanted is None or self.result.seen(wanted) else Status.FAILURE


@dataclass(frozen=True)
class ApproachResult:
    target: str
    position: tuple[float, float, float]
    """Dead-reckoned estimate of the target (also stored in the estimator's targets)."""
    range_m: float


class ApproachExecutor(Executor):
    action = "approach"

    def _begin(self) -> None:
        self.label = self.target()
        self.heading_cmd = self.ctx.heading()
        self.pitch_cmd = 0.0
        self.looks_unseen = 0

    def course(self) -> float:
        return self.heading_cmd

    def _find(self) -> Observation | None:
        """Look around with the camera (no motion), level then down at the seabed; point the heading command
        where the target is, and dive toward it when only the downward frame shows it."""
        down = math.radians(self.ctx.config.seabed_pitch_deg)
        for pitch, degs in ((0.0, SEARCH_OFFSETS_DEG), (down, (0, *SEARCH_OFFSETS_DEG))):
            for deg in degs:
                _, seen = self.ctx.look(math.radians(deg), pitch_offset=pitch)
                mine = next((o for o in (trusted_below(seen) if pitch else seen) if o.label == self.label), None)
                if mine is not None:
                    self.heading_cmd = self.ctx.heading() + math.radians(deg)
                    self.pitch_cmd = -MAX_PITCH_RAD if pitch else 0.0
                    return mine
        return None

    def _tick(self) -> Status:
        cfg, world = self.ctx.config, self.ctx.world
        _, seen = self.ctx.look()
        mine = next((o for o in seen if o.label == self.label), None)
        if mine is not None:  # a small far target flickers in and out of the detections: looks in a row count
            self.looks_unseen = 0
        laser = world.laser()
        blocked = laser.hit and laser.range_m < cfg.approach_stop_m
        # the laser ranges along the nose: blocked with the target off-centre, it ranges something else
        if mine is not None and (mine.position == "close" or (blocked and mine.position == "center-far")):
            return self._arrive()
        if self.steps >= cfg.approach_max_steps:
            return Status.FAILURE
        speed = 0.0 if blocked else TURN_MPS
        if mine is None:
            if self._find() is None:
                self.looks_unseen += 1
                if self.looks_unseen >= cfg.approach_search_steps:
                    return Status.FAILURE
                self.heading_cmd = self.ctx.heading() + math.pi / 2  # nothing around: turn and look again
                self.pitch_cmd = 0.0
            else:
                self.looks_unseen = 0
        elif mine.position == "left-far":
            self.heading_cmd = self.ctx.heading() + TURN_STEP_RAD
        elif mine.position == "right-far":
            self.heading_cmd = self.ctx.heading() - TURN_STEP_RAD
        elif mine.position == "top-far":
            self.pitch_cmd = min(MAX_PITCH_RAD, self.pitch_cmd + PITCH_STEP_RAD)
        elif mine.position == "bottom-far":
            self.pitch_cmd = max(-MAX_PITCH_RAD, self.pitch_cmd - PITCH_STEP_RAD)
        else:  # center-far
            speed = 0.0 if blocked else ADVANCE_MPS
        if blocked or world.dvl().altitude_m < MIN_ALTITUDE_M:  # diving onto the seabed or something else
            self.pitch_cmd = max(self.pitch_cmd, 0.0)
        self.ctx.drive(Control(self.heading_cmd, self.pitch_cmd, speed), cfg.approach_step_s)
        return Status.RUNNING

    def _arrive(self) -> Status:
        """Stop, range the target with the laser (or assume DEFAULT_CLOSE_M) and record its position. The
        pitch is held, so a wreck below stays in the camera's view for capture."""
        self.ctx.drive(Control(self.ctx.heading(), self.pitch_cmd, 0.0), 2 * self.ctx.config.dr_step_s)
        laser, attitude = self.ctx.world.laser(), self.ctx.world.imu().attitude
        range_m = (laser.range_m if laser.hit else DEFAULT_CLOSE_M) + NOSE_M
        pos = self.ctx.estimator.mark_target(self.label, range_m, attitude[2], attitude[1])
        self.result = ApproachResult(self.label, pos, range_m)
        return Status.SUCCESS
