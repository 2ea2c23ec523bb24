"""The `oceanplan` console script dispatches to each subcommand."""

from __future__ import annotations

import pytest

from oceanplan.cli import COMMANDS, main


def test_subcommands():
    assert set(COMMANDS) == {"solve", "llm", "mission", "experiments"}


def test_solve_through_the_console_script(capsys):
    assert main(["solve", "--json"]) == 0
    assert "report(warship)" in capsys.readouterr().out


@pytest.mark.parametrize("argv", [[], ["fly"]])
def test_unknown_or_missing_subcommand_is_usage(capsys, argv):
    assert main(argv) == 2
    assert "usage: oceanplan" in capsys.readouterr().err
