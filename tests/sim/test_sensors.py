import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sim.sensors import NO_NOISE, NoiseSpec, depth_reading, noisy, to_body

angle = st.floats(-math.pi, math.pi)


@given(angle, angle, angle, st.tuples(st.floats(-5, 5), st.floats(-5, 5), st.floats(-5, 5)))
def test_to_body_is_a_rotation(roll, pitch, yaw, v):
    b = to_body(v, roll, pitch, yaw)
    assert math.hypot(*b) == pytest.approx(math.hypot(*v), abs=1e-9)


def test_to_body_conventions():
    up = (0.0, 0.0, 1.0)
    # nose up: the world's up has a forward component
    assert to_body(up, 0.0, 0.3, 0.0)[0] == pytest.approx(math.sin(0.3))
    # right side down (roll +): the world's up has a leftward (+y) component
    assert to_body(up, 0.3, 0.0, 0.0)[1] == pytest.approx(math.sin(0.3))
    # heading north: a northward velocity is forward
    assert to_body((0.0, 1.0, 0.0), 0.0, 0.0, math.pi / 2) == pytest.approx((1.0, 0.0, 0.0))
    # heading east: a northward velocity is to the left
    assert to_body((0.0, 1.0, 0.0), 0.0, 0.0, 0.0) == pytest.approx((0.0, 1.0, 0.0))


def test_depth_reading_gives_hydrostatic_pressure():
    r = depth_reading(-10.0, np.random.default_rng(0), NO_NOISE)
    assert r.depth_m == 10.0 and r.pressure_kpa == pytest.approx(101.325 + 1025 * 9.81 * 10 / 1000)
    assert depth_reading(0.5, np.random.default_rng(0), NO_NOISE).depth_m == 0.0


def test_noise_is_seeded_and_sized():
    a = noisy((1.0, 2.0), 0.1, np.random.default_rng(3))
    assert a == noisy((1.0, 2.0), 0.1, np.random.default_rng(3)) and a != (1.0, 2.0)
    assert noisy((1.0, 2.0), 0.0, np.random.default_rng(3)) == (1.0, 2.0)
    assert NoiseSpec().gps > NoiseSpec().dvl > 0
