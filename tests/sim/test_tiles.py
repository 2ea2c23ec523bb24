import numpy as np

from sim import Control, OceanWorld
from sim.terrain import WorldTerrain
from sim.tiles import HeightCache


def test_tiles_swap_on_border_crossing_and_stay_three_by_three():
    world = OceanWorld("tiny")
    tiles = world.tiles
    assert len(tiles.bodies) == 9 and tiles.loads == 9
    L = world.scenario.tile_m
    start_tile = tiles.centre
    x_border = (start_tile[0] + 1) * L
    world.set_pose(x_border - 0.5, world.state.y, world.state.z, 0.0)
    assert tiles.loads == 9  # same tile: nothing happens
    world.step(Control(0.0, 0.0, 1.5), 1.0)  # crosses the border eastwards
    assert tiles.centre == (start_tile[0] + 1, start_tile[1])
    assert tiles.loads == 12 and tiles.unloads == 3 and len(tiles.bodies) == 9
    assert set(tiles.bodies) == {(tiles.centre[0] + i, tiles.centre[1] + j) for i in (-1, 0, 1) for j in (-1, 0, 1)}
    world.close()


def test_terrain_is_continuous_across_tile_borders():
    terrain = WorldTerrain(9, 2000.0)
    cache = HeightCache(terrain, 48.0, 25)
    left, right = cache.grid((3, 5)), cache.grid((4, 5))
    assert np.array_equal(left[:, -1], right[:, 0])  # the shared border column
    below, above = cache.grid((3, 4)), cache.grid((3, 5))
    assert np.array_equal(below[-1, :], above[0, :])
    xb = 4 * 48.0
    ys = np.linspace(5 * 48.0 + 0.1, 6 * 48.0 - 0.1, 50)
    for y in ys:  # approaching the border from both sides gives the same height
        assert abs(cache.height_at(xb - 1e-6, y) - cache.height_at(xb + 1e-6, y)) < 1e-3


def test_height_cache_matches_the_terrain_at_samples_and_the_mesh_rays():
    world = OceanWorld("tiny")
    from sim._bullet import p

    for x, y in [(100.0, 100.0), (96.0, 112.0), (130.0, 70.0)]:
        exact = float(world.terrain.height(np.array([x]), np.array([y]))[0])
        cached = world.heights.height_at(x, y)
        assert abs(exact - cached) < 0.3  # 2 m samples of a smooth plain
        hit = p.rayTest([x, y, 0.0], [x, y, -100.0], physicsClientId=world.client)[0]
        assert abs(hit[3][2] - cached) < 0.3
    world.close()


def test_pybullet_is_recycled_after_many_tile_loads_and_the_world_goes_on(monkeypatch):
    import sim.world

    monkeypatch.setattr(sim.world, "RECYCLE_TILES", 6)
    world = OceanWorld("tiny")
    from sim._bullet import p

    glider = next(o for o in world.objects if o.spec.name == "glider")
    for _ in range(3):
        x = (world.tiles.centre[0] + 1) * world.scenario.tile_m + 0.5
        world.set_pose(x - 1.0, 80.0, -9.0, 0.0)
        world.step(Control(0.0, 0.0, 1.5), 1.0)
    assert world.recycles >= 1 and len(world.tiles.bodies) == 9
    hit = p.rayTest([glider.x, glider.y, 0.0], [glider.x, glider.y, -30.0], physicsClientId=world.client)[0]
    assert hit[0] == glider.body  # objects were rebuilt with the simulation
    world.close()


def test_a_tile_across_a_region_border_is_painted_by_the_region_map():
    """Mission 1's canyon discs are smaller than a tile: each seabed pixel must show its own region's colour."""
    import math

    from sim.terrain import REGION_KINDS
    from sim.tiles import SEABED_RGB

    ref = np.array([SEABED_RGB[k] for k in REGION_KINDS])
    ref /= ref.sum(1, keepdims=True)
    world = OceanWorld("mission1", seed=100)
    try:
        cam, agree, n = world._camera(64, 64), 0, 0
        y = world.scenario.start.y
        x = next(
            world.scenario.start.x + d
            for d in np.arange(0.0, 60.0, 0.5)  # the plain-canyon border
            if REGION_KINDS[int(world.terrain.region(world.scenario.start.x + d, y))] == "canyon"
        )
        eye = [x, y, world.heights.height_at(x, y) + 8.0]
        fwd, right, up = (np.array(v) for v in cam.frame(0.0, -math.pi / 2 + 0.01))
        rgba, _ = cam.raw(eye, 0.0, -math.pi / 2 + 0.01)
        rgb = np.asarray(rgba).reshape(64, 64, 4)[..., :3].astype(float)
        _, dist = cam.capture(eye, 0.0, -math.pi / 2 + 0.01)
        t = math.tan(math.radians(world.scenario.camera_fov_deg) / 2)
        kinds = set()
        for r in range(2, 64, 6):
            for c in range(2, 64, 6):
                ray = fwd + ((c + 0.5) / 32 - 1) * t * right + (1 - (r + 0.5) / 32) * t * up
                hx, hy, _ = np.array(eye) + dist[r, c] * ray / np.linalg.norm(ray)
                region = int(world.terrain.region(hx, hy))
                kinds.add(region)
                colour = rgb[r, c] / rgb[r, c].sum()
                agree += int(np.argmin(((ref - colour) ** 2).sum(1))) == region
                n += 1
    finally:
        world.close()
    assert len(kinds) == 2  # the view really straddles the border
    assert agree >= 0.95 * n
