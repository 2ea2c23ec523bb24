"""navigate(auv, area): the DQN camera policy (or the scripted laser fallback) toward an area.

The area is a named place of the belief map (``region_12_7``: the context holds its dead-reckoned
position) or, for hand-written problems, a direction relative to the heading when the action
starts: front 0, left +90, right -90, back 180 degrees. The vehicle first turns to that direction,
then applies the policy's control inputs through training's own mapping (``sim.envs.action_control``:
turns of 30 degrees, "up" at 35 degrees, 2 s at 1.5 m/s), with the depth hold below as the pitch of
the other actions.
The policy was trained on courses whose goal lies straight ahead of the start, and it sees only
images: in an open mission world nothing in the picture says which way the area is, so the
executor keeps its turns within 60 degrees of the area's direction and brings it back on course
when the way ahead is clear (measured: without this it wandered off on 6 of 8 open-water runs), by
line-of-sight guidance onto the leg's line, so swerves leave no lasting sideways offset.
The policy only ever climbs ("up"), so each leg would end shallower than it began and a mission would
drift to the surface, where nothing on the seabed is in view: like an AUV's depth autopilot, the
executor pitches back down while the laser is clear and the DVL altitude allows (measured on Mission
1: without it the vehicle surfaced within 15 legs), to the cruise depth (the launch depth) or, with
``survey_altitude_m`` set, that far above the seabed as survey AUVs fly, never shallower than the
cruise depth nor more than ``survey_max_dive_m`` below it. Below the held depth - after
approach dived to what it photographed - it climbs back, so the next leg does not skim the seabed
into what stands on it.
The area counts as **reached** when dead reckoning has carried the vehicle ``navigate_distance_m``
along that direction (36 m, the length of a training course), or to a nearer place; FAILURE when the
policy's step budget is spent first. A far place takes several legs, each ending in a sense sweep:
the way there is searched too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from oceanplan.errors import InputError
from oceanplan.motion.executor import Executor, Status
from policies.scripted import FORWARD, TURN_LEFT, TURN_RIGHT, ScriptedNavigator
from sim import Control
from sim.envs import ACTION_S, TURN_RAD, action_control

AREA_OFFSETS = {"front": 0.0, "left": math.pi / 2, "right": -math.pi / 2, "back": math.pi}
FACING_RAD = math.radians(20.0)
TURN_SPEED = 1.0
MAX_OFFSET_TURNS = 2
"""The policy may swerve up to 2 turns (60 degrees) either side of the area's direction."""
CLEAR_M = 15.0
MAX_TURN_STEPS = 5
"""Enough for 180 degrees at the vehicle's 30 deg/s yaw rate, in 2 s control inputs."""
LOOKAHEAD_M = 15.0
"""Line-of-sight guidance aims this far ahead on the leg's line."""
DEPTH_GAIN = 0.08
"""Pitch (rad) per metre off the cruise depth ..."""
MAX_DIVE_RAD = math.radians(20.0)
"""... at most this steep ..."""
MIN_DIVE_ALTITUDE_M = 3.0
"""... and down only while the seabed is farther below than this."""
WALL_CLIMB_BELOW_M = 2.0
"""Holding a survey altitude this far below the cruise depth, something on the laser is the ground rising."""
MIN_LEG_M = 12.0
"""A place closer than this is still a leg this long away: a sweep from a few metres on sees new ground."""


@dataclass(frozen=True)
class NavigateResult:
    area: str
    direction: float
    """World heading of the area (rad)."""
    distance_m: float
    """Dead-reckoned distance made good along it."""
    policy_steps: int
    collisions: int


def wrap(angle: float) -> float:
    return math.remainder(angle, 2 * math.pi)


class NavigateExecutor(Executor):
    action = "navigate"

    def _begin(self) -> None:
        self.area = self.args[-1] if self.args else "front"
        self.origin = self.ctx.estimator.position
        self.leg_m = self.ctx.config.navigate_distance_m
        if self.area in self.ctx.places:
            px, py = self.ctx.places[self.area]
            dx, dy = px - self.origin[0], py - self.origin[1]
            self.direction = math.atan2(dy, dx)
            self.leg_m = max(MIN_LEG_M, min(self.leg_m, math.hypot(dx, dy)))
        elif self.area in AREA_OFFSETS:
            self.direction = wrap(self.ctx.heading() + AREA_OFFSETS[self.area])
        else:
            known = [*self.ctx.places, *AREA_OFFSETS]
            raise InputError(f"unknown area {self.area!r}; expected one of: {', '.join(known)}", where="navigate")
        self.heading_cmd = self.direction
        self.scripted = ScriptedNavigator() if self.ctx.navigate_policy is None else None
        self.facing = False
        self.policy_steps = 0
        self.collisions0 = self.ctx.world.collisions

    def course(self) -> float:
        return self.heading_cmd

    def made_good(self) -> float:
        x, y, _ = self.ctx.estimator.position
        return (x - self.origin[0]) * math.cos(self.direction) + (y - self.origin[1]) * math.sin(self.direction)

    def _action(self) -> int:
        """The policy's action, kept within MAX_OFFSET_TURNS of the area's direction (turns further
        out are masked and the best remaining Q value wins), and steered back toward it when the
        policy goes forward with nothing on the laser within CLEAR_M."""
        policy, laser = self.ctx.navigate_policy, self.ctx.world.laser()
        if policy is None:
            assert self.scripted is not None  # made in __init__ for a context without a policy
            return self.scripted.act(laser.range_m, laser.hit)
        offset = round(wrap(self.heading_cmd - self.direction) / TURN_RAD)
        w, h = policy.image_size
        q = policy.q_values(self.ctx.world.camera(w, h).rgb)[0]
        allowed = [
            a
            for a in range(4)
            if not ((a == 0 and offset >= MAX_OFFSET_TURNS) or (a == 1 and offset <= -MAX_OFFSET_TURNS))
        ]
        action = max(allowed, key=lambda a: q[a])
        wanted = self._line_of_sight()
        if action == FORWARD and offset != wanted and not (laser.hit and laser.range_m < CLEAR_M):
            return TURN_RIGHT if offset > wanted else TURN_LEFT
        return action

    def cross_track(self) -> float:
        """Dead-reckoned distance (m) left of the leg's line: swerves move the vehicle off it."""
        x, y, _ = self.ctx.estimator.position
        return -(x - self.origin[0]) * math.sin(self.direction) + (y - self.origin[1]) * math.cos(self.direction)

    def _line_of_sight(self) -> int:
        """Line-of-sight guidance back onto the leg's line, in the policy's 30-degree turns: aim at the
        point LOOKAHEAD_M ahead on the line (0 when on it)."""
        angle = math.atan2(-self.cross_track(), LOOKAHEAD_M)
        return max(-MAX_OFFSET_TURNS, min(MAX_OFFSET_TURNS, round(angle / TURN_RAD)))

    def target_z(self) -> float | None:
        """The depth to hold: ``survey_altitude_m`` above the seabed the DVL measures, never shallower than
        the cruise depth nor more than ``survey_max_dive_m`` below it (the cruise depth itself with no
        survey altitude)."""
        cruise, cfg = self.ctx.cruise_z, self.ctx.config
        if cruise is None or cfg.survey_altitude_m <= 0:
            return cruise
        seabed_z = self.ctx.estimator.z - self.ctx.world.dvl().altitude_m
        return max(min(cruise, seabed_z + cfg.survey_altitude_m), cruise - cfg.survey_max_dive_m)

    def _depth_hold(self) -> float:
        """Pitch towards the held depth: up when below it, down when above it and the way ahead and
        below is clear, else level. Well below the cruise depth at a survey altitude, it also climbs
        while the laser sees something ahead: the DVL reads the ground below only, and a canyon's wall
        comes up faster than that reading does."""
        world, target, cruise = self.ctx.world, self.target_z(), self.ctx.cruise_z
        above = 0.0 if target is None else self.ctx.estimator.z - target
        deep = (
            self.ctx.config.survey_altitude_m > 0
            and cruise is not None
            and self.ctx.estimator.z < cruise - WALL_CLIMB_BELOW_M
        )
        if deep and self._blocked():
            return MAX_DIVE_RAD
        if above < -0.5:
            return min(MAX_DIVE_RAD, -DEPTH_GAIN * above)
        if above < 0.5 or (not deep and self._blocked()) or world.dvl().altitude_m < MIN_DIVE_ALTITUDE_M:
            return 0.0  # (deep, the laser was read above: clear)
        return -min(MAX_DIVE_RAD, DEPTH_GAIN * above)

    def _blocked(self) -> bool:
        """Something on the forward laser within CLEAR_M."""
        laser = self.ctx.world.laser()
        return laser.hit and laser.range_m < CLEAR_M

    def _tick(self) -> Status:
        cfg = self.ctx.config
        if not self.facing:
            self.facing = abs(wrap(self.ctx.heading() - self.direction)) < FACING_RAD
            if not self.facing:
                self.ctx.drive(Control(self.direction, 0.0, TURN_SPEED), ACTION_S)
                return Status.FAILURE if self.steps > MAX_TURN_STEPS else Status.RUNNING
        control, self.heading_cmd = action_control(self._action(), self.heading_cmd, self._depth_hold)
        self.ctx.drive(control, ACTION_S)
        self.policy_steps += 1
        self.result = NavigateResult(
            self.area, self.direction, self.made_good(), self.policy_steps, self.ctx.world.collisions - self.collisions0
        )
        if self.result.distance_m >= self.leg_m:
            return Status.SUCCESS
        return Status.FAILURE if self.policy_steps >= cfg.navigate_max_steps else Status.RUNNING
