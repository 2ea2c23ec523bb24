"""Render the shipped reference images from the simulator: `python -m oceanplan.perception.make_references`.

The paper gives its VLM reference images of each object and landscape. Ours are rendered here, once,
and committed: per object class a sheet of 64x64 views (rows: plain, canyon, hill seabed, so sunlight
and veil vary with depth; columns: ranges and sides) whose alpha channel is the object's mask, found
by rendering a twin world without the object; a sheet of bare landscapes; and a sheet of bare seabed
views looking down as the sense action's seabed frames do, from near the seabed and from a cruise
depth, which the landscape model learns from: first in one-landscape worlds, then in procedural worlds
(development seeds), whose plains sink by up to 8 m toward the canyons and would otherwise look, darker,
like canyon rock.
`references.json` records each view's true distance and box, the shape model the detector calibrates
'close' from. Where each class's views are taken from (`view_range_m`, `aim_m`) is in its knowledge entry.

A class added as data (a knowledge entry and a scenario shape, see the README's "Adding a target class")
gets its own folder: `--kind NAME --scenario FILE --knowledge FILE --out DIR` renders only its sheet and
records, from an object of that kind in the scenario file.

Only this script and the oracle touch the simulator; the embedded detector reads the PNGs.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from oceanplan.config import MotionConfig
from oceanplan.errors import InputError, add_debug, cli_main
from oceanplan.perception.classes import ObjectClass, object_classes
from oceanplan.perception.landscape import SEABED_EDGE
from oceanplan.perception.references import REFERENCE_DIR
from sim import OceanWorld
from sim.objects import ObjectSpec
from sim.procedural import generate
from sim.scenario import Scenario, Start, load
from sim.sensors import NO_NOISE
from sim.shapes import ShapeSpec
from sim.terrain import REGION_KINDS, RegionDisc

LANDSCAPES = ("plain", "canyon", "hill")
FRAME = (64, 64)
FOV_DEG = 80.0
VIEWS_PER_LANDSCAPE = 16
SEABED_PITCH_DEG = MotionConfig().seabed_pitch_deg
"""The sense action's seabed frames look down this far: the seabed references are rendered the same way."""


def views(cls: ObjectClass) -> list[tuple[float, float, float, float, float]]:
    """Fixed, evenly spread views of a class over its `view_range_m`: (range m, side deg, image offset right
    deg, up deg, height m)."""
    rng = np.random.default_rng(sum(map(ord, cls.name)))
    near, far = cls.view_range_m
    return [
        (
            near + (far - near) * (k + rng.uniform()) / VIEWS_PER_LANDSCAPE,
            360.0 * k / VIEWS_PER_LANDSCAPE,
            rng.uniform(-30, 30),
            rng.uniform(-22, 22),
            rng.uniform(0.5, 4.0),
        )
        for k in range(VIEWS_PER_LANDSCAPE)
    ]


_PNG = [cv2.IMWRITE_PNG_COMPRESSION, 9]


def aim(
    world: OceanWorld,
    target: tuple[float, float, float],
    range_m: float,
    side_deg: float,
    right_deg: float = 0.0,
    up_deg: float = 0.0,
    height_m: float = 1.0,
) -> None:
    """Put the camera `range_m` from `target` (horizontally, on the side at azimuth `side_deg`, `height_m`
    above it) so that the target appears `right_deg` right of and `up_deg` above the image centre."""
    tx, ty, tz = target
    a = math.radians(side_deg)
    x, y = tx + range_m * math.cos(a), ty + range_m * math.sin(a)
    z = min(max(tz + height_m, world.heights.height_at(x, y) + 1.5), -1.0)
    yaw = math.atan2(ty - y, tx - x) + math.radians(right_deg)
    pitch = math.atan2(tz - z, range_m) - math.radians(up_deg)
    world.set_pose(x, y, z, yaw, pitch)


def target_point(
    world: OceanWorld, name: str, classes: tuple[ObjectClass, ...] | None = None
) -> tuple[float, float, float]:
    """Where to look at an object: its origin raised by its class's `aim_m` (ground truth; the classes of
    the shipped knowledge file by default)."""
    o = next(o for o in world.ground_truth().objects if o.name == name)
    return o.x, o.y, o.z + next(c.aim_m for c in (object_classes() if classes is None else classes) if c.name == o.kind)


def reference_world(kind: str | None, landscape: str, seed: int = 5, shape: ShapeSpec | None = None) -> OceanWorld:
    """A noise-free world of one landscape with one object (or none) at (200, 200), of `shape` when given:
    its twin without the object renders the same pixels exactly where the object is not, and noise-free PNGs
    stay small (the colour models add the camera's noise when they learn)."""
    objects = () if kind is None else (ObjectSpec(kind, kind, 200.0, 200.0, yaw=0.3, shape=shape),)
    return OceanWorld(
        Scenario(
            name=f"reference-{kind}-{landscape}",
            seed=seed,
            size_m=400.0,
            start=Start(120.0, 120.0, 1.0),
            regions=(RegionDisc(landscape, 200.0, 200.0, 900.0),),
            objects=objects,
            noise=NO_NOISE,
            camera_size=FRAME,
            camera_fov_deg=FOV_DEG,
        )
    )


def object_sheet(cls: ObjectClass, shape: ShapeSpec | None = None) -> tuple[np.ndarray, list[dict]]:
    """RGBA sheet (rows: landscapes, columns: views) and the record of each view, of the simulator's object
    of the class (built in, or of `shape`)."""
    kind, w, h = cls.name, *FRAME
    spread = views(cls)
    sheet = np.zeros((h * len(LANDSCAPES), w * len(spread), 4), np.uint8)
    records = []
    for row, landscape in enumerate(LANDSCAPES):
        world, bare = reference_world(kind, landscape, shape=shape), reference_world(None, landscape)
        try:
            target = target_point(world, kind, (cls,))
            for col, view in enumerate(spread):
                for wd in (world, bare):
                    aim(wd, target, *view)
                rgb, empty = world.camera().rgb, bare.camera().rgb
                seen = world.objects_in_view()
                if not seen:  # a far glider can fall between pixels: that cell stays blank, unrecorded
                    continue
                mask = np.any(rgb != empty, axis=2) & _box_mask(seen, FRAME)
                sheet[row * h : (row + 1) * h, col * w : (col + 1) * w] = np.dstack([rgb, 255 * mask.astype(np.uint8)])
                records.append(
                    {
                        "kind": kind,
                        "landscape": landscape,
                        "row": row,
                        "col": col,
                        "distance_m": round(seen[0].distance_m, 2),
                        "bbox": list(seen[0].bbox),
                        "pixels": int(mask.sum()),
                    }
                )
        finally:
            world.close()
            bare.close()
    return sheet, records


def _box_mask(seen, frame: tuple[int, int]) -> np.ndarray:
    """Pixels inside the ground-truth box (the object's own pixels within the visibility range)."""
    mask = np.zeros((frame[1], frame[0]), bool)
    for v in seen:
        x0, y0, x1, y1 = v.bbox
        mask[y0 : y1 + 1, x0 : x1 + 1] = True
    return mask


LANDSCAPE_VIEWS = 48
"""Bare views per landscape, at seeded spots over four worlds (seeds), headings, heights and pitches."""
SEABED_VIEWS = 96
"""Bare seabed views per landscape, half near the seabed and half from a cruise depth; the sheet stores
them at the landscape model's SEABED_EDGE (small)."""
CRUISE_DEPTH_M = (3.0, 12.0)
"""Depths the cruise-depth seabed views are taken from: the missions hold their launch depth, so the
altitude is what the terrain makes it (a plain a few metres below, a canyon floor 15-20 m, a hill 5-30 m)."""
MIN_ALTITUDE_M = 2.0


def landscape_sheet(seabed_pitch_deg: float | None = None, views: int = LANDSCAPE_VIEWS) -> np.ndarray:
    """RGB sheet of bare landscape views (rows: landscapes, columns: views): level-ish views at random
    pitches, or with `seabed_pitch_deg` a level vehicle's views looking that far down (the sense action's
    seabed frames), half of them 1-10 m above the seabed and half from a CRUISE_DEPTH_M depth."""
    w, h = FRAME
    sheet = np.zeros((h * len(LANDSCAPES), w * views, 3), np.uint8)
    for row, landscape in enumerate(LANDSCAPES):
        rng = np.random.default_rng(row if seabed_pitch_deg is None else row + len(LANDSCAPES))
        for seed in (5, 6, 7, 8):
            world = reference_world(None, landscape, seed)
            try:
                for col in range(seed - 5, views, 4):
                    x, y, z = _spot(world, rng, cruise=seabed_pitch_deg is not None and col % 8 >= 4)
                    yaw, pitch = rng.uniform(-math.pi, math.pi), math.radians(rng.uniform(-30, 8))
                    if seabed_pitch_deg is None:
                        world.set_pose(x, y, z, yaw, pitch)
                        rgb = world.camera().rgb
                    else:
                        world.set_pose(x, y, z, yaw, 0.0)
                        rgb = world.camera(pitch_offset=math.radians(seabed_pitch_deg)).rgb
                    sheet[row * h : (row + 1) * h, col * w : (col + 1) * w] = rgb
            finally:
                world.close()
    return sheet


PROCEDURAL_SEABED = (("wreck", 2000), ("wreck", 2001), ("glider-reef", 2000), ("glider-reef", 2001))
"""Procedural worlds (development seeds, those the verifier trains on) that add seabed views."""
PROCEDURAL_SEABED_VIEWS = 48
"""Seabed views per landscape from those worlds, spread evenly over them."""
SPOT_TRIES = 400
"""Random spots tried per view wanted before a world is judged to hold too little of a landscape."""
UNIFORM_M = 12.0
"""A procedural view is kept only if the landscape is the same this far around the spot below: it labels
the whole frame."""


def one_landscape(world: OceanWorld, x: float, y: float, radius_m: float = UNIFORM_M) -> str | None:
    """The terrain's landscape (a REGION_KINDS name) at (x, y) if it is the same on a ring of `radius_m`
    around, else None: a frame looking down there shows that landscape alone."""
    ring = radius_m * np.exp(1j * np.linspace(0.0, 2 * math.pi, 8, endpoint=False))
    kinds = world.terrain.region(np.r_[x, x + ring.real], np.r_[y, y + ring.imag])
    return None if (kinds != kinds[0]).any() else REGION_KINDS[int(kinds[0])]


def procedural_seabed_sheet(views: int = PROCEDURAL_SEABED_VIEWS) -> np.ndarray:
    """RGB sheet (rows: LANDSCAPES) of seabed frames in PROCEDURAL_SEABED's worlds without their objects,
    half from 1-10 m above the seabed and half from the worlds' cruise depth, at seeded spots whose landscape
    (the terrain's own region) is uniform within UNIFORM_M."""
    w, h = FRAME
    sheet = np.zeros((h * len(LANDSCAPES), w * views, 3), np.uint8)
    filled = dict.fromkeys(LANDSCAPES, 0)
    for k, (family, seed) in enumerate(PROCEDURAL_SEABED):
        scen = generate(family, seed)
        world = OceanWorld(
            dataclasses.replace(scen, objects=(), noise=NO_NOISE, camera_size=FRAME, camera_fov_deg=FOV_DEG), seed
        )
        rng, quota = np.random.default_rng([seed, k]), views * (k + 1) // len(PROCEDURAL_SEABED)
        try:
            for _ in range(SPOT_TRIES * views):
                if all(n >= quota for n in filled.values()):
                    break
                x, y = rng.uniform(100.0, scen.size_m - 100.0, 2)
                landscape = one_landscape(world, x, y)
                if landscape is None or filled[landscape] >= quota:
                    continue
                col = filled[landscape]
                ground = world.heights.height_at(x, y)
                z = min(ground + rng.uniform(1.0, 10.0), -1.0) if col % 2 else -scen.start.depth_m
                if z - ground < MIN_ALTITUDE_M:
                    continue
                world.set_pose(x, y, z, rng.uniform(-math.pi, math.pi), 0.0)
                row = LANDSCAPES.index(landscape)
                rgb = world.camera(pitch_offset=math.radians(SEABED_PITCH_DEG)).rgb
                sheet[row * h : (row + 1) * h, col * w : (col + 1) * w] = rgb
                filled[landscape] += 1
            else:
                short = ", ".join(kind for kind, n in filled.items() if n < quota)
                raise RuntimeError(f"{family} world {seed} holds too little {short} for its seabed views")
        finally:
            world.close()
    return sheet


def _spot(world: OceanWorld, rng: np.random.Generator, cruise: bool) -> tuple[float, float, float]:
    """A seeded camera spot 1-10 m above the seabed, or (`cruise`) at a cruise depth at least
    MIN_ALTITUDE_M above it."""
    while True:
        x, y = 200.0 + rng.uniform(-150, 150, size=2)
        ground = world.heights.height_at(x, y)
        if not cruise:
            return x, y, min(ground + rng.uniform(1.0, 10.0), -1.0)
        z = -rng.uniform(*CRUISE_DEPTH_M)
        if z - ground >= MIN_ALTITUDE_M:
            return x, y, z


def _write_sheets(out: Path, classes: tuple[ObjectClass, ...], shape: ShapeSpec | None = None) -> dict[str, Any]:
    """Write each class's `<name>.png` into `out`; the record of a references.json listing their views."""
    out.mkdir(parents=True, exist_ok=True)
    record: dict[str, Any] = {"frame": list(FRAME), "fov_deg": FOV_DEG, "objects": []}
    for cls in classes:
        sheet, seen = object_sheet(cls, shape)
        cv2.imwrite(str(out / f"{cls.name}.png"), cv2.cvtColor(sheet, cv2.COLOR_RGBA2BGRA), _PNG)
        record["objects"] += seen
    return record


def write_class(out: Path, cls: ObjectClass, shape: ShapeSpec) -> dict:
    """A class's own references folder: `<name>.png` and `references.json`, rendered from `shape`."""
    record = _write_sheets(out, (cls,), shape)
    (out / "references.json").write_text(json.dumps(record, indent=1) + "\n")
    return record


def write_references(out: Path = REFERENCE_DIR, classes: tuple[ObjectClass, ...] | None = None) -> dict:
    """Write `<class>.png` of `classes` (default: the shipped knowledge file's), `landscapes.png`, `seabed.png`
    and `references.json` into `out`; returns the record."""
    record = _write_sheets(out, object_classes() if classes is None else classes)
    record |= {"landscapes": list(LANDSCAPES), "seabed_pitch_deg": SEABED_PITCH_DEG}
    cv2.imwrite(str(out / "landscapes.png"), cv2.cvtColor(landscape_sheet(), cv2.COLOR_RGB2BGR), _PNG)
    seabed = np.hstack([landscape_sheet(SEABED_PITCH_DEG, SEABED_VIEWS), procedural_seabed_sheet()])
    seabed = cv2.resize(
        seabed,
        (seabed.shape[1] * SEABED_EDGE // FRAME[0], seabed.shape[0] * SEABED_EDGE // FRAME[1]),
        interpolation=cv2.INTER_AREA,
    )
    cv2.imwrite(str(out / "seabed.png"), cv2.cvtColor(seabed, cv2.COLOR_RGB2BGR), _PNG)
    (out / "references.json").write_text(json.dumps(record, indent=1) + "\n")
    return record


@cli_main
def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=REFERENCE_DIR, help="folder for the PNGs and references.json")
    parser.add_argument("--kind", help="render only this class, from its shape in --scenario, into its own --out")
    parser.add_argument("--scenario", help="a scenario file whose [shapes] gives --kind's shape")
    parser.add_argument("--knowledge", default="", help="the knowledge file with --kind's entry (default: shipped)")
    add_debug(parser)
    args = parser.parse_args(argv)
    if args.kind:
        cls, shape = _added_class(args.kind, args.knowledge, args.scenario)
        record = write_class(args.out, cls, shape)
        print(f"wrote {len(record['objects'])} views of {args.kind} to {args.out}")
        return 0
    record = write_references(args.out)
    print(f"wrote {len(record['objects'])} object views and {len(LANDSCAPES)} landscapes to {args.out}")
    return 0


def _added_class(kind: str, knowledge: str, scenario: str | None) -> tuple[ObjectClass, ShapeSpec]:
    """The class `kind` of `knowledge` and its shape in the `scenario` file."""
    cls = next((c for c in object_classes(knowledge) if c.name == kind), None)
    if cls is None:
        raise InputError(f"no <target name={kind!r}> in the knowledge file", where=knowledge or "--knowledge")
    if not scenario:
        raise InputError("--kind needs --scenario, a scenario file whose [shapes] gives its shape", where="--scenario")
    shape = next((o.shape for o in load(scenario).objects if o.kind == kind and o.shape), None)
    if shape is None:
        raise InputError(f"no object of kind {kind!r} with a [shapes.{kind}] table", where=scenario)
    return cls, shape


if __name__ == "__main__":
    raise SystemExit(main())
