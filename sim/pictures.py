"""Pictures for people: a top-down map of a world and camera frames as GIF, MP4 or WebM.

The map reads at a glance: landscapes in their colours (plain sand, hill dark rock, canyon red-brown),
hill-shaded and darkened with depth, objects marked and labelled, the trajectory drawn from a green
start dot to a red end dot, a legend and a scale bar. Drawn with OpenCV (already a dependency).

``python -m sim.pictures mission2 --out out/`` writes a map and a short camera GIF of a scripted run;
``--references`` adds :func:`reference_images` (what each object and landscape looks like).
"""

from __future__ import annotations

import argparse
import math
from fractions import Fraction
from pathlib import Path

import cv2
import numpy as np

from sim.exits import BadInput, add_debug, cli_main
from sim.seeds import seed_arg
from sim.terrain import REGION_KINDS

REGION_RGB = {"plain": (232, 214, 160), "hill": (110, 100, 92), "canyon": (176, 104, 76)}
OBJECT_RGB = {"warship": (60, 60, 70), "glider": (250, 205, 20), "coral_reef": (235, 70, 170)}
OTHER_RGB = (40, 200, 230)
"""The map's colour of a kind a scenario gives as a shape (drawn as a disc, as a reef is)."""


def _bgr(rgb) -> tuple[int, int, int]:
    return (int(rgb[2]), int(rgb[1]), int(rgb[0]))


def map_image(
    world, size_px: int = 800, extent: tuple[float, float, float, float] | None = None, legend: bool | None = None
) -> np.ndarray:
    """RGB uint8 (size_px, size_px, 3) top-down map of ``world`` (an OceanWorld) over ``extent``
    (x0, y0, x1, y1; default: the scenario's square). North is up. The legend box (default: on maps
    of 400 px and more) names the colours; smaller maps get only the scale bar."""
    x0, y0, x1, y1 = extent or world.terrain.bounds
    span = max(x1 - x0, y1 - y0)
    px = span / size_px
    xs = x0 + (np.arange(size_px) + 0.5) * px
    ys = y0 + span - (np.arange(size_px) + 0.5) * px
    gx, gy = np.meshgrid(xs, ys)
    h = world.terrain.height(gx, gy)
    kinds = world.terrain.region(gx, gy)
    base = np.array([REGION_RGB[k] for k in REGION_KINDS], float)[kinds]
    dzdx = np.gradient(h, axis=1) / px
    dzdy = -np.gradient(h, axis=0) / px
    shade = np.clip(0.75 + 0.6 * (-dzdx * 0.6 + dzdy * 0.6) / np.sqrt(1 + dzdx**2 + dzdy**2), 0.35, 1.2)
    depth_tone = np.clip(1.1 + h / 80.0, 0.35, 1.0)
    img = np.clip(base * (shade * depth_tone)[..., None], 0, 255).astype(np.uint8)
    canvas = np.ascontiguousarray(img[..., ::-1])

    def to_px(x, y):
        return int((x - x0) / px), int((y0 + span - y) / px)

    traj = world.trajectory
    if len(traj) == 1:  # a world that has not moved yet (a preview): the start and its heading
        c, yaw = to_px(*traj[0, 1:3]), float(traj[0, 6])
        tip = (int(c[0] + 28 * math.cos(yaw)), int(c[1] - 28 * math.sin(yaw)))
        cv2.arrowedLine(canvas, c, tip, (255, 255, 255), 4, cv2.LINE_AA, tipLength=0.35)
        cv2.arrowedLine(canvas, c, tip, (40, 40, 230), 2, cv2.LINE_AA, tipLength=0.35)
        cv2.circle(canvas, c, 7, (60, 200, 60), -1, cv2.LINE_AA)
    if len(traj) > 1:
        pts = np.array([to_px(x, y) for x, y in traj[:, 1:3]], np.int32)
        cv2.polylines(canvas, [pts], False, (255, 255, 255), 4, cv2.LINE_AA)
        cv2.polylines(canvas, [pts], False, (40, 40, 230), 2, cv2.LINE_AA)
        cv2.circle(canvas, tuple(pts[0]), 7, (60, 200, 60), -1, cv2.LINE_AA)
        cv2.circle(canvas, tuple(pts[-1]), 7, (40, 40, 230), -1, cv2.LINE_AA)
    scale = max(size_px / 120.0, 3.0)
    labels: list[tuple[int, int]] = []
    for obj in world.ground_truth().objects:
        c = to_px(obj.x, obj.y)
        colour = _bgr(OBJECT_RGB.get(obj.kind, OTHER_RGB))
        r = max(int(obj.radius_m / px), int(scale * 1.6))
        if obj.kind == "warship":
            d = (int(r * math.cos(obj.yaw)), int(-r * math.sin(obj.yaw)))
            cv2.line(canvas, (c[0] - d[0], c[1] - d[1]), (c[0] + d[0], c[1] + d[1]), (255, 255, 255), int(scale * 2.2))
            cv2.line(canvas, (c[0] - d[0], c[1] - d[1]), (c[0] + d[0], c[1] + d[1]), colour, int(scale * 1.4))
        elif obj.kind == "glider":
            tri = np.array([(c[0], c[1] - r), (c[0] - r, c[1] + r), (c[0] + r, c[1] + r)], np.int32)
            cv2.fillPoly(canvas, [tri], colour, cv2.LINE_AA)
            cv2.polylines(canvas, [tri], True, (0, 0, 0), 1, cv2.LINE_AA)
        else:
            cv2.circle(canvas, c, r, colour, -1, cv2.LINE_AA)
            cv2.circle(canvas, c, r, (255, 255, 255), 1, cv2.LINE_AA)
        at = [c[0] + r + 4, c[1] + 4]
        while any(abs(at[0] - lx) < 120 and abs(at[1] - ly) < 14 for lx, ly in labels):
            at[1] += 14  # keep labels of neighbouring objects apart
        labels.append(tuple(at))
        for colour, width in (((255, 255, 255), 3), ((20, 20, 20), 1)):
            cv2.putText(canvas, obj.name, tuple(at), cv2.FONT_HERSHEY_SIMPLEX, 0.45, colour, width, cv2.LINE_AA)
    _legend(canvas, span, px, size_px >= 400 if legend is None else legend)
    return np.ascontiguousarray(canvas[..., ::-1])


def _legend(canvas: np.ndarray, span: float, px: float, full: bool) -> None:
    bar_m = 10 ** math.floor(math.log10(span / 4))
    bar_px = int(bar_m / px)
    label = f"{bar_m:g} m" if bar_m < 1000 else f"{bar_m / 1000:g} km"
    font = cv2.FONT_HERSHEY_SIMPLEX
    if not full:  # just the scale bar, bottom left
        y = canvas.shape[0] - 10
        cv2.line(canvas, (8, y), (8 + bar_px, y), (255, 255, 255), 5)
        cv2.line(canvas, (8, y), (8 + bar_px, y), (0, 0, 0), 2)
        for colour, width in (((255, 255, 255), 3), ((0, 0, 0), 1)):
            cv2.putText(canvas, label, (12 + bar_px, y + 4), font, 0.4, colour, width, cv2.LINE_AA)
        return
    cv2.rectangle(canvas, (8, 8), (150, 124), (255, 255, 255), -1)
    cv2.rectangle(canvas, (8, 8), (150, 124), (0, 0, 0), 1)
    for k, kind in enumerate(REGION_KINDS):
        y = 24 + 18 * k
        cv2.rectangle(canvas, (16, y - 9), (30, y + 3), _bgr(REGION_RGB[kind]), -1)
        cv2.putText(canvas, kind, (38, y + 2), font, 0.42, (0, 0, 0), 1, cv2.LINE_AA)
    cv2.line(canvas, (16, 80), (30, 80), (40, 40, 230), 2)
    cv2.putText(canvas, "trajectory", (38, 84), font, 0.42, (0, 0, 0), 1, cv2.LINE_AA)
    cv2.line(canvas, (16, 108), (16 + bar_px, 108), (0, 0, 0), 3)
    cv2.putText(canvas, label, (22 + bar_px, 112), font, 0.42, (0, 0, 0), 1, cv2.LINE_AA)


def save_png(path: str | Path, rgb: np.ndarray) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(path), np.ascontiguousarray(rgb[..., ::-1])):
        raise OSError(f"could not write {path}")
    return path


VIDEO_CODECS = {
    ".mp4": ("libx264", {"crf": "28", "preset": "medium"}),
    ".webm": ("libvpx-vp9", {"crf": "36", "b": "0"}),
}
"""What PyAV (FFmpeg) encodes each video file name into: H.264 and VP9, which every browser plays."""


def save_video(path: str | Path, frames: list[np.ndarray], fps: float = 4.0, scale: int = 4) -> Path:
    """Frames (RGB uint8) to ``.gif`` (imageio) or to ``.mp4`` (H.264) or ``.webm`` (VP9) through PyAV,
    each pixel ``scale`` x ``scale``."""
    path = Path(path)
    if path.suffix not in (".gif", *VIDEO_CODECS):
        raise ValueError(f"{path}: use a .gif, .mp4 or .webm file name")
    path.parent.mkdir(parents=True, exist_ok=True)
    big = [np.kron(f, np.ones((scale, scale, 1), np.uint8)) for f in frames]
    if path.suffix == ".gif":
        import imageio.v3 as iio

        iio.imwrite(path, np.stack(big), duration=1000.0 / fps, loop=0)
        return path
    import av

    codec, options = VIDEO_CODECS[path.suffix]
    h, w = big[0].shape[:2]
    with av.open(str(path), "w") as container:
        stream = container.add_stream(codec, rate=Fraction(fps).limit_denominator(1000), options=options)
        assert isinstance(stream, av.VideoStream)  # a video codec's stream
        stream.width, stream.height, stream.pix_fmt = w + w % 2, h + h % 2, "yuv420p"  # 4:2:0 needs even sides
        for f in big:
            even = np.pad(f, ((0, h % 2), (0, w % 2), (0, 0)), mode="edge")
            container.mux(stream.encode(av.VideoFrame.from_ndarray(even, format="rgb24")))
        container.mux(stream.encode())
    return path


def reference_images(size: int = 128) -> dict[str, np.ndarray]:
    """What the camera shows of each object (side-on, close) and each landscape (a navigate course's
    first view): reference images for a vision-language model or a classifier, keyed by
    ``coral_reef``, ``glider``, ``warship``, ``plain``, ``hill``, ``canyon``."""
    from sim.course import make_course
    from sim.envs import OceanNavigateEnv
    from sim.world import OceanWorld

    images = {}
    world = OceanWorld("tiny")
    for obj in world.objects:
        distance, lift, pitch, side = {
            "glider": (4.0, 1.2, -0.25, 1.0),
            "coral_reef": (7.0, 3.0, -0.3, 0.0),
            "warship": (14.0, 5.0, -0.25, 1.6),
        }[obj.spec.kind]
        look = obj.yaw + side  # a three-quarter or broadside view
        x, y = obj.x - distance * math.cos(look), obj.y - distance * math.sin(look)
        z = (obj.z if obj.spec.kind == "glider" else world.heights.height_at(x, y)) + lift
        world.set_pose(x, y, z, look, pitch)
        images[obj.spec.kind] = world.camera(size, size).rgb
    world.close()
    env = OceanNavigateEnv(image_size=size)
    for kind, layout in (("plain", "open"), ("hill", "hill_left"), ("canyon", "canyon_left")):
        seed = next(s for s in range(1000) if make_course(s).layout == layout)
        images[kind] = env.reset(seed=seed)[0]
    env.close()
    return images


def map_px(text: str) -> int:
    """A map edge option's argparse ``type``: 16 to 8192 pixels (a bigger map would not fit in memory)."""
    try:
        value = int(text)
    except ValueError:
        value = 0
    if not 16 <= value <= 8192:
        raise argparse.ArgumentTypeError(f"expected a map edge from 16 to 8192 pixels, got {text!r}")
    return value


def _seconds(text: str) -> int:
    """``--seconds``: a scripted run of 1 to 3600 whole seconds."""
    try:
        value = int(float(text))
    except (ValueError, OverflowError):
        value = 0
    if not 1 <= value <= 3600:
        raise argparse.ArgumentTypeError(f"expected 1 to 3600 seconds, got {text!r}")
    return value


@cli_main
def main(argv: list[str]) -> int:
    from sim.scenario import names
    from sim.vehicle import Control
    from sim.world import OceanWorld

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scenario", choices=names())
    ap.add_argument("--seed", type=seed_arg)
    ap.add_argument("--seconds", type=_seconds, default=60, help="length of the scripted run (1 to 3600 s)")
    ap.add_argument("--out", default="out", help="folder for <scenario>_map.png and <scenario>_camera.gif")
    ap.add_argument("--references", action="store_true", help="also write reference_<name>.png images")
    ap.add_argument("--map-px", type=map_px, default=800, help="map width and height in pixels, 16 to 8192")
    add_debug(ap)
    args = ap.parse_args(argv)
    world = OceanWorld(args.scenario, seed=args.seed)
    frames = []
    heading0 = world.state.yaw
    for k in range(args.seconds):  # a gentle S-curve, 6 m above the seabed ahead, over obstacles
        s = world.state
        heading = heading0 + 0.6 * math.sin(k / 15.0)
        ahead = max(
            world.heights.height_at(s.x + d * math.cos(heading), s.y + d * math.sin(heading))
            for d in (0.0, 5.0, 10.0, 15.0)
        )
        pitch = max(-0.5, min(0.5, 0.2 * (min(ahead + 6.0, -2.0) - s.z)))
        laser = world.laser()
        if laser.hit and laser.range_m < 12.0:
            pitch = 0.7
        world.step(Control(heading, pitch, 1.5), 1.0)
        frames.append(world.camera(128, 128).rgb)
    out = Path(args.out)
    try:
        print(save_png(out / f"{world.scenario.name}_map.png", map_image(world, args.map_px)))
        print(save_video(out / f"{world.scenario.name}_camera.gif", frames, fps=8, scale=2))
        if args.references:
            for name, rgb in reference_images().items():
                print(save_png(out / f"reference_{name}.png", rgb))
    except OSError as exc:
        raise BadInput(f"{out}: cannot write the pictures: {exc.strerror or exc}") from None
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
