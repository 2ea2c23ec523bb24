"""The "LLM without task planner" ablation: proposals from action names only, judged by UP's validator.

The chat proposer is tested end to end: an openai config's ablation built by `make_planner`, against the
loopback server replaying scripted chat completions.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oceanplan.chat import Guarded
from oceanplan.config import LLMConfig, RemoteConfig
from oceanplan.errors import InputError
from oceanplan.llm.heuristic import Heuristic, structured, survey_text
from oceanplan.llm.no_task_planner import ChatProposer, EmbeddedProposer, NoTaskPlanner, parse_steps
from oceanplan.llm.planner import make_planner
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.types import Observation, SceneDescription
from tests.replay_server import replay_server

SCENE = SceneDescription((Observation("warship", "center-far"),))
COMMAND = "Search the aborted warship"
PAPERS_WRONG_PLAN = (
    '{"plan": ["navigate(ecomapper, front)", "sense(ecomapper, warship)", "approach(warship)", '
    '"navigate(ecomapper, front)", "sense(ecomapper, warship)", "capture(warship)", '
    '"report(warship)"]}'
)
RESPONSES = {
    **json.loads((Path(__file__).parent / "data" / "chat_responses.json").read_text()),
    "plan_backwards": 'Sure:\n```json\n{"plan": ["capture(warship)", "approach(warship)", "report(warship)"]}\n```',
    "plan_nested": '{"plan": ' + "[" * 40 + "]" * 40 + "}",
}


@pytest.fixture(scope="module")
def survey(auv_problem):
    return Heuristic("Directly survey the warship", "warship", structured(auv_problem, *survey_text("warship")))


def ablation(embedded, problem, seed=0):
    return NoTaskPlanner(embedded, problem, EmbeddedProposer(embedded.encoder, 0.1, seed))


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
        ("[" * 70_000, "the answer is 70000 characters long"),
        (RESPONSES["plan_nested"], "JSON nested deeper than 32 levels"),
        (json.dumps({"plan": ["report(warship)"] * 65}), "the plan has 65 steps; at most 64 are accepted"),
    ],
)
def test_unusable_proposals_are_named(auv_problem, text, fragment):
    with pytest.raises(InputError, match=fragment.replace("(", r"\(").replace(")", r"\)")):
        parse_steps(text, auv_problem)


def test_proposals_are_seeded_and_judged(embedded, auv_problem):
    runs = []
    for _ in range(2):
        judge = ablation(embedded, auv_problem, seed=7)
        runs.append([judge.plan(COMMAND, SCENE, SemanticMap()) for _ in range(10)])
    assert [h.proposal for h in runs[0]] == [h.proposal for h in runs[1]]
    assert {s.action for h in runs[0] for s in h.proposal.steps} <= {a.name for a in auv_problem.actions}
    for h in runs[0]:
        assert h.backend == "no-task-planner" and h.text == "Directly survey the warship"
        assert h.proposal.valid == judge.validate(h, h.proposal.steps)[0]
        assert h.proposal.proposer == "embedded sampler"


@pytest.fixture()
def server(monkeypatch):
    monkeypatch.setenv("NO_PROXY", "127.0.0.1")
    monkeypatch.setenv("OCEANPLAN_TEST_KEY", "sk-test-ablation")
    with replay_server(RESPONSES) as httpd:
        yield httpd


def chat_ablation(server, auv_problem, *script, **remote):
    """The ablation an openai config's experiments run (`with_backend`), on the replay server; and its log."""
    settings = {
        "base_url": f"http://127.0.0.1:{server.server_port}/v1",
        "model": "replay",
        "api_key_env": "OCEANPLAN_TEST_KEY",
        "timeout_s": 2.0,
        "retries": 0,
        "reprompts": 1,
        **remote,
    }
    config = LLMConfig(backend="openai", remote=RemoteConfig(**settings)).with_backend("no-task-planner")
    assert (config.backend, config.proposer) == ("no-task-planner", "openai")
    server.script = list(script)
    logs: list[str] = []
    planner = make_planner(config, auv_problem, log=logs.append)
    assert isinstance(planner, NoTaskPlanner) and isinstance(planner.proposer, ChatProposer)
    return planner, logs


def test_an_openai_ablation_has_the_chat_model_order_the_actions(server, auv_problem):
    planner, logs = chat_ablation(
        server,
        auv_problem,
        ("answer", "bare_json"),
        ("answer", "plan_backwards"),
        ("answer", "bare_json"),
        ("answer", "plan_valid"),
    )
    first, second = (planner.plan(COMMAND, SCENE, SemanticMap()) for _ in range(2))
    assert first.backend == second.backend == "no-task-planner" and first.text == "Directly survey the warship"
    # the model's own order, judged and not repaired
    assert str(first.proposal) == "[capture(warship), approach(warship), report(warship)]"
    assert (first.proposal.valid, first.proposal.reason) == (False, "inapplicable action capture(warship)")
    assert str(second.proposal) == "[approach(warship), capture(warship), report(warship)]" and second.proposal.valid
    assert first.proposal.proposer == "openai model 'replay' at attempt 1"
    # the heuristic's request, then the sequence's: actions and parameters, never what they need or do
    assert len(server.requests) == 4
    system, user = server.requests[1]["body"]["messages"]
    assert "navigate(auv - auv, area - area)" in system["content"] and "front - area" in system["content"]
    assert "precondition" not in system["content"] and "approached" not in system["content"]
    assert user["content"] == "Plan heuristic: Directly survey the warship (target: warship)."
    assert isinstance(planner, Guarded) and not planner.breaker.open  # the report's `remote` reads it
    assert any(line.startswith("llm prompt") and "You order the actions" in line for line in logs)


def test_rejected_sequences_are_sent_back_then_the_sampler_proposes_saying_so(server, auv_problem, embedded):
    planner, logs = chat_ablation(
        server, auv_problem, ("answer", "bare_json"), ("answer", "prose_only"), ("answer", "plan_nested")
    )
    h = planner.plan(COMMAND, SCENE, SemanticMap())
    assert len(server.requests) == 3  # the heuristic, the sequence and one re-prompt (reprompts = 1)
    resent = server.requests[2]["body"]["messages"]
    assert resent[-2] == {"role": "assistant", "content": RESPONSES["prose_only"]}
    assert "rejected: proposed plan: no JSON plan in the answer" in resent[-1]["content"]
    assert h.proposal.proposer == (
        "embedded sampler (fallback from openai: invalid answer: proposed plan: "
        "JSON nested deeper than 32 levels (at column 41))"
    )
    # what the sampler with the config's temperature and seed gives for this heuristic
    steps, _ = EmbeddedProposer(embedded.encoder, 0.1, 0).propose(h, auv_problem)
    assert h.proposal.steps == steps and steps
    assert any("llm proposer falling back to the embedded sampler" in line for line in logs)


def test_the_proposer_shares_the_planners_breaker(server, auv_problem):
    """A server that fails the heuristic and then the sequence has failed twice: with max_failures = 2 it is
    not asked again, for either."""
    planner, _ = chat_ablation(server, auv_problem, ("status", 400), ("status", 400), max_failures=2)
    first, second = (planner.plan(COMMAND, SCENE, SemanticMap()) for _ in range(2))
    assert len(server.requests) == 2
    assert first.proposal.proposer.startswith("embedded sampler (fallback from openai: BadRequestError")
    assert second.proposal.proposer.startswith("embedded sampler (openai distrusted after 2 failures in a row")
    assert planner.breaker.state().failures == 2 and planner.breaker.open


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
