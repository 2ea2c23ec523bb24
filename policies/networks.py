"""The navigate Q-network: the paper's convolutions -> flatten -> feed-forward -> four Q values.

Sized for training on two CPU cores: half the Nature-DQN width (16/32/32 channels) with a 256-unit
fully connected layer trains at ~10 ms per batch-64 update, a fifth of the full-width cost.
:class:`NavigateCNN` is the stable-baselines3 features extractor used in training;
:class:`QNetwork` is the same network standing alone (identical parameter names to SB3's
``policy.q_net``), so shipped weights load without SB3's pickles.
"""

from __future__ import annotations

import gymnasium as gym
import torch
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from torch import nn

DEFAULT_CHANNELS = (16, 32, 32)
DEFAULT_FEATURES = 256


class NavigateCNN(BaseFeaturesExtractor):
    """Conv 8x8/4, 4x4/2, 3x3/1 (ReLU) -> flatten -> FC ``features_dim`` (ReLU), on CHW images in [0, 1]."""

    def __init__(self, observation_space: gym.spaces.Box, channels: tuple[int, int, int] = DEFAULT_CHANNELS,
                 features_dim: int = DEFAULT_FEATURES):
        super().__init__(observation_space, features_dim)
        c0, c1, c2 = channels
        self.cnn = nn.Sequential(
            nn.Conv2d(observation_space.shape[0], c0, 8, stride=4), nn.ReLU(),
            nn.Conv2d(c0, c1, 4, stride=2), nn.ReLU(),
            nn.Conv2d(c1, c2, 3, stride=1), nn.ReLU(),
            nn.Flatten(),
        )
        with torch.no_grad():
            flat = self.cnn(torch.zeros(1, *observation_space.shape)).shape[1]
        self.linear = nn.Sequential(nn.Linear(flat, features_dim), nn.ReLU())

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        return self.linear(self.cnn(observations))


class QNetwork(nn.Module):
    """CNN features -> linear Q head; ``forward`` takes uint8 NHWC images as the env returns them."""

    def __init__(self, image_size: tuple[int, int], channels: tuple[int, int, int] = DEFAULT_CHANNELS,
                 features_dim: int = DEFAULT_FEATURES, n_actions: int = 4):
        super().__init__()
        w, h = image_size
        space = gym.spaces.Box(0, 255, (3, h, w), dtype="uint8")
        self.features_extractor = NavigateCNN(space, tuple(channels), features_dim)
        self.q_net = nn.Sequential(nn.Linear(features_dim, n_actions))

    def forward(self, images: torch.Tensor) -> torch.Tensor:
        x = images.permute(0, 3, 1, 2).float() / 255.0
        return self.q_net(self.features_extractor(x))
