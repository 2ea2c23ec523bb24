"""The tiny world and an execution context on it (ground-truth detector, scripted navigator)."""

from __future__ import annotations

import pytest

from oceanplan.config import MotionConfig
from oceanplan.motion import make_context
from sim import OceanWorld
from tests.motion.detectors import GroundTruthDetector


@pytest.fixture
def tiny():
    world = OceanWorld("tiny")
    yield world
    world.close()


@pytest.fixture
def context(tiny, tmp_path):
    """The tiny world with the ground-truth detector and the scripted navigator (fast, no weights)."""
    return make_context(tiny, GroundTruthDetector(tiny), tmp_path, MotionConfig(policy="scripted"))
