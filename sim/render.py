"""What the vehicle's camera sees, and pictures for people (top-down map, GIF/MP4).

The camera renders with pybullet's TinyRenderer (CPU, deterministic) and then applies a simple
underwater image model, per pixel, using the depth buffer:

* sunlight at the lit surface falls off with its depth, exp(z / light_depth_m): a shallow plain is
  bright, a deep hill dark;
* along the line of sight the water absorbs red fastest, then green and blue (Jerlov-like ratios),
  and scatters a blue-green veil in, so colours fade to water within the visibility range;
* the vehicle's lamp adds light that fades within a few metres, so close objects keep their colours.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim._bullet import p


@dataclass(frozen=True)
class WaterOptics:
    """Parameters of the underwater look."""

    visibility_m: float = 25.0
    """Distance at which the green channel keeps about 15% of its contrast."""
    light_depth_m: float = 30.0
    """Depth over which sunlight falls to 1/e."""
    lamp: float = 0.6
    lamp_range_m: float = 8.0
    water_rgb: tuple[float, float, float] = (0.10, 0.50, 0.60)
    absorption: tuple[float, float, float] = (1.8, 0.85, 0.75)
    """Relative extinction of red, green, blue (times 2.2 / visibility_m, per metre)."""


class Camera:
    """A forward camera of a fixed size; ``capture`` returns RGB uint8 (H, W, 3) and distance (m)."""

    def __init__(
        self,
        client: int,
        width: int = 64,
        height: int = 64,
        fov_deg: float = 70.0,
        optics: WaterOptics = WaterOptics(),
        near_m: float = 0.1,
    ):
        self.client, self.width, self.height, self.optics = client, int(width), int(height), optics
        self.near, self.far = near_m, 2.0 * optics.visibility_m
        self.proj = p.computeProjectionMatrixFOV(fov_deg, self.width / self.height, self.near, self.far)
        t = math.tan(math.radians(fov_deg) / 2.0)
        xs = (2.0 * (np.arange(self.width) + 0.5) / self.width - 1.0) * t * self.width / self.height
        ys = (1.0 - 2.0 * (np.arange(self.height) + 0.5) / self.height) * t
        self._yn = ys.astype(np.float32)[:, None]  # (H, 1): the camera never rolls, so a ray's
        self._row_norm = np.sqrt(1.0 + self._yn**2)  # vertical direction depends on its row only
        self._norm = np.sqrt(1.0 + xs.astype(np.float32)[None, :] ** 2 + self._yn**2)
        self._ext = -np.array(optics.absorption, np.float32) * (2.2 / optics.visibility_m)
        self._water = np.array(optics.water_rgb, np.float32)

    @staticmethod
    def frame(yaw: float, pitch: float) -> tuple[tuple[float, float, float], ...]:
        """Forward, right and up unit vectors for a camera at ``yaw``, ``pitch`` (+ up)."""
        cp, sp, cy, sy = math.cos(pitch), math.sin(pitch), math.cos(yaw), math.sin(yaw)
        return (cp * cy, cp * sy, sp), (sy, -cy, 0.0), (-cy * sp, -sy * sp, cp)

    def _render(self, eye, yaw: float, pitch: float, flags: int):
        fwd, _, up = self.frame(yaw, pitch)
        target = [eye[0] + fwd[0], eye[1] + fwd[1], eye[2] + fwd[2]]
        view = p.computeViewMatrix(list(eye), target, list(up))
        return p.getCameraImage(
            self.width,
            self.height,
            view,
            self.proj,
            renderer=p.ER_TINY_RENDERER,
            shadow=0,
            lightDirection=[0.3, 0.2, 1.0],
            lightAmbientCoeff=0.55,
            lightDiffuseCoeff=0.6,
            lightSpecularCoeff=0.0,
            flags=flags,
            physicsClientId=self.client,
        )

    def raw(self, eye, yaw: float, pitch: float):
        """The pybullet render only: (rgba uint8 (H, W, 4), depth buffer (H, W)); benchmarks time it."""
        _, _, rgba, depth, _ = self._render(eye, yaw, pitch, p.ER_NO_SEGMENTATION_MASK)
        return rgba, depth

    def segment(self, eye, yaw: float, pitch: float) -> tuple[np.ndarray, np.ndarray]:
        """Ground-truth labels: pybullet body id per pixel (-1: water) and distance along each ray (m)."""
        _, _, _, buf, seg = self._render(eye, yaw, pitch, 0)
        buf = np.asarray(buf, np.float32).reshape(self.height, self.width)
        zlin = (self.far * self.near) / (self.far - (self.far - self.near) * buf)
        return np.asarray(seg).reshape(self.height, self.width), zlin * self._norm

    def capture(
        self, eye, yaw: float, pitch: float, rng: np.random.Generator | None = None, noise_std: float = 0.0
    ) -> tuple[np.ndarray, np.ndarray]:
        """Render and apply the water model. Distance is metres along each pixel's ray (``far`` where
        nothing was hit). ``rng``/``noise_std`` add seeded Gaussian pixel noise (in 0-255 units)."""
        rgba, buf = self.raw(eye, yaw, pitch)
        buf = np.asarray(buf, np.float32).reshape(self.height, self.width)
        n, f = self.near, self.far
        zlin = (f * n) / (f - (f - n) * buf)
        dist = zlin * self._norm
        fwd, _, up = self.frame(yaw, pitch)
        o = self.optics
        rise = fwd[2] + self._yn * up[2]  # (H, 1) vertical component per unit forward depth
        light = np.exp(np.minimum(eye[2] + zlin * rise, 0.0) * (1.0 / o.light_depth_m))
        light += o.lamp * np.exp(dist * (-1.0 / o.lamp_range_m))
        light *= 1.4
        trans = np.exp(dist[..., None] * self._ext)
        miss = buf >= 0.9999
        trans[miss] = 0.0
        elev = np.clip(rise / self._row_norm, -0.6, 1.0)
        veil = (255.0 * math.exp(min(eye[2], 0.0) / o.light_depth_m)) * (0.75 + 0.5 * elev)[..., None] * self._water
        colour = np.asarray(rgba).reshape(self.height, self.width, 4)[..., :3]
        out = veil + trans * (colour * light[..., None] - veil)
        if rng is not None and noise_std > 0:
            out += _noise(rng, out.shape) * np.float32(noise_std)
        dist[miss] = self.far
        return np.clip(out, 0, 255).astype(np.uint8), dist


_BANK = np.random.default_rng(20261213).standard_normal(1 << 17, dtype=np.float32)


def _noise(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    """Unit Gaussian pixel noise: a window of a fixed bank at an offset drawn from ``rng`` — seeded
    like everything else, and ~30x cheaper than drawing every pixel."""
    size = int(np.prod(shape))
    if size > _BANK.size:
        return rng.standard_normal(shape, dtype=np.float32)
    start = int(rng.integers(0, _BANK.size - size + 1))
    return _BANK[start : start + size].reshape(shape)
