"""Perception fixtures: the embedded backend and the tiny world, built once; a loopback chat server that
replays scripted vision-model responses."""

from __future__ import annotations

import pytest

from oceanplan.config import VLMConfig
from oceanplan.perception.embedded import EmbeddedPerception
from sim import OceanWorld
from tests.replay_server import replay_server


@pytest.fixture(scope="session")
def embedded():
    return EmbeddedPerception(VLMConfig())


@pytest.fixture(scope="session")
def tiny():
    world = OceanWorld("tiny")
    yield world
    world.close()


@pytest.fixture()
def vision_server(monkeypatch):
    monkeypatch.setenv("NO_PROXY", "127.0.0.1")
    with replay_server() as httpd:
        yield httpd
