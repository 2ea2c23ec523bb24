"""The "LLM without task planner" ablation: proposals from action names only, judged by UP's validator."""

from __future__ import annotations

import json

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oceanplan.errors import InputError
from oceanplan.llm.heuristic import Heuristic, structured, survey_text
from oceanplan.llm.no_task_planner import EmbeddedProposer, NoTaskPlanner, parse_steps
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.types import Observation, SceneDescription

SCENE = SceneDescription((Observation("warship", "center-far"),))
PAPERS_WRONG_PLAN = (
    '{"plan": ["navigate(ecomapper, front)", "sense(ecomapper, warship)", "approach(warship)", '
    '"navigate(ecomapper, front)", "sense(ecomapper, warship)", "capture(warship)", '
    '"report(warship)"]}'
)


@pytest.fixture(scope="module")
def survey(auv_problem):
    return Heuristic("Directly survey the warship", "warship", structured(auv_problem, *survey_text("warship")))


def ablation(embedded, problem, seed=0):
    return NoTaskPlanner(embedded, problem, EmbeddedProposer(embedded.encoder, problem, 0.1, seed))


def test_validator_accepts_the_task_planners_plan_and_rejects_the_papers_wrong_one(embedded, auv_problem, survey):
    judge = ablation(embedded, auv_problem)
    good = parse_steps('["approach(warship)", "capture(warship)", "report(warship)"]', auv_problem)
    assert judge.validate(survey, good) == (True, "valid")
    valid, reason = judge.validate(survey, parse_steps(PAPERS_WRONG_PLAN, auv_problem))
    assert not valid and reason == "inapplicable action navigate(ecomapper, front)"
    assert judge.validate(survey, good[:2]) == (False, "the plan ends without reaching the goal")


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("approach the warship", "no JSON plan in the answer"),
        ('{"plan": ["survey(warship)"]}', "unknown action 'survey(warship)'"),
        ('{"plan": ["approach(warship, glider)"]}', "approach takes 1 argument(s)"),
        ('{"plan": ["approach(left)"]}', "'left' is not a target"),
        ('{"plan": "approach(warship)"}', "expected a list of action strings"),
        ('{"plan": [', "invalid JSON"),
    ],
)
def test_unusable_proposals_are_named(auv_problem, text, fragment):
    with pytest.raises(InputError, match=fragment.replace("(", r"\(").replace(")", r"\)")):
        parse_steps(text, auv_problem)


def test_proposals_are_seeded_and_judged(embedded, auv_problem):
    runs = []
    for _ in range(2):
        judge = ablation(embedded, auv_problem, seed=7)
        runs.append([judge.plan("Search the aborted warship", SCENE, SemanticMap()) for _ in range(10)])
    assert [h.proposal for h in runs[0]] == [h.proposal for h in runs[1]]
    assert {s.action for h in runs[0] for s in h.proposal.steps} <= {a.name for a in auv_problem.actions}
    for h in runs[0]:
        assert h.backend == "no-task-planner" and h.text == "Directly survey the warship"
        assert h.proposal.valid == judge.validate(h, h.proposal.steps)[0]


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ('{"plan": ' + "[" * 60000, "proposed plan: JSON nested deeper than 32 levels"),
        ('{"plan": ["' + "x" * 70000 + '"]}', "proposed plan: the answer is 70014 characters long"),
        ('{"plan": [1' + "0" * 5000 + "]}", "proposed plan: the JSON holds a number too long to read"),
    ],
    ids=["deep", "oversized", "long number"],
)
def test_hostile_proposals_are_rejected_before_decoding(auv_problem, text, fragment):
    with pytest.raises(InputError) as err:
        parse_steps(text, auv_problem)
    assert str(err.value).startswith(fragment)


STEPS = st.lists(
    st.sampled_from(["approach(warship)", "report(warship)", "navigate(ecomapper, left)", "sense(ecomapper, x)", "fly"])
    | st.text(max_size=12),
    max_size=6,
)


@settings(max_examples=150, deadline=5000, suppress_health_check=[HealthCheck.too_slow])
@given(
    answer=st.text(max_size=300)
    | STEPS.map(lambda s: json.dumps({"plan": s}))
    | st.tuples(st.integers(0, 2000), st.text(max_size=10)).map(lambda t: "[" * t[0] + t[1])
)
def test_any_proposal_is_steps_over_the_domain_or_a_named_rejection(auv_problem, answer):
    try:
        steps = parse_steps(answer, auv_problem)
    except InputError as exc:
        assert str(exc).startswith("proposed plan: ")
        return
    assert all(auv_problem.has_action(s.action) for s in steps)
