"""Fuzzing the model-answer parser: malformed answers raise InputError naming the bad token, never crash.

The default run is light; `OCEANPLAN_FUZZ_EXAMPLES=2000` runs each of the five properties 2,000 times
(10,000 generated answers in all).
"""

from __future__ import annotations

import ast
import json
import os
import re

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oceanplan import chat
from oceanplan.errors import InputError
from oceanplan.llm.answer import FIELDS, extract_json, parse_answer
from oceanplan.task.problem import with_task

EXAMPLES = int(os.environ.get("OCEANPLAN_FUZZ_EXAMPLES", "60"))
FUZZ = settings(
    max_examples=EXAMPLES,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
VALID = [
    {
        "heuristic": "Directly survey the warship",
        "target": "warship",
        "s_init": "(not (approached warship)) (detected warship) (not (reported warship))",
        "s_goal": "(reported warship)",
    },
    {
        "heuristic": "Explore the bright plain on the left",
        "target": "coral_reef",
        "s_init": "(not (detected coral_reef)) (explored front)",
        "s_goal": "(explored left) (detected coral_reef)",
    },
    {
        "heuristic": "Search the left area for the other glider",
        "target": "glider",
        "s_init": "(and (navigated ecomapper) (env_sensed))",
        "s_goal": "(and (explored left) (detected glider))",
    },
]
VOCAB = {
    "not",
    "and",
    "ecomapper",
    "left",
    "right",
    "front",
    "back",
    "warship",
    "glider",
    "coral_reef",
    "navigated",
    "explored",
    "env_sensed",
    "detected",
    "approached",
    "captured",
    "reported",
    "replanned",
    "rescued",
}
_SYMBOL = re.compile(r"[^\s()]+")
_QUOTED = re.compile(r"'(?:[^'\\]|\\.)*'|\"(?:[^\"\\]|\\.)*\"")
_AT_COLUMN = re.compile(r"('(?:[^'\\]|\\.)*'|\"(?:[^\"\\]|\\.)*\") at column (\d+)")

answers = st.sampled_from(VALID)
states = st.sampled_from(["s_init", "s_goal"])
bad_symbol = st.from_regex(r"[a-z_][a-z0-9_]{0,12}", fullmatch=True).filter(lambda s: s not in VOCAB)


def accepted_is_sound(answer, problem):
    """An accepted answer builds a problem over the domain's own fluents and objects."""
    task = with_task(problem, answer.task)
    assert answer.target in {o.name for o in problem.all_objects if o.type.name == "target"}
    assert len(task.goals) == len(answer.task.s_goal) > 0


def _literals(message: str) -> list[str]:
    out = []
    for m in _QUOTED.finditer(message):
        try:
            piece = ast.literal_eval(m.group(0))
        except (ValueError, SyntaxError):
            continue
        if isinstance(piece, str) and piece:
            out.append(piece)
    return out


def names_bad_token(message: str, text: str) -> bool:
    """The rejection points at the input: a state error quotes the token found at the column it names;
    an answer-level error quotes a piece of the answer or names the missing field."""
    role, _, detail = message.partition(": ")
    if role in ("s_init", "s_goal"):
        source = extract_json(text)[role]
        located = _AT_COLUMN.findall(detail)
        if located:
            return all(source[int(col) - 1 :].startswith(ast.literal_eval(tok)) for tok, col in located)
        if "stated both true and false" in detail:
            return detail.split(")")[0].lstrip("(").split()[0] in source
        return any(key in detail for key in ("unexpected end of text", "the goal is empty"))
    if any(f"has no {key!r} field" in message for key in FIELDS) or "the answer is empty" in message:
        return True
    return any(piece in text for piece in _literals(detail))


def check(text, problem, must_name=None):
    try:
        answer = parse_answer(text, problem)
    except InputError as exc:
        message = str(exc)
        assert names_bad_token(message, text), message
        if must_name is not None:
            assert repr(must_name) in message, message
        return None
    accepted_is_sound(answer, problem)
    return answer


@FUZZ
@given(answer=answers, role=states, data=st.data(), token=bad_symbol)
def test_replaced_symbol_is_named(auv_problem, answer, role, data, token):
    symbols = list(_SYMBOL.finditer(answer[role]))
    m = data.draw(st.sampled_from(symbols))
    mutated = dict(answer, **{role: answer[role][: m.start()] + token + answer[role][m.end() :]})
    # replacing the keyword 'and'/'not' can leave a structure error first; predicates and objects are named
    must = token if m.group() not in ("and", "not") else None
    assert check(json.dumps(mutated), auv_problem, must) is None


@FUZZ
@given(answer=answers, role=states, data=st.data(), junk=st.text(alphabet="() \n\tabz_-'\"", max_size=6))
def test_structural_noise_never_crashes(auv_problem, answer, role, data, junk):
    text = answer[role]
    at = data.draw(st.integers(0, len(text)))
    cut = data.draw(st.integers(0, 3))
    mutated = dict(answer, **{role: text[:at] + junk + text[at + cut :]})
    check(json.dumps(mutated), auv_problem)


@FUZZ
@given(answer=answers, data=st.data())
def test_json_level_damage_is_named(auv_problem, answer, data):
    key = data.draw(st.sampled_from(FIELDS))
    kind = data.draw(st.sampled_from(["drop", "type", "target", "truncate"]))
    if kind == "drop":
        text = json.dumps({k: v for k, v in answer.items() if k != key})
        assert f"no {key!r} field" in _reject(text, auv_problem)
        return
    if kind == "type":
        value = data.draw(st.one_of(st.integers(), st.none(), st.lists(st.integers(), max_size=2)))
        text = json.dumps(dict(answer, **{key: value}))
        assert f"field {key!r} must be a string" in _reject(text, auv_problem)
        return
    if kind == "target":
        token = data.draw(bad_symbol)
        check(json.dumps(dict(answer, target=token)), auv_problem, must_name=token)
        return
    full = json.dumps(answer)
    check(full[: data.draw(st.integers(0, len(full) - 1))], auv_problem)


def _reject(text, problem):
    try:
        parse_answer(text, problem)
    except InputError as exc:
        return str(exc)
    raise AssertionError(f"accepted {text!r}")


@FUZZ
@given(
    answer=answers,
    before=st.text(max_size=40),
    after=st.text(max_size=40),
    fence=st.sampled_from(["", "```json\n{}\n```", "```\n{}\n```", "Answer: {}"]),
)
def test_chatter_and_fences_are_tolerated(auv_problem, answer, before, after, fence):
    body = json.dumps(answer)
    wrapped = fence.replace("{}", body) if fence else body
    text = f"{before.replace('{', '(').replace('`', '')}\n{wrapped}\n{after.replace('{', '(').replace('`', '')}"
    parsed = parse_answer(text, auv_problem)
    assert parsed.target == answer["target"] and str(parsed.task.s_goal[-1]) in answer["s_goal"]
    accepted_is_sound(parsed, auv_problem)


@FUZZ
@given(text=st.text(max_size=200))
def test_arbitrary_text_never_crashes(auv_problem, text):
    check(text, auv_problem)


def test_goal_must_concern_the_target(auv_problem):
    text = json.dumps(dict(VALID[0], target="glider"))
    assert "s_goal '(reported warship)' does not mention the target 'glider'" in _reject(text, auv_problem)


def _deep_goal(depth: int) -> dict:
    return dict(VALID[0], s_goal="(and " * depth + "(reported warship)" + ")" * depth)


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("[" * 60000, "llm answer: JSON nested deeper than 32 levels"),
        ('{"a": ' + "[" * 60000, "llm answer: JSON nested deeper than 32 levels"),
        ("[" * 100000, "llm answer: the answer is 100000 characters long; at most 65536"),
        ("Sure:\n```json\n" + '{"s_goal": ' * 5000 + "\n```", "llm answer: JSON nested deeper than 32 levels"),
        (json.dumps(dict(VALID[0], heuristic="x" * 70000)), "at most 65536 are accepted"),
        (json.dumps(_deep_goal(5000)), "s_goal: parentheses nested deeper than 32 levels"),
        ('he said "x {"a": ' + "[" * 5000 + "]" * 5000 + "}", "JSON nested deeper than 32 levels"),
    ],
    ids=["60000 [", "deep list in object", "100000 [", "deep JSON in a fence", "oversized", "deep s_goal", "quote"],
)
def test_deep_or_oversized_answers_are_refused(auv_problem, text, fragment):
    assert fragment in _reject(text, auv_problem)


def test_a_recursion_error_in_the_decoder_becomes_an_input_error(auv_problem, monkeypatch):
    monkeypatch.setattr(chat, "MAX_JSON_DEPTH", 10**6)  # lift the scan: the decoder meets the depth itself
    with pytest.raises(InputError, match="llm answer: JSON nested too deeply"):
        extract_json('{"a": ' + "[" * 60000)


def test_an_answer_nested_up_to_the_cap_still_parses(auv_problem):
    extra = {"notes": [[[[{"deep": [1]}]]]]}
    parsed = parse_answer("Here it is:\n```json\n" + json.dumps(dict(VALID[2], **extra)) + "\n```", auv_problem)
    assert parsed.target == "glider"
    assert parse_answer(json.dumps(_deep_goal(20)), auv_problem).task.s_goal[0].predicate == "reported"


def test_a_number_too_long_to_read_is_a_rejected_answer(auv_problem):
    text = json.dumps(VALID[0])[:-1] + ', "n": 1' + "0" * 5000 + "}"
    assert "llm answer: the JSON holds a number too long to read" in _reject(text, auv_problem)


@FUZZ
@given(
    depth=st.integers(0, 3000),
    opener=st.sampled_from(["[", '{"s_goal": ', '{"a": [', "```json\n{"]),
    tail=st.text(max_size=20),
)
def test_deep_answers_are_rejected_never_a_recursion_error(auv_problem, depth, opener, tail):
    try:
        accepted_is_sound(parse_answer(opener * depth + tail, auv_problem), auv_problem)
    except InputError as exc:
        assert str(exc).startswith("llm answer: ")
