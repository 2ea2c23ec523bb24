"""The one place that wires the loop: command → heuristic → plan → executors → sensors → flag → planner.

Each phase: the latest sense sweep is folded into the georeferenced belief map (oceanplan/map) and
into a scene of what is in view, the search strategy offers the map's places (PDDL area objects of
this phase), the LLM planner gives a heuristic (s_init/s_goal), the task planner a validated plan,
and the motion planner executes it action by action while the holistic replanner reads the IMU,
laser and DVL after every dead-reckoning step (which also feed the map's track and depth):

- flag 3 → the running executor applies a corrective control and carries on;
- flag 2 → the executor is stopped, the state is rewritten with `replanned` and re-solved (rescue),
  or, for a violated precondition, re-solved from the perceived state (the first in a phase is
  reported to the LLM planner: a remote model whose plans keep being blocked ends up distrusted);
- flag 1 → the phase ends and the LLM planner re-assesses (a missing effect, a failed action, the
  heuristic's plan ran out without reaching the goal, or its target is reported and the command has
  another goal open);
- flag 0 → the last open goal's target is reported: the mission is done.

A compound command's goals are pursued one at a time (`agenda`), over one belief map and one semantic
map kept across them.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from unified_planning.model import Problem

from oceanplan.config import Config
from oceanplan.errors import NoPlanError
from oceanplan.llm.goals import Command, split_goals
from oceanplan.llm.knowledge import load_knowledge
from oceanplan.llm.planner import Accountable, make_planner
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.map.belief import BeliefMap
from oceanplan.map.observe import observe_views
from oceanplan.map.swath import SonarSettings, observe_ping
from oceanplan.mission.agenda import Agenda, outline
from oceanplan.mission.events import EventLog
from oceanplan.mission.outputs import FrameRecorder, video_frame
from oceanplan.mission.scene import fold
from oceanplan.mission.startup import Stages, search_setup
from oceanplan.motion import EXECUTORS, Executor, Status, make_context
from oceanplan.perception.backends import make_perception
from oceanplan.replan.conditions import apply_effects
from oceanplan.replan.feedback import feedback
from oceanplan.replan.flags import Flag, Trigger
from oceanplan.replan.replanner import Replanner
from oceanplan.search import SearchState, make_strategy
from oceanplan.task import pddl_io
from oceanplan.task.places import with_places
from oceanplan.task.problem import rescue_task, with_targets
from oceanplan.task.session import PlanningSession
from oceanplan.types import Literal, Plan, PlanningTask, PlanStep
from sim import Control, OceanWorld
from sim.scenario import Scenario

LASTING = frozenset({"captured", "reported", "replanned", "rescued"})
"""Predicates whose facts outlive a phase; the others describe the vehicle's current surroundings
(`approached` among them: it holds while the sweep sees the object close)."""
PING_S = 1.0
"""The map reads the multibeam once a second: a fan every 1.5 m of track, against 5 m cells."""


@dataclass(frozen=True)
class Outcome:
    """How a phase ended: the trigger that ended it and, for the last phase, the mission's end."""

    trigger: Trigger
    finished: bool = False
    success: bool = False


class Mission:
    """A whole mission on one simulated world; `run()` returns the report's raw material."""

    def __init__(
        self,
        command: str,
        scenario: Scenario | str,
        config: Config,
        seed: int | None,
        out_dir: Path,
        on_event: Callable[[dict], None] | None = None,
        goals: Command | None = None,
    ) -> None:
        """`goals`: the command grounded part by part (`goals.ground_goals`); by default split by its words."""
        self.command, self.config, self.out_dir = command, config, Path(out_dir)
        self.goals = goals or split_goals(command)
        self.agenda = Agenda(self.goals)
        if config.mission.torch_threads > 0:
            torch.set_num_threads(config.mission.torch_threads)
        self.events = EventLog(self.out_dir / "events.jsonl")
        self.on_event = on_event or (lambda event: None)
        clock = Stages()
        with clock("world"):
            self.world = OceanWorld(scenario, seed)
        with clock("task planner"):
            domain = Path(config.planner.domain) if config.planner.domain else pddl_io.default_domain()
            self.problem = pddl_io.read_problem(domain, pddl_io.default_problem())  # errors name the file and line
            self.problem = with_targets(self.problem, load_knowledge(config.llm.knowledge or None).names())
            self.session = PlanningSession(self.problem, config.planner.engine, config.planner.htn)
        with clock("perception"):
            self.perception = make_perception(
                config.vlm, self.world, log=lambda text: self.log("vlm", text=text), knowledge=config.llm.knowledge
            )
        with clock("llm planner"):
            self.llm = make_planner(config.llm, self.problem, log=lambda text: self.log("llm", text=text))
        with clock("motion"):
            self.context = make_context(self.world, self.perception.detect, self.out_dir, config.motion)
        with clock("belief map"):
            knowledge = load_knowledge(config.llm.knowledge or None)
            named = knowledge.named_in(command)
            self.command_target = named[0] if named else ""
            """The target class the command names word for word: what the oracle heads for, the report times."""
            self.belief = BeliefMap(
                self.world.scenario.size_m,
                config.search.cell_m,
                tuple(kind for kind, _ in knowledge.landscapes),
                config.search.pd,
            )
            search = config.search
            known = knowledge.target(self.command_target).sonar_pd if self.command_target else None
            self.sonar = (
                SonarSettings(known or search.sonar_pd, search.contact_false_rate, search.contact_m)
                if search.multibeam
                else None
            )
            self.strategy = make_strategy(search_setup(config, self.world, self.sonar, self.command_target))
            self._pinged_at = -math.inf
        self.startup_stages = clock.seconds
        self.context = dataclasses.replace(self.context, monitor=self._monitor, describer=self.perception.describe)
        self.replanner = Replanner(config.replan, clock=lambda: self.world.time)
        self.map = SemanticMap()
        self.track: list[tuple[float, float, float]] = []
        """Dead-reckoned (t, x, y) after every step: the map's frame, compared with the truth in the report."""
        self._prior_weights: dict[str, dict[str, float]] = {}
        """The knowledge prior per goal (its words): the hints do not change during a mission."""
        self.state: set[Literal] = set()
        self.flags: dict[str, int] = {str(f): 0 for f in Flag}
        self.phases: list[dict] = []
        self.frames = FrameRecorder(config.mission.video_frames)
        self._video_rng = np.random.default_rng([self.world.seed, 11])  # the video draws no sensor noise
        self.proposals = 0
        self.invalid_plans = 0
        self._last_views: tuple = ()
        self.target = ""
        self.first_heuristic_at = 0.0
        """perf_counter() when the LLM planner first answered (the report's `first_heuristic_s`)."""
        self._phase_problem = self.problem
        """The domain with this phase's places as its areas: what plans are checked against."""
        self._phase_places: tuple[str, ...] | None = None
        """This phase's place names: the task planner plans over its pool of areas renamed to them."""

    # ---- logging ---------------------------------------------------------------------------------
    def log(self, kind: str, **data) -> dict:
        event = self.events.write(kind, self.world.time, **data)
        self.on_event(event)
        return event

    def _flag(self, trigger: Trigger, how: str = "") -> None:
        """Count and log a flag as handled by its owner; `how` says what a corrective control did."""
        self.flags[str(trigger.flag)] += 1
        owner = trigger.flag.owner
        self.log(
            "flag",
            flag=str(trigger.flag),
            cause=trigger.cause,
            detail=trigger.detail,
            direction=trigger.direction,
            handled_by=f"{owner}: {how}" if how else owner,
        )

    def _end(self, trigger: Trigger) -> Outcome:
        """Log a flag that ends the phase and hand it to its owner: on 0 the mission ends, on 1 the
        next phase's LLM planner re-assesses."""
        self._flag(trigger)
        done = trigger.flag is Flag.DONE
        return Outcome(trigger, finished=done, success=done)

    def _monitor(self, control: Control) -> None:
        """Called by the motion context after every dead-reckoning step: feed the replanner and the map."""
        w = self.world
        dvl = w.dvl()
        self.replanner.observe(feedback(w.time, w.imu(), dvl, w.laser(), control.speed))
        x, y, z = self.context.estimator.position
        if self.track:
            _, x0, y0 = self.track[-1]
            self.belief.move(x0, y0, x, y, w.time)
        self.track.append((w.time, x, y))
        self.belief.sound(x, y, z - dvl.altitude_m)
        if self.sonar is not None and w.time - self._pinged_at >= PING_S:
            self._pinged_at = w.time
            observe_ping(self.belief, w.multibeam(), x, y, z, self.context.heading(), w.time, self.sonar)
        self.frames.offer(lambda: video_frame(w, 96, self._video_rng))

    # ---- the belief map and the search -------------------------------------------------------------
    def _observe(self, views) -> None:
        """A sense sweep into the belief map (footprints, landscapes, sightings)."""
        x, y, _ = self.context.estimator.position
        observe_views(
            self.belief,
            views,
            x,
            y,
            self.world.dvl().altitude_m,
            self.world.scenario.visibility_m,
            self.config.vlm.fov_deg,
            self.world.time,
        )

    def _places(self, x: float, y: float, heading: float):
        """This phase's places (best first) and the problem holding them as its area objects."""
        goal = self.agenda.current.goal.text
        if goal not in self._prior_weights:  # asked once per goal
            knows = self.config.search.prior == "knowledge"
            self._prior_weights[goal] = self.llm.prior_weights(goal, self.belief.classes) if knows else {}
        self.belief.set_prior(self._prior_weights[goal])
        places = self.strategy.places(SearchState(self.belief, x, y, heading, self.world.time))
        return places, with_places(self.problem, [p.name for p in places])

    # ---- the loop --------------------------------------------------------------------------------
    def run(self) -> Outcome:
        self.log(
            "mission",
            command=self.command,
            scenario=self.world.scenario.name,
            seed=self.world.seed,
            config_hash=self.config.digest(),
        )
        cfg = self.config.mission
        views = self._sweep()
        outcome = Outcome(Trigger(Flag.NONE, "start"))
        for phase in range(1, cfg.max_phases + 1):
            if self.world.time >= cfg.max_sim_time_s:
                outcome = Outcome(Trigger(Flag.NONE, "time_budget", f"{cfg.max_sim_time_s:.0f} s spent"), True)
                break
            outcome = self._phase(phase, views)
            if outcome.finished:
                break
            views = self._last_views or self._sweep()
        else:
            outcome = Outcome(Trigger(Flag.NONE, "phase_budget", f"{cfg.max_phases} phases spent"), True)
        self.log("end", success=outcome.success, cause=outcome.trigger.cause, detail=outcome.trigger.detail)
        return outcome

    def _sweep(self) -> tuple:
        """A sense sweep outside any plan (mission start, or a phase whose plan sensed nothing)."""
        executor = EXECUTORS["sense"](("ecomapper",))
        self._run_action(executor, PlanStep("sense", ("ecomapper",)))
        views = executor.result.views if executor.result else ()
        self._observe(views)
        return views

    def _phase(self, phase: int, views) -> Outcome:
        x, y, _ = self.context.estimator.position
        heading = self.context.heading()
        described = [(math.remainder(v.heading - heading, 2 * math.pi), v.scene) for v in views]
        scene = fold(described, math.degrees(heading), self.config.vlm.fov_deg)
        places, problem = self._places(x, y, heading)
        explored = {
            p.name
            for p in places  # a contact stays unexplored until a camera looked at it
            if p.kind != "contact" and self.belief.explored(p.x, p.y, self.config.search.cell_m * 4)
        }
        # Facts about targets persist; what is about the vehicle's surroundings (places explored, having
        # navigated or sensed here, being close to something) starts afresh each phase, from the scene
        # and the belief map.
        self.state = (
            {lit for lit in self.state if lit.predicate in LASTING}
            | {Literal("detected", (o.label,)) for o in scene.objects}
            | {Literal("approached", (o.label,)) for o in scene.objects if o.position == "close"}
            | {Literal("explored", (a,)) for a in explored}
        )
        self.map = self.map.update(scene, places, explored)
        if phase == 1 and self.goals.compound:  # the whole command as one HTN task network, logged
            self.log("outline", **outline(self.agenda, self.session, tuple(p.name for p in places)))
        choice = self.agenda.choose(lambda goal: self.llm.plan(goal.text, scene, self.map))
        heuristic = choice.heuristic
        self.first_heuristic_at = self.first_heuristic_at or time.perf_counter()
        if self.agenda.start(self.world.time) and self.goals.compound:
            self.log("goal", goal=choice.goal.text, target=heuristic.target, why=choice.why)
        if heuristic.area:  # the chosen place may lie beyond ground the map calls explored: it decides
            self.state.discard(Literal("explored", (heuristic.area,)))
        self.target = heuristic.target
        self.context = dataclasses.replace(self.context, places={p.name: (p.x, p.y) for p in places})
        self._phase_problem = problem
        self._phase_places = tuple(p.name for p in places)
        self.log(
            "phase",
            phase=phase,
            goal=choice.goal.text,
            heuristic=heuristic.text,
            target=heuristic.target,
            s_init=heuristic.s_init,
            s_goal=heuristic.s_goal,
            explanation=heuristic.explanation,
            scene=[o.text for o in scene.objects] + [d.text for d in scene.landscapes],
            places=[p.text for p in places],
            chosen=heuristic.area,
            belief=self.belief.state(),
            semantic_map=str(self.map),
        )
        self._last_views = ()
        if heuristic.proposal is not None:  # the no-task-planner ablation: the model's own sequence
            self.proposals += 1
            self.invalid_plans += not heuristic.proposal.valid
            self.log(
                "proposal",
                plan=str(heuristic.proposal),
                valid=heuristic.proposal.valid,
                reason=heuristic.proposal.reason,
                proposer=heuristic.proposal.proposer,
            )
            plan = Plan(heuristic.proposal.steps, self.llm.name, heuristic.proposal.valid)
        else:
            try:
                plan = self.session.solve(heuristic.task, places=self._phase_places)
            except NoPlanError as exc:
                return self._end(self.replanner.no_plan(exc))
        self.phases.append(
            {
                "phase": phase,
                "goal": choice.goal.text,
                "heuristic": heuristic.text,
                "s_init": heuristic.s_init,
                "s_goal": heuristic.s_goal,
                "plan": [str(s) for s in plan.steps],
                "start_s": round(self.world.time, 1),
            }
        )
        return self._execute(plan, heuristic.task)

    def _execute(self, plan: Plan, task: PlanningTask) -> Outcome:
        self.log("plan", plan=[str(s) for s in plan.steps], planner=plan.engine, methods=list(plan.methods))
        replans = 0
        steps = list(plan.steps)
        # a model's own sequence runs unchecked (ablation)
        checks = self._phase_problem if plan.engine == self.session.planner else None
        while steps:
            step = steps.pop(0)
            violated = self.replanner.before(checks, step, self.state)
            if violated is not None:  # flag 2: the task planner re-solves from the perceived state
                self._flag(violated)
                replans += 1
                if replans == 1 and isinstance(self.llm, Accountable):  # the heuristic's own plan is blocked
                    self.llm.report_failure(f"its plan was blocked: {violated.detail}")
                # these flag-1 ends are not logged as flags: the flag 2 just logged says why the phase ends
                escalated = self.replanner.replans_exhausted(violated, replans)
                if escalated is not None:
                    return Outcome(escalated)
                try:
                    steps = list(
                        self.session.solve(
                            PlanningTask(tuple(self.state), task.s_goal), places=self._phase_places
                        ).steps
                    )
                except NoPlanError as exc:
                    return Outcome(self.replanner.no_plan(exc))
                self.log("plan", plan=[str(s) for s in steps], planner=self.session.planner, cause=violated.cause)
                continue
            ended = self._dispatch(step, checks)
            if ended is not None:
                return ended
        for done in self.agenda.update(self.state, self.world.time):
            self.log("goal_reported", goal=done.goal.text, target=done.target, open=len(self.agenda.open))
        others = self.agenda.others(self.target)  # the command's other open goals: flag 0 waits for them
        return self._end(self.replanner.plan_ended(task.s_goal, self.state, self.target, others))

    def _dispatch(self, step: PlanStep, checks: Problem | None) -> Outcome | None:
        """Run one action; an Outcome when it ends the phase (or the mission), None to go on."""
        executor = EXECUTORS[step.action](step.args)
        status = self._run_action(executor, step)
        if isinstance(status, Outcome):
            return status
        if step.action == "sense" and executor.result is not None:
            self._last_views = executor.result.views
            self._observe(self._last_views)
            self.state.discard(Literal("detected", (step.args[-1],)))
            self.state |= {Literal("detected", (o.label,)) for o in executor.result.observations}
            self.state.add(Literal("env_sensed"))
        elif status is Status.SUCCESS:
            self.state = apply_effects(self._phase_problem, step, self.state)
        missed = self.replanner.after(checks, step, self.state, failed=status is Status.FAILURE)
        return None if missed is None else self._end(missed)

    def _run_action(self, executor: Executor, step: PlanStep) -> Status | Outcome:
        """Start, step until done, stop; after every step the replanner decides and the flag's owner acts."""
        self.log("action", action=str(step))
        self.replanner.reset()
        executor.start(self.context)
        status = Status.RUNNING
        while status is Status.RUNNING:
            status = executor.step()
            trigger = self.replanner.during(step.action)
            if trigger is None:
                continue
            if trigger.flag is Flag.MOTION:  # the motion planner corrects and the action goes on
                before = self.context.heading()
                control = executor.correct(trigger.cause)
                turn = math.degrees(math.remainder(control.heading - before, 2 * math.pi))
                side = "turn left" if turn > 1 else "turn right" if turn < -1 else "hold heading"
                self._flag(trigger, f"{side} ({turn:+.0f} deg)")
                self.replanner.reset()
            else:  # flag 2: the task planner takes over
                executor.stop()
                self._flag(trigger)
                return self._rescue(trigger)
        self.log("action_end", action=str(step), status=status.value)
        return status

    def _rescue(self, trigger: Trigger) -> Outcome:
        """Flag 2: rewrite the state with `replanned`, re-solve, execute what the task planner gives."""
        plan = self.session.solve(rescue_task(self.state), places=self._phase_places)
        self.log("plan", plan=[str(s) for s in plan.steps], planner=plan.engine, cause=trigger.cause)
        for step in plan.steps:
            executor = EXECUTORS[step.action](step.args, cause=trigger.detail)
            self._run_action(executor, step)
            self.state = apply_effects(self._phase_problem, step, self.state)
        return Outcome(trigger, finished=True, success=False)

    def close(self) -> None:
        self.session.close()
        self.world.close()
        self.events.close()
