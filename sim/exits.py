"""How the simulator's CLIs (``python -m sim``, ``python -m sim.pictures``) end: one line on stderr and exit 2
for bad input, 3 for an internal error, never a traceback unless ``--debug``.

The same contract as ``oceanplan.errors.cli_main``, which :mod:`sim` cannot import (it imports no oceanplan):
an exception whose class carries an ``exit_code`` (:class:`BadInput`, and so ``ScenarioError``) ends the
command with that code; any other is an internal error.
"""

from __future__ import annotations

import argparse
import functools
import sys
import traceback
from collections.abc import Callable
from typing import Protocol

INTERNAL_ERROR = 3
MAX_MESSAGE = 2000


class BadInput(ValueError):
    """Input a person can fix (a scenario, an output path): the message says where and what was expected."""

    exit_code = 2


def one_line(exc: BaseException) -> str:
    """The message of ``exc`` as one line: its lines joined with ' | ', cut at MAX_MESSAGE characters."""
    text = " | ".join(line.strip() for line in str(exc).splitlines() if line.strip()) or type(exc).__name__
    return text if len(text) <= MAX_MESSAGE else text[: MAX_MESSAGE - 3] + "..."


def add_debug(parser: argparse.ArgumentParser) -> None:
    """The ``--debug`` option (read by :func:`cli_main` before parsing): a traceback as well as the line."""
    parser.add_argument("--debug", action="store_true", help="on an error, print its traceback (same exit code)")


class CliMain(Protocol):
    """A CLI's entry point: `main()` reads sys.argv, `main([...])` (the tests, the console script) a list."""

    def __call__(self, argv: list[str] | None = None) -> int: ...


def cli_main(main: Callable[[list[str]], int]) -> CliMain:
    """Wrap ``main(argv) -> exit code`` so that an error ends it with one line and its exit code (see the
    module docstring); argparse's own exits (usage, --help) pass through."""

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
