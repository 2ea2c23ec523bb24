"""A navigator that sees the terrain: proof that every navigate course is solvable in 30 steps.

It plans with the env's own transition model (:meth:`sim.envs.OceanNavigateEnv.transition`, which
runs the same integrator and collision check as ``step``) by weighted A* over the four actions,
from the true state — ground truth a camera policy never gets. Its success rate is the ceiling
against which learned policies are judged; ``always forward`` and ``climb k times then forward``
(:func:`blind_policy`) are the floors.
"""

from __future__ import annotations

import heapq
import itertools

import gymnasium as gym

from sim.envs import OceanNavigateEnv
from sim.vehicle import VehicleState

MAX_PROGRESS_PER_STEP_M = 3.1


def _key(state, heading_cmd: float) -> tuple:
    return (
        round(state.x / 0.4),
        round(state.y / 0.4),
        round(state.z / 0.4),
        round(heading_cmd / 0.5236),
        round(state.pitch * 8),
        round(state.speed * 4),
    )


def navigate_env(env: gym.Env) -> OceanNavigateEnv:
    """The OceanNavigateEnv inside ``env`` (``gym.make`` wraps it): the oracle reads its true state."""
    base = env.unwrapped
    if not isinstance(base, OceanNavigateEnv):
        raise TypeError(f"expected an OceanNavigateEnv, got {type(base).__name__}")
    return base


def plan(
    env: gym.Env, max_steps: int | None = None, weight: float = 1.5, max_expansions: int = 20000
) -> list[int] | None:
    """Actions from the env's current state to the goal plane (None if none found in budget)."""
    env = navigate_env(env)
    limit = env.max_steps - env.steps if max_steps is None else max_steps
    goal = env.course.goal_x
    start = (env.world.state, env.heading_command)
    tie = itertools.count()

    def h(state):
        return max(0.0, goal - state.x) / MAX_PROGRESS_PER_STEP_M

    frontier: list[tuple[float, int, int, tuple[VehicleState, float], list[int]]] = [
        (weight * h(start[0]), next(tie), 0, start, [])
    ]
    seen = {_key(*start)}
    for _ in range(max_expansions):
        if not frontier:
            return None
        _, _, g, (state, heading), actions = heapq.heappop(frontier)
        if g >= limit:
            continue
        for action in (2, 0, 1, 3):
            nxt, nh, collided = env.transition(state, heading, action)
            if collided and env.on_collision == "terminate":
                continue
            if nxt.x >= goal and not collided:
                return [*actions, action]
            key = _key(nxt, nh)
            if key in seen:
                continue
            seen.add(key)
            heapq.heappush(frontier, (g + 1 + weight * h(nxt), next(tie), g + 1, (nxt, nh), [*actions, action]))
    return None


class OracleNavigator:
    """Plans on the first call after each reset, then replays; ``act(obs)`` ignores the image."""

    def __init__(self, env: gym.Env):
        self.env = navigate_env(env)
        self._plan: list[int] = []

    def act(self, obs=None) -> int:
        if self.env.steps == 0 or not self._plan:
            self._plan = plan(self.env) or [2]
        return self._plan.pop(0)


def blind_policy(climbs: int):
    """``climb k times then forward``: a function (step index, obs ignored) -> action; k = 0 is
    "always forward"."""
    return lambda step, obs=None: 3 if step < climbs else 2
