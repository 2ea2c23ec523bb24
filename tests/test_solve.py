"""`python -m oceanplan.solve`: good runs, IPC domains, and 10+ malformed inputs with exit codes."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from oceanplan.solve import main
from oceanplan.task.pddl_io import default_domain, default_problem

IPC = Path(__file__).parent / "data" / "ipc"
DOMAIN = str(default_domain())


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_default_problem_prints_plan_validity_and_timings(capsys):
    code, out, _ = run(capsys, DOMAIN)
    assert code == 0
    assert "1. approach(warship)\n  2. capture(warship)\n  3. report(warship)" in out
    assert "3 step(s), valid" in out
    assert "parse" in out and "compile" in out and "search" in out


def test_json_output_and_init_goal(capsys):
    code, out, _ = run(
        capsys, DOMAIN, "--init", "(detected glider) (approached glider)", "--goal", "(reported glider)", "--json"
    )
    result = json.loads(out)
    assert code == 0 and result["plan"] == ["capture(glider)", "report(glider)"] and result["valid"]
    assert set(result["timings_ms"]) == {"parse_s", "compile_s", "search_s", "validate_s"}


def test_htn_flag_and_written_pddl(capsys, tmp_path):
    code, out, _ = run(capsys, DOMAIN, "--htn", "--goal", "(reported warship)", "--write-pddl", str(tmp_path), "--json")
    result = json.loads(out)
    assert code == 0 and result["htn"] and result["methods"][0] == "mission_search(warship)"
    written = sorted(p.name for p in tmp_path.iterdir())
    assert "htn_encoded_domain.pddl" in written
    assert "(:action method_survey_full" in (tmp_path / "htn_encoded_domain.pddl").read_text()


def test_planner_from_config_file(capsys, tmp_path):
    config = tmp_path / "c.toml"
    config.write_text('[planner]\nengine = "pyperplan-opt"\n')
    code, out, _ = run(capsys, "--config", str(config), "--json")
    assert code == 0 and json.loads(out)["planner"] == "pyperplan-opt"


@pytest.mark.parametrize("name", ["blocks", "gripper", "logistics"])
def test_ipc_domains(capsys, name):
    code, out, _ = run(capsys, str(IPC / f"{name}_domain.pddl"), str(IPC / f"{name}_problem.pddl"), "--json")
    assert code == 0 and json.loads(out)["valid"]


def _broken(tmp_path: Path, source: Path, old: str, new: str) -> str:
    text = source.read_text()
    assert old in text
    path = tmp_path / source.name
    path.write_text(text.replace(old, new, 1))
    return str(path)


CASES = {
    "domain syntax": (
        lambda t: [_broken(t, default_domain(), "(:action capture", "(:action capture (")],
        2,
        "auv_domain.pddl:36:",
    ),
    "domain unknown predicate": (
        lambda t: [_broken(t, default_domain(), "(approached ?t))\n", "(aproached ?t))\n")],
        2,
        "auv_domain.pddl:",
    ),
    "problem unknown object": (
        lambda t: [DOMAIN, _broken(t, default_problem(), "(detected warship))", "(detected submarine))")],
        2,
        "mission1_phase5.pddl:10",
    ),
    "problem wrong arity": (
        lambda t: [
            DOMAIN,
            _broken(t, default_problem(), "(:goal (reported warship))", "(:goal (reported warship glider))"),
        ],
        2,
        "has arity 1 but 2 parameters",
    ),
    "problem unbalanced": (
        lambda t: [DOMAIN, _broken(t, default_problem(), "(:init (detected warship))", "(:init (detected warship)")],
        2,
        "mission1_phase5.pddl",
    ),
    "missing file": (lambda t: [str(t / "nope.pddl")], 2, "no such file"),
    "init unknown predicate": (
        lambda t: ["--init", "(detectd warship)", "--goal", "(reported warship)"],
        2,
        "s_init: unknown predicate 'detectd'",
    ),
    "goal wrong arity": (lambda t: ["--goal", "(reported)"], 2, "s_goal: predicate 'reported' at column 2 takes 1"),
    "goal unknown object": (lambda t: ["--goal", "(reported submarine)"], 2, "unknown object 'submarine'"),
    "goal wrong type": (lambda t: ["--goal", "(reported left)"], 2, "is a area, but reported expects a target"),
    "empty goal": (lambda t: ["--init", "(detected warship)", "--goal", ""], 2, "the goal is empty"),
    "unknown planner": (lambda t: ["--planner", "lama"], 2, "unknown planner 'lama'"),
    "unsolvable goal": (
        lambda t: ["--no-htn", "--init", "(replanned)", "--goal", "(reported warship)"],
        1,
        "without a proof",
    ),
    "goal the HTN does not decompose into": (
        lambda t: ["--init", "(replanned)", "--goal", "(reported warship)"],
        1,
        "does not reach the goal",
    ),
    "bad config": (lambda t: ["--config", _write(t, "[planner]\nengine = 3\n")], 2, "engine must be a str"),
}


def _write(tmp_path: Path, text: str) -> str:
    path = tmp_path / "bad.toml"
    path.write_text(text)
    return str(path)


@pytest.mark.parametrize("case", list(CASES))
def test_malformed_inputs_exit_with_a_message_not_a_traceback(capsys, tmp_path, case):
    argv, code, fragment = CASES[case]
    exit_code, out, err = run(capsys, *argv(tmp_path))
    assert exit_code == code
    assert fragment in err
    assert "Traceback" not in err + out


def test_json_error_object(capsys):
    code, out, _ = run(capsys, "--goal", "(reported submarine)", "--json")
    assert code == 2 and json.loads(out)["exit_code"] == 2


def test_module_entry_point_exit_codes():
    ok = subprocess.run([sys.executable, "-m", "oceanplan.solve", DOMAIN], capture_output=True, text=True)
    bad = subprocess.run([sys.executable, "-m", "oceanplan.solve", "--goal", "(x)"], capture_output=True, text=True)
    assert ok.returncode == 0 and "report(warship)" in ok.stdout and "credits" not in ok.stdout.lower()
    assert bad.returncode == 2 and "unknown predicate 'x'" in bad.stderr and "Traceback" not in bad.stderr


def test_committed_htn_encoding_is_current_and_solvable(capsys, tmp_path):
    generated = Path(DOMAIN).parent / "generated"
    run(capsys, "--htn", "--goal", "(reported warship)", "--write-pddl", str(tmp_path))
    for path in generated.glob("*.pddl"):
        assert (tmp_path / path.name).read_text() == path.read_text(), f"regenerate {path}"
    code, out, _ = run(
        capsys, str(generated / "htn_encoded_domain.pddl"), str(generated / "htn_encoded_problem.pddl"), "--json"
    )
    plan = json.loads(out)["plan"]
    assert code == 0 and plan[0].startswith("method_mission_search(warship")
