"""The chat prompt's few-shot examples: valid answers over the domain, and none of them a shipped mission's phase."""

from __future__ import annotations

import pytest
from unified_planning.model import Problem

from oceanplan.experiments.__main__ import COMMANDS
from oceanplan.llm import prompts
from oceanplan.llm.answer import Answer, parse_answer
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.task.places import with_places
from oceanplan.types import Observation, SceneDescription
from sim import scenario

SHIPPED = [scenario.load(name).description for name in scenario.names()] + [c for c, _ in COMMANDS.values()]


def answer_of(example: prompts.Example, problem: Problem) -> Answer:
    """The example's answer parsed as a live one is, over the domain with the example's places as its areas."""
    return parse_answer(example.answer, with_places(problem, [p.name for p in example.semantic_map.places]))


@pytest.mark.parametrize("example", prompts.EXAMPLES, ids=lambda e: e.command)
def test_each_example_answer_is_valid_over_its_phase_problem(auv_problem, example):
    places = [p.name for p in example.semantic_map.places]
    answer = answer_of(example, auv_problem)
    assert answer.target in {o.name for o in auv_problem.all_objects if o.type.name == "target"}
    searched = [lit.args[0] for lit in answer.task.s_goal if lit.predicate == "explored"]
    assert set(searched) <= set(places)
    assert example.query.startswith(f"Command: {example.command}\n") and "places to search" in example.query


def test_the_examples_make_each_decision_once(auv_problem):
    """Survey what is in view; search a place by memory and knowledge; pass over an object that lacks what
    the command places it by."""
    answers = [answer_of(e, auv_problem) for e in prompts.EXAMPLES]
    assert [a.heuristic.split(" ")[0] for a in answers] == ["Directly", "Search", "The"]
    assert [any(lit.predicate == "explored" for lit in a.task.s_goal) for a in answers] == [False, True, True]
    assert len({a.target for a in answers}) == 3


@pytest.mark.parametrize("example", prompts.EXAMPLES, ids=lambda e: e.command)
def test_no_example_is_taken_from_a_shipped_mission(knowledge, example):
    """Neither the command nor anything in its scene appears in a shipped scenario's description or a
    mission's command, and it names another target (and reference) than every mission does."""
    texts = [example.command] + [o.text for o in example.scene.objects] + [d.text for d in example.scene.landscapes]
    for text in texts:
        assert not any(text.lower() in shipped.lower() for shipped in SHIPPED), text
    missions = {knowledge.named_in(command) for command, _ in COMMANDS.values()}
    assert knowledge.named_in(example.command) not in missions


def test_the_examples_come_between_the_system_prompt_and_the_live_query(auv_problem, knowledge):
    scene = SceneDescription((Observation("glider", "left-far", 0.8),))
    messages = prompts.messages(auv_problem, knowledge, "Search the glider", scene, SemanticMap().update(scene))
    assert [m["role"] for m in messages] == ["system"] + ["user", "assistant"] * len(prompts.EXAMPLES) + ["user"]
    assert [m["content"] for m in messages[2:-1:2]] == [e.answer for e in prompts.EXAMPLES]
    assert messages[-1]["content"].startswith("Command: Search the glider\nObjects in view: a glider left-far")
