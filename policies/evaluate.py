"""Evaluate navigate policies on terrain seeds the DQN never trained on, in one table.

    python -m policies.evaluate --seeds 5000-5049 [--policy PATH] [--json]

Policies: the DQN (``--policy``, default the shipped one), random, always forward, the best
open-loop "climb k times then forward" (k picked on these same seeds, so a generous floor), the
scripted laser controller (:mod:`policies.scripted`) and the terrain-seeing oracle
(:class:`sim.oracle.OracleNavigator`, the ceiling). Success = crossing the goal plane within 30
control inputs; collision rate = share of episodes with at least one collision; mean steps = control
inputs per episode (a failure counts all it used).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Iterable
from dataclasses import asdict, dataclass

import gymnasium as gym
import numpy as np

import sim  # noqa: F401  (registers OceanNavigate-v0)
from policies.navigate import NavigatePolicy, PolicyError, load_navigate_policy
from policies.scripted import ScriptedNavigator
from sim.oracle import OracleNavigator, blind_policy, navigate_env

Actor = Callable[[np.ndarray], int]
ActorFactory = Callable[[gym.Env], Actor]
"""Called at the start of each episode with the env; returns the per-step ``act(obs) -> action``."""

OPEN_LOOP_KS = range(1, 8)


@dataclass(frozen=True)
class Metrics:
    success_rate: float
    collision_rate: float
    mean_steps: float
    episodes: int


def make_env() -> gym.Env:
    return gym.make("OceanNavigate-v0")


def run_episodes(env: gym.Env, factory: ActorFactory, seeds: Iterable[int]) -> Metrics:
    """Play one episode per seed (``reset(seed=k)`` gives course k) and summarise."""
    successes, collided, steps = [], [], []
    for seed in seeds:
        obs, info = env.reset(seed=int(seed))
        act = factory(env)
        done = False
        while not done:
            obs, _, terminated, truncated, info = env.step(int(act(obs)))
            done = terminated or truncated
        successes.append(info["success"])
        collided.append(info["collisions"] > 0)
        steps.append(info["steps"])
    return Metrics(float(np.mean(successes)), float(np.mean(collided)), float(np.mean(steps)), len(steps))


def dqn_actor(policy: NavigatePolicy) -> ActorFactory:
    return lambda env: lambda obs: int(policy.predict(obs))  # one image: one action


def random_actor(seed: int = 0) -> ActorFactory:
    rng = np.random.default_rng(seed)
    return lambda env: lambda obs: int(rng.integers(4))


def open_loop_actor(climbs: int) -> ActorFactory:
    def factory(env):
        policy, step = blind_policy(climbs), iter(range(10**6))
        return lambda obs: policy(next(step))

    return factory


def scripted_actor(env: gym.Env) -> Actor:
    nav, world = ScriptedNavigator(), navigate_env(env).world

    def act(obs):
        laser = world.laser()
        return nav.act(laser.range_m, laser.hit)

    return act


def oracle_actor(env: gym.Env) -> Actor:
    return OracleNavigator(env).act


def evaluate_all(seeds: list[int], policy: NavigatePolicy | None) -> dict[str, dict]:
    """Every baseline (and the DQN when given) on ``seeds``; the open-loop entry names its best k."""
    env = make_env()
    try:
        results: dict[str, dict] = {}
        if policy is not None:
            results["dqn"] = asdict(run_episodes(env, dqn_actor(policy), seeds))
        results["random"] = asdict(run_episodes(env, random_actor(), seeds))
        results["always_forward"] = asdict(run_episodes(env, open_loop_actor(0), seeds))
        loops = {k: run_episodes(env, open_loop_actor(k), seeds) for k in OPEN_LOOP_KS}
        best = max(loops, key=lambda k: (loops[k].success_rate, -k))
        results["open_loop_best"] = {**asdict(loops[best]), "k": best}
        results["scripted"] = asdict(run_episodes(env, scripted_actor, seeds))
        results["oracle"] = asdict(run_episodes(env, oracle_actor, seeds))
        return results
    finally:
        env.close()


def parse_seeds(text: str) -> list[int]:
    """'5000-5049' or '1,2,7' or a mix: '1-3,9'."""
    seeds: list[int] = []
    for part in text.split(","):
        lo, _, hi = part.strip().partition("-")
        try:
            seeds.extend(range(int(lo), int(hi or lo) + 1))
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected seeds like 5000-5049 or 1,2,3, got {text!r}") from None
    if not seeds:
        raise argparse.ArgumentTypeError(f"no seeds in {text!r}")
    return seeds


def table(results: dict[str, dict]) -> str:
    lines = [f"{'policy':<22} {'success':>8} {'collision':>10} {'mean steps':>11}"]
    for name, m in results.items():
        label = f"{name} (k={m['k']})" if "k" in m else name
        lines.append(f"{label:<22} {m['success_rate']:>8.0%} {m['collision_rate']:>10.0%} {m['mean_steps']:>11.1f}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m policies.evaluate", description=__doc__.split("\n\n")[0])
    ap.add_argument(
        "--seeds",
        type=parse_seeds,
        default=parse_seeds("5000-5049"),
        help="held-out course seeds, e.g. 5000-5049 (default)",
    )
    ap.add_argument("--policy", help="a saved policy .pt (default: the shipped policies/navigate_dqn.pt)")
    ap.add_argument("--json", action="store_true", help="print {policy: {success_rate, ...}} as JSON")
    args = ap.parse_args(argv)
    try:
        policy = load_navigate_policy(args.policy)
    except PolicyError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    results = evaluate_all(args.seeds, policy)
    print(json.dumps(results, indent=2) if args.json else table(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
