"""A phase's places renamed onto a fixed pool of area objects, so that a new phase is a new state.

Each mission phase offers a few named places of the map (`region_12_7`, ...) as its areas. Were
they the planner's objects, every phase would be a new problem to prepare (ground, compile, encode
the HTN): most of a phase's planning time. The session plans instead over a pool of area objects
that never changes (`pool_area_0`, `pool_area_1`, ...) and renames at its boundary: the phase's places
onto the pool on the way in, the plan's arguments back on the way out. The renaming is a
bijection on the phase's places. A plan naming a pool object the phase did not use (a goal that any
area would serve: the planner may pick an unused one) raises OutsidePhase, and the session solves
that phase's own problem instead.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from unified_planning.model import Problem

from oceanplan.errors import InvalidPlanError
from oceanplan.task.places import with_places
from oceanplan.types import Literal, PlanningTask, PlanStep

POOL_PREFIX = "pool_area_"
POOL_STEP = 8
"""The pool grows in steps of this many objects when a phase offers more places than it holds."""
_POOL_NAME = re.compile(rf"\b{POOL_PREFIX}\d+\b")


class OutsidePhase(InvalidPlanError):
    """The plan goes to a pool area that stands for none of the phase's places."""


class PlacePool:
    """The problem with the pool's areas for one domain problem, and the renaming for each phase."""

    def __init__(self, domain: Problem) -> None:
        self.domain = domain
        self.problem: Problem | None = None
        self._size = 0
        self._inward: dict[str, str] = {}
        self._outward: dict[str, str] = {}

    def enter(self, places: Sequence[str], task: PlanningTask) -> tuple[Problem, PlanningTask]:
        """The pool's problem (the same object while the pool is large enough) and `task` renamed onto it."""
        if len(places) > self._size or self.problem is None:
            self._size = -(-max(len(places), 1) // POOL_STEP) * POOL_STEP
            self.problem = with_places(self.domain, [f"{POOL_PREFIX}{i}" for i in range(self._size)])
        self._inward = {name: f"{POOL_PREFIX}{i}" for i, name in enumerate(dict.fromkeys(places))}
        self._outward = {v: k for k, v in self._inward.items()}
        return self.problem, PlanningTask(self._rename(task.s_init), self._rename(task.s_goal))

    def _rename(self, literals: tuple[Literal, ...]) -> tuple[Literal, ...]:
        return tuple(
            Literal(lit.predicate, tuple(self._inward.get(a, a) for a in lit.args), lit.positive) for lit in literals
        )

    def leave(
        self, steps: tuple[PlanStep, ...], methods: tuple[str, ...]
    ) -> tuple[tuple[PlanStep, ...], tuple[str, ...]]:
        """A plan's steps and HTN methods with the phase's place names back."""
        back = tuple(PlanStep(s.action, tuple(self._out(a) for a in s.args)) for s in steps)
        named = tuple(_POOL_NAME.sub(lambda m: self._out(m.group()), m) for m in methods)
        return back, named

    def _out(self, name: str) -> str:
        if _POOL_NAME.fullmatch(name):
            if name not in self._outward:
                raise OutsidePhase(f"the plan goes to {name}, a place this phase does not offer")
            return self._outward[name]
        return name
