"""The PDDL the field writes, through `python -m oceanplan.solve` with each engine: one probe problem per
feature (tests/data/features), solved and validated where an engine can take it (after rewriting or
compiling), refused in one line naming the feature and the engines that can where it cannot. Then the
IPC plan file, `--planner auto`, and an engine's own failure (exit 3, never 1)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from oceanplan.solve import main
from oceanplan.task.engines import ENGINES

FEATURES = Path(__file__).parent / "data" / "features"
ENGINE_NAMES = ("pyperplan", "fast-downward", "fast-downward-opt", "aries")
SOLVED_BY_ALL = ("either", "derived", "equality", "name_clash", "conditional", "forall", "not_exists")
PLAN_LENGTH = {
    "either": 2, "derived": 3, "equality": 1, "name_clash": 1, "conditional": 2, "forall": 2, "not_exists": 3,
}  # fmt: skip


def files(name: str) -> list[str]:
    return [str(FEATURES / f"{name}_domain.pddl"), str(FEATURES / f"{name}_problem.pddl")]


def solve(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def needs(engine: str) -> None:
    if not ENGINES[engine].available():
        pytest.skip(f"{ENGINES[engine].module} not installed")


@pytest.mark.parametrize("engine", ENGINE_NAMES)
@pytest.mark.parametrize("feature", SOLVED_BY_ALL)
def test_each_feature_is_solved_and_validated_by_each_engine(capsys, feature, engine):
    needs(engine)
    code, out, err = solve(capsys, *files(feature), "--planner", engine, "--json", "--timeout", "60")
    result = json.loads(out)
    assert code == 0, err
    assert result["valid"] and len(result["plan"]) == PLAN_LENGTH[feature] and result["cost"] == PLAN_LENGTH[feature]
    if feature == "either":  # the split copies of `move` print under its own name
        assert {s["action"] for s in result["steps"]} == {"move"} and result["rewritten"] == ["either types"]


@pytest.mark.parametrize(
    ("engine", "cost", "note"),
    [
        ("pyperplan", 10, "pyperplan does not take action costs: it planned as if every step cost 1"),
        ("fast-downward", 10, "fast-downward does not guarantee a cost-minimal plan (fast-downward-opt minimises"),
        ("fast-downward-opt", 5, None),
    ],
)
def test_action_costs_are_minimised_where_the_engine_can_and_said_where_not(capsys, engine, cost, note):
    needs(engine)
    code, out, _ = solve(capsys, *files("costs"), "--planner", engine, "--json")
    result = json.loads(out)
    assert code == 0 and result["valid"] and result["cost_metric"] and result["cost"] == cost
    if note is None:
        assert result["notes"] == []
    else:
        assert len(result["notes"]) == 1 and note in result["notes"][0]


@pytest.mark.parametrize(
    ("feature", "engine", "fragment"),
    [
        ("costs", "aries", "planner aries cannot solve this problem: it lacks STATIC_FLUENTS_IN_ACTIONS_COST; "),
        ("derived_recursive", "pyperplan", "derived predicate reach is recursive (reach -> reach)"),
    ],
)
def test_what_no_engine_here_takes_is_refused_in_one_line(capsys, feature, engine, fragment):
    needs(engine)
    code, out, err = solve(capsys, *files(feature), "--planner", engine)
    assert code == 2 and fragment in err and len(err.strip().splitlines()) == 1 and not out
    if feature == "costs":
        assert err.strip().endswith("fast-downward, fast-downward-opt can")


def test_the_plan_file_is_in_the_ipc_format_with_its_cost(capsys, tmp_path):
    needs("fast-downward-opt")
    plan = tmp_path / "costs.plan"
    code, out, _ = solve(capsys, *files("costs"), "--planner", "fast-downward-opt", "--plan-file", str(plan))
    assert code == 0 and f"wrote    {plan}" in out and "cost     5 (action costs)" in out
    assert plan.read_text() == "(drive a b)\n(drive b c)\n; cost = 5 (general cost)\n"
    code, _, _ = solve(capsys, *files("either"), "--plan-file", str(plan))
    lines = plan.read_text().splitlines()
    assert code == 0 and lines[-1] == "; cost = 2 (unit cost)" and all(x.startswith("(move ") for x in lines[:-1])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["costs.plan"]  # no temporary file left


def test_auto_picks_the_first_engine_that_takes_the_problem_and_says_why(capsys):
    code, out, _ = solve(capsys, *files("conditional"), "--planner", "auto")
    assert code == 0 and "planner  pyperplan (flat)" in out
    assert "chosen   pyperplan, the first engine that takes this problem once CONDITIONAL_EFFECTS" in out
    assert "compiled away conditional effects, negative conditions (for pyperplan)" in out


def test_auto_picks_an_engine_that_minimises_costs_for_a_problem_with_them(capsys):
    needs("fast-downward-opt")
    code, out, _ = solve(capsys, *files("costs"), "--planner", "auto", "--json")
    result = json.loads(out)
    assert code == 0 and result["planner"] == "fast-downward-opt" and result["cost"] == 5
    assert result["chosen"] == "fast-downward-opt, the first engine that takes this problem and minimises its costs"


@pytest.mark.parametrize(
    ("status", "code", "said"),
    [
        ("INTERNAL_ERROR", 3, "planner pyperplan failed (status INTERNAL_ERROR): Condition failed: kind(cost)"),
        ("UNSUPPORTED_PROBLEM", 2, "planner: planner pyperplan refused the problem as unsupported: Condition failed"),
    ],
)
def test_an_engine_that_fails_exits_3_and_one_that_refuses_2_never_1(capsys, monkeypatch, status, code, said):
    from unified_planning.engines import PlanGenerationResult, PlanGenerationResultStatus
    from unified_planning.engines.results import LogLevel, LogMessage

    from oceanplan.task import engines

    def failing(engine, found, problem, timeout=None):
        log = [LogMessage(LogLevel.ERROR, "Condition failed: kind(cost)\nmore")]
        return PlanGenerationResult(PlanGenerationResultStatus[status], None, engine.name, log_messages=log)

    monkeypatch.setattr(engines, "solve", failing)
    exit_code, out, err = solve(capsys, *files("equality"), "--json")
    error = json.loads(out)
    assert exit_code == code and error["exit_code"] == code and error["error"].startswith(said)
    assert len(err.strip().splitlines()) == 1


def test_auto_on_a_hierarchy_takes_the_first_engine(capsys):
    from tests.task.hddl_problems import ipc

    code, out, _ = solve(capsys, *map(str, ipc("Towers")), "--planner", "auto", "--timeout", "60")
    assert code == 0 and "chosen   pyperplan, the first engine of the registry" in out


def test_what_no_compiler_removes_is_refused_before_compiling_anything(capsys, tmp_path):
    """A temporal problem with action costs: dropping the costs would not make it pyperplan's."""
    domain, problem = tmp_path / "d.pddl", tmp_path / "p.pddl"
    domain.write_text(
        "(define (domain t) (:requirements :durative-actions :action-costs) (:predicates (done))"
        " (:functions (total-cost)) (:durative-action go :parameters () :duration (= ?duration 2)"
        " :condition (and) :effect (and (at end (done)) (at end (increase (total-cost) 1)))))"
    )
    problem.write_text(
        "(define (problem t1) (:domain t) (:init (= (total-cost) 0)) (:goal (done)) (:metric minimize (total-cost)))"
    )
    code, out, err = solve(capsys, str(domain), str(problem), "--planner", "pyperplan")
    assert code == 2 and "planner pyperplan cannot solve this problem: it lacks " in err and "CONTINUOUS_TIME" in err
    assert len(err.strip().splitlines()) == 1 and not out
