"""Bathymetry: the depth trend is read off smooth ground; rocky relief neither makes nor hides a slope."""

from __future__ import annotations

import numpy as np

from oceanplan.map.bathymetry import ROUGH_M, ROUGH_SPAN, Bathymetry

DEEP, SHALLOW, LEVEL = 0, 1, 2


def _track(b: Bathymetry, xs: np.ndarray, z: np.ndarray, y: float = 500.0) -> None:
    for x, h in zip(xs, z):
        b.sound(float(x), y, float(h))


def test_smoothness_is_high_on_sediment_and_low_on_rock():
    b = Bathymetry(200, 5.0)
    xs = np.arange(0.0, 600.0, 3.0)
    rng = np.random.default_rng(0)
    plain = -15.0 + 0.2 * np.sin(xs / 40.0) + 0.05 * rng.standard_normal(len(xs))
    rock = -28.0 + 10.0 * np.sin(xs / 17.0) + 0.5 * rng.standard_normal(len(xs))
    _track(b, xs, np.where(xs < 300.0, plain, rock))
    w = b.smoothness()
    assert len(w) == len(b.soundings)
    sample = xs[: len(w)]
    assert w[(sample > 40) & (sample < 260)].min() > 0.8
    assert w[(sample > 340) & (sample < 560)].max() < 0.1
    assert w.min() > 0.0 and w.max() <= 1.0


def test_rugged_ground_alone_shows_little_slope():
    """A rocky track is weak evidence of the regional slope: its trend stays short of an opinion."""
    b = Bathymetry(200, 5.0)
    xs = np.arange(300.0, 700.0, 3.0)
    _track(b, xs, -30.0 - 0.05 * (xs - 300.0) + 8.0 * np.sin(xs / 15.0))
    d = b.trend()
    assert d[..., DEEP].max() < 0.4 and d[..., SHALLOW].max() < 0.4
    smooth = Bathymetry(200, 5.0)
    _track(smooth, xs, -30.0 - 0.05 * (xs - 300.0))  # the same fall on sediment is an opinion
    assert smooth.trend()[..., DEEP].max() > 0.75


def test_smooth_slope_beside_rock_still_points_downhill():
    b = Bathymetry(200, 5.0)
    xs = np.arange(300.0, 600.0, 3.0)
    _track(b, xs, -15.0 - 0.05 * (xs - 300.0))  # sediment deepening eastward
    hill = np.arange(600.0, 700.0, 3.0)
    _track(b, hill, -40.0 + 12.0 * np.sin(hill / 9.0))  # then a rocky patch, far deeper
    assert b.smoothness()[: len(xs) - 2 * ROUGH_SPAN - 1].min() > 0.9
    d = b.trend()
    cell = lambda x: d[500 // 5, int(x // 5)]  # noqa: E731 - a one-line lookup
    assert cell(640.0)[DEEP] > 0.5 and cell(320.0)[SHALLOW] > 3 * cell(320.0)[DEEP]
    assert ROUGH_M > 0


def test_the_trend_stays_with_the_ground_sounded_not_with_the_vehicle():
    """A level plain sounded and left stays level; ground far from every sounding has no opinion, so a
    place does not gain probability just by lying a fixed distance from wherever the vehicle is now."""
    b = Bathymetry(300, 5.0)
    xs = np.arange(200.0, 700.0, 2.5)
    _track(b, xs, np.full(len(xs), -15.0), y=500.0)  # a level plain, west to east
    _track(b, np.arange(700.0, 1200.0, 2.5), np.full(200, -15.0), y=500.0)  # the vehicle goes on east
    d = b.trend()
    row = d[500 // 5]
    assert row[300 // 5][LEVEL] > 0.6 and row[300 // 5][LEVEL] > 4 * row[300 // 5][DEEP]  # left behind, still level
    assert abs(row[1300 // 5][LEVEL] - row[100 // 5][LEVEL]) < 0.05  # ahead and behind alike
    far = d[1450 // 5, 1450 // 5]
    assert np.allclose(far, 1.0 / 3.0, atol=0.03)  # 950 m from any sounding: no opinion


def test_a_slope_sounded_along_a_leg_reads_deeper_beyond_its_end():
    b = Bathymetry(300, 5.0)
    xs = np.arange(200.0, 600.0, 2.5)
    _track(b, xs, -15.0 - 0.02 * (xs - 200.0))  # 8 m deeper over 400 m, eastward
    d = b.trend()
    row = d[500 // 5]
    assert row[700 // 5][DEEP] > 0.6 and row[700 // 5][DEEP] > 5 * row[700 // 5][SHALLOW]
    assert row[150 // 5][SHALLOW] > row[150 // 5][DEEP]
