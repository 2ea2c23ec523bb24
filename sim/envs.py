"""Gymnasium environments. ``OceanNavigate-v0`` is the paper's navigate training task.

Actions (Discrete(4), the paper's control inputs): 0 turn left, 1 turn right, 2 move forward,
3 move up. Each is held for 2 s at 1.5 m/s: a turn changes the heading command by 30 degrees (the
vehicle arcs, it cannot turn on the spot), "up" pitches the nose up 35 degrees, forward levels out.
Observation: the current camera image, uint8 (H, W, 3). The course (:mod:`sim.course`) is drawn
from the reset seed: ``reset(seed=k)`` always gives course ``k``; ``reset()`` without a seed draws a
course seed >= 1,000,000 from the env's RNG, so training never meets small held-out seeds.

Episode: **success** = crossing the goal plane 36 m ahead (the vehicle got "safely through the
area"; with ``on_collision="terminate"`` any collision ends the episode first). ``terminated`` on
success (or collision when terminating); ``truncated`` after ``max_steps`` control inputs (30, the
paper's limit, counted inside the env — the registration adds no TimeLimit wrapper).

Rewards (``reward=``):

* ``"paper"`` — -0.1 per step, -0.1 more on a step with a collision, +10 on success.
* ``"progress"`` — +0.1 per metre gained toward the goal plane (negative when losing ground), -0.1 on a
  collision, +10 on success, -2 on failure (a terminating collision or the step limit).

Collisions (``on_collision=``): ``"push_back"`` puts the vehicle back where the action began
(stopped, keeping its new heading) and the episode goes on; ``"terminate"`` ends it.

``info`` always has: position (x, y, z), heading, region, layout, course_seed, collided, collisions,
progress (0 at the start, 1 at the goal plane), success, steps.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np

from sim.course import Course, make_course
from sim.scenario import Scenario, Start
from sim.vehicle import Control, VehicleParams, VehicleState
from sim.world import OceanWorld

TURN_RAD = math.radians(30.0)
UP_PITCH_RAD = math.radians(35.0)
ACTION_S = 2.0
SPEED = 1.5
ACTIONS = ("turn_left", "turn_right", "forward", "up")


def action_control(
    action: int, heading_cmd: float, level_pitch: Callable[[], float] | None = None
) -> tuple[Control, float]:
    """The control an action applies from the heading command ``heading_cmd``, and the new command: the
    one mapping that training and a mission's navigate executor share, so the policy meets in a mission
    the controls it learnt on. Actions other than "up" hold ``level_pitch()`` (None: level, as in
    training); it is called only for them, since a depth hold reads noisy sensors."""
    if action == 0:
        heading_cmd += TURN_RAD
    elif action == 1:
        heading_cmd -= TURN_RAD
    if action == 3:
        pitch = UP_PITCH_RAD
    elif level_pitch is not None:
        pitch = level_pitch()
    else:
        pitch = 0.0
    return Control(heading_cmd, pitch, SPEED), heading_cmd


def course_scenario(course: Course, image_size: tuple[int, int], visibility_m: float = 30.0) -> Scenario:
    """The world of one navigate course: just the seabed, no objects, no current, no faults."""
    x, y, z = course.start
    return Scenario(
        name=f"navigate-{course.seed}",
        seed=course.seed,
        size_m=course.terrain.bounds[2],
        start=Start(x, y, -z, 0.0),
        description=f"navigate course ({course.layout})",
        vehicle=VehicleParams(min_depth_m=-course.ceiling_z),
        visibility_m=visibility_m,
        camera_size=image_size,
        camera_fov_deg=90.0,
        tile_m=course.terrain.bounds[2],
        tile_samples=course.terrain.heights.shape[0],
        terrain=course.terrain,
    )


class OceanNavigateEnv(gym.Env):
    """See the module docstring for the task, actions, rewards and info."""

    # declared as gym.Env declares it; a class attribute still, since gym.make reads it before building one
    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 4}  # noqa: RUF012

    def __init__(
        self,
        image_size: int | tuple[int, int] = 64,
        reward: str = "paper",
        on_collision: str = "push_back",
        max_steps: int = 30,
        render_mode: str | None = None,
    ):
        if reward not in ("paper", "progress"):
            raise ValueError(f"reward must be 'paper' or 'progress', got {reward!r}")
        if on_collision not in ("push_back", "terminate"):
            raise ValueError(f"on_collision must be 'push_back' or 'terminate', got {on_collision!r}")
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        w, h = (image_size, image_size) if isinstance(image_size, int) else image_size
        self.image_size = (w, h)
        self.reward_mode, self.on_collision, self.max_steps = reward, on_collision, int(max_steps)
        self.render_mode = render_mode
        self.observation_space = gym.spaces.Box(0, 255, (h, w, 3), np.uint8)
        self.action_space = gym.spaces.Discrete(4)
        self.course = make_course(0)
        self.world = OceanWorld(course_scenario(self.course, self.image_size), seed=0)
        self._heading = 0.0
        self._steps = 0
        self._collisions = 0

    @property
    def heading_command(self) -> float:
        """The heading the turns have commanded so far (rad; 0 = the course's +x)."""
        return self._heading

    @property
    def steps(self) -> int:
        """Control inputs applied in this episode."""
        return self._steps

    # the transition shared by step() and the oracle's lookahead
    def control_for(self, action: int, heading_cmd: float) -> tuple[Control, float]:
        """The control an action applies from the current heading command, and the new command."""
        return action_control(action, heading_cmd)

    def push_back(self, before: VehicleState, after: VehicleState) -> VehicleState:
        """The state after a collision in push_back mode: where the action began, stopped."""
        return VehicleState(before.x, before.y, before.z, 0.0, after.pitch, after.yaw)

    def transition(self, state: VehicleState, heading_cmd: float, action: int) -> tuple[VehicleState, float, bool]:
        """Model of one step without side effects (exact here: the course is static)."""
        control, heading_cmd = self.control_for(int(action), heading_cmd)
        after, collided = self.world.predict(control, ACTION_S, state)
        if collided and self.on_collision == "push_back":
            after = self.push_back(state, after)
        return after, heading_cmd, collided

    def _info(self, collided: bool, success: bool) -> dict:
        s, c = self.world.state, self.course
        return {
            "position": np.array([s.x, s.y, s.z]),
            "heading": float(s.yaw),
            "region": c.kind,
            "layout": c.layout,
            "course_seed": c.seed,
            "collided": bool(collided),
            "collisions": self._collisions,
            "progress": float((s.x - c.start[0]) / (c.goal_x - c.start[0])),
            "success": bool(success),
            "steps": self._steps,
        }

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        course_seed = int(seed) if seed is not None else int(self.np_random.integers(1_000_000, 2**31 - 1))
        self.course = make_course(course_seed)
        self.world.reset(seed=course_seed, scenario=course_scenario(self.course, self.image_size))
        self._heading, self._steps, self._collisions = 0.0, 0, 0
        return self.world.camera().rgb, self._info(False, False)

    def step(self, action):
        if not self.action_space.contains(action):
            raise ValueError(f"action must be in 0..3 ({', '.join(ACTIONS)}), got {action!r}")
        before = self.world.state
        control, self._heading = self.control_for(int(action), self._heading)
        collided = self.world.step(control, ACTION_S).collided
        if collided:
            self._collisions += 1
            if self.on_collision == "push_back":
                s = self.push_back(before, self.world.state)
                self.world.set_pose(s.x, s.y, s.z, s.yaw, s.pitch)
        self._steps += 1
        after = self.world.state
        success = after.x >= self.course.goal_x and not collided
        terminated = success or (collided and self.on_collision == "terminate")
        truncated = not terminated and self._steps >= self.max_steps
        reward = -0.1 * collided + 10.0 * success
        if self.reward_mode == "paper":
            reward += -0.1
        else:
            reward += 0.1 * (after.x - before.x) - 2.0 * ((terminated and not success) or truncated)
        return self.world.camera().rgb, float(reward), terminated, truncated, self._info(collided, success)

    def render(self):
        if self.render_mode == "rgb_array":
            return self.world.camera(256, 256).rgb
        return None

    def close(self):
        self.world.close()


def register_envs() -> None:
    """Register the ids (idempotent): ``OceanNavigate-v0`` with the paper's reward and push-back."""
    if "OceanNavigate-v0" not in gym.registry:
        gym.register(
            "OceanNavigate-v0",
            entry_point="sim.envs:OceanNavigateEnv",
            kwargs={"reward": "paper", "on_collision": "push_back"},
        )
