import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import sim  # noqa: F401  (registers the ids)
from sim import Control
from sim.envs import SPEED, TURN_RAD, UP_PITCH_RAD, OceanNavigateEnv, action_control
from sim.oracle import OracleNavigator, blind_policy

INFO_KEYS = {
    "position",
    "heading",
    "region",
    "layout",
    "course_seed",
    "collided",
    "collisions",
    "progress",
    "success",
    "steps",
}


def _episode(env, seed, policy):
    obs, info = env.reset(seed=seed)
    frames, rewards, k, done = [obs], [], 0, False
    while not done:
        obs, r, term, trunc, info = env.step(policy(k, obs))
        frames.append(obs)
        rewards.append(r)
        k += 1
        done = term or trunc
    return frames, rewards, info


def test_check_env_passes():
    env = gym.make("OceanNavigate-v0")
    check_env(env.unwrapped, skip_render_check=True)
    env.close()


def test_spaces_and_info_schema():
    env = gym.make("OceanNavigate-v0")
    assert env.observation_space.shape == (64, 64, 3) and env.observation_space.dtype == np.uint8
    assert env.action_space.n == 4
    _, info = env.reset(seed=3)
    assert set(info) == INFO_KEYS and info["steps"] == 0 and info["progress"] == 0.0
    _, _, _, _, info = env.step(2)
    assert set(info) == INFO_KEYS and info["region"] in ("plain", "hill", "canyon")
    env.close()


def test_same_seed_same_episode():
    env_a, env_b = gym.make("OceanNavigate-v0"), gym.make("OceanNavigate-v0")
    actions = [2, 0, 2, 3, 1, 2, 2, 0, 2, 2]
    for env in (env_a, env_b):
        env.reset(seed=11)
    for a in actions:
        oa, ra, *_, ia = env_a.step(a)
        ob, rb, *_, ib = env_b.step(a)
        assert np.array_equal(oa, ob) and ra == rb and np.array_equal(ia["position"], ib["position"])
    o1, _ = env_a.reset(seed=12)
    o2, _ = env_b.reset(seed=13)
    assert not np.array_equal(o1, o2)


def test_truncates_after_30_control_inputs_with_the_paper_reward():
    env = gym.make("OceanNavigate-v0")
    seed = next(s for s in range(100) if env.unwrapped.reset(seed=s)[1]["layout"].startswith("hill"))
    _, rewards, info = _episode(env, seed, blind_policy(0))
    assert info["steps"] == 30 and not info["success"]
    assert info["collisions"] > 0
    assert min(rewards) == pytest.approx(-0.2) and max(rewards) == pytest.approx(-0.1)


def test_progress_reward_and_terminate_on_collision():
    env = OceanNavigateEnv(reward="progress", on_collision="terminate")
    seed = next(s for s in range(100) if env.reset(seed=s)[1]["layout"].startswith("canyon"))
    _, rewards, info = _episode(env, seed, blind_policy(0))
    assert info["collided"] and info["steps"] < 30
    assert rewards[0] > 0.1 and rewards[-1] < -2.0
    with pytest.raises(ValueError, match="reward"):
        OceanNavigateEnv(reward="dense")


def test_the_task_needs_the_camera_and_is_always_solvable():
    """Blind policies fail most seeds, an oracle that sees the terrain solves all (issue 4's bar)."""
    env = gym.make("OceanNavigate-v0")
    seeds = range(9000, 9020)
    oracle = OracleNavigator(env)
    assert all(_episode(env, s, lambda k, o: oracle.act(o))[2]["success"] for s in seeds)
    rates = []
    for climbs in range(5):
        rates.append(np.mean([_episode(env, s, blind_policy(climbs))[2]["success"] for s in seeds]))
    assert rates[0] <= 0.3 and max(rates) <= 0.5


def test_reset_without_seed_draws_training_courses_away_from_small_seeds():
    env = gym.make("OceanNavigate-v0")
    env.reset(seed=0)
    seeds = {env.reset()[1]["course_seed"] for _ in range(5)}
    assert len(seeds) == 5 and min(seeds) >= 1_000_000


def test_action_control_maps_actions_and_reads_the_level_pitch_only_for_actions_that_hold_it():
    """The env and the mission's navigate share this mapping; the mission's depth hold reads noisy
    sensors, so "up" must not call it."""
    calls = []

    def depth_hold():
        calls.append(1)
        return -0.2

    assert action_control(0, 1.0) == (Control(1.0 + TURN_RAD, 0.0, SPEED), 1.0 + TURN_RAD)
    assert action_control(1, 1.0, depth_hold) == (Control(1.0 - TURN_RAD, -0.2, SPEED), 1.0 - TURN_RAD)
    assert action_control(2, 1.0, depth_hold) == (Control(1.0, -0.2, SPEED), 1.0)
    assert len(calls) == 2
    assert action_control(3, 1.0, depth_hold) == (Control(1.0, UP_PITCH_RAD, SPEED), 1.0)
    assert len(calls) == 2
    env = OceanNavigateEnv()
    assert [env.control_for(a, 0.3) for a in range(4)] == [action_control(a, 0.3) for a in range(4)]
    env.close()
