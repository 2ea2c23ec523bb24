"""s_init/s_goal text: what parses, and that every rejection names the bad token."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oceanplan.errors import InputError
from oceanplan.task import statetext
from oceanplan.task.statetext import parse_literals, parse_task
from oceanplan.types import Literal


def test_paper_mission1_phase5_text(auv_problem):
    task = parse_task(
        "(not (approached warship)) (detected warship) (not (reported warship))", "(reported warship)", auv_problem
    )
    assert task.s_init == (
        Literal("approached", ("warship",), False),
        Literal("detected", ("warship",)),
        Literal("reported", ("warship",), False),
    )
    assert task.s_goal == (Literal("reported", ("warship",)),)
    assert str(task) == (
        "s_init = (not (approached warship)) (detected warship) (not (reported warship))\ns_goal = (reported warship)"
    )


def test_and_wrapper_and_nullary_predicates(auv_problem):
    assert parse_literals("(and (replanned) (explored left))", auv_problem) == (
        Literal("replanned"),
        Literal("explored", ("left",)),
    )


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("(detectd warship)", "unknown predicate 'detectd' at column 2; expected one of: approached"),
        ("(detected warship glider)", "takes 1 argument(s)"),
        ("(detected)", "takes 1 argument(s)"),
        (
            "(detected submarine)",
            "unknown object 'submarine' at column 11; expected a target: warship, glider, coral_reef",
        ),
        ("(detected left)", "object 'left' at column 11 is a area, but detected expects a target"),
        ("(detected warship", "unexpected end of text, expected ')' closing the atom"),
        ("detected warship", "expected '(' starting a literal (token 'detected' at column 1)"),
        ("(detected (warship))", "nested atoms are not allowed"),
        ("(not (detected warship)", "expected ')' closing (not ...)"),
        ("(detected warship))", "expected '(' starting a literal (token ')' at column 19)"),
    ],
)
def test_rejections_name_the_token(auv_problem, text, fragment):
    with pytest.raises(InputError) as err:
        parse_literals(text, auv_problem, "s_init")
    assert fragment in str(err.value)
    assert str(err.value).startswith("s_init: ")


def test_empty_goal_and_contradictions(auv_problem):
    with pytest.raises(InputError, match="the goal is empty"):
        parse_task("(detected warship)", "  ", auv_problem)
    with pytest.raises(InputError, match=r"\(detected warship\) is stated both true and false"):
        parse_task("(detected warship) (not (detected warship))", "(reported warship)", auv_problem)


def _nested_and(depth: int) -> str:
    return "(and " * depth + "(reported warship)" + ")" * depth


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        (_nested_and(5000), "parentheses nested deeper than 32 levels (at column 161)"),
        ("(" * 60000, "parentheses nested deeper than 32 levels (at column 33)"),
        ("(reported warship) " * 4000, "characters long; at most 65536 are accepted"),
    ],
    ids=["5000 nested and", "60000 open parentheses", "oversized"],
)
@pytest.mark.parametrize("role", ["s_init", "s_goal"])
def test_deep_or_oversized_text_is_refused_before_parsing(auv_problem, text, fragment, role):
    with pytest.raises(InputError) as err:
        parse_literals(text, auv_problem, role)
    assert fragment in str(err.value) and str(err.value).startswith(f"{role}: ")


def test_nesting_up_to_the_cap_still_parses(auv_problem):
    assert parse_literals(_nested_and(statetext.MAX_DEPTH - 1), auv_problem) == (Literal("reported", ("warship",)),)
    with pytest.raises(InputError, match="nested deeper than 32"):
        parse_literals(_nested_and(statetext.MAX_DEPTH), auv_problem)


def test_a_recursion_error_in_the_parser_becomes_an_input_error(auv_problem, monkeypatch):
    monkeypatch.setattr(statetext, "MAX_DEPTH", 10**6)
    with pytest.raises(InputError, match="s_goal: parentheses nested too deeply"):
        parse_literals(_nested_and(5000), auv_problem, "s_goal")


def test_solve_cli_refuses_deep_init_without_a_traceback(capsys):
    from oceanplan.solve import main

    assert main(["--init", _nested_and(5000), "--goal", "(reported warship)"]) == 2
    assert "s_init: parentheses nested deeper than 32 levels" in capsys.readouterr().err


FUZZ = settings(max_examples=200, deadline=5000, suppress_health_check=[HealthCheck.too_slow])
WORDS = [
    "(",
    ")",
    "(",
    ")",
    "and",
    "not",
    "detected",
    "reported",
    "explored",
    "navigated",
    "replanned",
    "warship",
    "glider",
    "left",
    "ecomapper",
    "?x",
    "(and",
    "((",
    "))",
    "whale",
    ";",
    "\n",
    "\u00e9",
]
TOKEN_SOUP = st.lists(st.sampled_from(WORDS) | st.text(max_size=4), max_size=80).map(" ".join)
DEEP = st.tuples(st.integers(0, 200), st.sampled_from(["(and ", "(not ", "(", "(and (not "]), TOKEN_SOUP).map(
    lambda t: t[1] * t[0] + t[2] + ")" * t[0]
)


def _domain(problem):
    fluents = {f.name: f.arity for f in problem.fluents}
    objects = {o.name for o in problem.all_objects}
    return fluents, objects


@FUZZ
@given(text=st.text(max_size=300) | TOKEN_SOUP | DEEP, role=st.sampled_from(["s_init", "s_goal"]))
def test_any_text_parses_to_domain_literals_or_an_input_error_naming_its_role(auv_problem, text, role):
    """Whatever a model or a pilot writes: literals over the domain's own fluents and objects, or an
    InputError that names the role — never another exception, never a hang (the deadline)."""
    try:
        literals = parse_literals(text, auv_problem, role)
    except InputError as exc:
        assert str(exc).startswith(f"{role}: ")
        return
    fluents, objects = _domain(auv_problem)
    for lit in literals:
        assert fluents[lit.predicate] == len(lit.args) and set(lit.args) <= objects


@FUZZ
@given(s_init=TOKEN_SOUP | DEEP, s_goal=TOKEN_SOUP | DEEP)
def test_any_pair_of_states_is_a_task_or_an_input_error(auv_problem, s_init, s_goal):
    try:
        task = parse_task(s_init, s_goal, auv_problem)
    except InputError as exc:
        assert str(exc).split(": ", 1)[0] in ("s_init", "s_goal")
        return
    again = parse_task(" ".join(map(str, task.s_init)), " ".join(map(str, task.s_goal)), auv_problem)
    assert task.s_goal and again == task  # what was accepted prints back to the same task
