"""The `oceanplan` console script: `oceanplan solve ...` and the other subcommands.

Each subcommand ends as its own CLI does: one line on stderr and exit 2 for bad input, 3 for an internal
error, `--debug` for the traceback (`oceanplan.errors.cli_main`).
"""

from __future__ import annotations

import sys
from collections.abc import Callable

from oceanplan.errors import cli_main


def _solve(argv: list[str]) -> int:
    from oceanplan.solve import main

    return main(argv)


def _llm(argv: list[str]) -> int:
    from oceanplan.llm.__main__ import main

    return main(argv)


def _mission(argv: list[str]) -> int:
    from oceanplan.mission.__main__ import main

    return main(argv)


def _experiments(argv: list[str]) -> int:
    from oceanplan.experiments.__main__ import main

    return main(argv)


COMMANDS: dict[str, Callable[[list[str]], int]] = {
    "solve": _solve,
    "llm": _llm,
    "mission": _mission,
    "experiments": _experiments,
}


@cli_main
def main(argv: list[str]) -> int:
    if not argv or argv[0] not in COMMANDS:
        print(f"usage: oceanplan {{{','.join(COMMANDS)}}} ...", file=sys.stderr)
        return 0 if argv and argv[0] in ("-h", "--help") else 2
    return COMMANDS[argv[0]](argv[1:])


if __name__ == "__main__":
    sys.exit(main())
