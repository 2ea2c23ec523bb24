"""The run-time Q-network is plain torch and computes exactly what the SB3 policy it was trained as does; its
weights load as data, never as code."""

from __future__ import annotations

import pickle
import shutil
from pathlib import Path

import numpy as np
import pytest
import torch

from policies import PolicyError, load_navigate_policy
from policies.navigate import SHIPPED

pytest.importorskip("stable_baselines3")

from stable_baselines3.common.vec_env import DummyVecEnv

from policies.train_navigate import build_model, config_from_args, make_env


def test_the_shipped_weights_give_the_sb3_policys_q_values_and_actions_bit_for_bit(tmp_path):
    policy = load_navigate_policy()
    n = policy.meta["network"]
    cfg, _ = config_from_args(
        [
            "--smoke",
            "--out",
            str(tmp_path),
            "--image-size",
            str(n["image_size"][0]),
            "--channels",
            *map(str, n["channels"]),
            "--features-dim",
            str(n["features_dim"]),
        ]
    )
    env = make_env(cfg)
    model = build_model(cfg, DummyVecEnv([lambda: env]))
    model.q_net.load_state_dict(torch.load(SHIPPED, weights_only=True))  # strict: SB3 takes the file unchanged
    model.q_net.eval()
    courses = [env.reset(seed=seed)[0] for seed in range(8)]  # development course seeds
    noise = np.random.default_rng(0).integers(0, 256, (4, *courses[0].shape), dtype=np.uint8)
    batch = np.stack([*courses, *noise, np.zeros_like(noise[0]), np.full_like(noise[0], 255)])

    with torch.no_grad():
        sb3 = model.q_net(model.policy.obs_to_tensor(batch)[0])
        chw = torch.as_tensor(batch).permute(0, 3, 1, 2).contiguous()  # one at a time, the same tensor to both
        same_input = [
            (model.q_net(x[None]), policy.net.q_net(policy.net.features_extractor(x[None].float() / 255.0)))
            for x in chw
        ]
    assert torch.equal(torch.as_tensor(policy.q_values(batch)), sb3)
    assert all(torch.equal(theirs, ours) for theirs, ours in same_input)
    assert np.array_equal(policy.predict(batch), model.predict(batch, deterministic=True)[0])
    env.close()


class Payload:
    """Unpickling this touches `marker`: what a planted weights file could run instead."""

    def __init__(self, marker: Path) -> None:
        self.marker = marker

    def __reduce__(self):
        return (Path.touch, (self.marker,))


def test_policy_weights_are_read_as_data_only(tmp_path):
    marker = tmp_path / "payload-ran"
    pickle.loads(pickle.dumps(Payload(marker)))  # the payload works
    assert marker.exists()
    marker.unlink()
    planted = tmp_path / "policy.pt"
    shutil.copy(SHIPPED.with_suffix(".json"), planted.with_suffix(".json"))
    torch.save({"q_net.0.weight": Payload(marker)}, planted)
    with pytest.raises(PolicyError, match="UnpicklingError: Weights only load failed"):
        load_navigate_policy(planted)
    assert not marker.exists()
