"""Terrain streaming: heightfield tiles around the vehicle, so step cost does not grow with world size.

Rendering cost grows with the triangles loaded, so only the 3 x 3 tiles around the vehicle live in
pybullet; they are swapped when the vehicle crosses a tile border. Tile (i, j) covers
[i L, (i+1) L] x [j L, (j+1) L] and samples the terrain on its own closed grid, so two neighbours
evaluate the same border points of the same continuous function: the seabed has no seams.

A tile is painted with its landscape's texture, or texel by texel from the region map where it
straddles a border: the missions' region discs are often smaller than a tile.

Collision checks and altitude use :class:`HeightCache` — bilinear interpolation of those same tile
samples — so what the vehicle hits is what the camera shows, and no pybullet query is needed for it.
"""

from __future__ import annotations

import math
import os
import tempfile
from collections import OrderedDict
from pathlib import Path

import cv2
import numpy as np

from sim._bullet import p
from sim.terrain import REGION_KINDS, Terrain, value_noise

TILE_TEXELS = 128
"""Texels along a tile's edge (the landscape sheets' size): 0.4 m each on a 48 m tile."""
SEABED_RGB = {"plain": (0.92, 0.86, 0.66), "hill": (0.46, 0.43, 0.40), "canyon": (0.66, 0.50, 0.40)}
"""Albedo of each landscape: pale sand, dark rock, reddish-brown rock."""


def _read_texture(path: Path) -> np.ndarray:
    """A texture file as BGR pixels: an unreadable one fails here, not as a shape mismatch in np.stack."""
    image = cv2.imread(str(path))
    if image is None:
        raise FileNotFoundError(f"cannot read the seabed texture {path}")
    return image


def seabed_texture_files(size: int = 128) -> dict[str, Path]:
    """Speckled seabed textures, one PNG per landscape, written once to a cache folder in the system
    temp dir (pybullet loads textures from files only). Deterministic: fixed noise seeds."""
    folder = Path(tempfile.gettempdir()) / f"oceanplan-sim-textures-{size}"
    files = {kind: folder / f"{kind}.png" for kind in REGION_KINDS}
    if all(f.exists() for f in files.values()):
        return files
    folder.mkdir(parents=True, exist_ok=True)
    u = np.arange(size, dtype=float)
    gx, gy = np.meshgrid(u, u)
    for k, kind in enumerate(REGION_KINDS):
        grain = 0.55 * value_noise(gx, gy, 1.5, 40 + k) + 0.45 * value_noise(gx, gy, 9.0, 50 + k)
        rgb = np.clip(np.array(SEABED_RGB[kind]) * (0.8 + 0.25 * grain)[..., None], 0, 1)
        tmp = files[kind].with_suffix(f".{os.getpid()}.tmp.png")
        cv2.imwrite(str(tmp), (rgb[..., ::-1] * 255).astype(np.uint8))
        tmp.replace(files[kind])  # atomic: parallel processes never load a half-written file
    return files


class HeightCache:
    """Tile sample grids (``grid[iy, ix]``), computed on first use and kept for the last ``keep``
    tiles. :meth:`height_at` is scalar pure Python: it runs a few times per physics sub-step."""

    def __init__(self, terrain: Terrain, tile_m: float, samples: int, keep: int = 36):
        self.terrain = terrain
        self.tile_m = float(tile_m)
        self.samples = int(samples)
        self.spacing_m = self.tile_m / (self.samples - 1)
        self.keep = keep
        self._grids: OrderedDict[tuple[int, int], tuple[np.ndarray, list]] = OrderedDict()
        self._last: tuple[tuple[int, int], list] | None = None

    def tile_of(self, x: float, y: float) -> tuple[int, int]:
        return (math.floor(x / self.tile_m), math.floor(y / self.tile_m))

    def _entry(self, key: tuple[int, int]) -> tuple[np.ndarray, list]:
        entry = self._grids.get(key)
        if entry is None:
            i, j = key
            xs = np.linspace(i * self.tile_m, (i + 1) * self.tile_m, self.samples)
            ys = np.linspace(j * self.tile_m, (j + 1) * self.tile_m, self.samples)
            gx, gy = np.meshgrid(xs, ys)
            g = self.terrain.height(gx, gy)
            entry = (g, g.tolist())  # the list copy makes scalar lookups several times faster
            self._grids[key] = entry
            if len(self._grids) > self.keep:
                self._grids.popitem(last=False)
        else:
            self._grids.move_to_end(key)
        return entry

    def grid(self, key: tuple[int, int]) -> np.ndarray:
        """Heights of tile ``key`` as an array ``[iy, ix]`` (shared border rows/columns with neighbours)."""
        return self._entry(key)[0]

    def height_at(self, x: float, y: float) -> float:
        """Seabed z under (x, y), interpolated like the streamed mesh."""
        L = self.tile_m
        i, j = math.floor(x / L), math.floor(y / L)
        last = self._last
        if last is not None and last[0] == (i, j):
            g = last[1]
        else:
            g = self._entry((i, j))[1]
            self._last = ((i, j), g)
        fx = (x - i * L) / self.spacing_m
        fy = (y - j * L) / self.spacing_m
        n = self.samples - 2
        a, b = min(int(fx), n), min(int(fy), n)
        fx, fy = fx - a, fy - b
        row0, row1 = g[b], g[b + 1]
        h0 = row0[a] + fx * (row0[a + 1] - row0[a])
        h1 = row1[a] + fx * (row1[a + 1] - row1[a])
        return h0 + fy * (h1 - h0)


class TileStreamer:
    """Keeps the 3 x 3 tiles around the vehicle loaded as pybullet heightfields.

    Finite terrains (``terrain.bounds`` with ``terrain.finite``) only load tiles that overlap them.
    ``loads`` and ``unloads`` count tile swaps (tests and benchmarks read them). pybullet keeps a
    removed heightfield's memory until the simulation is reset: the owner resets it now and then
    (see :meth:`sim.world.OceanWorld._build_bullet`).
    """

    def __init__(self, client: int, cache: HeightCache):
        self.client = client
        self.cache = cache
        self._texture_files = seabed_texture_files()
        self._textures: dict[str | tuple[int, int], int] = {}
        self._sheets: np.ndarray | None = None
        self.bodies: dict[tuple[int, int], int] = {}
        self.centre: tuple[int, int] | None = None
        self.loads = 0
        self.unloads = 0

    def _exists(self, key: tuple[int, int]) -> bool:
        if not self.cache.terrain.finite:
            return True
        x0, y0, x1, y1 = self.cache.terrain.bounds
        L = self.cache.tile_m
        i, j = key
        return i * L < x1 and (i + 1) * L > x0 and j * L < y1 and (j + 1) * L > y0

    def update(self, x: float, y: float) -> bool:
        """Load/unload tiles if (x, y) lies in a new tile; returns whether anything changed."""
        centre = self.cache.tile_of(x, y)
        if centre == self.centre:
            return False
        self.centre = centre
        wanted = {(centre[0] + di, centre[1] + dj) for di in (-1, 0, 1) for dj in (-1, 0, 1)}
        wanted = {k for k in wanted if self._exists(k)}
        for key in [k for k in self.bodies if k not in wanted]:
            p.removeBody(self.bodies.pop(key), physicsClientId=self.client)
            self.unloads += 1
        for key in sorted(wanted - set(self.bodies)):
            self.bodies[key] = self._load(key)
            self.loads += 1
        return True

    def forget(self) -> None:
        """Drop all bodies and textures after the pybullet simulation was reset (counters stay)."""
        self.bodies.clear()
        self._textures.clear()
        self.centre = None

    def _load(self, key: tuple[int, int]) -> int:
        g = self.cache.grid(key)
        n, L, s = self.cache.samples, self.cache.tile_m, self.cache.spacing_m
        lo, hi = float(g.min()), float(g.max())
        shape = p.createCollisionShape(
            p.GEOM_HEIGHTFIELD,
            meshScale=[s, s, 1.0],
            heightfieldData=g.ravel().tolist(),
            numHeightfieldRows=n,
            numHeightfieldColumns=n,
            physicsClientId=self.client,
        )
        i, j = key
        body = p.createMultiBody(
            0, shape, basePosition=[(i + 0.5) * L, (j + 0.5) * L, 0.5 * (lo + hi)], physicsClientId=self.client
        )
        p.changeVisualShape(body, -1, textureUniqueId=self._texture(key), physicsClientId=self.client)
        return body

    def _texture(self, key: tuple[int, int]) -> int:
        """The tile's texture: its landscape's, or where the tile straddles a region border, one painted texel
        by texel from the region map (a scenario's region discs are often smaller than a tile)."""
        kinds = self._texel_kinds(key)
        first = int(kinds.flat[0])
        if (kinds == first).all():
            kind = REGION_KINDS[first]
            if kind not in self._textures:  # loaded on first use: a navigate course needs only one
                self._textures[kind] = p.loadTexture(str(self._texture_files[kind]), physicsClientId=self.client)
            return self._textures[kind]
        if key not in self._textures:
            if self._sheets is None:
                self._sheets = np.stack([_read_texture(self._texture_files[k]) for k in REGION_KINDS])
            sheets = self._sheets
            n = kinds.shape[0]
            rgb = sheets[kinds, np.arange(n)[:, None], np.arange(n)[None, :]]
            with tempfile.TemporaryDirectory(prefix="oceanplan-tile-") as folder:  # pybullet loads files only
                path = Path(folder) / "tile.png"
                cv2.imwrite(str(path), rgb)
                self._textures[key] = p.loadTexture(str(path), physicsClientId=self.client)
        return self._textures[key]

    def _texel_kinds(self, key: tuple[int, int]) -> np.ndarray:
        """Region index at the centre of every texel of tile ``key``, in texture order."""
        L, i, j = self.cache.tile_m, *key
        u = (np.arange(TILE_TEXELS) + 0.5) / TILE_TEXELS
        gx, gy = np.meshgrid(i * L + u * L, j * L + u * L)
        # pybullet lays a heightfield's texture with u running against x (measured: painted this way,
        # 99.8 % of seabed pixels in the mission worlds show their region's colour, against 78 % per tile)
        return np.asarray(self.cache.terrain.region(gx, gy), int)[:, ::-1]
