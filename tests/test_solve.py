"""`python -m oceanplan.solve`: good runs, IPC domains (HDDL ones too), 10+ malformed inputs with exit codes."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from oceanplan.solve import main
from oceanplan.task.engines import ENGINES
from oceanplan.task.pddl_io import default_domain, default_problem
from tests.task.hddl_problems import TRANSPORT_PLAN, ipc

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
    assert code == 0 and plan[0].startswith("method_mission_search_s1(warship")


# ---- HDDL input, time and size limits, internal errors ----------------------------------------


def test_hddl_is_planned_through_its_own_hierarchy(capsys, tmp_path):
    domain, problem = ipc("Transport")
    code, out, _ = run(capsys, str(domain), str(problem), "--json", "--write-pddl", str(tmp_path), "--timeout", "60")
    result = json.loads(out)
    assert code == 0 and result["valid"] and result["hierarchical"] and result["htn"]
    assert result["plan"] == list(TRANSPORT_PLAN) and result["stack_depth"] == 8
    assert result["methods"][0].startswith("m_deliver_ordering_0(")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["htn_encoded_domain.pddl", "htn_encoded_problem.pddl"]


@pytest.mark.skipif(not ENGINES["aries"].available(), reason="up-aries not installed")
def test_hddl_natively_with_aries(capsys):
    code, out, _ = run(capsys, *map(str, ipc("Towers")), "--planner", "aries", "--timeout", "60")
    assert code == 0 and "(HDDL hierarchy, natively)" in out and "1 step(s), valid" in out


def _partial_order(tmp_path: Path) -> list[str]:
    domain, problem = ipc("Transport")
    text = domain.read_text()
    ordering = "\t\t:ordering (and\n\t\t\t(< task0 task1)\n\t\t\t(< task1 task2)\n\t\t\t(< task2 task3)\n\t\t)\n"
    assert ordering in text
    (tmp_path / "domain.hddl").write_text(text.replace(ordering, ""))
    return [str(tmp_path / "domain.hddl"), str(problem)]


HDDL_CASES = {
    "partial order": (_partial_order, [], "method m_deliver_ordering_0 is partially ordered"),
    "no-htn": (lambda t: list(map(str, ipc("Towers"))), ["--no-htn"], "drop --no-htn"),
    "goal": (lambda t: list(map(str, ipc("Towers"))), ["--goal", "(reported warship)"], "own task network"),
    "stack depth for PDDL": (lambda t: [DOMAIN], ["--stack-depth", "4"], "--stack-depth is for a hierarchical"),
    "AUV HTN on blocks": (
        lambda t: [str(IPC / "blocks_domain.pddl"), str(IPC / "blocks_problem.pddl")],
        ["--htn"],
        "--htn: the AUV HTN's methods need the AUV domain",
    ),
    "file too large": (lambda t: [DOMAIN], ["--max-input-mb", "0.001"], "over the 0.001 MB input limit"),
}


@pytest.mark.parametrize("case", list(HDDL_CASES))
def test_hddl_and_limit_refusals_exit_2_with_one_line(capsys, tmp_path, case):
    files, flags, fragment = HDDL_CASES[case]
    code, out, err = run(capsys, *files(tmp_path), *flags)
    assert code == 2 and fragment in err and len(err.strip().splitlines()) == 1
    assert "Traceback" not in out + err


@pytest.mark.parametrize("flag", ["--timeout", "--stack-depth", "--max-input-mb"])
def test_limits_must_be_positive(capsys, flag):
    with pytest.raises(SystemExit) as exit_:
        main([DOMAIN, flag, "0"])
    assert exit_.value.code == 2 and "expected a positive number" in capsys.readouterr().err


def test_timeout_is_passed_to_the_session(capsys, monkeypatch):
    from oceanplan.task import session

    seen = []
    real = session.PlanningSession.__init__

    def spy(self, *args, **kwargs):
        seen.append(kwargs.get("timeout"))
        real(self, *args, **kwargs)

    monkeypatch.setattr(session.PlanningSession, "__init__", spy)
    assert run(capsys, DOMAIN, "--timeout", "12.5")[0] == 0 and seen == [12.5]


def test_timeout_bounds_the_whole_command_reading_included(capsys, monkeypatch):
    from oceanplan.task import pddl_io

    def slow_read(*args, **kwargs):  # a huge problem: unified-planning's reader can take minutes
        time.sleep(30)

    monkeypatch.setattr(pddl_io, "read", slow_read)
    t0 = time.perf_counter()
    code, out, err = run(capsys, DOMAIN, "--timeout", "0.5", "--json")
    assert code == 1 and time.perf_counter() - t0 < 10
    assert "no plan within --timeout 0.5 s (reading, encoding and search together)" in err
    assert json.loads(out)["proven_unsolvable"] is False
    assert signal.getsignal(signal.SIGUSR1) is signal.SIG_DFL  # the handler is put back


def test_an_internal_error_exits_3_with_a_json_error_never_1(capsys, monkeypatch):
    from oceanplan.task import session

    def broken(self, *args, **kwargs):
        raise RuntimeError("boom")

    monkeypatch.setattr(session.PlanningSession, "solve", broken)
    code, out, err = run(capsys, DOMAIN, "--json")
    error = json.loads(out)
    assert code == 3 and error["exit_code"] == 3 and error["internal"] and "RuntimeError: boom" in error["error"]
    assert err.startswith("internal error: RuntimeError: boom (at test_solve.py:") and "Traceback" not in err
    code, _, err = run(capsys, DOMAIN, "--debug")  # the same exit code, with the traceback
    assert code == 3 and "Traceback" in err and "RuntimeError: boom" in err and "internal error: " in err


# ---- start-up: what the CLI imports ----------------------------------------------------------------

HEAVY = ("torch", "pybullet", "cv2", "oceanplan.llm", "oceanplan.perception", "oceanplan.motion", "oceanplan.mission")


def _imported_after(argv: list[str]) -> set[str]:
    """The modules a fresh interpreter holds after `main(argv)` (run in the checkout)."""
    code = (
        "import sys\nfrom oceanplan.solve import main\ntry:\n    main(sys.argv[1:])\nexcept SystemExit:\n    pass\n"
        "print('\\n'.join(sys.modules))"
    )
    root = Path(__file__).resolve().parents[1]
    done = subprocess.run([sys.executable, "-c", code, *argv], cwd=root, capture_output=True, text=True, check=True)
    return set(done.stdout.split("\n"))


def test_help_imports_nothing_of_unified_planning_and_a_solve_nothing_heavy():
    assert not {m for m in _imported_after(["--help"]) if m.startswith("unified_planning")}
    modules = _imported_after([str(IPC / "gripper_domain.pddl"), str(IPC / "gripper_problem.pddl")])
    assert "unified_planning" in modules and not {m for m in modules if m.split(".")[0] in HEAVY or m in HEAVY}
