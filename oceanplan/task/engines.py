"""The engine registry: a config word → the unified-planning engine that solves, and what it needs."""

from __future__ import annotations

import importlib.util
import signal
import threading
from collections.abc import Callable
from dataclasses import dataclass

from unified_planning.engines import Engine, PlanGenerationResult, PlanGenerationResultStatus
from unified_planning.model import AbstractProblem
from unified_planning.shortcuts import OneshotPlanner

from oceanplan.errors import EngineUnavailable, InputError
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

    def available(self) -> bool:
        return importlib.util.find_spec(self.module) is not None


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
    "fast-downward-opt": EngineSpec("fast-downward-opt", "up_fast_downward", "fast-downward", summary="optimal FD"),
    "aries": EngineSpec("aries", "up_aries", "aries", hierarchical=True, summary="CP-based, solves HTNs natively"),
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


def open_engine(name: str) -> Engine:
    """A ready OneshotPlanner for `name` (kept open by the caller and reused for every re-solve)."""
    quiet_environment()
    found = spec(name)
    return found.factory() if found.factory else OneshotPlanner(name=found.up_name)


def supports(engine: Engine, problem: AbstractProblem) -> bool:
    return type(engine).supports(problem.kind)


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
