"""Seabed height and landscape type, evaluable anywhere and deterministic from a seed.

Two terrains share one small interface (``height(x, y)``, ``region(x, y)``, ``bounds``) so the tile
streamer, the collision check and the renderer never care where heights come from:

* :class:`WorldTerrain` — the large procedural seabed of the missions (any size, no stored grid), with
  the paper's three landscapes: a bright shallow **plain**, a deep rugged **hill** region and a
  **canyon** region (a plateau cut by narrow meandering channels). Regions are seeded Voronoi cells,
  optionally overridden by discs a scenario places, and blended smoothly at their borders.
* :class:`GridTerrain` — a stored height grid (the short navigate courses of :mod:`sim.course`).
* :class:`SlopeTerrain` — the generated worlds of :mod:`sim.procedural`: a continental slope cut by
  meandering canyons that deepens toward their axes, plains and hills from noise, and shallow rises.

Coordinates are ENU metres: x east, y north, z up, the sea surface at z = 0 (so seabed heights are
negative).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from sim.ranges import finite, one_of, positive

REGION_KINDS = ("plain", "hill", "canyon")

_M32 = np.uint64(0xFFFFFFFF)


def _hash01(ix: np.ndarray, iy: np.ndarray, seed: int) -> np.ndarray:
    """A uniform [0, 1) value per integer lattice point: an integer hash, so it is the same everywhere,
    in any evaluation order and on any machine."""
    mixed = ix.astype(np.int64) * 374761393 + iy.astype(np.int64) * 668265263 + seed * 1442695041
    h = mixed.astype(np.uint64) & _M32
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

    kind: str = field(metadata=one_of(REGION_KINDS))
    x: float = field(metadata=finite())
    y: float = field(metadata=finite())
    radius_m: float = field(metadata=positive())


class WorldTerrain:
    """The procedural mission seabed. Heights are a pure function of (x, y, seed)."""

    finite = False  # heights exist beyond the mapped square; tiles stream there too

    def __init__(
        self,
        seed: int,
        size_m: float,
        regions: tuple[RegionDisc, ...] = (),
        cell_m: float = 300.0,
        blend_m: float = 40.0,
    ):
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
        cut = np.exp(-((channel / 0.035) ** 2))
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

    def __init__(self, heights: np.ndarray, spacing_m: float, kind: str, origin: tuple[float, float] = (0.0, 0.0)):
        self.heights = np.asarray(heights, float)
        self.spacing_m = float(spacing_m)
        self.kind = kind
        self.origin = origin
        ny, nx = self.heights.shape
        self._extent = ((nx - 1) * spacing_m, (ny - 1) * spacing_m)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        return (self.origin[0], self.origin[1], self.origin[0] + self._extent[0], self.origin[1] + self._extent[1])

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


# ---------------------------------------------------------------------------------- SlopeTerrain
SLOPE_PLAIN_Z = -15.0
"""Mean plain (and canyon plateau) level of a :class:`SlopeTerrain` before the slope and rises."""
SLOPE_DEPTH_M = 8.0
"""Extra depth at a canyon axis: the seabed deepens toward it like a continental slope."""
SLOPE_LENGTH_M = 500.0
"""Distance from a canyon axis over which that extra depth fades (smoothstep) to nothing."""
CHANNEL_DEPTH_M = 4.5
"""Depth of a channel below its rims; its floor (the inner 40 % of the width) is flat."""
RIM_M = 30.0
"""How far beyond a channel's walls the seabed still counts (and is painted) as canyon."""
HILL_RELIEF_M = 24.0
"""Hills rise from -40 m by up to this much, so their tops stay near -15 m, below any cruise depth."""


@dataclass(frozen=True)
class Canyon:
    """A meandering channel: its axis as a polyline of (x, y) points and its width (m)."""

    axis: tuple[tuple[float, float], ...]
    width_m: float


@dataclass(frozen=True)
class Rise:
    """A broad shallowing of the seabed: ``height_m`` at (x, y), fading to nothing at ``radius_m``."""

    x: float
    y: float
    radius_m: float
    height_m: float


def _smoothstep(t: np.ndarray) -> np.ndarray:
    t = np.clip(t, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def segment_distance(x: np.ndarray, y: np.ndarray, a: np.ndarray, b: np.ndarray, reach: float) -> np.ndarray:
    """Distance (m) from each point (flat arrays ``x``, ``y``) to the nearest of the segments a[k]-b[k]
    (arrays (m, 2)), ``inf`` beyond ``reach``. Segments whose box lies farther than ``reach`` from all
    the points are skipped, so the cost follows the nearby segments; points go in chunks so a large map
    stays small in memory."""
    out = np.full(x.shape, np.inf)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    chunk = 40_000
    for k in range(0, x.size, chunk):
        px, py = x[k : k + chunk], y[k : k + chunk]
        near = (
            (hi[:, 0] >= px.min() - reach)
            & (lo[:, 0] <= px.max() + reach)
            & (hi[:, 1] >= py.min() - reach)
            & (lo[:, 1] <= py.max() + reach)
        )
        if not near.any():
            continue
        ax, ay = a[near, 0], a[near, 1]
        dx, dy = b[near, 0] - ax, b[near, 1] - ay
        inv = 1.0 / np.maximum(dx * dx + dy * dy, 1e-12)
        rx, ry = px[:, None] - ax, py[:, None] - ay
        t = (rx * dx + ry * dy) * inv
        np.clip(t, 0.0, 1.0, out=t)
        rx -= t * dx
        ry -= t * dy
        d = np.sqrt((rx * rx + ry * ry).min(axis=1))
        out[k : k + chunk] = np.where(d <= reach, d, np.inf)
    return out


def _build_segments(canyon: Canyon) -> tuple[np.ndarray, np.ndarray]:
    pts = np.asarray(canyon.axis, float)
    a, b = pts[:-1], pts[1:]
    a.setflags(write=False)
    b.setflags(write=False)
    return a, b


_cached_segments = functools.lru_cache(maxsize=256)(_build_segments)


def _axis_segments(canyon: Canyon) -> tuple[np.ndarray, np.ndarray]:
    """A canyon's axis as segment start and end points (arrays (m, 2), read-only), built once per canyon."""
    try:
        return _cached_segments(canyon)
    except TypeError:  # an axis given as lists is not hashable: build it afresh
        return _build_segments(canyon)


def axis_distance(canyons: Iterable[Canyon], x, y) -> np.ndarray:
    """Exact distance (m) from the given points (arrays broadcast) to the nearest axis of ``canyons``
    (``inf`` without canyons)."""
    x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
    fx, fy = x.ravel(), y.ravel()
    d = np.full(fx.shape, np.inf)
    for c in canyons:
        d = np.minimum(d, segment_distance(fx, fy, *_axis_segments(c), np.inf))
    return d.reshape(x.shape)


class SlopeTerrain:
    """A generated continental-slope seabed (:mod:`sim.procedural`), a pure function of its parts.

    Canyons are meandering channels ``CHANNEL_DEPTH_M`` deep with ``RIM_M`` of canyon rock either side;
    toward every canyon axis the whole seabed deepens by up to ``SLOPE_DEPTH_M`` over ``SLOPE_LENGTH_M``
    and each :class:`Rise` lifts it, so depth under the vehicle hints at what lies beyond the camera's
    range. Elsewhere seeded noise splits plain from hill (about ``hill_share`` of the area); ``plains``
    discs force a plain. Same three landscape kinds (and textures) as :class:`WorldTerrain`.

    Cheap on the streamer's 25 x 25 grids: the broad slope is read from a 5 m raster of the distance to
    the axes (built once, bilinear), exact segment distances are taken only within a channel's reach,
    and a kind whose weight is zero over a query is not evaluated.
    """

    finite = False  # heights exist beyond the mapped square; tiles stream there too
    SLOPE_CELL_M = 5.0

    def __init__(
        self,
        seed: int,
        size_m: float,
        canyons: tuple[Canyon, ...] = (),
        plains: tuple[RegionDisc, ...] = (),
        rises: tuple[Rise, ...] = (),
        hill_share: float = 0.4,
        blend_m: float = 30.0,
    ):
        self.seed, self.size_m = int(seed), float(size_m)
        self.canyons, self.plains, self.rises = tuple(canyons), tuple(plains), tuple(rises)
        self.blend_m = blend_m
        # fbm(500 m, 2 octaves) is close to uniform on [-0.45, 0.45] in its middle: a threshold for the share
        self._hill_threshold = 0.9 * (0.5 - hill_share) if hill_share > 0 else np.inf
        self._segments = [_axis_segments(c) for c in self.canyons]
        self._boxes = [(*np.min(c.axis, axis=0), *np.max(c.axis, axis=0)) for c in self.canyons]
        self._slope: GridTerrain | None = None

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        return (0.0, 0.0, self.size_m, self.size_m)

    def axis_distance(self, x, y) -> np.ndarray:
        """Exact distance (m) to the nearest canyon axis (``inf`` without canyons; for generators and tests)."""
        return axis_distance(self.canyons, x, y)

    def _slope_grid(self) -> GridTerrain:
        """The slope's depth factor (1 on an axis, 0 from ``SLOPE_LENGTH_M`` on) as a bilinear raster covering
        the square plus that length around it (beyond it every point is out of reach of all canyons)."""
        if self._slope is None:
            import cv2  # a dependency of the tile streamer already

            cell, pad = self.SLOPE_CELL_M, SLOPE_LENGTH_M
            n = math.ceil((self.size_m + 2 * pad) / cell) + 1
            img = np.full((n, n), 255, np.uint8)
            for c in self.canyons:  # pixel (row j, column i) is the point (i cell - pad, j cell - pad)
                pts = np.round((np.asarray(c.axis) + pad) / cell * 16).astype(np.int32)
                cv2.polylines(img, [pts], False, 0, 1, cv2.LINE_8, shift=4)
            dist = cv2.distanceTransform(img, cv2.DIST_L2, cv2.DIST_MASK_PRECISE).astype(float) * cell
            factor = 1.0 - _smoothstep(dist / SLOPE_LENGTH_M) if self.canyons else np.zeros((n, n))
            self._slope = GridTerrain(factor, cell, "canyon", origin=(-pad, -pad))
        return self._slope

    def slope(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Depth factor of the slope toward the nearest canyon axis (0..1) at the given points."""
        return self._slope_grid().height(x, y)

    def _canyon_fields(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per point (flat arrays): the channel cut (0..1) and the canyon weight (0..1)."""
        cut, weight = np.zeros(x.shape), np.zeros(x.shape)
        if not x.size:
            return cut, weight
        lo_x, lo_y, hi_x, hi_y = x.min(), y.min(), x.max(), y.max()
        for canyon, (a, b), (x0, y0, x1, y1) in zip(self.canyons, self._segments, self._boxes):
            half = 0.5 * canyon.width_m
            reach = half + RIM_M + self.blend_m
            if x1 < lo_x - reach or x0 > hi_x + reach or y1 < lo_y - reach or y0 > hi_y + reach:
                continue  # the whole canyon is out of reach: skip it cheaply
            d = segment_distance(x, y, a, b, reach)
            if not np.isfinite(d).any():
                continue
            cut = np.maximum(cut, 1.0 - _smoothstep((d / half - 0.4) / 0.6))
            weight = np.maximum(weight, _smoothstep((half + RIM_M + 0.5 * self.blend_m - d) / self.blend_m))
        return cut, weight

    def _weights(self, x: np.ndarray, y: np.ndarray, canyon_w: np.ndarray) -> np.ndarray:
        """Weights of plain, hill, canyon (shape (3, n), summing to 1)."""
        if np.isfinite(self._hill_threshold):
            hill = _smoothstep((fbm(x, y, 500.0, self.seed + 21, 2) - self._hill_threshold) / 0.12 + 0.5)
        else:
            hill = np.zeros(x.shape)
        for k, disc in enumerate(self.plains):
            d = np.hypot(x - disc.x, y - disc.y)
            near = d < 1.15 * disc.radius_m + self.blend_m
            if near.any():  # a ragged edge: the radius wanders by up to 15 %
                d = d + 0.15 * disc.radius_m * value_noise(x, y, 0.5 * disc.radius_m, self.seed + 31 + k)
                hill = hill * (1.0 - _smoothstep((disc.radius_m + self.blend_m - d) / self.blend_m))
        rest = 1.0 - canyon_w
        return np.stack([rest * (1.0 - hill), rest * hill, canyon_w])

    def height(self, x, y) -> np.ndarray:
        """Seabed z (m, negative below the surface) at the given points (arrays broadcast)."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        shape, x, y = x.shape, x.ravel(), y.ravel()
        cut, canyon_w = self._canyon_fields(x, y)
        w = self._weights(x, y, canyon_w)
        s = self.seed
        h = np.zeros(x.shape)
        if w[0].any() or w[2].any():  # plain; the canyon plateau is the same sand, rougher
            sand = SLOPE_PLAIN_Z + 0.8 * fbm(x, y, 80.0, s + 1, 3) + 0.25 * value_noise(x, y, 6.0, s + 2)
            h += (w[0] + w[2]) * sand
        if w[1].any():
            bumps = np.clip(fbm(x, y, 110.0, s + 3, 3) + 0.15, 0.0, 1.0) ** 0.8
            h += w[1] * (-40.0 + HILL_RELIEF_M * bumps + 1.0 * value_noise(x, y, 12.0, s + 4))
        if w[2].any():
            h += w[2] * 0.7 * value_noise(x, y, 9.0, s + 7)
        h -= SLOPE_DEPTH_M * self.slope(x, y) + CHANNEL_DEPTH_M * cut
        for r in self.rises:
            h += r.height_m * (1.0 - _smoothstep(np.hypot(x - r.x, y - r.y) / r.radius_m))
        return h.reshape(shape)

    def region(self, x, y) -> np.ndarray:
        """Index into :data:`REGION_KINDS` of the dominant landscape at the given points."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        shape, x, y = x.shape, x.ravel(), y.ravel()
        return np.argmax(self._weights(x, y, self._canyon_fields(x, y)[1]), axis=0).reshape(shape)
