"""Plain frozen data passed between the stages of the pipeline."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from oceanplan.errors import InputError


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
    """A validated task plan. `methods` records the HTN decomposition when one was used; `cost` is the
    plan's action cost by the problem's metric (None without one); `compiled` names what was compiled
    away for the engine, `notes` what its plan does not mean (e.g. costs it ignored)."""

    steps: tuple[PlanStep, ...]
    engine: str
    valid: bool
    timings: Timings = field(default_factory=Timings)
    methods: tuple[str, ...] = ()
    cost: int | float | None = None
    compiled: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()

    def __str__(self) -> str:
        return "[" + ", ".join(map(str, self.steps)) + "]"


# ---- what perception reports: objects with the paper's position categories, and landscapes ----

POSITIONS = ("left-far", "right-far", "center-far", "top-far", "bottom-far", "close")
AREAS = ("left", "right", "front", "back")
# Where an object in each position category lies, as a navigable area.
POSITION_AREA = {
    "left-far": "left",
    "right-far": "right",
    "center-far": "front",
    "top-far": "front",
    "bottom-far": "front",
    "close": "front",
}
AREA_PHRASE = {"left": "on the left", "right": "on the right", "front": "in front", "back": "behind"}


def area_of(offset: float) -> str:
    """The vehicle-relative area a view offset (rad, + left of the bow) looks into."""
    deg = math.degrees(math.remainder(offset, 2 * math.pi))
    if abs(deg) <= 45.0:
        return "front"
    if abs(deg) >= 135.0:
        return "back"
    return "left" if deg > 0 else "right"


def object_name(label: str) -> str:
    """The domain object for a label as people write it: 'coral reef' -> 'coral_reef'."""
    return "_".join(label.lower().replace("-", " ").split())


@dataclass(frozen=True)
class Observation:
    """One detected object: its class (a domain target; 'coral reef' is stored as 'coral_reef'), position
    category, and detector confidence."""

    label: str
    position: str
    confidence: float = 1.0
    heading_deg: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "label", object_name(self.label))
        if self.position not in POSITIONS:
            raise InputError(
                f"unknown position {self.position!r}; expected one of: {', '.join(POSITIONS)}", where="observation"
            )
        if not 0.0 <= self.confidence <= 1.0:
            raise InputError(f"confidence {self.confidence!r} is not within [0, 1]", where="observation")

    @property
    def area(self) -> str:
        return POSITION_AREA[self.position]

    @property
    def text(self) -> str:
        return f"a {self.label.replace('_', ' ')} {self.position}"


@dataclass(frozen=True)
class LandscapeDescriptor:
    """One landscape in view, e.g. kind 'bright plain', area 'left', text 'a bright plain on the left'; or
    one remembered from an earlier phase and not explored yet (`distance_m` > 0, `seen_phase`)."""

    kind: str
    area: str
    text: str = ""
    confidence: float = 1.0
    distance_m: float = 0.0
    """How far away a remembered landscape lies; 0 for one in view now."""
    seen_phase: int = 0
    """The phase whose sweep saw a remembered landscape."""

    def __post_init__(self) -> None:
        if self.area not in AREAS:
            raise InputError(f"unknown area {self.area!r}; expected one of: {', '.join(AREAS)}", where="landscape")
        if not self.kind.strip():
            raise InputError("a landscape needs a kind such as 'bright plain'", where="landscape")
        if self.distance_m < 0:
            raise InputError(f"distance {self.distance_m!r} m is negative", where="landscape")
        if not self.text:
            where = AREA_PHRASE[self.area]
            if self.distance_m > 0:
                where += f", {self.distance_m:.0f} m away (seen in phase {self.seen_phase})"
            object.__setattr__(self, "text", f"a {self.kind} {where}")


@dataclass(frozen=True)
class SceneDescription:
    """Everything perception reports for one phase."""

    objects: tuple[Observation, ...] = ()
    landscapes: tuple[LandscapeDescriptor, ...] = ()
    heading_deg: float | None = None

    def seen(self, label: str) -> tuple[Observation, ...]:
        return tuple(o for o in self.objects if o.label == label)

    def seen_near(self, label: str, reference: str | None) -> tuple[Observation, ...]:
        """Sightings of `label` beside `reference` (all of them when there is none): in an area where the
        reference is seen too, or anywhere when the reference is close by."""
        if reference is None:
            return self.seen(label)
        refs = self.seen(reference)
        if any(r.position == "close" for r in refs):
            return self.seen(label)
        return tuple(o for o in self.seen(label) if o.area in {r.area for r in refs})
