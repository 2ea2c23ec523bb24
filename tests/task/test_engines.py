"""Every engine in the registry solves the default problem; missing or unknown ones say what to do; time limits."""

from __future__ import annotations

import signal
import time

import pytest
from unified_planning.engines import PlanGenerationResultStatus

from oceanplan.errors import EngineUnavailable, InputError
from oceanplan.task import engines
from oceanplan.task.session import PlanningSession

PAPER_PLAN = ["approach(warship)", "capture(warship)", "report(warship)"]


@pytest.mark.parametrize("name", list(engines.ENGINES))
@pytest.mark.parametrize("htn", [False, True])
def test_every_engine_solves_the_default_problem(auv_problem, name, htn):
    spec = engines.ENGINES[name]
    if not spec.available():
        pytest.skip(f"{spec.module} not installed (pip install 'oceanplan[{spec.extra}]')")
    with PlanningSession(auv_problem, name, htn=htn) as session:
        plan = session.solve()
    assert [str(s) for s in plan.steps] == PAPER_PLAN


def test_unknown_engine_lists_the_known_ones():
    with pytest.raises(InputError, match="unknown planner 'lama'; expected one of: pyperplan, pyperplan-opt"):
        engines.spec("lama")


def test_missing_engine_names_the_pip_extra(monkeypatch):
    monkeypatch.setitem(engines.ENGINES, "ghost", engines.EngineSpec("ghost", "no_such_module_xyz", "ghost"))
    with pytest.raises(EngineUnavailable, match=r"pip install 'oceanplan\[ghost\]'"):
        engines.spec("ghost")


class _Slow:
    """An engine that ignores time limits and would take 30 s."""

    name = "slow"

    def solve(self, problem, timeout=None):
        assert timeout is None, "an engine without timeout support is not given one"
        time.sleep(30)


def test_an_engine_that_ignores_its_time_limit_is_stopped_by_the_alarm():
    spec = engines.EngineSpec("slow", "time", "", timeout=False)
    t0 = time.perf_counter()
    result = engines.solve(_Slow(), spec, problem=None, timeout=0.2)
    assert result.status == PlanGenerationResultStatus.TIMEOUT and result.plan is None
    assert time.perf_counter() - t0 < 5
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0), "the alarm is disarmed afterwards"


def test_pyperplan_is_not_given_a_timeout_it_would_only_warn_about(auv_problem, recwarn):
    with PlanningSession(auv_problem, "pyperplan", timeout=30) as session:
        assert session.solve().valid
    assert not [w for w in recwarn if "timeout" in str(w.message).lower()]
