import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from sim.vehicle import Control, VehicleParams, VehicleState, substep, wrap_angle

PRM = VehicleParams()
STILL = (0.0, 0.0, 0.0)


def _run(state, control, seconds, water=STILL, prm=PRM, **kw):
    for _ in range(round(seconds / 0.1)):
        state = substep(state, control, 0.1, prm, water, **kw)
    return state


def test_heading_and_pitch_are_rate_limited():
    s = _run(VehicleState(0, 0, -20), Control(math.pi / 2, 0.3, 1.5), 1.0)
    assert s.yaw == pytest.approx(PRM.max_yaw_rate * 1.0)
    assert s.pitch == pytest.approx(0.3)  # reached within 1 s at 30 deg/s
    s = _run(s, Control(math.pi / 2, 2.0, 1.5), 5.0)
    assert s.pitch == pytest.approx(PRM.max_pitch)


def test_surge_speed_follows_thrust_with_a_lag_and_a_fault_cuts_it():
    s = _run(VehicleState(0, 0, -20), Control(0.0, 0.0, 1.5), 1.0)
    assert s.speed == pytest.approx(1.5 * (1 - math.exp(-1.0)), rel=1e-6)
    s = _run(s, Control(0.0, 0.0, 1.5), 10.0)
    assert s.speed == pytest.approx(1.5, abs=1e-3)
    s = _run(s, Control(0.0, 0.0, 1.5), 10.0, thrust=0.2)
    assert s.speed == pytest.approx(0.3, abs=1e-3)
    assert _run(s, Control(0.0, 0.0, 9.0), 20.0).speed == pytest.approx(PRM.max_speed, abs=1e-3)


def test_current_carries_the_vehicle_and_buoyancy_lifts_it():
    s = _run(VehicleState(0, 0, -20), Control(0.0, 0.0, 0.0), 10.0, water=(0.2, -0.1, 0.0))
    assert (s.x, s.y) == (pytest.approx(2.0), pytest.approx(-1.0))
    assert s.z == pytest.approx(-20 + 10 * PRM.buoyancy_rise_mps)


def test_envelope_keeps_the_vehicle_below_min_depth_but_surfacing_ignores_it():
    prm = VehicleParams(min_depth_m=5.0)
    s = _run(VehicleState(0, 0, -6), Control(0.0, 0.6, 1.5), 10.0, prm=prm)
    assert s.z == pytest.approx(-5.0)
    s = _run(s, Control(0.0, 0.0, 0.0), 20.0, prm=prm, vertical_rate=0.5)
    assert s.z == 0.0
    s = _run(s, Control(0.0, -0.5, 1.5), 2.0, prm=prm)  # from above the envelope it may still descend
    assert s.z < -0.5


@given(st.floats(-10, 10), st.floats(-10, 10))
def test_wrap_angle_is_in_range_and_equivalent(a, b):
    w = wrap_angle(a - b)
    assert -math.pi <= w < math.pi
    assert math.isclose(math.cos(w), math.cos(a - b), abs_tol=1e-9)


@given(st.floats(-math.pi, math.pi), st.floats(-0.78, 0.78), st.floats(0, 2.0))  # |pitch| < max_pitch
def test_velocity_matches_attitude_and_speed(heading, pitch, speed):
    s = VehicleState(0, 0, -50, pitch=pitch, yaw=heading, speed=speed)
    n = substep(s, Control(heading, pitch, speed), 0.1, VehicleParams(buoyancy_rise_mps=0.0), STILL)
    assert math.hypot(n.vx, n.vy, n.vz) == pytest.approx(speed, abs=1e-9)
    if speed > 0.1:
        assert math.atan2(n.vz, math.hypot(n.vx, n.vy)) == pytest.approx(pitch, abs=1e-6)
