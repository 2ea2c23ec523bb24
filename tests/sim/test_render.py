import math

import numpy as np
import pytest

from sim import OceanWorld
from sim.envs import OceanNavigateEnv


def _look_at(world, name, distance):
    obj = next(o for o in world.objects if o.spec.name == name)
    bearing = math.atan2(obj.y - 100.0, obj.x - 100.0)
    x, y = obj.x - distance * math.cos(bearing), obj.y - distance * math.sin(bearing)
    z = obj.z if name == "glider" else world.heights.height_at(x, y) + 3.0
    world.set_pose(x, y, z, bearing, pitch=0.0 if name == "glider" else -0.2)
    return world.camera(64, 64, with_depth=True)


def _near(photo, metres=12.0):
    return photo.rgb[photo.depth < metres].astype(float)


@pytest.fixture(scope="module")
def tiny_world():
    world = OceanWorld("tiny")
    yield world
    world.close()


def test_the_three_objects_look_different_up_close(tiny_world):
    glider = _near(_look_at(tiny_world, "glider", 4.0))
    reef = _near(_look_at(tiny_world, "reef", 6.0), 9.0)
    wreck = _near(_look_at(tiny_world, "warship", 10.0), 14.0)
    # yellow: red and green well above blue; coral: red/blue above green; wreck: grey-blue, no warm hues
    yellow = (glider[:, 0] > 1.3 * glider[:, 2]) & (glider[:, 1] > 1.3 * glider[:, 2])
    warm_or_purple = reef[:, 0] > 1.1 * reef[:, 1]
    assert yellow.sum() >= 15
    assert warm_or_purple.sum() >= 30
    assert (wreck[:, 0] > 1.1 * wreck[:, 1]).mean() < 0.1 and (wreck[:, 0] > 1.3 * wreck[:, 2]).mean() < 0.1


def test_depth_image_agrees_with_the_laser(tiny_world):
    photo = _look_at(tiny_world, "glider", 5.0)
    laser = tiny_world.laser()
    assert laser.hit and 2.5 < laser.range_m < 4.5  # the glider, seen from 5 m (centre to centre)
    assert abs(float(photo.depth[31:33, 31:33].min()) - laser.range_m) < 0.15


def test_objects_fade_into_the_water_with_distance(tiny_world):
    def contrast(d):
        rgb = _look_at(tiny_world, "glider", d).rgb[20:40].astype(float)
        return float(np.abs(rgb - np.median(rgb, axis=(0, 1))).max())

    assert contrast(3.0) > 2 * contrast(15.0)


def test_bright_shallow_plain_and_dark_deep_hill():
    env = OceanNavigateEnv()
    means = {}
    for seed in range(40):
        obs, info = env.reset(seed=seed)
        means.setdefault(info["layout"], []).append(obs[40:].mean())  # the seabed half of the image
    assert np.mean(means["open"]) > 1.5 * np.mean(means["hill_left"] + means["hill_right"])
    assert np.mean(means["open"]) > 1.5 * np.mean(means["canyon_left"] + means["canyon_right"])
    env.close()


def test_water_colour_is_blue_green_and_darker_deeper(tiny_world):
    tiny_world.set_pose(100.0, 100.0, -2.0, 0.0, pitch=0.3)
    shallow = tiny_world.camera(32, 32).rgb[:8].reshape(-1, 3).mean(axis=0)
    tiny_world.set_pose(100.0, 100.0, -11.0, 0.0, pitch=0.3)
    deep = tiny_world.camera(32, 32).rgb[:8].reshape(-1, 3).mean(axis=0)
    assert shallow[1] > shallow[0] and shallow[2] > shallow[0]  # green and blue over red
    assert shallow.sum() > deep.sum()


def test_objects_in_view_labels_what_the_camera_shows(tiny_world):
    _look_at(tiny_world, "glider", 5.0)
    seen = tiny_world.objects_in_view()
    assert [o.name for o in seen] == ["glider"]
    x0, y0, x1, y1 = seen[0].bbox
    assert x0 < 32 < x1 and y0 <= 32 <= y1 and 2.5 < seen[0].distance_m < 4.5
    turned = tiny_world.objects_in_view(heading_offset=math.pi)  # looking back: nothing within range
    assert "glider" not in [o.name for o in turned]
    left = tiny_world.objects_in_view(heading_offset=0.5)  # turned left: the glider moves right
    assert not left or left[0].bbox[0] > x0
