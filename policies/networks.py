"""The navigate Q-network: the paper's convolutions -> flatten -> feed-forward -> four Q values.

Sized for training on two CPU cores: half the Nature-DQN width (16/32/32 channels) with a 256-unit
fully connected layer trains at ~10 ms per batch-64 update, a fifth of the full-width cost.
Plain torch, so a mission runs without the training library: the stable-baselines3 features
extractor that training needs (``policies.train_navigate.NavigateCNN``) takes its layers from
:class:`NavigateFeatures`, so SB3's ``policy.q_net`` and :class:`QNetwork` have the same parameter
names and a saved ``state_dict`` loads into either.
"""

from __future__ import annotations

import torch
from torch import nn

DEFAULT_CHANNELS = (16, 32, 32)
DEFAULT_FEATURES = 256


class NavigateFeatures(nn.Module):
    """Conv 8x8/4, 4x4/2, 3x3/1 (ReLU) -> flatten -> FC ``features_dim`` (ReLU), on CHW images in [0, 1]."""

    def __init__(
        self,
        image_shape: tuple[int, int, int],
        channels: tuple[int, int, int] = DEFAULT_CHANNELS,
        features_dim: int = DEFAULT_FEATURES,
    ):
        super().__init__()
        c0, c1, c2 = channels
        self.cnn = nn.Sequential(
            nn.Conv2d(image_shape[0], c0, 8, stride=4),
            nn.ReLU(),
            nn.Conv2d(c0, c1, 4, stride=2),
            nn.ReLU(),
            nn.Conv2d(c1, c2, 3, stride=1),
            nn.ReLU(),
            nn.Flatten(),
        )
        with torch.no_grad():
            flat = self.cnn(torch.zeros(1, *image_shape)).shape[1]
        self.linear = nn.Sequential(nn.Linear(flat, features_dim), nn.ReLU())

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        return self.linear(self.cnn(observations))


class QNetwork(nn.Module):
    """CNN features -> linear Q head; ``forward`` takes uint8 NHWC images as the env returns them."""

    def __init__(
        self,
        image_size: tuple[int, int],
        channels: tuple[int, int, int] = DEFAULT_CHANNELS,
        features_dim: int = DEFAULT_FEATURES,
        n_actions: int = 4,
    ):
        super().__init__()
        w, h = image_size
        self.features_extractor = NavigateFeatures((3, h, w), channels, features_dim)
        self.q_net = nn.Sequential(nn.Linear(features_dim, n_actions))

    def forward(self, images: torch.Tensor) -> torch.Tensor:
        x = images.permute(0, 3, 1, 2).float() / 255.0
        return self.q_net(self.features_extractor(x))
