"""The multibeam into the map: returns placed across the track, objects told from slopes, the swath searched."""

import math

import numpy as np
import pytest

from oceanplan.errors import InputError
from oceanplan.map.belief import BeliefMap
from oceanplan.map.swath import SonarSettings, observe_ping, seabed_points, standing, swath_m
from sim.multibeam import MultibeamPing

SETTINGS = SonarSettings(pd=0.9, false_rate=9e-4, standing_m=1.5)  # a likelihood ratio of 1000


def fan(seabed, x=500.0, y=500.0, z=-10.0, heading=0.0, beams=41, half_deg=65.0):
    """A noise-free ping over a seabed height function `seabed(x, y)`, by marching each beam."""
    angles = np.linspace(-math.radians(half_deg), math.radians(half_deg), beams)
    ranges = []
    for a in angles:
        for r in np.arange(0.0, 60.0, 0.02):
            across = r * math.sin(a)
            px, py = x - across * math.sin(heading), y + across * math.cos(heading)
            if z - r * math.cos(a) <= seabed(px, py):
                ranges.append(r)
                break
        else:
            ranges.append(np.nan)
    return MultibeamPing(angles, np.array(ranges))


def test_returns_land_across_the_heading():
    ping = fan(lambda x, y: -30.0, heading=0.0)  # heading east: port is north
    across, px, py, pz = seabed_points(ping.angles, ping.ranges, 0.0, 500.0, 500.0, -10.0, 0.0)
    assert np.all(np.diff(across) > 0) and np.allclose(pz, -30.0, atol=0.05)
    assert np.allclose(px, 500.0) and py[-1] > 540.0 and py[0] < 460.0  # starboard (south) to port (north)
    assert swath_m(65.0, 20.0) == pytest.approx(0.8 * 2 * 20.0 * math.tan(math.radians(65.0)))


def test_a_slope_stands_nowhere_an_object_does():
    slope = fan(lambda x, y: -25.0 + 0.3 * (y - 500.0))  # a steep wall rising to port
    across, _, _, pz = seabed_points(slope.angles, slope.ranges, 0.0, 500.0, 500.0, -10.0, 0.0)
    assert np.abs(standing(across, pz)).max() < 0.5
    box = fan(lambda x, y: -25.0 + (4.0 if abs(y - 510.0) < 3.0 else 0.0))  # 4 m tall, 6 m wide, 10 m to port
    across, _, py, pz = seabed_points(box.angles, box.ranges, 0.0, 500.0, 500.0, -10.0, 0.0)
    h = standing(across, pz)
    assert h.max() > 2.5 and np.all(np.abs(py[h > 1.5] - 510.0) < 3.5)  # the wall returns lift the fit a little


def test_a_ping_searches_its_swath_and_leaves_a_contact_to_the_camera():
    bm = BeliefMap(1000.0, pd=0.8)
    box = fan(lambda x, y: -25.0 + (4.0 if abs(y - 510.0) < 3.0 and abs(x - 500.0) < 3.0 else 0.0))
    before = bm.probability.copy()
    found = observe_ping(bm, box, 500.0, 500.0, -10.0, 0.0, 0.0, SETTINGS)
    assert len(found) == 1 and not found[0].confirmed
    assert bm.probability[bm.cell(500.0, 470.0)] < 0.2 * before[bm.cell(500.0, 470.0)]  # seen: not there
    assert bm.survival[bm.cell(500.0, 510.0)] == 1.0  # the contact's spot: not searched by the sonar
    assert len(bm.soundings) > 10 and bm.pending() == ()
    observe_ping(bm, box, 500.5, 500.0, -10.0, 0.0, 0.5, SETTINGS)  # the next ping confirms it
    (contact,) = bm.pending()
    assert abs(contact.y - 510.0) < 3.5 and contact.height_m > 2.5
    p = bm.probability
    assert p[bm.cell(contact.x, contact.y)] > 100 * p[bm.cell(500.0, 700.0)]  # a strong lead
    bm.look(contact.x - 10.0, contact.y, 0.0, 80.0, 20.0, time_s=10.0)  # a camera looks: the echo is spent
    assert bm.pending() == () and bm.inspected(contact)
    assert bm.probability[bm.cell(contact.x, contact.y)] < bm.probability[bm.cell(500.0, 700.0)]


def test_repeated_pings_of_one_pass_are_one_look():
    bm = BeliefMap(1000.0, pd=0.8)
    flat = fan(lambda x, y: -25.0)
    for k in range(6):
        observe_ping(bm, flat, 500.0 + 0.75 * k, 500.0, -10.0, 0.0, 0.5 * k, SETTINGS)
    assert bm.survival[bm.cell(501.0, 480.0)] == pytest.approx(0.1)
    observe_ping(bm, flat, 501.0, 500.0, -10.0, 0.0, 100.0, SETTINGS)  # a later pass looks again
    assert bm.survival[bm.cell(501.0, 480.0)] == pytest.approx(0.01)
    assert bm.covered[bm.cell(501.0, 480.0)] and bm.looks.sum() == 0  # covered by sonar, no camera frame


def test_bad_sonar_settings_are_refused():
    with pytest.raises(InputError, match="sonar_pd"):
        SonarSettings(pd=1.5, false_rate=9e-4, standing_m=1.5)
    with pytest.raises(InputError, match="contact_false_rate"):
        SonarSettings(pd=0.5, false_rate=0.6, standing_m=1.5)
