"""`sim.exits.cli_main`: how the simulator's CLIs end — one line and exit 2 for bad input, 3 for anything
else, the traceback only with --debug."""

from __future__ import annotations

import argparse

import pytest

from sim.exits import BadInput, cli_main, one_line
from sim.scenario import ScenarioError


def _failing(exc: BaseException):
    @cli_main
    def main(argv: list[str]) -> int:
        raise exc

    return main


@pytest.mark.parametrize(
    ("exc", "code", "line"),
    [
        (ScenarioError("w.toml: key 'x': expected a number"), 2, "error: w.toml: key 'x': expected a number"),
        (BadInput("out.txt: expected a .png file"), 2, "error: out.txt: expected a .png file"),
        (RuntimeError("boom\nsecond line"), 3, "internal error: RuntimeError: boom | second line; rerun with --debug"),
        (ZeroDivisionError(), 3, "internal error: ZeroDivisionError: ZeroDivisionError; rerun with --debug"),
    ],
)
def test_an_error_ends_with_one_line_and_its_exit_code(capsys, exc, code, line):
    assert _failing(exc)(["x"]) == code
    err = capsys.readouterr().err
    assert err.startswith(line) and err.count("\n") == 1 and "Traceback" not in err


def test_debug_prints_the_traceback_with_the_same_exit_code(capsys):
    assert _failing(RuntimeError("boom"))(["x", "--debug"]) == 3
    err = capsys.readouterr().err
    assert "Traceback (most recent call last)" in err and err.endswith("internal error: RuntimeError: boom\n")


def test_usage_errors_and_interrupts_end_cleanly(capsys):
    @cli_main
    def usage(argv: list[str]) -> int:
        argparse.ArgumentParser(prog="p").parse_args(argv)
        return 0

    with pytest.raises(SystemExit) as done:
        usage(["--nope"])
    assert done.value.code == 2
    assert _failing(KeyboardInterrupt())([]) == 130 and capsys.readouterr().err.endswith("interrupted\n")


def test_a_long_message_is_cut():
    assert len(one_line(ValueError("x" * 10_000))) == 2000
