"""The mission's report.json and its pictures, built from what the loop recorded.

Energy is an estimate from the trajectory: a hotel load plus propulsion power growing with the cube
of speed, sized for an EcoMapper-class vehicle (about 45 W at 1.5 m/s cruise); the report says so.
"""

from __future__ import annotations

import dataclasses
import math
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from oceanplan.chat import Guarded
from oceanplan.files import replacing
from oceanplan.llm.knowledge import load_knowledge
from oceanplan.llm.phrases import RELATION
from oceanplan.map.picture import Truth, save_picture
from oceanplan.mission.html_report import write_page
from oceanplan.mission.outputs import LOG, strict, versions, write_report
from sim.pictures import map_image, save_png, save_video

VERIFY_RADIUS_M = 25.0
"""Evaluation only: a report counts as a success when its target estimate lies this close to a real
object of that class (ground truth), and, when the command names a reference ("the glider near the
coral reef"), that object lies this close to one of the reference's class: reporting another glider
is not a success. Reporting a target that was never found is not a success either."""
HOTEL_W = 15.0
PROPULSION_W_AT_CRUISE = 30.0
CRUISE_MPS = 1.5


def energy_wh(trajectory: np.ndarray) -> float:
    """Hotel load over the whole time plus k·v³ propulsion, from the ground-truth trajectory."""
    if len(trajectory) < 2:
        return 0.0
    dt = np.diff(trajectory[:, 0])
    speed = np.linalg.norm(np.diff(trajectory[:, 1:4], axis=0), axis=1) / np.maximum(dt, 1e-9)
    k = PROPULSION_W_AT_CRUISE / CRUISE_MPS**3
    joules = float(np.sum((HOTEL_W + k * np.minimum(speed, 3.0) ** 3) * dt))
    return joules / 3600.0


def distance_m(trajectory: np.ndarray) -> float:
    if len(trajectory) < 2:
        return 0.0
    return float(np.sum(np.linalg.norm(np.diff(trajectory[:, 1:4], axis=0), axis=1)))


def command_reference(command: str, knowledge: str = "") -> str | None:
    """Evaluation only: the class (a target of the knowledge file at `knowledge`, empty: the shipped one) a
    command's target must be near, by exact name after a spatial word ("near", "close to", ...), so that the
    judge does not depend on the planner being judged."""
    parts = RELATION.split(command.lower(), maxsplit=1)
    if len(parts) < 2:
        return None
    words = {name.lower(): t.name for t in load_knowledge(knowledge or None).targets for name in (t.label, *t.synonyms)}
    hits = [(parts[1].find(w), -len(w), kind) for w, kind in words.items() if w in parts[1]]
    return min(hits)[2] if hits else None


def build_report(mission, outcome, wall_time_s: float, startup_s: float, first_heuristic_s: float | None) -> dict:
    world, estimator = mission.world, mission.context.estimator
    traj = world.trajectory
    truth = {o.name: o for o in world.ground_truth().objects}
    kinds = {o.name: o.kind for o in world.ground_truth().objects}
    targets: dict[str, dict[str, Any]] = {}
    for name, (x, y, z) in estimator.targets.items():
        nearest = min(
            (o for o in truth.values() if o.kind == name), default=None, key=lambda o: math.hypot(o.x - x, o.y - y)
        )
        error = None if nearest is None else round(math.hypot(nearest.x - x, nearest.y - y), 2)
        targets[name] = {
            "estimate": [round(x, 2), round(y, 2), round(z, 2)],
            "error_m": error,
            "nearest_object": None if nearest is None else nearest.name,
        }
    goals = goal_sections(mission, targets, truth)
    verified = all(g["verified"] for g in goals)
    return {
        "command": mission.command,
        "scenario": world.scenario.name,
        "seed": world.seed,
        "success": outcome.success and verified,
        "reported": outcome.success,
        "verified": verified,
        "end": outcome.trigger.cause,
        "end_detail": outcome.trigger.detail,
        "target": mission.target,
        # one section per goal of the command, in the order they were pursued; a goal not reported is a failure
        "ordered": mission.goals.ordered,
        "goals": goals,
        "unreported": [g["goal"] for g in goals if not g["reported"]],
        "sim_time_s": round(world.time, 2),
        "budget_s": mission.config.mission.max_sim_time_s,
        "wall_time_s": round(wall_time_s, 2),
        "startup_s": round(startup_s, 2),
        # what the set-up stages did not take is the loop's imports and the config
        "startup_stages_s": {
            "imports and config": round(startup_s - sum(mission.startup_stages.values()), 3),
            **mission.startup_stages,
        },
        # the first sweep runs while the language model may still be loading: its first answer came then
        "first_heuristic_s": None if first_heuristic_s is None else round(first_heuristic_s, 2),
        "distance_m": round(distance_m(traj), 2),
        "energy_wh": round(energy_wh(traj), 3),
        "energy_model": f"{HOTEL_W:.0f} W hotel + propulsion {PROPULSION_W_AT_CRUISE:.0f} W at "
        f"{CRUISE_MPS} m/s, scaling with speed cubed (estimate)",
        "collisions": world.collisions,
        "replans": {flag: n for flag, n in mission.flags.items() if flag != "∅"},
        "phases": mission.phases,
        "proposed_plans": mission.proposals,
        "invalid_plans": mission.invalid_plans,
        "events_lost": mission.events.lost,
        "actions": dict(Counter(e.split("(")[0] for p in mission.phases for e in p["plan"])),
        "targets": targets,
        "object_kinds": kinds,
        "gps_fixes": [{"time_s": round(f.time_s, 1), "drift_m": round(f.drift_m, 2)} for f in estimator.fixes],
        "search": search_figures(mission, truth),
        # the remote models' failures and whether their breakers opened (only the backends that have one)
        "remote": {
            role: dataclasses.asdict(backend.breaker.state())
            for role, backend in (("llm", mission.llm), ("vlm", mission.perception))
            if isinstance(backend, Guarded)
        },
        "versions": versions(),
        "config_hash": mission.config.digest(),
        "out_dir": str(mission.out_dir),
    }


def goal_sections(mission, targets: dict[str, dict[str, Any]], truth: dict) -> list[dict]:
    """Per goal: its target, when it was pursued and reported, the estimate judged against the truth as
    VERIFY_RADIUS_M says (with the goal's own reference), and its photos and report record."""
    out, sections = mission.out_dir, []
    progress = sorted(mission.agenda.progress, key=lambda p: (p.started_s is None, p.started_s or 0.0))
    for p in progress:
        found = targets.get(p.target, {})
        error = found.get("error_m")
        verified = error is not None and error <= VERIFY_RADIUS_M
        reference = command_reference(p.goal.text, mission.config.llm.knowledge)
        if verified and reference is not None:
            obj = truth[found["nearest_object"]]
            verified = any(
                o.kind == reference and math.hypot(o.x - obj.x, o.y - obj.y) <= VERIFY_RADIUS_M for o in truth.values()
            )
        record = out / f"report_{p.target}.json"
        photos = sorted(str(f.relative_to(out)) for f in out.glob(f"photos/{p.target}_*.png")) if p.target else []
        sections.append(
            {
                "goal": p.goal.text,
                "target": p.target,
                "reference": reference,
                "reported": p.reported_s is not None,
                "verified": verified,
                "started_s": None if p.started_s is None else round(p.started_s, 1),
                "reported_s": None if p.reported_s is None else round(p.reported_s, 1),
                "phases": p.phases,
                "error_m": error,
                "photos": photos,
                "record": record.name if p.target and record.is_file() else None,
            }
        )
    return sections


def search_figures(mission, truth: dict) -> dict:
    """Evaluation of the search: re-covered track, the oracle's straight-line time to the target (the lower
    bound) and how far the map's dead-reckoned frame drifted from the truth."""
    start = mission.world.scenario.start
    wanted = [o for o in truth.values() if o.name == mission.command_target]
    wanted = wanted or [o for o in truth.values() if o.kind == mission.command_target]
    oracle_s = None if not wanted else round(math.hypot(wanted[0].x - start.x, wanted[0].y - start.y) / CRUISE_MPS, 1)
    drift = np.zeros(0)
    traj = mission.world.trajectory
    if mission.track and len(traj):
        t, x, y = np.asarray(mission.track).T
        drift = np.hypot(x - np.interp(t, traj[:, 0], traj[:, 1]), y - np.interp(t, traj[:, 0], traj[:, 2]))
    belief = mission.belief.state()
    return {
        "strategy": mission.config.search.strategy,
        "prior": mission.config.search.prior,
        "recovered_fraction": round(mission.belief.recovered_fraction, 4),
        "oracle_s": oracle_s,
        "map_drift_max_m": round(float(drift.max()), 2) if drift.size else None,
        "map_drift_end_m": round(float(drift[-1]), 2) if drift.size else None,
        "belief": belief,
    }


def write_media(mission, report: dict) -> dict:
    """The pictures, the report page (report.html), then report.json with `missing_media`: what a failed
    write (a full disk) left out, the photos among them. Each file is written whole or not at all; a
    failure is a warning, never the mission's result. Returns the report as written."""
    out = mission.out_dir
    missing = [str(p.relative_to(out)) for p in mission.context.unwritten]
    for name, draw in _media(mission).items():
        try:
            with replacing(out / name) as tmp:
                draw(tmp)
        except OSError as exc:
            LOG.warning("%s not written (%s): the report lists it under missing_media", out / name, exc)
            missing.append(name)
    report = strict({**report, "missing_media": missing})
    try:  # the page shows what is missing so far: it cannot list itself
        write_page(out, report)
    except OSError as exc:
        LOG.warning("%s not written (%s): the report lists it under missing_media", out / "report.html", exc)
        report = {**report, "missing_media": [*missing, "report.html"]}
    try:
        write_report(out / "report.json", report)
    except OSError as exc:
        LOG.warning("%s not written (%s)", out / "report.json", exc)
    return report


def _media(mission) -> dict[str, Callable[[Path], object]]:
    """Each picture's file name and the writer that draws it into a given path."""
    traj = mission.world.trajectory
    media: dict[str, Callable[[Path], object]] = {}
    if len(traj):
        x0, y0 = traj[:, 1].min(), traj[:, 2].min()
        x1, y1 = traj[:, 1].max(), traj[:, 2].max()
        pad = max(40.0, 0.15 * max(x1 - x0, y1 - y0))
        bounds = (x0 - pad, y0 - pad, x1 + pad, y1 + pad)
        media["trajectory.png"] = lambda path: save_png(path, map_image(mission.world, 800, bounds))
    truth = Truth(
        tuple((float(x), float(y)) for x, y in traj[::20, 1:3]),
        tuple((o.kind, o.x, o.y) for o in mission.world.ground_truth().objects),
    )
    places = mission.map.places
    media["map.png"] = lambda path: save_picture(
        mission.belief, path, places=places, chosen=places[0].name if places else None, truth=truth
    )
    if mission.frames.frames:
        video = f"camera.{mission.config.mission.video}"
        media[video] = lambda path: save_video(path, mission.frames.frames, fps=8.0, scale=2)
    return media
