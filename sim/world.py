"""OceanWorld: the simulated ocean the mission executor, the perception and the DQN drive.

A world is built from a :class:`~sim.scenario.Scenario` (or a shipped scenario name) and a seed.
Time advances only in :meth:`OceanWorld.step` (and the surface/dive manoeuvres), in fixed sub-steps
of ``dt`` seconds, so a run is a pure function of scenario, seed and the calls made.

What planners may use: :meth:`step`, :meth:`sensors`, :meth:`camera`, :meth:`multibeam`, :meth:`surface`, :meth:`dive`,
:attr:`time`. What they must not (evaluation, oracle perception and tests only):
:meth:`ground_truth`, :meth:`predict`, :meth:`set_pose`, :attr:`trajectory`.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, replace

import numpy as np

from sim import scenario as scenario_mod
from sim._bullet import connect, p
from sim.currents import CurrentField
from sim.faults import ActiveFault, Fault, LateralGust, MovingObstacle, ThrusterDegradation
from sim.multibeam import MultibeamPing, MultibeamSpec, ping
from sim.objects import ObjectState, SceneObject
from sim.render import Camera, WaterOptics
from sim.scenario import Scenario
from sim.sensors import (
    GRAVITY,
    CameraImage,
    DepthReading,
    DvlReading,
    GpsFix,
    ImuReading,
    LaserReading,
    SensorReadings,
    depth_reading,
    noisy,
    to_body,
)
from sim.terrain import REGION_KINDS, WorldTerrain
from sim.tiles import HeightCache, TileStreamer
from sim.vehicle import Control, VehicleState, substep

LASER_RANGE_M = 20.0
RECYCLE_TILES = 45
SURFACE_Z = -0.5
"""Above this z the GPS antenna is out of the water."""
ORACLE_MEMBERS = ("ground_truth", "objects_in_view", "predict", "set_pose", "trajectory")
"""The members that read or write the truth: evaluation, the oracle baselines, training and tests only.
A mission test makes them raise while a mission with the default config runs."""


@dataclass(frozen=True)
class GroundTruth:
    """The true state of the world (never given to planners)."""

    time_s: float
    pose: tuple[float, float, float, float, float, float]
    velocity: tuple[float, float, float]
    region: str
    seabed_z: float
    objects: tuple[ObjectState, ...]
    collisions: int


@dataclass(frozen=True)
class ObjectInView:
    """Ground truth of an object in a camera view: its pixels nearer than the visibility range, their
    bounding box (x0, y0, x1, y1; inclusive pixel indices, y down) and the nearest distance (m)."""

    name: str
    kind: str
    pixels: int
    bbox: tuple[int, int, int, int]
    distance_m: float


@dataclass(frozen=True)
class StepResult:
    """What one :meth:`OceanWorld.step` did: whether the hull touched anything, and the running count."""

    collided: bool
    collisions: int


class OceanWorld:
    """See the module docstring. ``dt`` is the physics sub-step (s)."""

    def __init__(
        self, scenario: Scenario | str = "tiny", seed: int | None = None, dt: float = 0.1, imu_window_s: float = 0.5
    ):
        self.client = connect()
        self.closed = False
        self.dt = dt
        self.imu_window_s = imu_window_s
        self._setup(scenario_mod.resolve(scenario, seed), seed)

    # ----------------------------------------------------------------- building
    def _setup(self, scen: Scenario, seed: int | None) -> None:
        self.scenario = scen
        self.seed = scen.seed if seed is None else int(seed)
        p.resetSimulation(physicsClientId=self.client)
        self.terrain = scen.terrain if scen.terrain is not None else WorldTerrain(self.seed, scen.size_m, scen.regions)
        self.heights = HeightCache(self.terrain, scen.tile_m, scen.tile_samples)
        self.tiles = TileStreamer(self.client, self.heights)
        self.recycles = 0
        self.params = scen.vehicle
        self.currents = CurrentField(scen.current, self.seed)
        self.optics = WaterOptics(visibility_m=scen.visibility_m)
        self._cameras: dict[tuple[int, int], Camera] = {}
        self.camera_size = scen.camera_size
        self.rng = np.random.default_rng([self.seed, 7])
        self.last_forward: tuple[float, np.ndarray] | None = None
        """(sim time, RGB) of the last forward frame the sensors rendered: a video reuses it for free."""
        # the IMU yaw's constant error (rad; ground truth); its own stream, so the other noise is unchanged
        sign = 1.0 if np.random.default_rng([self.seed, 102]).random() < 0.5 else -1.0
        self.compass_bias = sign * math.radians(scen.noise.heading_bias_deg)
        self.multibeam_spec = MultibeamSpec()
        self._sonar_rng = np.random.default_rng([self.seed, 13])  # its own stream: pinging leaves the rest
        self.objects = [
            SceneObject(self.client, spec, self.heights.height_at, k) for k, spec in enumerate(scen.objects)
        ]
        self._moving = [o for o in self.objects if o.spec.path]
        self._pending: list[Fault] = []
        self.active_faults: list[ActiveFault] = []
        for fault in scen.faults:
            self.inject_fault(fault)
        st = scen.start
        self._ticks = 0
        self.time = 0.0
        self.collisions = 0
        self._in_contact = False
        self._last_hit = -math.inf
        self.state = VehicleState(st.x, st.y, -st.depth_m, yaw=scenario_mod.start_heading(st, self.seed))
        self._traj: list[tuple[float, ...]] = []
        self._vel_hist: deque = deque(maxlen=max(2, round(self.imu_window_s / self.dt) + 1))
        self._record()
        self._build_bullet(rebuild_objects=False)
        if self._collides(self.state):
            ground = self.heights.height_at(st.x, st.y)
            raise ValueError(
                f"scenario {scen.name!r}: the start ({st.x:g}, {st.y:g}) at depth {st.depth_m:g} m "
                f"is in the seabed or an object (seabed depth there: {-ground:.1f} m)"
            )

    def _build_bullet(self, rebuild_objects: bool = True) -> None:
        """(Re)create the pybullet side: tiles around the vehicle, objects, the hull probe.

        pybullet never frees a removed heightfield's memory (~0.36 MB per 25^2 tile) until the
        simulation is reset, so the world resets it every ``RECYCLE_TILES`` tile loads: memory stays
        bounded on long missions, at the cost of a rebuild of a few milliseconds.
        """
        if rebuild_objects:
            p.resetSimulation(physicsClientId=self.client)
            for obj in self.objects:
                obj.build()
            self.tiles.forget()
            self.recycles += 1
        self._loads_at_build = self.tiles.loads
        capsule = p.createCollisionShape(
            p.GEOM_CAPSULE,
            radius=self.params.radius_m,
            height=self.params.length_m - 2 * self.params.radius_m,
            collisionFrameOrientation=p.getQuaternionFromEuler([0, math.pi / 2, 0]),
            physicsClientId=self.client,
        )  # pybullet capsules stand on z
        self._hull = p.createMultiBody(0, capsule, basePosition=[0, 0, 500], physicsClientId=self.client)
        self.tiles.update(self.state.x, self.state.y)

    def reset(self, seed: int | None = None, scenario: Scenario | str | None = None) -> SensorReadings:
        """Rebuild the world (optionally with another seed or scenario) and return the first readings."""
        scen = self.scenario if scenario is None else scenario_mod.resolve(scenario, seed)
        self._setup(scen, self.seed if seed is None else seed)
        return self.sensors()

    def close(self) -> None:
        """Disconnect the pybullet client (also done by ``with OceanWorld(...) as world:``)."""
        if not self.closed and p.isConnected(self.client):
            p.disconnect(self.client)
        self.closed = True

    def __enter__(self) -> OceanWorld:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # ----------------------------------------------------------------- physics
    def _water(self, x: float, y: float) -> tuple[float, float, float]:
        return self.currents.at(x, y)

    def _margin(self, s: VehicleState) -> float:
        """How far the hull is from touching anything (m; negative: closer than the clearance).
        Seabed: vertical gap under the nose, centre and tail; objects: pybullet closest points."""
        clearance = self.params.clearance_m
        margin = min(z - self.heights.height_at(x, y) for x, y, z in s.hull_points(self.params.length_m)) - clearance
        reach = 0.5 * self.params.length_m + clearance
        near = [o for o in self.objects if math.dist((o.x, o.y, o.z), (s.x, s.y, s.z)) < o.radius_m + reach]
        if near:
            p.resetBasePositionAndOrientation(
                self._hull, [s.x, s.y, s.z], self._quat(s.yaw, s.pitch, s.roll), physicsClientId=self.client
            )
            for o in near:
                for point in p.getClosestPoints(self._hull, o.body, clearance, physicsClientId=self.client):
                    margin = min(margin, point[8] - clearance)
            p.resetBasePositionAndOrientation(self._hull, [0, 0, 500], [0, 0, 0, 1], physicsClientId=self.client)
        return margin

    def _collides(self, s: VehicleState) -> bool:
        return self._margin(s) < 0.0

    @staticmethod
    def _quat(yaw: float, pitch: float, roll: float = 0.0):
        # pybullet's Euler pitch is positive nose-down about +y; ours is nose-up
        return p.getQuaternionFromEuler([roll, -pitch, yaw])

    def _advance(
        self, s: VehicleState, control: Control, water, thrust: float, vertical_rate: float | None = None
    ) -> tuple[VehicleState, bool]:
        new = substep(s, control, self.dt, self.params, water, thrust, vertical_rate)
        if self._margin(new) >= 0.0:
            return new, False
        # contact: keep the part of the motion that does not push deeper — sliding up or down a face
        # first (a vehicle pitched up climbs along what it hit), then along the seabed — else stop
        # where it was (still free to turn and pitch)
        floor = min(0.0, self._margin(s))
        for slid in (
            replace(new, x=s.x, y=s.y, vx=0.0, vy=0.0),
            replace(new, z=s.z, vz=0.0),
            replace(new, x=s.x, y=s.y, z=s.z, speed=0.0, vx=0.0, vy=0.0, vz=0.0),
        ):
            if self._margin(slid) >= floor:
                return slid, True
        return replace(s, speed=0.0, vx=0.0, vy=0.0, vz=0.0), True

    def _fire_triggers(self) -> None:
        if not self._pending:
            return
        s = self.state
        for fault in [f for f in self._pending if f.trigger.met(self.time, s.x, s.y)]:
            self._pending.remove(fault)
            self.active_faults.append(ActiveFault(fault, self.time, s.yaw))
            if isinstance(fault, MovingObstacle):
                obj = self._object(fault.name)
                side = 1.0 if fault.side == "left" else -1.0
                fx, fy, lx, ly = math.cos(s.yaw), math.sin(s.yaw), -math.sin(s.yaw), math.cos(s.yaw)
                x0 = s.x + fx * fault.distance_m + side * lx * fault.lateral_m
                y0 = s.y + fy * fault.distance_m + side * ly * fault.lateral_m
                obj.z = s.z
                obj.drive_across(self.time, x0, y0, -side * lx * fault.speed_mps, -side * ly * fault.speed_mps)
                obj.update(self.time)
                if obj not in self._moving:
                    self._moving.append(obj)

    def _fault_effects(self) -> tuple[float, tuple[float, float]]:
        thrust, gx, gy = 1.0, 0.0, 0.0
        if not self.active_faults:
            return thrust, (gx, gy)
        for a in self.active_faults:
            if isinstance(a.fault, ThrusterDegradation):
                thrust *= a.fault.factor
            elif isinstance(a.fault, LateralGust):
                mag = a.fault.speed_mps * a.fault.profile(self.time - a.onset_s)
                side = 1.0 if a.fault.side == "left" else -1.0
                gx += -side * math.sin(a.heading) * mag
                gy += side * math.cos(a.heading) * mag
        return thrust, (gx, gy)

    def _run(self, control: Control, duration_s: float, vertical_rate: float | None = None, until=None) -> bool:
        collided = False
        base = self._water(self.state.x, self.state.y)
        for _ in range(max(1, round(duration_s / self.dt))):
            self._fire_triggers()
            thrust, (gx, gy) = self._fault_effects()
            self.state, hit = self._advance(
                self.state, control, (base[0] + gx, base[1] + gy, base[2]), thrust, vertical_rate
            )
            self._ticks += 1
            self.time = self._ticks * self.dt  # no drift from summing dt
            for obj in self._moving:
                obj.update(self.time)
            if hit and self.time - self._last_hit > 1.0:  # contacts within 1 s are one collision
                self.collisions += 1
            if hit:
                self._last_hit = self.time
            self._in_contact = hit
            collided |= hit
            self._record()
            if (
                self.tiles.update(self.state.x, self.state.y)
                and self.tiles.loads - self._loads_at_build >= RECYCLE_TILES
            ):
                self._build_bullet()
            if until is not None and until(self.state):
                break
        return collided

    def _record(self) -> None:
        s = self.state
        self._traj.append((self.time, s.x, s.y, s.z, s.roll, s.pitch, s.yaw))
        self._vel_hist.append((self.time, s.vx, s.vy, s.vz, s.roll, s.pitch, s.yaw))

    # ----------------------------------------------------------------- control API
    def step(self, control: Control, duration_s: float) -> StepResult:
        """Hold ``control`` for ``duration_s`` seconds of sim time (rounded to whole sub-steps)."""
        if not duration_s > 0:
            raise ValueError(f"duration_s must be > 0, got {duration_s!r}")
        return StepResult(self._run(control, duration_s), self.collisions)

    def surface(self, max_time_s: float = 600.0) -> float:
        """Stop the propeller and rise vertically to the surface; returns the seconds it took."""
        t0 = self.time
        hold = Control(self.state.yaw, 0.0, 0.0)
        self._run(hold, max_time_s, self.params.ascent_rate_mps, until=lambda s: s.z >= 0.0)
        return self.time - t0

    def dive(self, depth_m: float, max_time_s: float = 600.0) -> float:
        """Sink vertically to ``depth_m`` (stops early on the seabed); returns the seconds it took."""
        t0 = self.time
        hold = Control(self.state.yaw, 0.0, 0.0)
        self._run(hold, max_time_s, -self.params.ascent_rate_mps, until=lambda s: s.z <= -depth_m or self._in_contact)
        return self.time - t0

    def inject_fault(self, fault: Fault) -> None:
        """Schedule a fault; it fires when its trigger is met (at once for an empty Trigger())."""
        if isinstance(fault, MovingObstacle):
            self._object(fault.name)
        self._pending.append(fault)

    def _object(self, name: str) -> SceneObject:
        for o in self.objects:
            if o.spec.name == name:
                return o
        raise ValueError(
            f"no object named {name!r} in scenario {self.scenario.name!r} "
            f"(objects: {[o.spec.name for o in self.objects]})"
        )

    # ----------------------------------------------------------------- sensing
    def _camera(self, width: int, height: int) -> Camera:
        key = (int(width), int(height))
        if key not in self._cameras:
            self._cameras[key] = Camera(self.client, *key, fov_deg=self.scenario.camera_fov_deg, optics=self.optics)
        return self._cameras[key]

    def _nose(self, yaw: float, pitch: float, ahead: float | None = None) -> list[float]:
        """The camera and laser sit at the tip of the nose (the hull probe is parked while they
        look, so it never hides anything; the collision clearance keeps the nose out of objects)."""
        if ahead is None:
            ahead = 0.5 * self.params.length_m
        s = self.state
        return [
            s.x + ahead * math.cos(pitch) * math.cos(yaw),
            s.y + ahead * math.cos(pitch) * math.sin(yaw),
            s.z + ahead * math.sin(pitch),
        ]

    def camera(
        self,
        width: int | None = None,
        height: int | None = None,
        heading_offset: float = 0.0,
        pitch_offset: float = 0.0,
        with_depth: bool = False,
        rng: np.random.Generator | None = None,
    ) -> CameraImage:
        """A photo from the nose camera, turned by the given offsets (rad) — for photos and sweeps. Its
        noise comes from `rng` when given: a recording (a video) must not change what the sensors read next."""
        w, h = width or self.camera_size[0], height or self.camera_size[1]
        yaw, pitch = self.state.yaw + heading_offset, self.state.pitch + pitch_offset
        rgb, dist = self._camera(w, h).capture(
            self._nose(self.state.yaw, self.state.pitch),
            yaw,
            pitch,
            self.rng if rng is None else rng,
            self.scenario.noise.camera,
        )
        if rng is None and heading_offset == 0.0 and pitch_offset == 0.0:
            self.last_forward = (self.time, rgb)
        return CameraImage(rgb, dist if with_depth else None, yaw, pitch, self.scenario.camera_fov_deg)

    def laser(self) -> LaserReading:
        s = self.state
        start = self._nose(s.yaw, s.pitch)
        end = self._nose(s.yaw, s.pitch, 0.5 * self.params.length_m + LASER_RANGE_M)
        hit = p.rayTest(start, end, physicsClientId=self.client)[0]
        if hit[0] < 0:
            return LaserReading(LASER_RANGE_M, LASER_RANGE_M, False)
        r = hit[2] * LASER_RANGE_M + float(self.rng.normal(0.0, self.scenario.noise.laser))
        return LaserReading(max(0.0, r), LASER_RANGE_M, True)

    def multibeam(self) -> MultibeamPing:
        """One ping of the downward multibeam echosounder under the hull (:mod:`sim.multibeam`)."""
        s = self.state
        return ping(self.client, s.x, s.y, s.z, s.yaw, self.multibeam_spec, self._sonar_rng, self.params.radius_m)

    def imu(self) -> ImuReading:
        t0, *v0 = self._vel_hist[0]
        t1, *v1 = self._vel_hist[-1]
        span = max(t1 - t0, self.dt)
        acc = ((v1[0] - v0[0]) / span, (v1[1] - v0[1]) / span, (v1[2] - v0[2]) / span + GRAVITY)
        s, n = self.state, self.scenario.noise
        rates = tuple((a - b) / span for a, b in zip(v1[3:], v0[3:]))
        rates = (rates[0], rates[1], math.remainder(v1[5] - v0[5], 2 * math.pi) / span)
        return ImuReading(
            noisy(to_body(acc, s.roll, s.pitch, s.yaw), n.accel, self.rng),
            noisy(rates, n.gyro, self.rng),
            noisy((s.roll, s.pitch, s.yaw + self.compass_bias), n.attitude, self.rng),
            span,
        )

    def dvl(self) -> DvlReading:
        s, n = self.state, self.scenario.noise
        v = to_body((s.vx, s.vy, s.vz), s.roll, s.pitch, s.yaw)
        return DvlReading(noisy(v, n.dvl, self.rng), max(0.0, s.z - self.heights.height_at(s.x, s.y)))

    def depth(self) -> DepthReading:
        return depth_reading(self.state.z, self.rng, self.scenario.noise)

    def sensors(self, with_depth: bool = False) -> SensorReadings:
        """All readings now (one camera frame of the scenario's camera size)."""
        s, n = self.state, self.scenario.noise
        gps = None
        if s.z >= SURFACE_Z:
            gx, gy = noisy((s.x, s.y), n.gps, self.rng)
            gps = GpsFix(gx, gy)
        return SensorReadings(
            self.time, self.camera(with_depth=with_depth), self.imu(), self.dvl(), self.laser(), self.depth(), gps
        )

    # ----------------------------------------------------------------- ground truth (not for planners)
    def ground_truth(self) -> GroundTruth:
        s = self.state
        region = REGION_KINDS[int(self.terrain.region(s.x, s.y))]
        return GroundTruth(
            self.time,
            s.pose,
            (s.vx, s.vy, s.vz),
            region,
            self.heights.height_at(s.x, s.y),
            tuple(o.state() for o in self.objects),
            self.collisions,
        )

    def objects_in_view(
        self,
        width: int | None = None,
        height: int | None = None,
        heading_offset: float = 0.0,
        pitch_offset: float = 0.0,
    ) -> tuple[ObjectInView, ...]:
        """Which objects a :meth:`camera` call with the same arguments shows, and where (oracle
        perception, evaluation of a perception backend). Nearest first."""
        w, h = width or self.camera_size[0], height or self.camera_size[1]
        s = self.state
        seg, dist = self._camera(w, h).segment(
            self._nose(s.yaw, s.pitch), s.yaw + heading_offset, s.pitch + pitch_offset
        )
        seen = []
        for obj in self.objects:
            mask = (seg == obj.body) & (dist < self.scenario.visibility_m)
            if mask.any():
                rows, cols = np.nonzero(mask)
                seen.append(
                    ObjectInView(
                        obj.spec.name,
                        obj.spec.kind,
                        int(mask.sum()),
                        (int(cols.min()), int(rows.min()), int(cols.max()), int(rows.max())),
                        float(dist[mask].min()),
                    )
                )
        return tuple(sorted(seen, key=lambda o: o.distance_m))

    @property
    def trajectory(self) -> np.ndarray:
        """Every sub-step so far: rows of (t, x, y, z, roll, pitch, yaw)."""
        return np.array(self._traj)

    def set_pose(self, x: float, y: float, z: float, yaw: float, pitch: float = 0.0) -> None:
        """Teleport the vehicle, stopped (training envs and tests)."""
        self.state = VehicleState(x, y, z, 0.0, pitch, yaw)
        self._in_contact = False
        self._last_hit = -math.inf
        self._vel_hist.clear()
        self._record()
        self.tiles.update(x, y)

    def predict(
        self, control: Control, duration_s: float, state: VehicleState | None = None
    ) -> tuple[VehicleState, bool]:
        """What :meth:`step` would do from ``state`` (default: now) if faults and moving objects stood
        still — no side effects. For model-based oracles (:mod:`sim.oracle`)."""
        s = self.state if state is None else state
        water = self._water(s.x, s.y)
        thrust, _ = self._fault_effects()
        collided = False
        for _ in range(max(1, round(duration_s / self.dt))):
            s, hit = self._advance(s, control, water, thrust)
            collided |= hit
        return s, collided
