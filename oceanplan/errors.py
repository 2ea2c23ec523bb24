"""One family of errors, each carrying what a person needs to fix the input, and the CLI exit code; and
`cli_main`, which makes every CLI end with one line and that code, never a traceback.

`sim` cannot import this module (it imports no oceanplan), so its CLIs end the same way through `sim.exits`.
"""

from __future__ import annotations

import argparse
import functools
import sys
import traceback
from collections.abc import Callable
from typing import Protocol


class OceanPlanError(Exception):
    """Base class. `exit_code` is what a CLI returns when this error ends it."""

    exit_code = 3


class InputError(OceanPlanError):
    """Bad input: a malformed file, an unknown token, a bad config value. Says where and what was expected."""

    exit_code = 2

    def __init__(self, message: str, *, where: str | None = None) -> None:
        self.where = where
        super().__init__(f"{where}: {message}" if where else message)


class EngineUnavailable(InputError):
    """A configured engine whose package is not installed; names the pip extra that brings it."""


class NoPlanError(OceanPlanError):
    """The planner returned no plan. `proven` says whether unsolvability was proven or search gave up."""

    exit_code = 1

    def __init__(self, message: str, *, proven: bool) -> None:
        self.proven = proven
        super().__init__(message)


class EngineFailed(OceanPlanError):
    """A planning engine that ended in an internal error of its own: not an answer, so never exit 1."""

    exit_code = 3


class InvalidPlanError(OceanPlanError):
    """A planner returned a plan that the validator rejects: a bug, never a result."""

    exit_code = 3


INTERNAL_ERROR = OceanPlanError.exit_code
"""The exit code of an error that is no one's input: a bug, a failed dependency, a broken environment."""
MAX_MESSAGE = 2000
"""The longest last line a CLI prints for an error; a longer message is cut (its value may be huge)."""


def one_line(exc: BaseException) -> str:
    """The message of `exc` as one line: its lines joined with ' | ', cut at MAX_MESSAGE characters."""
    text = " | ".join(line.strip() for line in str(exc).splitlines() if line.strip()) or type(exc).__name__
    return text if len(text) <= MAX_MESSAGE else text[: MAX_MESSAGE - 3] + "..."


def add_debug(parser: argparse.ArgumentParser) -> None:
    """The `--debug` option every CLI takes (read by `cli_main` before parsing): the traceback as well as the line."""
    parser.add_argument("--debug", action="store_true", help="on an error, print its traceback (same exit code)")


class CliMain(Protocol):
    """A CLI's entry point: `main()` reads sys.argv, `main([...])` (the tests, the console script) a list."""

    def __call__(self, argv: list[str] | None = None) -> int: ...


def cli_main(main: Callable[[list[str]], int]) -> CliMain:
    """Wrap a CLI's `main(argv) -> exit code` so that it ends with one line on stderr, never a traceback:
    an error that carries an `exit_code` (OceanPlanError, sim's ScenarioError) prints `error: <message>` and
    returns that code (2 for bad input); any other exception is an internal error, exit 3, printed with its
    type. `--debug` anywhere in argv prints the traceback as well, with the same exit code. argparse's own
    exits (usage, --help) pass through."""

    @functools.wraps(main)
    def run(argv: list[str] | None = None) -> int:
        argv = sys.argv[1:] if argv is None else list(argv)
        try:
            return main(argv)
        except KeyboardInterrupt:
            print("interrupted", file=sys.stderr)
            return 130
        except Exception as exc:
            if "--debug" in argv:
                traceback.print_exc()
            code = getattr(exc, "exit_code", None)
            if isinstance(code, int) and not isinstance(code, bool):
                print(f"error: {one_line(exc)}", file=sys.stderr)
                return code
            hint = "" if "--debug" in argv else "; rerun with --debug for the traceback"
            print(f"internal error: {type(exc).__name__}: {one_line(exc)}{hint}", file=sys.stderr)
            return INTERNAL_ERROR

    return run
