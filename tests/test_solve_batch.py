"""`python -m oceanplan.solve DOMAIN PROBLEM...` (or a folder): one table, the start-up paid once."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from oceanplan.solve import main
from oceanplan.solve_batch import problems_of

BATCH = Path(__file__).parent / "data" / "batch"
DOMAIN = str(BATCH / "domain.pddl")
SOLVABLE = [str(BATCH / f"p0{i}.pddl") for i in range(1, 5)]


def solve(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_a_folder_is_its_problems_in_natural_order_without_the_domain(tmp_path):
    for name in ("p10.pddl", "p2.pddl", "domain.pddl", "p1-domain.pddl", "notes.txt"):
        (tmp_path / name).write_text("")
    assert [p.name for p in problems_of(tmp_path / "domain.pddl", [tmp_path])] == ["p2.pddl", "p10.pddl"]


def test_a_folder_is_solved_in_one_process_into_a_csv_table(capsys, tmp_path):
    table = tmp_path / "out.csv"
    code, out, _ = solve(capsys, DOMAIN, str(BATCH), "--table", str(table), "--timeout", "60")
    rows = list(csv.DictReader(table.open()))
    assert [Path(r["problem"]).name for r in rows] == [f"p0{i}.pddl" for i in range(1, 6)]
    assert [r["status"] for r in rows] == ["solved"] * 4 + ["no plan"]
    assert [r["steps"] for r in rows[:4]] == ["3", "7", "11", "15"] and rows[0]["cost"] == "3"
    assert rows[0]["engine"] == "pyperplan" and "without a proof" in rows[4]["error"]
    assert code == 1  # the highest of the rows' exit codes
    assert "solved 4 of 5 in " in out and "in this process (start-up " in out


def test_two_workers_give_the_same_table_as_json(capsys, tmp_path):
    code, out, _ = solve(capsys, DOMAIN, *SOLVABLE, "--jobs", "2", "--json", "--table", str(tmp_path / "t.json"))
    table = json.loads(out)
    assert code == 0 and table["jobs"] == 2 and table["solved"] == 4
    assert [r["steps"] for r in table["problems"]] == [3, 7, 11, 15]
    assert json.loads((tmp_path / "t.json").read_text())["problems"] == table["problems"]


def test_a_batch_writes_one_ipc_plan_file_per_problem(capsys, tmp_path):
    code, _, _ = solve(capsys, DOMAIN, *SOLVABLE[:2], "--plan-file", str(tmp_path / "plans"))
    assert code == 0 and sorted(p.name for p in (tmp_path / "plans").iterdir()) == ["p01.plan", "p02.plan"]
    assert (tmp_path / "plans" / "p01.plan").read_text().endswith("; cost = 3 (unit cost)\n")


@pytest.mark.parametrize(
    ("flags", "fragment"),
    [
        (["--goal", "(at ball1 roomb)"], "--goal: --goal is for one problem, not a batch"),
        (["--table", "out.txt"], "--table: expected a .csv or .json file"),
    ],
)
def test_one_problem_flags_are_refused_for_a_batch(capsys, flags, fragment):
    code, out, err = solve(capsys, DOMAIN, *SOLVABLE[:2], *flags)
    assert code == 2 and fragment in err and not out


def test_a_bad_problem_is_a_row_of_its_own_and_the_batch_exits_2(capsys, tmp_path):
    bad = tmp_path / "bad.pddl"
    bad.write_text("(define (problem x) (:domain gripper-strips) (:objects a - room) (:init (at-robby b)) (:goal))")
    code, out, _ = solve(capsys, DOMAIN, SOLVABLE[0], str(bad), "--json")
    rows = json.loads(out)["problems"]
    assert code == 2 and [r["status"] for r in rows] == ["solved", "bad input"] and "bad.pddl" in rows[1]["error"]
