"""The seabed's depth as the vehicle measured it, and the trend it shows beyond the sensors' reach.

Soundings under the track (depth sensor + DVL altitude) are kept one per half cell run; those of the
multibeam's swath beside it are averaged per map cell, so a fan of beams over the same ground, ping
after ping, adds no weight to one spot.
On the continental slope the seabed deepens toward canyon axes over hundreds of metres: local planes
fitted through the soundings say which way is deeper long before a camera or a sonar sees the canyon. The regional slope is read off smooth sediment, as a hydrographer reads it: rocky
ground's relief (metres over tens of metres) says nothing of the slope and would swamp it, so each track
sounding is weighted down by the rugosity of the track around it.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

ROUGH_M = 0.45
"""Rugosity (m, RMS of the track's curvature over `ROUGH_SPAN` soundings either side) at which a track
sounding counts half toward the trend: between the simulated sediment plains' (median 0.15 m) and the
rocky hills' (median 1.4 m)."""
ROUGH_SPAN = 6
"""Soundings either side (kept at least half a cell apart) over which the rugosity is measured."""
GRID_M = 25.0
"""Grid (m) on which the local planes are fitted: fine beside their `trend_radius_m` / 2 Gaussian."""
EVIDENCE = 10.0
"""Weight of the soundings near a cell (each counts exp(-d^2 / 2 sigma^2) at distance d) at which the
trend's opinion there counts half: 25 m of smooth track through the cell, or a 200 m leg 400 m away."""
RIDGE_M = 20.0
"""The depth plane's slope is shrunk unless the soundings spread well beyond this (a straight track
fixes no slope across it); the shrinkage counts every sounding, so rough ones, which weigh little in
the fit, leave the slope near none."""


def _sigmoid(z: np.ndarray) -> np.ndarray:
    return 0.5 * (1 + np.tanh(0.5 * z))


def _weighted_median(values: np.ndarray, weights: np.ndarray) -> float:
    order = np.argsort(values)
    cum = np.cumsum(weights[order])
    return float(values[order][np.searchsorted(cum, 0.5 * cum[-1])])


class Bathymetry:
    """Mean seabed height (z, m, negative down) per cell of a square grid, and its depth trend."""

    def __init__(
        self,
        n: int,
        cell_m: float,
        *,
        trend_radius_m: float = 400.0,
        level_m: float = 3.0,
        trend_scale_m: float = 1.5,
    ) -> None:
        self.n, self.cell_m = n, float(cell_m)
        self.trend_radius_m = trend_radius_m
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

    def smoothness(self) -> np.ndarray:
        """(m,) weight in (0, 1] of each sounding (rows of :attr:`soundings`) for the trend: 1 / (1 + (r /
        ROUGH_M)^2), r the RMS along-track curvature z_i - (z_{i-k} + z_{i+k}) / 2 (k = ROUGH_SPAN) over the
        2k + 1 soundings around it. Swath cells and tracks too short to judge count fully."""
        z = self._track[: self._n_track, 2]
        m, k = len(z), ROUGH_SPAN
        rough = np.zeros(m)
        if m > 2 * k:
            curve = np.zeros(m)
            curve[k:-k] = z[k:-k] - 0.5 * (z[: -2 * k] + z[2 * k :])
            curve[:k], curve[-k:] = curve[k], curve[-k - 1]
            sq = np.concatenate([[0.0], np.cumsum(curve * curve)])
            lo, hi = np.clip(np.arange(m) - k, 0, m), np.clip(np.arange(m) + k + 1, 0, m)
            rough = np.sqrt((sq[hi] - sq[lo]) / (hi - lo))
        track = 1.0 / (1.0 + (rough / ROUGH_M) ** 2)
        return np.concatenate([track, np.ones(int(np.count_nonzero(self.count)))])

    def trend(self) -> np.ndarray:
        """(n, n, 3) P(deeper, shallower, level seabed | cell) than the median of all soundings so far (a
        reference that moves slowly, so a place does not turn "deeper" because the vehicle climbed).

        Each cell's depth is predicted by its own local plane (a locally weighted regression): the soundings,
        weighted by :meth:`smoothness` and by a Gaussian of `trend_radius_m` / 2 of their distance to the
        cell, on a `GRID_M` grid; logistic in the predicted depth difference (`level_m` either side counts as
        level, `trend_scale_m` wide). The opinion fades with the weight of the soundings near the cell, not
        with the vehicle's distance: ground sounded level stays level when the vehicle leaves, and ground
        far from every sounding has none, so no ring of unsounded ground travels with the vehicle."""
        if self._trend is not None and self._trend[0] == self.version:
            return self._trend[1]
        n = self.n
        s, smooth = self.soundings, self.smoothness()
        if smooth.sum() < 3:  # too few soundings, or rough ground alone: no opinion
            out = np.full((n, n, 3), 1.0 / 3.0, np.float32)
        else:
            z_here, weight = self._local_planes(s, smooth)
            deeper = np.float32(_weighted_median(s[:, 2], smooth)) - z_here  # seabed_z falls as it deepens
            sc, lv = np.float32(self.trend_scale_m), np.float32(self.level_m)
            fade = weight / (weight + np.float32(EVIDENCE))
            p_deep, p_shallow = _sigmoid((deeper - lv) / sc), _sigmoid((-deeper - lv) / sc)
            rest = (1 - fade) / 3
            out = np.stack(
                [fade * p_deep + rest, fade * p_shallow + rest, fade * (1 - p_deep - p_shallow) + rest], axis=2
            ).astype(np.float32)
        self._trend = (self.version, out)
        return out

    def _local_planes(self, s: np.ndarray, smooth: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per map cell (float32 (n, n) each): the seabed z its local plane predicts there, and the weight of
        the soundings behind it. The weighted moments of the soundings are binned on a GRID_M grid and
        blurred by the Gaussian, then each grid cell solves its 3 x 3 normal equations about its centre
        (the slope shrunk by RIDGE_M as before); the fields are resampled to the map's cells."""
        g = GRID_M
        nc = max(1, math.ceil(self.n * self.cell_m / g))
        ix = np.clip((s[:, 0] // g).astype(int), 0, nc - 1)
        iy = np.clip((s[:, 1] // g).astype(int), 0, nc - 1)
        u, v, z, w = s[:, 0] / g, s[:, 1] / g, s[:, 2], smooth  # positions in grid cells keep sums small
        rows = (w, w * u, w * v, w * z, w * u * u, w * u * v, w * v * v, w * u * z, w * v * z, np.ones_like(w))
        flat = iy * nc + ix
        sigma = 0.5 * self.trend_radius_m / g
        m = [
            cv2.GaussianBlur(
                np.bincount(flat, r, nc * nc).reshape(nc, nc), (0, 0), sigma, borderType=cv2.BORDER_CONSTANT
            )
            for r in rows
        ]
        s0, su, sv, sz, suu, suv, svv, suz, svz, count = m
        cu, cv_ = np.meshgrid(np.arange(nc) + 0.5, np.arange(nc) + 0.5)
        du, dv = su - cu * s0, sv - cv_ * s0  # moments about each grid cell's centre
        duu = suu - 2 * cu * su + cu * cu * s0
        dvv = svv - 2 * cv_ * sv + cv_ * cv_ * s0
        duv = suv - cu * sv - cv_ * su + cu * cv_ * s0
        duz, dvz = suz - cu * sz, svz - cv_ * sz
        ridge = count * (RIDGE_M / g) ** 2  # every sounding, rough or not, shrinks the slope
        normal = np.stack(
            [np.stack([s0, du, dv], -1), np.stack([du, duu + ridge, duv], -1), np.stack([dv, duv, dvv + ridge], -1)],
            -2,
        )
        normal += 1e-9 * np.eye(3)
        z0 = np.linalg.solve(normal, np.stack([sz, duz, dvz], -1)[..., None])[..., 0, 0]
        fine = (self.n, self.n)
        z_here = cv2.resize(z0.astype(np.float32), fine, interpolation=cv2.INTER_LINEAR)
        peak = 2 * math.pi * sigma * sigma  # the blur's kernel sums to 1: scaled, a sounding at the cell counts 1
        weight = cv2.resize((peak * np.maximum(s0, 0.0)).astype(np.float32), fine, interpolation=cv2.INTER_LINEAR)
        return z_here, weight
