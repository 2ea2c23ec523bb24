"""The `oceanplan` console script dispatches to each subcommand."""

from __future__ import annotations

import argparse
import dataclasses
import importlib
import subprocess
import sys
from pathlib import Path

import pytest

import sim.__main__ as sim_main
import sim.seeds as sim_seeds
from oceanplan.cli import COMMANDS, main
from oceanplan.config import SEED_MAX, Config, PlannerConfig
from oceanplan.task import pddl_io
from sim.seeds import seed_arg as shared_seed_arg

ROOT = Path(__file__).resolve().parents[1]


def test_subcommands():
    assert set(COMMANDS) == {"solve", "llm", "mission", "experiments", "sim"}


def _first_line(module: str) -> str:
    return importlib.import_module(module).__doc__.splitlines()[0]


@pytest.mark.parametrize("module", COMMANDS.values())
def test_each_subcommands_docstring_starts_with_a_whole_sentence(module):
    """The help shows the first line alone: it must not stop mid-sentence."""
    assert _first_line(module).endswith("."), module


def test_help_lists_every_subcommand_with_its_docstrings_first_line(capsys):
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("usage: oceanplan {solve,llm,mission,experiments,sim} ...\n")
    rows = {line.split(maxsplit=1)[0]: line.split(maxsplit=1)[1] for line in out.splitlines() if line.startswith("  ")}
    assert list(rows) == list(COMMANDS)
    for name, module in COMMANDS.items():
        described = rows[name].rstrip(".").lower()
        assert described and _first_line(module).rstrip(".").lower().endswith(described), (name, rows[name])
    assert rows["mission"] == "run one whole mission" and rows["sim"].startswith("list, check and preview")


@pytest.mark.parametrize(("argv", "problem"), [([], "a command is required"), (["fly"], "unknown command 'fly'")])
def test_unknown_or_missing_subcommand_is_usage(capsys, argv, problem):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("usage: oceanplan") and "  experiments  run the paper's experiments" in err
    assert err.endswith(f"error: {problem}; expected one of: solve, llm, mission, experiments, sim\n")


def test_help_imports_no_subcommand():
    """`oceanplan --help` answers at once: no subcommand module, nor what they pull in, is imported."""
    script = (
        "import sys; from oceanplan.cli import COMMANDS, main; code = main(['--help']); "
        "heavy = [*COMMANDS.values(), 'sim', 'torch', 'pybullet', 'unified_planning', 'numpy', 'tqdm']; "
        "print(code, [m for m in heavy if m in sys.modules], file=sys.stderr)"
    )
    done = subprocess.run([sys.executable, "-c", script], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert done.stderr == "0 []\n" and "sim" in done.stdout


def test_sim_through_the_console_script(capsys):
    assert main(["sim"]) == 0
    assert "tiny " in capsys.readouterr().out


def test_solve_through_the_console_script(capsys):
    assert main(["solve", "--json"]) == 0
    assert "report(warship)" in capsys.readouterr().out


def test_solve_names_the_config_file_of_an_unknown_engine(tmp_path, capsys):
    config = tmp_path / "c.toml"
    config.write_text('[planner]\nengine = "lama"\n')
    assert main(["solve", "--config", str(config)]) == 2
    assert f"error: {config} [planner]: unknown planner 'lama'; expected one of: pyperplan" in capsys.readouterr().err


MISSION = ["mission", "Search the aborted warship", "--scenario", "tiny", "--quiet"]


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        (
            '[llm]\nbackend = "gpt"\n',
            "[llm]: unknown LLM backend 'gpt'; expected one of: embedded, openai, no-task-planner, no-llm",
        ),
        (
            '[llm]\nbackend = "no-llm"\n[vlm]\nbackend = "sonar"\n',
            "[vlm]: unknown perception backend 'sonar'; expected one of: embedded, oracle, openai",
        ),
        (
            '[llm]\nbackend = "no-llm"\n[planner]\nengine = "lama"\n',
            "[planner]: unknown planner 'lama'; expected one of: pyperplan, pyperplan-opt",
        ),
        (
            '[llm]\nbackend = "no-llm"\n[search]\nstrategy = "spiral"\n',
            "[search]: unknown search strategy 'spiral'; expected one of: belief, lawnmower",
        ),
        (
            '[llm]\nbackend = "openai"\nbase_url = "http://127.0.0.1:8000/v1"\n',
            "[llm]: key 'base_url' has moved to the [llm.remote] table",
        ),
    ],
)
def test_a_mission_refuses_a_bad_config_before_it_starts(tmp_path, capsys, text, fragment):
    """The registries check the configured names at start-up: exit 2 naming the file, and no outputs."""
    config, out = tmp_path / "c.toml", tmp_path / "out"
    config.write_text(text)
    assert main([*MISSION, "--config", str(config), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert f"error: {config} {fragment}" in err and "Traceback" not in err
    assert not out.exists()


@pytest.mark.parametrize(
    ("domain", "fragment"),
    [
        (None, "no such file (expected a PDDL domain or problem file)"),
        ("(define (domain auv)\n  (:predicates (navigated ?auv - auv)\n", "bad.pddl"),
    ],
)
def test_a_mission_reads_the_configured_domain_and_names_a_bad_one(tmp_path, capsys, domain, fragment):
    path = tmp_path / "bad.pddl"
    if domain is not None:
        path.write_text(domain)
    config = tmp_path / "c.toml"
    config.write_text(f'[llm]\nbackend = "no-llm"\n[planner]\ndomain = "{path}"\n')
    assert main([*MISSION, "--config", str(config), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert f"error: {path}" in err and fragment in err and "Traceback" not in err


def test_a_mission_plans_over_the_configured_domain(tmp_path):
    from oceanplan.mission.loop import Mission

    path = tmp_path / "domain.pddl"
    path.write_text(pddl_io.default_domain().read_text().replace("(:predicates\n", "(:predicates\n    (custom)\n", 1))
    config = dataclasses.replace(
        Config(), planner=PlannerConfig(domain=str(path)), llm=dataclasses.replace(Config().llm, backend="no-llm")
    )
    mission = Mission(MISSION[1], "tiny", config, 3, tmp_path / "out")
    try:
        assert "custom" in {f.name for f in mission.problem.fluents}
    finally:
        mission.close()


SEED_ARGS = [shared_seed_arg, sim_main.seed_arg]  # one function, as the CLIs import it


@pytest.mark.parametrize("seed_arg", SEED_ARGS, ids=["oceanplan", "sim"])
def test_a_seed_is_an_integer_from_0_to_2_to_the_32_less_1(seed_arg):
    assert [seed_arg(t) for t in ("0", "17", str(SEED_MAX))] == [0, 17, 2**32 - 1] and SEED_MAX == sim_seeds.SEED_MAX
    for text in ("-1", str(2**32), "1e23", "1.5", "seven", ""):
        with pytest.raises(argparse.ArgumentTypeError, match=f"from 0 to 4294967295, got {text!r}$"):
            seed_arg(text)


@pytest.mark.parametrize("seed", ["-1", "4294967296", "1e23"])
@pytest.mark.parametrize(
    ("run", "argv"),
    [(main, [*MISSION, "--seed"]), (sim_main.main, ["tiny", "--seed"]), (sim_main.main, ["preview", "tiny", "--seed"])],
    ids=["mission", "sim", "sim-preview"],
)
def test_every_seed_option_refuses_a_bad_seed_with_exit_2(tmp_path, capsys, monkeypatch, run, argv, seed):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as done:
        run([*argv, seed])
    err = capsys.readouterr().err
    assert done.value.code == 2 and "Traceback" not in err and not list(tmp_path.iterdir())
    assert f"error: argument --seed: expected a seed, an integer from 0 to 4294967295, got '{seed}'\n" in err


def _one_line_exit_2(capsys, argv, *fragments):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1 and "Traceback" not in err, err
    assert all(f in err for f in fragments), err


BAD_INPUT = [
    ("config", b"\x89PNG\r\n\x1a\n\x00\xff" * 20, "not UTF-8 text (byte 0); expected a TOML config file"),
    ("config", None, "is a folder; expected a TOML config file"),
    ("scenario", bytes(range(256)), "not UTF-8 text (byte 128); expected a scenario file (TOML or JSON)"),
    ("scenario", b'[[objects]]\nkind = "glider"\nx = 1\ny = 1\npath = ["a", "b"]\n', "key 'objects[0].path[0]'"),
    ("scenario", b"[start]\nheading_deg = nan\n", "key 'start.heading_deg': expected a finite number, got nan"),
]


@pytest.mark.parametrize(
    ("option", "content", "fragment"),
    BAD_INPUT,
    ids=["binary config", "folder config", "binary scenario", "path as strings", "nan heading"],
)
def test_a_mission_refuses_a_bad_file_in_one_line_before_its_folder(tmp_path, capsys, option, content, fragment):
    path = tmp_path / "input.toml"
    if content is None:
        path.mkdir()
    else:
        path.write_bytes(content)
    argv = [a for a in MISSION if a != "tiny"] if option == "scenario" else MISSION
    argv = [*argv[:3], str(path), *argv[3:]] if option == "scenario" else [*argv, "--config", str(path)]
    _one_line_exit_2(capsys, [*argv, "--out", str(tmp_path / "out")], fragment)
    assert not (tmp_path / "out").exists()


def _policy_config(tmp_path, pt: bytes | None, sidecar: bytes | None) -> Path:
    """A config naming a policy beside it: the shipped files, or `pt`/`sidecar` in their place (`pt` b"": no
    policy file at all)."""
    from policies.navigate import SHIPPED

    policy = tmp_path / "policy.pt"
    if pt != b"":
        policy.write_bytes(SHIPPED.read_bytes() if pt is None else pt)
    policy.with_suffix(".json").write_bytes(SHIPPED.with_suffix(".json").read_bytes() if sidecar is None else sidecar)
    config = tmp_path / "c.toml"
    config.write_text(f'[llm]\nbackend = "no-llm"\n[motion]\npolicy = "{policy}"\n')
    return config


@pytest.mark.parametrize(
    ("pt", "sidecar", "fragment"),
    [
        (b"", None, "navigate policy file not found: "),
        (b"PK\x03\x04 not a zip", None, "policy.pt: not a saved policy state_dict ("),
        (None, b'{"network": ', "policy.json: not a valid policy sidecar (JSON)"),
        (
            None,
            b'{"network": {"image_size": [64, 64], "channels": [16, 32, 32], "features_dim": 99999999}}',
            "network.features_dim: expected an integer from 1 to 4096",
        ),
    ],
    ids=["missing", "corrupt .pt", "corrupt JSON", "huge network"],
)
def test_a_mission_with_a_missing_or_corrupt_policy_exits_2_naming_it(tmp_path, capsys, pt, sidecar, fragment):
    config = _policy_config(tmp_path, pt, sidecar)
    argv = [*MISSION, "--config", str(config), "--out", str(tmp_path / "out")]
    _one_line_exit_2(capsys, argv, "error: [motion] policy: ", fragment)


def test_an_internal_error_is_exit_3_in_one_line_and_debug_shows_it(tmp_path, capsys, monkeypatch):
    import oceanplan.mission.__main__ as mission_main

    def broken(*args, **kwargs):
        raise RuntimeError("resolver broke")

    monkeypatch.setattr(mission_main, "resolve", broken)
    argv = [*MISSION, "--out", str(tmp_path / "out")]
    assert main(argv) == 3
    assert capsys.readouterr().err == (
        "internal error: RuntimeError: resolver broke; rerun with --debug for the traceback\n"
    )
    assert main([*argv, "--debug"]) == 3
    err = capsys.readouterr().err
    assert "Traceback (most recent call last)" in err and err.endswith("internal error: RuntimeError: resolver broke\n")


def test_solve_takes_debug_through_the_console_script(capsys):
    assert main(["solve", "--json", "--debug"]) == 0
    assert "report(warship)" in capsys.readouterr().out
