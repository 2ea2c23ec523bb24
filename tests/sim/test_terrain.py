import numpy as np

from sim.terrain import REGION_KINDS, GridTerrain, RegionDisc, WorldTerrain, value_noise


def test_heights_are_a_pure_function_of_seed_and_place():
    a, b = WorldTerrain(5, 2000.0), WorldTerrain(5, 2000.0)
    xs, ys = np.linspace(0, 2000, 300), np.linspace(2000, 0, 300)
    assert np.array_equal(a.height(xs, ys), b.height(xs, ys))
    # evaluation order and batching do not matter
    assert a.height(np.array([xs[7]]), np.array([ys[7]]))[0] == a.height(xs, ys)[7]
    assert not np.allclose(a.height(xs, ys), WorldTerrain(6, 2000.0).height(xs, ys))


def test_world_has_all_three_landscapes_with_their_character():
    t = WorldTerrain(1, 3000.0)
    g = np.linspace(0, 3000, 150)
    x, y = np.meshgrid(g, g)
    kinds, h = t.region(x, y), t.height(x, y)
    assert set(np.unique(kinds)) == {0, 1, 2}
    means = {REGION_KINDS[k]: h[kinds == k].mean() for k in range(3)}
    assert means["plain"] > means["canyon"] and means["plain"] > means["hill"]
    assert -20 < means["plain"] < -8
    assert h.max() < 0  # everything is under water


def test_region_disc_overrides_the_procedural_map():
    t = WorldTerrain(1, 2000.0, (RegionDisc("canyon", 500.0, 500.0, 200.0),))
    assert t.region(np.array([500.0]), np.array([550.0]))[0] == REGION_KINDS.index("canyon")


def test_value_noise_is_continuous_and_bounded():
    x = np.linspace(0, 100, 10001)
    v = value_noise(x, np.zeros_like(x), 10.0, 3)
    assert v.min() >= -1 and v.max() <= 1
    assert np.abs(np.diff(v)).max() < 0.01


def test_grid_terrain_interpolates_and_clamps():
    g = GridTerrain(np.array([[0.0, 1.0], [2.0, 3.0]]), 2.0, "hill")
    assert g.height(1.0, 1.0) == 1.5
    assert g.height(-5.0, -5.0) == 0.0 and g.height(9.0, 9.0) == 3.0
    assert g.bounds == (0.0, 0.0, 2.0, 2.0)
