"""The paper's three objects, built from pybullet primitives with looks a camera can tell apart, and any
other kind whose shape a scenario gives as data (:mod:`sim.shapes`).

* **warship** — an aborted wreck: a 36 m dark grey hull with a pointed bow, a lighter superstructure,
  a funnel, a gun turret and rust, heeled over and sunk into the sand, its stern broken off.
* **glider** — a 2.1 m yellow torpedo with swept wings and a black tail fin; it can follow a slow
  scripted loop of waypoints (and the moving-obstacle fault drives it across the AUV's path).
* **coral reef** — a cluster of pink, orange and purple blobs and branches on the seabed.

Each object is one static multibody (a base and fixed links), so a single id moves it, colours it
and answers ray tests. :data:`BUILDERS` maps each built-in kind to the function that makes its parts; a
spec's ``shape`` (data) wins over it.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from sim._bullet import p
from sim.ranges import MAX_DEPTH_M, at_least, finite, inside, within
from sim.shapes import ShapeSpec

OBJECT_KINDS = ("warship", "glider", "coral_reef")
"""The kinds built here in code; a scenario may add others as data (a shape)."""

RADIUS_M = {"warship": 19.0, "glider": 1.2, "coral_reef": 5.5}
"""Bounding-sphere radius (m) of each kind of object as built here."""
LIFT_M = {"warship": 1.6, "glider": 4.0, "coral_reef": 0.0}
"""Height (m) of each kind's origin above the seabed when its spec leaves ``z`` None."""


@dataclass(frozen=True)
class ObjectSpec:
    """An object in a scenario. ``z`` None puts it on the seabed (the glider 4 m above it, a shape its
    ``lift_m``); ``path`` is a loop of (x, y) waypoints the object visits at ``speed_mps`` after its start.
    ``kind`` is one of OBJECT_KINDS, or any name when ``shape`` gives its parts (:func:`sim.spec.validate`)."""

    kind: str
    name: str
    x: float = field(metadata=inside())
    y: float = field(metadata=inside())
    z: float | None = field(default=None, metadata=within(-MAX_DEPTH_M, 0.0))
    yaw: float = field(default=0.0, metadata=finite(key="yaw_deg"))
    path: tuple[tuple[float, float], ...] = field(default=(), metadata=finite())
    speed_mps: float = field(default=0.3, metadata=at_least(0.0))
    shape: ShapeSpec | None = field(default=None, metadata={"apart": True})
    """The parts of a kind given as data; checked once per kind, under the scenario's ``shapes.KIND``."""


def radius_m(spec: ObjectSpec) -> float:
    """The bounding-sphere radius (m) of the object `spec` builds."""
    return spec.shape.radius_m if spec.shape else RADIUS_M[spec.kind]


def lift_m(spec: ObjectSpec) -> float:
    """Height (m) of its origin above the seabed when ``z`` is None."""
    return spec.shape.lift_m if spec.shape else LIFT_M[spec.kind]


@dataclass(frozen=True)
class ObjectState:
    """Ground truth of one object (evaluation and oracle perception only)."""

    name: str
    kind: str
    x: float
    y: float
    z: float
    yaw: float
    radius_m: float


_GREY, _LIGHT, _DARK, _RUST = (0.30, 0.32, 0.34, 1), (0.46, 0.48, 0.51, 1), (0.16, 0.16, 0.18, 1), (0.50, 0.26, 0.14, 1)
_YELLOW, _BLACK = (1.0, 0.82, 0.05, 1), (0.05, 0.05, 0.05, 1)
_CORAL = ((1.0, 0.42, 0.62, 1), (1.0, 0.55, 0.18, 1), (0.62, 0.30, 0.85, 1))

# a part: (geometry, size, local position, local roll-pitch-yaw, rgba); geometry box: half extents,
# sphere: (radius,), cylinder (along local z): (radius, length)
Part = tuple[str, tuple[float, ...], tuple[float, ...], tuple[float, ...], tuple]


def _warship_parts() -> list[Part]:
    along = (0.0, math.pi / 2, 0.0)  # cylinder axis along x
    parts: list[Part] = [
        ("box", (13.0, 2.8, 2.2), (2.0, 0, 0), (0, 0, 0), _GREY),
        ("box", (2.0, 2.0, 2.2), (15.0, 0, 0), (0, 0, math.pi / 4), _GREY),
        ("box", (4.0, 2.0, 1.8), (-1.0, 0, 4.0), (0, 0, 0), _LIGHT),
        ("box", (2.0, 1.6, 1.0), (-1.5, 0, 6.6), (0, 0, 0), _LIGHT),
        ("cylinder", (0.9, 4.0), (-7.0, 0, 4.2), (0, 0, 0), _DARK),
        ("box", (1.6, 1.6, 0.8), (9.0, 0, 3.0), (0, 0, 0), _DARK),
        ("cylinder", (0.2, 4.0), (11.5, 0, 3.2), along, _DARK),
        ("box", (3.0, 0.05, 1.0), (4.0, 2.82, 0.3), (0, 0, 0), _RUST),
        # the broken-off stern section, lying askew behind a gap
        ("box", (4.5, 2.6, 2.0), (-16.5, 0.8, -0.4), (0.25, 0.05, 0.35), _GREY),
    ]
    return parts


def _glider_parts() -> list[Part]:
    along = (0.0, math.pi / 2, 0.0)
    parts: list[Part] = [
        ("cylinder", (0.2, 1.7), (0, 0, 0), along, _YELLOW),
        ("sphere", (0.2,), (0.85, 0, 0), (0, 0, 0), _YELLOW),
        ("sphere", (0.16,), (-0.85, 0, 0), (0, 0, 0), _BLACK),
        ("box", (0.18, 0.8, 0.02), (-0.1, 0, 0), (0, 0, 0.35), _YELLOW),
        ("box", (0.18, 0.8, 0.02), (-0.1, 0, 0), (0, 0, -0.35), _YELLOW),
        ("box", (0.15, 0.02, 0.25), (-0.9, 0, 0.25), (0, 0, 0), _BLACK),
        ("cylinder", (0.015, 0.7), (-0.95, 0, 0.5), (0.0, -0.6, 0.0), _BLACK),
    ]
    return parts


def _reef_parts(name_seed: int, height_at) -> list[Part]:
    rng = np.random.default_rng(name_seed)
    parts: list[Part] = []
    for k in range(16):
        r, a = 4.0 * math.sqrt(rng.uniform()), rng.uniform(0, 2 * math.pi)
        dx, dy = r * math.cos(a), r * math.sin(a)
        ground = height_at(dx, dy)
        colour = _CORAL[k % 3]
        if k % 4 == 3:  # a branch
            length = rng.uniform(1.2, 2.4)
            parts.append(
                (
                    "cylinder",
                    (0.18, length),
                    (dx, dy, ground + 0.5 * length),
                    (rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), 0.0),
                    colour,
                )
            )
        else:
            rad = rng.uniform(0.45, 1.2)
            parts.append(("sphere", (rad,), (dx, dy, ground + 0.5 * rad), (0, 0, 0), colour))
    return parts


HeightAt = Callable[[float, float], float]
"""The seabed's height at an offset (dx, dy) from an object's origin, relative to the origin's ground."""
Built = tuple[list[Part], tuple[float, float]]
"""An object's parts and its (roll, pitch) as it lies."""

BUILDERS: dict[str, Callable[[int, HeightAt], Built]] = {
    "warship": lambda index, height_at: (_warship_parts(), (0.35, -0.07)),  # heeled over, bow down
    "glider": lambda index, height_at: (_glider_parts(), (0.0, 0.0)),
    "coral_reef": lambda index, height_at: (_reef_parts(1000 + index, height_at), (0.0, 0.0)),
}
"""Built-in kind -> its parts for the `index`-th object of a world (a reef's blobs are seeded by it)."""


def parts_of(spec: ObjectSpec, index: int, height_at: HeightAt) -> Built:
    """The parts and lie of the `index`-th object: its shape's, else its built-in kind's."""
    if spec.shape is not None:
        return [(q.geometry, q.size, q.at, q.rpy, (*q.rgba, 1.0)[:4]) for q in spec.shape.parts], (0.0, 0.0)
    return BUILDERS[spec.kind](index, height_at)


def _shape(client: int, part: Part) -> tuple[int, int]:
    geom, size, pos, rpy, rgba = part
    frame = dict(physicsClientId=client)
    orn = p.getQuaternionFromEuler(rpy)
    col = dict(collisionFramePosition=pos, collisionFrameOrientation=orn, **frame)
    vis = dict(visualFramePosition=pos, visualFrameOrientation=orn, rgbaColor=rgba, **frame)
    if geom == "box":
        return (
            p.createCollisionShape(p.GEOM_BOX, halfExtents=size, **col),
            p.createVisualShape(p.GEOM_BOX, halfExtents=size, **vis),
        )
    if geom == "sphere":
        return (
            p.createCollisionShape(p.GEOM_SPHERE, radius=size[0], **col),
            p.createVisualShape(p.GEOM_SPHERE, radius=size[0], **vis),
        )
    return (
        p.createCollisionShape(p.GEOM_CYLINDER, radius=size[0], height=size[1], **col),
        p.createVisualShape(p.GEOM_CYLINDER, radius=size[0], length=size[1], **vis),
    )


def _build(client: int, parts: list[Part], position, orientation) -> int:
    """One static multibody: the first part is the base, the others fixed links at its origin
    (each shape carries its own offset)."""
    shapes = [_shape(client, part) for part in parts]
    n = len(parts) - 1
    return p.createMultiBody(
        0,
        shapes[0][0],
        shapes[0][1],
        basePosition=position,
        baseOrientation=orientation,
        linkMasses=[0] * n,
        linkCollisionShapeIndices=[c for c, _ in shapes[1:]],
        linkVisualShapeIndices=[v for _, v in shapes[1:]],
        linkPositions=[[0, 0, 0]] * n,
        linkOrientations=[[0, 0, 0, 1]] * n,
        linkInertialFramePositions=[[0, 0, 0]] * n,
        linkInertialFrameOrientations=[[0, 0, 0, 1]] * n,
        linkParentIndices=[0] * n,
        linkJointTypes=[p.JOINT_FIXED] * n,
        linkJointAxis=[[0, 0, 1]] * n,
        physicsClientId=client,
    )


class SceneObject:
    """A built object: its pybullet body and (possibly moving) pose."""

    def __init__(self, client: int, spec: ObjectSpec, height_at, index: int):
        self.client, self.spec = client, spec
        ground = height_at(spec.x, spec.y)
        parts, (self.roll, self.pitch) = parts_of(
            spec, index, lambda dx, dy: height_at(spec.x + dx, spec.y + dy) - ground
        )
        self.radius_m = radius_m(spec)
        z = ground + lift_m(spec) if spec.z is None else spec.z
        self.start = (spec.x, spec.y, z)
        self.x, self.y, self.z, self.yaw = spec.x, spec.y, z, spec.yaw
        self._parts = parts
        self.body = -1
        self.build()
        self._linear: tuple[float, float, float, float, float] | None = None  # t0, x0, y0, vx, vy

    def build(self) -> None:
        """(Re)create the pybullet body at the current pose (after a simulation reset)."""
        self.body = _build(
            self.client,
            self._parts,
            [self.x, self.y, self.z],
            p.getQuaternionFromEuler([self.roll, self.pitch, self.yaw]),
        )

    def drive_across(self, t0: float, x0: float, y0: float, vx: float, vy: float) -> None:
        """Replace the scripted loop by a straight crossing from (x0, y0) at (vx, vy) from t0."""
        self._linear = (t0, x0, y0, vx, vy)

    def update(self, t: float) -> None:
        """Move to the scripted pose at sim time ``t`` (static objects stay put)."""
        if self._linear is not None:
            t0, x0, y0, vx, vy = self._linear
            self.x, self.y, self.yaw = x0 + vx * (t - t0), y0 + vy * (t - t0), math.atan2(vy, vx)
        elif self.spec.path:
            self.x, self.y, self.yaw = self._along_path(t)
        else:
            return
        p.resetBasePositionAndOrientation(
            self.body,
            [self.x, self.y, self.z],
            p.getQuaternionFromEuler([self.roll, self.pitch, self.yaw]),
            physicsClientId=self.client,
        )

    def _along_path(self, t: float) -> tuple[float, float, float]:
        pts = [self.start[:2], *self.spec.path, self.start[:2]]
        seg = [math.dist(a, b) for a, b in itertools.pairwise(pts)]
        s = (self.spec.speed_mps * t) % max(sum(seg), 1e-9)
        for (a, b), length in zip(itertools.pairwise(pts), seg):
            if s <= length and length > 0:
                f = s / length
                return (a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), math.atan2(b[1] - a[1], b[0] - a[0]))
            s -= length
        return (*self.start[:2], self.spec.yaw)

    def state(self) -> ObjectState:
        return ObjectState(self.spec.name, self.spec.kind, self.x, self.y, self.z, self.yaw, self.radius_m)
