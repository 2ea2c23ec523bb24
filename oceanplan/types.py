"""Plain frozen data passed between the stages of the pipeline."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Literal:
    """A ground PDDL atom, possibly negated: `(detected warship)` or `(not (approached warship))`."""

    predicate: str
    args: tuple[str, ...] = ()
    positive: bool = True

    def atom(self) -> str:
        inner = " ".join((self.predicate, *self.args))
        return f"({inner})"

    def __str__(self) -> str:
        return self.atom() if self.positive else f"(not {self.atom()})"


@dataclass(frozen=True)
class PlanningTask:
    """The LLM planner's structured heuristic: a symbolic initial state and goal."""

    s_init: tuple[Literal, ...]
    s_goal: tuple[Literal, ...]

    def __str__(self) -> str:
        init = " ".join(map(str, self.s_init)) or "()"
        goal = " ".join(map(str, self.s_goal))
        return f"s_init = {init}\ns_goal = {goal}"


@dataclass(frozen=True)
class PlanStep:
    """One primitive action of a task plan, e.g. `approach(warship)`."""

    action: str
    args: tuple[str, ...] = ()

    def __str__(self) -> str:
        return f"{self.action}({', '.join(self.args)})"


@dataclass(frozen=True)
class Timings:
    """Wall-clock seconds spent in each planning stage of one solve."""

    parse_s: float = 0.0
    compile_s: float = 0.0
    search_s: float = 0.0
    validate_s: float = 0.0

    @property
    def total_s(self) -> float:
        return self.parse_s + self.compile_s + self.search_s + self.validate_s


@dataclass(frozen=True)
class Plan:
    """A validated task plan. `methods` records the HTN decomposition when one was used."""

    steps: tuple[PlanStep, ...]
    engine: str
    valid: bool
    timings: Timings = field(default_factory=Timings)
    methods: tuple[str, ...] = ()

    def __str__(self) -> str:
        return "[" + ", ".join(map(str, self.steps)) + "]"
