import pytest

from sim import OceanWorld


@pytest.fixture
def tiny():
    world = OceanWorld("tiny")
    yield world
    world.close()
