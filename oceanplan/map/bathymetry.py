"""The seabed's depth as the vehicle measured it, and the trend it shows beyond the sensors' reach.

Soundings under the track (depth sensor + DVL altitude) are kept one per half cell run; those of the
multibeam's swath beside it are averaged per map cell, so a fan of beams over the same ground, ping
after ping, adds no weight to one spot.
On the continental slope the seabed deepens toward canyon axes over hundreds of metres: a plane
fitted through the soundings around the vehicle says which way is deeper long before a camera or a
sonar sees the canyon.
"""

from __future__ import annotations

import math

import numpy as np

RIDGE_M = 40.0
"""The depth plane's slope is shrunk unless the soundings spread well beyond this (a straight track
fixes no slope across it)."""


def _sigmoid(z: np.ndarray) -> np.ndarray:
    return 0.5 * (1 + np.tanh(0.5 * z))


class Bathymetry:
    """Mean seabed height (z, m, negative down) per cell of a square grid, and its depth trend."""

    def __init__(
        self,
        n: int,
        cell_m: float,
        *,
        trend_radius_m: float = 400.0,
        trend_reach_m: float = 150.0,
        level_m: float = 3.0,
        trend_scale_m: float = 1.5,
    ) -> None:
        self.n, self.cell_m = n, float(cell_m)
        self.trend_radius_m, self.trend_reach_m = trend_radius_m, trend_reach_m
        self.level_m, self.trend_scale_m = level_m, trend_scale_m
        self.centres = (np.arange(n) + 0.5) * cell_m
        self._track = np.zeros((0, 3))
        self._n_track = 0
        self.total = np.zeros((n, n, 3))
        """Per cell, the sums of the swath soundings' x, y and z."""
        self.count = np.zeros((n, n), np.int32)
        self.version = 0
        """Bumped by every sounding kept: the trend's cache key."""
        self._trend: tuple[tuple, np.ndarray] | None = None

    def sound(self, x: float, y: float, seabed_z: float) -> None:
        """A seabed height under the vehicle; samples closer than half a cell to the last kept one are dropped
        (a hovering sweep adds nothing to the slope)."""
        if not math.isfinite(seabed_z):
            return
        if self._n_track:
            lx, ly, _ = self._track[self._n_track - 1]
            if math.hypot(x - lx, y - ly) < 0.5 * self.cell_m:
                return
        if self._n_track == len(self._track):
            grown = np.zeros((max(64, 2 * self._n_track), 3))
            grown[: self._n_track] = self._track[: self._n_track]
            self._track = grown
        self._track[self._n_track] = (x, y, seabed_z)
        self._n_track += 1
        self.version += 1

    def sound_swath(self, x: np.ndarray, y: np.ndarray, seabed_z: np.ndarray) -> None:
        """Seabed heights beside the track (a sonar's fan), averaged per cell; non-finite ones and those off
        the map are dropped."""
        x, y, z = (np.atleast_1d(np.asarray(v, float)) for v in (x, y, seabed_z))
        ok = np.isfinite(x) & np.isfinite(y) & np.isfinite(z)
        ix, iy = np.floor(x[ok] / self.cell_m).astype(int), np.floor(y[ok] / self.cell_m).astype(int)
        inside = (ix >= 0) & (ix < self.n) & (iy >= 0) & (iy < self.n)
        if not inside.any():
            return
        where = (iy[inside], ix[inside])
        np.add.at(self.total, where, np.stack([x[ok][inside], y[ok][inside], z[ok][inside]], axis=1))
        np.add.at(self.count, where, 1)
        self.version += 1

    @property
    def soundings(self) -> np.ndarray:
        """(m, 3) rows of (x, y, seabed z): the track's samples, then the swath's per-cell means."""
        iy, ix = np.nonzero(self.count)
        return np.concatenate([self._track[: self._n_track], self.total[iy, ix] / self.count[iy, ix, None]])

    def trend(self, x: float, y: float) -> np.ndarray:
        """(n, n, 3) P(deeper, shallower, level seabed | cell) than the median of all soundings so far (a
        reference that moves slowly, so a place does not turn "deeper" because the vehicle climbed), from a
        weighted least-squares plane through the soundings within `trend_radius_m` of (x, y); logistic in the
        predicted depth difference (`level_m` either side counts as level, `trend_scale_m` wide), fading to
        no opinion beyond `trend_reach_m` of (x, y): a plane extrapolated far would put the deepest place
        always at the edge of its reach, a goal that recedes as the vehicle moves."""
        key = (x, y, self.version)
        if self._trend is not None and self._trend[0] == key:
            return self._trend[1]
        n, big_r = self.n, self.trend_radius_m
        s = self.soundings
        dx, dy = s[:, 0] - x, s[:, 1] - y
        r2 = dx * dx + dy * dy
        near = r2 <= big_r * big_r
        if near.sum() >= 3:
            w = np.exp(-r2[near] / (2 * (0.5 * big_r) ** 2))
            a = np.stack([np.ones_like(w), dx[near], dy[near]], axis=1)
            normal = (a * w[:, None]).T @ a + np.diag([0.0, 1.0, 1.0]) * w.sum() * RIDGE_M**2
            z0, gx, gy = np.linalg.solve(normal + 1e-9 * np.eye(3), (a * w[:, None]).T @ s[near, 2])
            c = self.centres.astype(np.float32)
            cx, cy = c[None, :] - np.float32(x), c[:, None] - np.float32(y)
            below = np.float32(np.median(s[:, 2]) - z0)  # how much deeper than the median the seabed is here
            deeper = below - (np.float32(gx) * cx + np.float32(gy) * cy)  # seabed_z falls as it deepens
            sc, lv = np.float32(self.trend_scale_m), np.float32(self.level_m)
            reach = np.float32(self.trend_reach_m)
            fade = np.exp(-np.maximum(np.sqrt(cx * cx + cy * cy) - reach, 0) / reach)
            p_deep, p_shallow = _sigmoid((deeper - lv) / sc), _sigmoid((-deeper - lv) / sc)
            rest = (1 - fade) / 3
            out = np.stack(
                [fade * p_deep + rest, fade * p_shallow + rest, fade * (1 - p_deep - p_shallow) + rest], axis=2
            )
        else:  # too few soundings around: no opinion
            out = np.full((n, n, 3), 1.0 / 3.0, np.float32)
        self._trend = (key, out)
        return out
