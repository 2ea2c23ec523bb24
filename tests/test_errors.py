"""`oceanplan.errors.cli_main`: every CLI ends with one line and its exit code — 2 bad input, 3 an internal
error — and `--debug` adds the traceback."""

from __future__ import annotations

import pytest

from oceanplan.errors import MAX_MESSAGE, InputError, InvalidPlanError, NoPlanError, cli_main, one_line
from sim.scenario import ScenarioError


def _failing(exc: BaseException):
    @cli_main
    def main(argv: list[str]) -> int:
        raise exc

    return main


@pytest.mark.parametrize(
    ("exc", "code", "line"),
    [
        (InputError("no such config file", where="c.toml"), 2, "error: c.toml: no such config file\n"),
        (
            ScenarioError("w.toml: key 'seed': expected an integer"),
            2,
            "error: w.toml: key 'seed': expected an integer\n",
        ),
        (NoPlanError("no plan", proven=True), 1, "error: no plan\n"),
        (InvalidPlanError("the plan skips a step"), 3, "error: the plan skips a step\n"),
        (
            OSError(28, "No space left on device"),
            3,
            "internal error: OSError: [Errno 28] No space left on device; rerun with --debug for the traceback\n",
        ),
        (RecursionError("deep"), 3, "internal error: RecursionError: deep; rerun with --debug for the traceback\n"),
    ],
)
def test_an_error_ends_with_one_line_and_its_exit_code(capsys, exc, code, line):
    assert _failing(exc)(["cmd"]) == code
    assert capsys.readouterr().err == line


def test_debug_adds_the_traceback_and_keeps_the_exit_code(capsys):
    assert _failing(InputError("bad", where="x"))(["cmd", "--debug"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("Traceback (most recent call last)") and err.endswith("error: x: bad\n")


def test_a_message_becomes_one_bounded_line():
    assert one_line(ValueError("first\n\n  second  \n")) == "first | second"
    assert len(one_line(ValueError("v" * 50_000))) == MAX_MESSAGE
    assert one_line(KeyError()) == "KeyError"
