"""The training script: smoke run end to end, presets, seed ranges, the network's parameter names."""

from __future__ import annotations

import csv
import dataclasses
import json
import math

import pytest
import torch

from policies import load_navigate_policy
from policies.networks import QNetwork

pytest.importorskip("stable_baselines3")

from policies.train_navigate import TEST_SEEDS, VALIDATION_SEEDS, build_model, config_from_args, make_env, train


def test_smoke_training_runs_and_the_huber_loss_is_finite(tmp_path):
    cfg, options = config_from_args(["--smoke", "--out", str(tmp_path), "--name", "smoke"])
    assert not options.ship
    summary = train(cfg)
    run = tmp_path / "smoke"
    rows = list(csv.DictReader((run / "episodes.csv").open()))
    assert len(rows) == cfg.episodes == summary["episodes"]
    losses = [float(r["huber_loss"]) for r in rows if r["huber_loss"]]
    assert losses and all(math.isfinite(v) for v in losses)
    assert all(math.isfinite(float(r["reward"])) for r in rows)
    assert list(csv.DictReader((run / "validation.csv").open()))
    assert (run / "curves.png").stat().st_size > 10_000
    assert summary["demo_transitions"] > 0 and summary["updates"] > 0
    meta = json.loads((run / "policy.json").read_text())
    assert meta["config"] == json.loads(json.dumps(dataclasses.asdict(cfg)))
    assert meta["heldout"]["episodes"] == cfg.test_episodes
    policy = load_navigate_policy(run / "policy.pt")
    assert policy.predict(make_env(cfg).observation_space.sample()) in range(4)


def test_paper_preset_is_the_papers_table():
    cfg, _ = config_from_args(["--preset", "paper"])
    assert (
        cfg.gamma,
        cfg.buffer_size,
        cfg.batch_size,
        cfg.learning_rate,
        cfg.learning_starts,
        cfg.target_update,
        cfg.episodes,
        cfg.eps_final,
    ) == (0.95, 60_000, 64, 0.005, 2000, 500, 5000, 0.05)
    assert cfg.reward == "paper" and cfg.demo_episodes == 0


def test_cli_flags_override_the_preset():
    cfg, options = config_from_args(
        ["--preset", "paper", "--learning-rate", "0.001", "--explore-probs", "1", "1", "2", "1", "--ship"]
    )
    assert cfg.learning_rate == 0.001 and cfg.explore_probs == (1.0, 1.0, 2.0, 1.0) and options.ship


def test_validation_seeds_are_neither_training_nor_test_seeds():
    assert not set(VALIDATION_SEEDS) & set(TEST_SEEDS)
    assert max(VALIDATION_SEEDS) < 1_000_000  # reset() draws training courses from 1,000,000 up


def test_standalone_network_loads_the_sb3_q_net_exactly(tmp_path):
    cfg, _ = config_from_args(["--smoke", "--out", str(tmp_path)])
    env = make_env(cfg)
    from stable_baselines3.common.vec_env import DummyVecEnv

    model = build_model(cfg, DummyVecEnv([lambda: env]))
    net = QNetwork((cfg.image_size, cfg.image_size), cfg.channels, cfg.features_dim)
    net.load_state_dict(model.q_net.state_dict())  # strict: same names and shapes
    obs = env.reset(seed=0)[0]
    with torch.no_grad():
        ours = net(torch.as_tensor(obs[None]))
        sb3 = model.q_net(model.policy.obs_to_tensor(obs)[0])
    assert torch.allclose(ours, sb3, atol=1e-6)
