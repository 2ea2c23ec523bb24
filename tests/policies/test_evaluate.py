"""The shipped policy and the evaluation table."""

from __future__ import annotations

import json

import numpy as np
import pytest

from policies import PolicyError, load_navigate_policy
from policies.evaluate import (
    dqn_actor,
    main,
    make_env,
    open_loop_actor,
    parse_seeds,
    random_actor,
    run_episodes,
)
from policies.navigate import SHIPPED

HELD_OUT_5 = range(5000, 5005)


@pytest.fixture(scope="module")
def env():
    e = make_env()
    yield e
    e.close()


def test_shipped_policy_beats_random_on_5_held_out_seeds(env):
    policy = load_navigate_policy()
    dqn = run_episodes(env, dqn_actor(policy), HELD_OUT_5)
    rand = run_episodes(env, random_actor(), HELD_OUT_5)
    assert dqn.success_rate >= 0.8
    assert dqn.success_rate - rand.success_rate >= 0.6
    assert dqn.mean_steps < rand.mean_steps


def test_shipped_json_records_training_and_both_evaluations():
    meta = json.loads(SHIPPED.with_suffix(".json").read_text())
    assert meta["train_wall_s"] <= 30 * 60
    assert meta["selected"]["success_rate"] >= 0.9  # on the validation seeds it was selected on
    assert meta["heldout"]["seeds"] == "5000-5049" and meta["heldout"]["episodes"] == 50
    assert meta["timesteps"] > 0 and meta["config"]["seed"] is not None
    assert SHIPPED.stat().st_size < 5_000_000


def test_policy_predicts_single_images_and_batches(env):
    policy = load_navigate_policy()
    obs = env.reset(seed=5000)[0]
    assert policy.predict(obs) in range(4)
    assert policy.predict(np.stack([obs, obs])).shape == (2,)


def test_missing_policy_names_the_file(tmp_path):
    with pytest.raises(PolicyError, match=r"nothing\.pt"):
        load_navigate_policy(tmp_path / "nothing.pt")
    assert main(["--policy", str(tmp_path / "nothing.pt")]) == 2


def test_json_table_has_every_policy(capsys):
    assert main(["--seeds", "5000-5001", "--json"]) == 0
    results = json.loads(capsys.readouterr().out)
    assert set(results) == {"dqn", "random", "always_forward", "open_loop_best", "scripted", "oracle"}
    for m in results.values():
        assert set(m) >= {"success_rate", "collision_rate", "mean_steps"} and m["episodes"] == 2
    assert results["oracle"]["success_rate"] == 1.0
    assert results["open_loop_best"]["k"] >= 1


def test_open_loop_climbs_then_goes_forward(env):
    env.reset(seed=5000)
    act = open_loop_actor(2)(env)
    assert [act(None) for _ in range(4)] == [3, 3, 2, 2]


def test_parse_seeds():
    assert parse_seeds("5000-5002,7") == [5000, 5001, 5002, 7]
    with pytest.raises(Exception, match="expected seeds"):
        parse_seeds("a-b")
