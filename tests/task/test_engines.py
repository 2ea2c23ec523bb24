"""Every engine in the registry solves the default problem; missing or unknown ones say what to do."""

from __future__ import annotations

import pytest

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
