"""One planning session per process: parse and compile once, re-solve fast as the state changes.

The replanner calls `solve(task)` each time the world moves on. What the engine sees (the flat
problem, the HTN, or the HTN's STRIPS encoding, compiled for the engine's capabilities) is prepared
once and kept; a state change only rewrites its initial state in place, and so does a new goal of
positive atoms (the flat goal, or the HTN encoding's initial task network). A mission phase's places
are renamed onto a fixed pool of areas (`oceanplan.task.slots`), so a new phase is a new state too.
Every plan is mapped back and validated against the original flat problem, and an HTN plan (from the
encoding or aries alike) must also be a decomposition of the goal's task network (`refinement`): an
invalid plan raises, it is never returned.
"""

from __future__ import annotations

import time

from unified_planning.engines import Engine, PlanGenerationResultStatus, ValidationResultStatus
from unified_planning.engines.results import POSITIVE_OUTCOMES
from unified_planning.model import AbstractProblem, FNode, Problem
from unified_planning.model.htn import HierarchicalProblem
from unified_planning.plans import ActionInstance, SequentialPlan
from unified_planning.shortcuts import PlanValidator

from oceanplan.errors import InputError, InvalidPlanError, NoPlanError
from oceanplan.task import engines
from oceanplan.task.compilation import Compiled, for_engine
from oceanplan.task.costs import plan_cost
from oceanplan.task.htn import auv_htn, goal_network
from oceanplan.task.htn_encoding import HTNEncoding, stack_depth
from oceanplan.task.places import with_places
from oceanplan.task.problem import atom, goal_of, with_task
from oceanplan.task.refinement import require_decomposition
from oceanplan.task.slots import OutsidePhase, PlacePool
from oceanplan.types import Literal, Plan, PlanningTask, PlanStep, Timings


def _steps(actions) -> tuple[PlanStep, ...]:
    return tuple(PlanStep(a.action.name, tuple(str(p) for p in a.actual_parameters)) for a in actions)


class _Prepared:
    """The problem an engine solves for one goal, compiled to what it supports, kept across states."""

    def __init__(self, original: Problem, engine: Engine, spec: engines.EngineSpec, htn: bool) -> None:
        self.encoding: HTNEncoding | None = None
        self.htn: HierarchicalProblem | None = None
        source: AbstractProblem = original
        if htn:
            source = self.htn = auv_htn(original)
            if not spec.hierarchical:  # a stack deep enough for any one-task goal: a new goal is a new state
                depth = max(stack_depth(source), *(stack_depth(source, [t]) for t in source.tasks))
                self.encoding = HTNEncoding(source, depth)
                source = self.encoding.problem
        self.source = source
        if isinstance(source, HierarchicalProblem):  # aries, natively
            if not engines.supports(engine, source):
                raise InputError(f"planner {spec.up_name} cannot solve this hierarchical problem", where="planner")
            self.compiled = Compiled(source)
        else:
            assert isinstance(source, Problem)
            self.compiled = for_engine(source, engine, spec.up_name)
        self.problem, self.map_back = self.compiled.problem, self.compiled.back
        names = {f.name for f in self.problem.fluents}
        self._twin = {f.name: f"not_{f.name}" for f in source.fluents if f"not_{f.name}" in names}
        self._flat = source is original

    def set_fact(self, fact: FNode, value: bool) -> None:
        """Rewrite one atom of the initial state everywhere, with the negated twin the compiler made."""
        for problem in {id(self.source): self.source, id(self.problem): self.problem}.values():
            problem.set_initial_value(fact, value)
        twin = self._twin.get(fact.fluent().name)
        if twin is not None and self.problem is not self.source:
            self.problem.set_initial_value(self.problem.fluent(twin)(*fact.args), not value)

    def set_goal(self, goals: tuple[Literal, ...]) -> bool:
        """Take a new goal of positive atoms in place (the original problem's goal is the caller's); False
        when this preparation cannot (a negative goal, a native HTN, a deeper task network)."""
        if not all(g.positive for g in goals):
            return False
        if self.encoding is not None:
            facts = self.encoding.network_facts(goal_network(goals))
            if facts is None:
                return False
            for fact in self.encoding.network:
                self.set_fact(fact, False)
            for fact in facts:
                self.set_fact(fact, True)
            self.encoding.network = facts
            return True
        if not self._flat:
            return False
        if self.problem is not self.source:  # the compiled copy holds the same positive atoms
            self.problem.clear_goals()
            for goal in goals:
                self.problem.add_goal(atom(self.problem, goal))
        return True

    def require_decomposition(self, original: Problem, steps: tuple[PlanStep, ...], planner: str) -> None:
        """An HTN plan must decompose the task network of `original`'s goal, whichever engine found it."""
        if self.htn is None:
            return
        tasks = {t.name: t for t in self.htn.tasks}
        network = [(tasks[t], [original.object(a) for a in args]) for t, args in goal_network(goal_of(original))]
        require_decomposition(self.htn, original, steps, planner, network)

    def decode(self, result, original: Problem) -> tuple[SequentialPlan, tuple[PlanStep, ...], tuple[str, ...]]:
        """The engine's plan as primitive actions of `original`, and the HTN methods used."""
        plan = result.plan
        if self.map_back is not None:
            plan = plan.replace_action_instances(self.map_back)
        if self.encoding is not None:
            decoded = self.encoding.decode(plan)
            actions = [
                ActionInstance(original.action(s.action), [original.object(a) for a in s.args]) for s in decoded.steps
            ]
            return SequentialPlan(actions, environment=original.environment), decoded.steps, decoded.methods
        if hasattr(plan, "action_plan"):  # a hierarchical plan from a native HTN engine
            methods = tuple(f"{m.method.name}({', '.join(map(str, m.parameters))})" for _, m in plan.methods())
            return plan.action_plan, _steps(plan.action_plan.actions), methods
        return plan, _steps(plan.actions), ()


def _only_goal_missed(problem: Problem, plan: SequentialPlan) -> bool:
    """Whether every action of `plan` is applicable in turn and only the goal is not reached."""
    with PlanValidator(name="sequential_plan_validator") as validator:
        validator.skip_checks = True
        relaxed = problem.clone()
        relaxed.clear_goals()
        return validator.validate(relaxed, plan).status == ValidationResultStatus.VALID


class PlanningSession:
    """Solve PlanningTasks over one domain with one engine, flat or through the HTN."""

    def __init__(
        self,
        base: Problem,
        planner: str = "pyperplan",
        htn: bool = False,
        parse_s: float = 0.0,
        validate: bool = True,
        timeout: float | None = None,
    ) -> None:
        """`validate=False` is for sub-problems whose composed plan the caller validates as a whole;
        `timeout` bounds each search, in seconds (`engines.solve`)."""
        self.base = base
        self.validate = validate
        self.timeout = timeout
        self.planner = planner
        self.htn = htn
        self._spec = engines.spec(planner)
        self._engine = engines.open_engine(planner)
        self._validator = PlanValidator(name="sequential_plan_validator")
        # Capabilities are checked once, when a problem is prepared; UP would recompute the
        # problem kind on every call otherwise, which costs more than the search itself.
        self._engine.skip_checks = True
        self._validator.skip_checks = True
        self._parse_s = parse_s
        self._original: Problem | None = None
        self._prepared: _Prepared | None = None
        self._goal: tuple | None = None
        self._facts: set[FNode] = set()
        self._pool = PlacePool(base)

    def close(self) -> None:
        self._engine.__exit__(None, None, None)
        self._validator.__exit__(None, None, None)

    def __enter__(self) -> PlanningSession:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def solve(
        self, task: PlanningTask | None = None, base: Problem | None = None, places: tuple[str, ...] | None = None
    ) -> Plan:
        """A validated plan for `task` (default: the base problem's own state and goal). With `places`
        (a mission phase's areas, replacing the base problem's) the task is planned over the session's
        pool of areas and its plan renamed back; a new `base` is prepared afresh."""
        if places is not None:
            if task is None:
                raise InputError("a phase's places need the task that names them", where="planner")
            try:
                return self._solve(*self._pool.enter(places, task), pooled=True)
            except OutsidePhase:  # rare: the phase's own problem, in a session of its own (the pool stays)
                with PlanningSession(with_places(self._pool.domain, places), self.planner, self.htn) as own:
                    return own.solve(task)
        return self._solve(base, task, pooled=False)

    def _solve(self, base: Problem | None, task: PlanningTask | None, pooled: bool) -> Plan:
        t0 = time.perf_counter()
        if base is not None and base is not self.base:
            self.base, self._original, self._prepared, self._goal = base, None, None, None
        original = self._set_task(task)
        if self._prepared is None:
            self._prepared = _Prepared(original, self._engine, self._spec, self.htn)
        compile_s = time.perf_counter() - t0
        t1 = time.perf_counter()
        result = engines.solve(self._engine, self._spec, self._prepared.problem, self.timeout)
        search_s = time.perf_counter() - t1
        self._check_status(result)
        plan, steps, methods = self._prepared.decode(result, original)
        t2 = time.perf_counter()
        cost = None
        if self.validate:
            cost = self.check(original, plan)
            self._prepared.require_decomposition(original, steps, self.planner)
        validate_s = time.perf_counter() - t2
        parse_s, self._parse_s = self._parse_s, 0.0  # parsing is charged to the first solve only
        if pooled:
            steps, methods = self._pool.leave(steps, methods)
        timings = Timings(parse_s, compile_s, search_s, validate_s)
        compiled = self._prepared.compiled
        return Plan(steps, self.planner, self.validate, timings, methods, cost, compiled.applied, compiled.notes)

    def check(self, problem: Problem, plan: SequentialPlan) -> int | float | None:
        """Validate `plan` on `problem` with UP's SequentialPlanValidator; an invalid plan raises. Returns
        the plan's action cost by `problem`'s metric (None without one)."""
        verdict = self._validator.validate(problem, plan)
        if verdict.status != ValidationResultStatus.VALID and self.htn and _only_goal_missed(problem, plan):
            raise NoPlanError(  # the hierarchy's refinement runs, but its task network does not mean this goal
                f"the HTN's decomposition [{', '.join(map(str, plan.actions))}] runs but does not reach the goal "
                f"(planner {self.planner}); "
                "plan flat ([planner] htn = false) for goals the HTN's methods do not decompose into",
                proven=False,
            )
        if verdict.status != ValidationResultStatus.VALID:
            raise InvalidPlanError(f"planner {self.planner} returned an invalid plan {plan}: {verdict.reason}")
        return plan_cost(verdict.metric_evaluations)

    def _set_task(self, task: PlanningTask | None) -> Problem:
        """Bring the original problem (and the prepared one) to the task's state and goal."""
        if self._original is not None and task is None:
            return self._original
        goal = task.s_goal if task else None
        if task is not None and goal != self._goal and self._original is not None and self._prepared is not None:
            if self._prepared.set_goal(task.s_goal):  # a new goal in place; the state follows below
                self._original.clear_goals()
                for literal in task.s_goal:
                    self._original.add_goal(atom(self._original, literal))
                self._goal = goal
            else:
                self._prepared = None
        if self._original is None or goal != self._goal:
            self._original = with_task(self.base, task) if task else self.base.clone()
            self._facts = {f for f, v in self._original.explicit_initial_values.items() if v.is_true()}
            self._goal, self._prepared = goal, None
            return self._original
        assert task is not None  # a None task returned above, with or without an original
        wanted = {atom(self._original, lit) for lit in task.s_init if lit.positive}
        for fact, value in [(f, False) for f in self._facts - wanted] + [(f, True) for f in wanted - self._facts]:
            self._original.set_initial_value(fact, value)
            if self._prepared is not None:
                self._prepared.set_fact(fact, value)
        self._facts = wanted
        return self._original

    def _check_status(self, result) -> None:
        """No plan is exit 1 only when the engine searched: a problem it refuses is bad input (2), an
        engine that fails is an internal error (3), each with the engine's first error line."""
        status = result.status
        if status in POSITIVE_OUTCOMES:
            return
        error = engines.refusal(result, self.planner)
        if error is not None:
            raise error
        proven = status == PlanGenerationResultStatus.UNSOLVABLE_PROVEN
        why = "the goal is proven unreachable" if proven else "search ended without a plan and without a proof"
        raise NoPlanError(f"{why} (planner {self.planner}, status {status.name})", proven=proven)
