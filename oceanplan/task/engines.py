"""The engine registry: a config word → the unified-planning engine that solves, and what it needs."""

from __future__ import annotations

import importlib.util
import signal
import threading
from collections.abc import Callable, Iterable
from dataclasses import dataclass

from unified_planning.engines import Engine, OptimalityGuarantee, PlanGenerationResult, PlanGenerationResultStatus
from unified_planning.model import AbstractProblem
from unified_planning.shortcuts import OneshotPlanner

from oceanplan.errors import EngineFailed, EngineUnavailable, InputError, OceanPlanError
from oceanplan.task.up_env import quiet_environment


@dataclass(frozen=True)
class EngineSpec:
    """How to reach one planner through unified-planning.

    `module` is the integration package that must be importable, `extra` the pip extra of
    oceanplan that installs it, `hierarchical` whether it solves HTN problems natively, `timeout`
    whether its unified-planning integration honours `solve(problem, timeout=...)` (up-pyperplan's
    ignores it with a warning, so `solve` below stops pyperplan with an alarm instead).
    """

    up_name: str
    module: str
    extra: str
    hierarchical: bool = False
    timeout: bool = True
    summary: str = ""
    factory: Callable[[], Engine] | None = None
    """Builds the engine directly instead of asking unified-planning's factory for `up_name`."""
    overstated: frozenset[str] = frozenset()
    """Features the integration's supported kind claims but the engine fails on: they are compiled away
    where a compiler can (`compilation.for_engine`), refused otherwise."""

    def available(self) -> bool:
        return importlib.util.find_spec(self.module) is not None

    def supported_features(self) -> frozenset[str]:
        """What the engine takes: its integration's supported kind, less what that overstates."""
        return frozenset(self.engine_class().supported_kind().features) - self.overstated

    def engine_class(self) -> type[Engine]:
        """The engine's class, whose `supported_kind` and `satisfies` answer without opening it."""
        return quiet_environment().factory.engine(self.up_name)


def _incremental_pyperplan(**options: str) -> Callable[[], Engine]:
    def make() -> Engine:
        from oceanplan.task.pyperplan_incremental import IncrementalPyperplan

        return IncrementalPyperplan(**options)

    return make


ENGINES: dict[str, EngineSpec] = {
    "pyperplan": EngineSpec(
        "pyperplan",
        "up_pyperplan",
        "",
        timeout=False,
        summary="weighted A* with h_add, in process (default)",
        factory=_incremental_pyperplan(),
    ),
    "pyperplan-opt": EngineSpec(
        "pyperplan-opt",
        "up_pyperplan",
        "",
        timeout=False,
        summary="A* with LM-cut, optimal",
        factory=_incremental_pyperplan(search="astar", heuristic="lmcut"),
    ),
    "fast-downward": EngineSpec("fast-downward", "up_fast_downward", "fast-downward", summary="LAMA-style, subprocess"),
    "fast-downward-opt": EngineSpec(
        "fast-downward-opt",
        "up_fast_downward",
        "fast-downward",
        summary="optimal FD",
        # its translator makes axioms of a negated quantifier, which the optimal search does not take
        overstated=frozenset({"EXISTENTIAL_CONDITIONS", "UNIVERSAL_CONDITIONS"}),
    ),
    "aries": EngineSpec(
        "aries",
        "up_aries",
        "aries",
        hierarchical=True,
        summary="CP-based, solves HTNs natively",
        overstated=frozenset({"STATIC_FLUENTS_IN_ACTIONS_COST"}),  # it takes constant costs only
    ),
}


def spec(name: str, where: str = "planner") -> EngineSpec:
    """The spec registered under `name`; an unknown or uninstalled engine is an InputError."""
    try:
        found = ENGINES[name]
    except KeyError:
        raise InputError(f"unknown planner {name!r}; expected one of: {', '.join(ENGINES)}", where=where) from None
    if not found.available():
        install = f"pip install 'oceanplan[{found.extra}]'" if found.extra else f"pip install {found.module}"
        raise EngineUnavailable(f"planner {name!r} needs the {found.module} package: {install}", where=where)
    return found


AUTO = "auto"
"""The --planner word for the first engine of ENGINES that takes the problem (`choose`)."""


def installed() -> list[str]:
    return [name for name, found in ENGINES.items() if found.available()]


def taking(features: Iterable[str], compilable: Iterable[str] = ()) -> list[str]:
    """The installed engines that support every one of `features`, natively or once `compilable` ones
    are compiled away."""
    wanted = set(features) - set(compilable)
    return [n for n in installed() if wanted <= ENGINES[n].supported_features()]


def optimal_for_costs() -> list[str]:
    """The installed engines that take action costs and guarantee a cost-optimal plan."""
    return [
        n for n in taking(["ACTIONS_COST"]) if ENGINES[n].engine_class().satisfies(OptimalityGuarantee.SOLVED_OPTIMALLY)
    ]


def open_engine(name: str) -> Engine:
    """A ready OneshotPlanner for `name` (kept open by the caller and reused for every re-solve)."""
    quiet_environment()
    found = spec(name)
    return found.factory() if found.factory else OneshotPlanner(name=found.up_name)


def supports(engine: Engine, problem: AbstractProblem) -> bool:
    return type(engine).supports(problem.kind)


def refusal(result: PlanGenerationResult, planner: str) -> OceanPlanError | None:
    """The error for a result that is no search outcome: a problem the engine refuses is bad input
    (exit 2), an engine that fails an internal error (exit 3), each with the engine's first error line;
    None for a plan or a search without one (no plan, exit 1, is the caller's)."""
    status = result.status
    if status not in (PlanGenerationResultStatus.UNSUPPORTED_PROBLEM, PlanGenerationResultStatus.INTERNAL_ERROR):
        return None
    errors = [m.message for m in result.log_messages or () if m.message.strip()]
    said = f": {errors[0].splitlines()[0]}" if errors else ""
    if status == PlanGenerationResultStatus.UNSUPPORTED_PROBLEM:
        return InputError(f"planner {planner} refused the problem as unsupported{said}", where="planner")
    return EngineFailed(f"planner {planner} failed (status {status.name}){said}")


class _Expired(Exception):
    """Raised by the alarm that stops an engine which ignores its time limit."""


def solve(engine: Engine, found: EngineSpec, problem: AbstractProblem, timeout: float | None = None):
    """`engine.solve(problem)` within `timeout` seconds (None: no limit): passed to the engine where its
    integration honours it, else an alarm that interrupts it (in the main thread only: signals are
    delivered there; elsewhere such an engine runs unbounded). Out of time is status TIMEOUT."""
    if timeout is None:
        return engine.solve(problem)
    if found.timeout:
        return engine.solve(problem, timeout=timeout)
    if threading.current_thread() is not threading.main_thread():
        return engine.solve(problem)

    armed = [True]

    def expire(signum, frame):
        if armed[0]:  # not once the engine has returned: its result stands
            raise _Expired

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, max(timeout, 1e-3))
    try:
        result = engine.solve(problem)
        armed[0] = False
        return result
    except _Expired:
        return PlanGenerationResult(PlanGenerationResultStatus.TIMEOUT, None, engine.name)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
