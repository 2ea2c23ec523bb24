"""Seabed height and landscape type, evaluable anywhere and deterministic from a seed.

Two terrains share one small interface (``height(x, y)``, ``region(x, y)``, ``bounds``) so the tile
streamer, the collision check and the renderer never care where heights come from:

* :class:`WorldTerrain` — the large procedural seabed of the missions (any size, no stored grid), with
  the paper's three landscapes: a bright shallow **plain**, a deep rugged **hill** region and a
  **canyon** region (a plateau cut by narrow meandering channels). Regions are seeded Voronoi cells,
  optionally overridden by discs a scenario places, and blended smoothly at their borders.
* :class:`GridTerrain` — a stored height grid (the short navigate courses of :mod:`sim.course`).

Coordinates are ENU metres: x east, y north, z up, the sea surface at z = 0 (so seabed heights are
negative).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

REGION_KINDS = ("plain", "hill", "canyon")

_M32 = np.uint64(0xFFFFFFFF)


def _hash01(ix: np.ndarray, iy: np.ndarray, seed: int) -> np.ndarray:
    """A uniform [0, 1) value per integer lattice point: an integer hash, so it is the same everywhere,
    in any evaluation order and on any machine."""
    h = (ix.astype(np.int64) * 374761393 + iy.astype(np.int64) * 668265263 + seed * 1442695041)
    h = h.astype(np.uint64) & _M32
    h = ((h ^ (h >> np.uint64(13))) * np.uint64(1274126177)) & _M32
    h = h ^ (h >> np.uint64(16))
    return h.astype(np.float64) / 4294967296.0


def value_noise(x: np.ndarray, y: np.ndarray, scale: float, seed: int) -> np.ndarray:
    """Smooth lattice noise in [-1, 1] with features about ``scale`` metres wide."""
    gx, gy = np.asarray(x, float) / scale, np.asarray(y, float) / scale
    x0, y0 = np.floor(gx), np.floor(gy)
    fx, fy = gx - x0, gy - y0
    sx, sy = fx * fx * (3 - 2 * fx), fy * fy * (3 - 2 * fy)
    i, j = x0.astype(np.int64), y0.astype(np.int64)
    v00, v10 = _hash01(i, j, seed), _hash01(i + 1, j, seed)
    v01, v11 = _hash01(i, j + 1, seed), _hash01(i + 1, j + 1, seed)
    top = v00 + sx * (v10 - v00)
    bottom = v01 + sx * (v11 - v01)
    return 2.0 * (top + sy * (bottom - top)) - 1.0


def fbm(x: np.ndarray, y: np.ndarray, scale: float, seed: int, octaves: int = 4) -> np.ndarray:
    """Fractal sum of :func:`value_noise` octaves, roughly in [-1, 1]."""
    total = np.zeros(np.broadcast(np.asarray(x), np.asarray(y)).shape)
    amp, norm = 1.0, 0.0
    for k in range(octaves):
        total += amp * value_noise(x, y, scale / 2**k, seed + 7919 * k)
        norm += amp
        amp *= 0.5
    return total / norm


class Terrain(Protocol):
    """What the streamer, the collision check and the renderer need from a seabed."""

    finite: bool
    """Whether heights exist only inside ``bounds`` (then only tiles overlapping it are streamed)."""

    @property
    def bounds(self) -> tuple[float, float, float, float]: ...

    def height(self, x, y) -> np.ndarray: ...

    def region(self, x, y) -> np.ndarray: ...


@dataclass(frozen=True)
class RegionDisc:
    """A landscape a scenario pins in place: ``kind`` inside ``radius_m`` of (x, y)."""

    kind: str
    x: float
    y: float
    radius_m: float


class WorldTerrain:
    """The procedural mission seabed. Heights are a pure function of (x, y, seed)."""

    finite = False  # heights exist beyond the mapped square; tiles stream there too

    def __init__(self, seed: int, size_m: float, regions: tuple[RegionDisc, ...] = (),
                 cell_m: float = 300.0, blend_m: float = 40.0):
        self.seed = int(seed)
        self.size_m = float(size_m)
        self.regions = tuple(regions)
        self.cell_m = cell_m
        self.blend_m = blend_m

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """The mapped square (x0, y0, x1, y1); heights exist beyond it, the map and scenarios do not."""
        return (0.0, 0.0, self.size_m, self.size_m)

    def _weights(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Per-point weights of the three kinds, shape (3, ...), summing to 1."""
        gx, gy = np.floor(x / self.cell_m), np.floor(y / self.cell_m)
        w = np.zeros((3, *x.shape))
        dists, kinds = [], []
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                ci, cj = gx + di, gy + dj
                sx = (ci + 0.15 + 0.7 * _hash01(ci, cj, self.seed + 11)) * self.cell_m
                sy = (cj + 0.15 + 0.7 * _hash01(ci, cj, self.seed + 13)) * self.cell_m
                dists.append(np.hypot(x - sx, y - sy))
                kinds.append((_hash01(ci, cj, self.seed + 17) * 3).astype(int))
        dmin = np.min(dists, axis=0)
        for d, k in zip(dists, kinds):
            s = np.exp(-(d - dmin) / self.blend_m)
            for kind in range(3):
                w[kind] += s * (k == kind)
        w /= w.sum(axis=0)
        for disc in self.regions:  # a ragged edge: the radius wanders by about 15 %
            wobble = 0.15 * disc.radius_m * value_noise(x, y, 0.5 * disc.radius_m, self.seed + 19)
            d = np.hypot(x - disc.x, y - disc.y) + wobble
            e = np.clip((disc.radius_m + self.blend_m - d) / self.blend_m, 0.0, 1.0)
            e = e * e * (3 - 2 * e)
            w *= 1.0 - e
            w[REGION_KINDS.index(disc.kind)] += e
        return w

    def _kind_heights(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        s = self.seed
        plain = -14.0 + 1.5 * fbm(x, y, 80.0, s + 1, 3) + 0.25 * value_noise(x, y, 6.0, s + 2)
        bumps = fbm(x, y, 110.0, s + 3, 4)
        hill = -40.0 + 26.0 * np.clip(bumps + 0.15, 0.0, None) ** 0.8 + 1.2 * fbm(x, y, 12.0, s + 4, 2)
        channel = fbm(x, y, 260.0, s + 5, 3)
        cut = np.exp(-(channel / 0.035) ** 2)
        canyon = -26.0 + 2.0 * fbm(x, y, 50.0, s + 6, 3) - 30.0 * cut + 0.8 * value_noise(x, y, 9.0, s + 7)
        return np.stack([plain, hill, canyon])

    def height(self, x, y) -> np.ndarray:
        """Seabed z (m, negative below the surface) at the given points (arrays broadcast)."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        return np.sum(self._weights(x, y) * self._kind_heights(x, y), axis=0)

    def region(self, x, y) -> np.ndarray:
        """Index into :data:`REGION_KINDS` of the dominant landscape at the given points."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        return np.argmax(self._weights(x, y), axis=0)


class GridTerrain:
    """A stored height grid ``heights[iy, ix]`` with sample spacing ``spacing_m`` from ``origin``;
    points outside the grid take the nearest edge height. One landscape kind for the whole grid."""

    finite = True  # only tiles overlapping the grid are streamed

    def __init__(self, heights: np.ndarray, spacing_m: float, kind: str,
                 origin: tuple[float, float] = (0.0, 0.0)):
        self.heights = np.asarray(heights, float)
        self.spacing_m = float(spacing_m)
        self.kind = kind
        self.origin = origin
        ny, nx = self.heights.shape
        self._extent = ((nx - 1) * spacing_m, (ny - 1) * spacing_m)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        return (self.origin[0], self.origin[1],
                self.origin[0] + self._extent[0], self.origin[1] + self._extent[1])

    def height(self, x, y) -> np.ndarray:
        ny, nx = self.heights.shape
        gx = np.clip((np.asarray(x, float) - self.origin[0]) / self.spacing_m, 0, nx - 1)
        gy = np.clip((np.asarray(y, float) - self.origin[1]) / self.spacing_m, 0, ny - 1)
        i = np.minimum(np.floor(gx).astype(int), nx - 2)
        j = np.minimum(np.floor(gy).astype(int), ny - 2)
        fx, fy = gx - i, gy - j
        h = self.heights
        top = h[j, i] + fx * (h[j, i + 1] - h[j, i])
        bottom = h[j + 1, i] + fx * (h[j + 1, i + 1] - h[j + 1, i])
        return top + fy * (bottom - top)

    def region(self, x, y) -> np.ndarray:
        return np.full(np.broadcast(np.asarray(x), np.asarray(y)).shape, REGION_KINDS.index(self.kind))
