"""The executor lifecycle every plan action shares, and the resources they run with.

Shaped like a py_trees behaviour: ``start(context)`` once per plan step (initialise), ``step()`` per
control cycle returning a :class:`Status` (update), ``stop()`` when done or pre-empted (terminate).
The mission loop reads the sensors between steps; when the replanner raises flag 3 it calls
``executor.correct(cause)``, which drives one corrective control and lets the action continue.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from oceanplan.config import MotionConfig
from oceanplan.errors import InputError
from oceanplan.motion.corrections import CORRECTIONS
from oceanplan.motion.dead_reckoning import DeadReckoner
from oceanplan.perception.geometry import seen_below
from oceanplan.types import Observation, SceneDescription
from policies.navigate import NavigatePolicy
from sim import Control, OceanWorld

Detector = Callable[[np.ndarray, float, float], tuple[Observation, ...]]
"""Perception's role: one RGB frame, turned and pitched by these offsets (rad) from the nose, -> the objects
in it with their position categories (only the oracle reads the offsets)."""
Describer = Callable[[np.ndarray, float, np.ndarray, float], SceneDescription]
"""Perception's scene role: a view (level frame, compass heading in degrees, its seabed frame, that frame's
pitch in degrees) -> the objects in either frame and the landscapes: what a sense sweep records per view."""


class Status(enum.Enum):
    RUNNING = "running"
    SUCCESS = "success"
    FAILURE = "failure"


@dataclass(frozen=True)
class ExecutionContext:
    """What every executor runs with. ``navigate_policy`` None means the scripted laser navigator."""

    world: OceanWorld
    detector: Detector
    estimator: DeadReckoner
    output_dir: Path
    navigate_policy: NavigatePolicy | None = None
    config: MotionConfig = field(default_factory=MotionConfig)
    monitor: Callable[[Control], None] | None = None
    """Called after every dead-reckoning step with the control held: the replanner's feedback tap."""
    cruise_z: float | None = None
    """Depth (z, m, negative) navigate returns to after climbing over an obstacle: the launch depth."""
    describer: Describer | None = None
    """Describes a sense view in one call (a remote VLM is asked once per view); None: the detector's objects
    of both frames, no landscapes."""
    places: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    """This phase's named places (PDDL areas) and their dead-reckoned positions: where navigate heads."""
    unwritten: list[Path] = field(default_factory=list)
    """Photos a failed write (a full disk) left out: the mission's report lists them. Shared by the copies
    `replace` makes of this context."""

    def drive(self, control: Control, duration_s: float) -> bool:
        """Hold ``control`` for ``duration_s``, updating dead reckoning every ``dr_step_s``; True on a collision."""
        collided, left = False, duration_s
        while left > 1e-9:
            chunk = min(self.config.dr_step_s, left)
            collided |= self.world.step(control, chunk).collided
            self.sense_motion()
            if self.monitor is not None:
                self.monitor(control)
            left -= chunk
        return collided

    def sense_motion(self) -> None:
        """Feed the estimator the DVL, attitude and depth now."""
        w = self.world
        self.estimator.update(w.time, w.dvl(), w.imu(), w.depth())

    def heading(self) -> float:
        """Compass heading (rad) from the IMU's AHRS."""
        return self.world.imu().attitude[2]

    def look(
        self, heading_offset: float = 0.0, size: int | None = None, pitch_offset: float = 0.0
    ) -> tuple[np.ndarray, tuple[Observation, ...]]:
        """A camera frame turned by ``heading_offset`` and pitched by ``pitch_offset`` from the nose, and what
        the detector finds in it."""
        n = size or self.config.detect_size
        rgb = self.world.camera(n, n, heading_offset=heading_offset, pitch_offset=pitch_offset).rgb
        return rgb, tuple(self.detector(rgb, heading_offset, pitch_offset))

    def describe_view(
        self, heading_offset: float, heading_deg: float
    ) -> tuple[np.ndarray, np.ndarray, SceneDescription]:
        """A sense view turned by ``heading_offset`` from the nose (compass ``heading_deg``): its level
        frame, its seabed frame (pitched by ``seabed_pitch_deg``) and what perception makes of both."""
        pitch = math.radians(self.config.seabed_pitch_deg)
        if self.describer is None:
            rgb, level = self.look(heading_offset)
            seabed, below = self.look(heading_offset, pitch_offset=pitch)
            objects = tuple(replace(o, heading_deg=heading_deg) for o in seen_below(level, below))
            return rgb, seabed, SceneDescription(objects, (), heading_deg)
        n = self.config.detect_size
        rgb = self.world.camera(n, n, heading_offset=heading_offset).rgb
        seabed = self.world.camera(n, n, heading_offset=heading_offset, pitch_offset=pitch).rgb
        return rgb, seabed, self.describer(rgb, heading_deg, seabed, self.config.seabed_pitch_deg)


class Executor:
    """Base of the six action executors; subclasses implement ``_tick`` and usually ``_begin``."""

    action: ClassVar[str]

    def __init__(self, args: tuple[str, ...] = (), **options: Any):
        self.args = tuple(args)
        self.options = options
        self.context: ExecutionContext | None = None
        self.status: Status | None = None
        self.steps = 0
        self.result: Any = None
        """What the action produced (sense: the views; capture: photo paths; report/rescue: the record)."""

    @property
    def ctx(self) -> ExecutionContext:
        if self.context is None:
            raise RuntimeError(f"{self.action}: step() before start()")
        return self.context

    def start(self, context: ExecutionContext) -> None:
        self.context, self.steps, self.result, self.status = context, 0, None, Status.RUNNING
        self._begin()

    def step(self) -> Status:
        if self.status is None:
            raise RuntimeError(f"{self.action}: step() before start()")
        if self.status is not Status.RUNNING:
            return self.status
        self.steps += 1
        self.status = self._tick()
        return self.status

    def stop(self) -> None:
        """Pre-empt: a running action ends as FAILURE (the next action's controls take over)."""
        if self.status is Status.RUNNING:
            self.status = Status.FAILURE

    def correct(self, cause: str) -> Control:
        """Flag 3: drive the corrective control for ``cause`` (a key of CORRECTIONS) from the sensors now;
        returns the control applied. The action resumes on the next ``step()``."""
        if cause not in CORRECTIONS:
            raise InputError(
                f"unknown correction {cause!r}; expected one of: {', '.join(CORRECTIONS)}",
                where=f"{self.action}.correct",
            )
        control = CORRECTIONS[cause](self.ctx.world.sensors(), self.course())
        self.ctx.drive(control, self.ctx.config.correction_s)
        return control

    def course(self) -> float | None:
        """The direction a correction should restore (None: the heading at the time)."""
        return None

    def _begin(self) -> None:
        """Initialise a run (default: nothing)."""

    def _tick(self) -> Status:
        raise NotImplementedError

    def target(self) -> str:
        """The action's target argument (the last one, as in approach(warship))."""
        if not self.args:
            raise InputError(f"{self.action} needs a target argument", where=self.action)
        return self.args[-1]
