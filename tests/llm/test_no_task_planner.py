"""The "LLM without task planner" ablation: proposals from action names only, judged by UP's validator."""

from __future__ import annotations

import pytest

from oceanplan.llm.heuristic import Heuristic, structured, survey_text
from oceanplan.llm.no_task_planner import NoTaskPlanner
from oceanplan.llm.observations import Observation, SceneDescription
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.types import PlanStep

SCENE = SceneDescription((Observation("warship", "center-far"),))


@pytest.fixture(scope="module")
def survey(auv_problem):
    return Heuristic("Directly survey the warship", "warship", structured(auv_problem, *survey_text("warship")))


def seq(*names):
    out = []
    for text in names:
        action, _, args = text.partition("(")
        out.append(PlanStep(action, tuple(a.strip() for a in args.rstrip(")").split(",") if a.strip())))
    return tuple(out)


def test_validator_accepts_the_task_planners_plan_and_rejects_the_papers_wrong_one(embedded, auv_problem, survey):
    ablation = NoTaskPlanner(embedded, auv_problem)
    assert ablation.validate(survey, seq("approach(warship)", "capture(warship)", "report(warship)")) == (True, "valid")
    wrong = seq("navigate(ecomapper, front)", "sense(ecomapper, warship)", "approach(warship)",
                "navigate(ecomapper, front)", "sense(ecomapper, warship)", "capture(warship)", "report(warship)")
    valid, reason = ablation.validate(survey, wrong)
    assert not valid and reason == "inapplicable action navigate(ecomapper, front)"
    assert ablation.validate(survey, seq("approach(warship)", "capture(warship)")) == (
        False, "the plan ends without reaching the goal")


def test_proposals_are_seeded_and_judged(embedded, auv_problem):
    runs = []
    for _ in range(2):
        ablation = NoTaskPlanner(embedded, auv_problem, seed=7)
        runs.append([ablation.plan("Search the aborted warship", SCENE, SemanticMap()) for _ in range(10)])
    assert [h.proposal for h in runs[0]] == [h.proposal for h in runs[1]]
    names = {s.action for h in runs[0] for s in h.proposal.steps}
    assert names <= {a.name for a in auv_problem.actions}
    for h in runs[0]:
        assert h.backend == "no-task-planner" and h.text == "Directly survey the warship"
        assert h.proposal.valid == (ablation.validate(h, h.proposal.steps)[0])
