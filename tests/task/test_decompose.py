"""Many-target surveys through one sub-problem per target."""

from __future__ import annotations

from unified_planning.model import Object

from oceanplan.task.decompose import survey_targets
from oceanplan.task.statetext import parse_task


def test_survey_of_targets_in_mixed_states_is_valid_and_minimal(auv_problem):
    base = auv_problem.clone()
    for name in ("t0", "t1"):
        base.add_object(Object(name, base.user_type("target")))
    task = parse_task(
        "(detected warship) (detected t0) (approached t0) (detected t1) (approached t1) (captured t1)",
        "(reported warship) (reported t0) (reported t1)",
        base,
    )
    plan = survey_targets(base, task)
    assert plan.valid
    assert [str(s) for s in plan.steps] == [
        "approach(warship)",
        "capture(warship)",
        "report(warship)",
        "capture(t0)",
        "report(t0)",
        "report(t1)",
    ]
    assert plan.methods == ("mission(warship)", "mission(t0)", "mission(t1)")
