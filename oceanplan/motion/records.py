"""capture, report and rescue: the actions whose product is a file in the mission output folder.

* ``capture(target)`` — ``photos`` frames of ``photo_size`` pixels, a few degrees apart, saved as
  PNG under ``photos/`` (looking down at the seabed, where only that frame shows the target); SUCCESS
  when the detector sees the target in at least one of them. A target that was already close (so never
  approached) is placed where the first photo showing it looks.
* ``report(target)`` — surface, take a GPS fix (which also resets dead reckoning), write
  ``report_<target>.json`` (photos, the target's dead-reckoned position, the vehicle's fix, the drift
  the fix corrected, mission time), then dive back to the depth it left, no deeper than the cruise
  depth (it surfaced beside what it approached, perhaps over it).
* ``rescue(auv)`` — surface and write ``rescue.json`` (GPS position, cause, time); it stays up.
"""

from __future__ import annotations

import datetime as dt
import json
import logging
import math
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from oceanplan.files import replacing, write_text
from oceanplan.motion.executor import Executor, Status
from oceanplan.perception.geometry import trusted_below

LOG = logging.getLogger("oceanplan.motion")
PHOTO_SPREAD_DEG = 8.0
CLOSE_RANGE_M = 4.0
"""Range assumed for a target first placed by a photo: it was seen close, within the close category."""


@dataclass(frozen=True)
class CaptureResult:
    target: str
    photos: tuple[Path, ...]
    seen_in: int
    """How many of the photos the detector saw the target in."""


def photo_dir(output_dir: Path) -> Path:
    path = Path(output_dir) / "photos"
    path.mkdir(parents=True, exist_ok=True)
    return path


class CaptureExecutor(Executor):
    action = "capture"

    def _begin(self) -> None:
        self.label = self.target()
        self.photos: list[Path] = []
        """The photos written: a failed write leaves one out, and the capture goes on."""
        self.taken = 0
        self.seen_in = 0

    def _tick(self) -> Status:
        cfg = self.ctx.config
        k = self.taken
        offset = math.radians(PHOTO_SPREAD_DEG) * (k - (cfg.photos - 1) / 2)
        rgb, seen = self.ctx.look(offset, cfg.photo_size)
        pitch = 0.0
        if not any(o.label == self.label for o in seen):  # a target close below: photograph it looking down
            down_pitch = math.radians(cfg.seabed_pitch_deg)
            down, seen_down = self.ctx.look(offset, cfg.photo_size, down_pitch)
            if any(o.label == self.label for o in trusted_below(seen_down)):
                rgb, seen, pitch = down, seen_down, down_pitch
        self.taken += 1
        self._save(f"{self.label}_{k}.png", rgb)
        shown = any(o.label == self.label for o in seen)
        self.seen_in += shown
        estimator = self.ctx.estimator
        if shown and self.label not in estimator.targets:
            attitude = self.ctx.world.imu().attitude
            estimator.mark_target(self.label, CLOSE_RANGE_M, attitude[2] + offset, attitude[1] + pitch)
        self.result = CaptureResult(self.label, tuple(self.photos), self.seen_in)
        if self.taken < cfg.photos:
            return Status.RUNNING
        return Status.SUCCESS if self.seen_in else Status.FAILURE

    def _save(self, name: str, rgb: np.ndarray) -> None:
        """Write a photo whole or not at all; one the disk refuses is a warning and goes on the context's
        `unwritten` list, so that the mission goes on and its report says so."""
        path = Path(self.ctx.output_dir) / "photos" / name
        try:
            with replacing(photo_dir(self.ctx.output_dir) / name) as tmp:
                if not cv2.imwrite(str(tmp), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)):
                    raise OSError(f"could not write {tmp}")
        except OSError as exc:
            LOG.warning("photo %s not written (%s)", path, exc)
            self.ctx.unwritten.append(path)
            return
        self.photos.append(path)


def surface_fix(executor: Executor) -> dict | None:
    """Surface, fix GPS into the estimator; the fix and the drift it corrected, or None without GPS."""
    ctx = executor.ctx
    ctx.world.surface()
    ctx.sense_motion()
    readings = ctx.world.sensors()
    if readings.gps is None:
        return None
    fix = ctx.estimator.fix(readings.time_s, readings.gps)
    return {"x": round(fix.x, 2), "y": round(fix.y, 2), "dead_reckoning_drift_m": round(fix.drift_m, 2)}


def write_json(path: Path, record: dict) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    return write_text(path, json.dumps(record, indent=2) + "\n")


def stamp(executor: Executor) -> dict:
    return {
        "mission_time_s": round(executor.ctx.world.time, 1),
        "written_utc": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
    }


class ReportExecutor(Executor):
    action = "report"

    def _begin(self) -> None:
        self.label = self.target()
        self.depth_m = -self.ctx.estimator.z
        if self.ctx.cruise_z is not None:  # it may have dived to what it approached: not blindly back onto it
            self.depth_m = min(self.depth_m, -self.ctx.cruise_z)

    def _tick(self) -> Status:
        if self.steps == 1:
            fix = surface_fix(self)
            if fix is None:
                return Status.FAILURE
            out = Path(self.ctx.output_dir)
            target = self.ctx.estimator.targets.get(self.label)
            record = {
                "target": self.label,
                "photos": sorted(str(p.relative_to(out)) for p in photo_dir(out).glob(f"{self.label}_*.png")),
                "target_position": None if target is None else dict(zip("xyz", (round(v, 2) for v in target))),
                "vehicle_fix": fix,
                **stamp(self),
            }
            self.result = write_json(out / f"report_{self.label}.json", record)
            return Status.RUNNING
        self.ctx.world.dive(self.depth_m)
        self.ctx.sense_motion()
        return Status.SUCCESS


class RescueExecutor(Executor):
    """Options: ``cause`` — why (the replanner's flag-2 cause), recorded in the signal."""

    action = "rescue"

    def _tick(self) -> Status:
        fix = surface_fix(self)
        est = self.ctx.estimator
        record = {
            "signal": "rescue",
            "cause": self.options.get("cause", "unspecified"),
            "position": fix or {"x": round(est.x, 2), "y": round(est.y, 2), "source": "dead reckoning"},
            **stamp(self),
        }
        self.result = write_json(Path(self.ctx.output_dir) / "rescue.json", record)
        return Status.SUCCESS if fix is not None else Status.FAILURE
