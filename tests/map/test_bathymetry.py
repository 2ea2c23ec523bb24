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
    d = b.trend(500.0, 500.0)
    assert d[..., DEEP].max() < 0.4 and d[..., SHALLOW].max() < 0.4
    smooth = Bathymetry(200, 5.0)
    _track(smooth, xs, -30.0 - 0.05 * (xs - 300.0))  # the same fall on sediment is an opinion
    assert smooth.trend(500.0, 500.0)[..., DEEP].max() > 0.9


def test_smooth_slope_beside_rock_still_points_downhill():
    b = Bathymetry(200, 5.0)
    xs = np.arange(300.0, 600.0, 3.0)
    _track(b, xs, -15.0 - 0.05 * (xs - 300.0))  # sediment deepening eastward
    hill = np.arange(600.0, 700.0, 3.0)
    _track(b, hill, -40.0 + 12.0 * np.sin(hill / 9.0))  # then a rocky patch, far deeper
    assert b.smoothness()[: len(xs) - 2 * ROUGH_SPAN - 1].min() > 0.9
    d = b.trend(550.0, 500.0)
    cell = lambda x: d[500 // 5, int(x // 5)]  # noqa: E731 - a one-line lookup
    assert cell(640.0)[DEEP] > 0.5 and cell(320.0)[SHALLOW] > 3 * cell(320.0)[DEEP]
    assert ROUGH_M > 0
