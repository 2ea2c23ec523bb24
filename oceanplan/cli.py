"""The `oceanplan` console script: `oceanplan solve ...` and the other subcommands.

`oceanplan --help` lists the subcommands, each with the first line of its module's docstring, read from the
source file so that the list cannot drift from the modules and `--help` imports none of them (they pull in
torch, pybullet and unified-planning). No subcommand, or an unknown one, prints that list on stderr and
exits 2. Each subcommand ends as its own CLI does: one line on stderr and exit 2 for bad input, 3 for an
internal error, `--debug` for the traceback (`oceanplan.errors.cli_main`).
"""

from __future__ import annotations

import ast
import importlib
import importlib.util
import re
import sys
from pathlib import Path

from oceanplan.errors import cli_main

COMMANDS: dict[str, str] = {
    "solve": "oceanplan.solve",
    "llm": "oceanplan.llm.__main__",
    "mission": "oceanplan.mission.__main__",
    "experiments": "oceanplan.experiments.__main__",
    "sim": "sim.__main__",
}
"""Each subcommand's module: its `main(argv)` runs the subcommand, its docstring's first line describes it."""

_USAGE_PREFIX = re.compile(r"^`+[^`]*`+:\s*")
"""The "`python -m ...`: " that most of the docstrings' first lines start with."""


def _source(module: str) -> Path:
    """The file of `module`, found without importing it or its packages (`import sim` loads pybullet)."""
    top, *rest = module.split(".")
    spec = importlib.util.find_spec(top)
    if spec is None or not spec.submodule_search_locations:
        raise ModuleNotFoundError(f"no package {top!r}")
    return Path(next(iter(spec.submodule_search_locations))).joinpath(*rest).with_suffix(".py")


def summary(module: str) -> str:
    """The one-line description of a subcommand: its module docstring's first line, less the usage."""
    doc = ast.get_docstring(ast.parse(_source(module).read_text(encoding="utf-8"))) or ""
    line = _USAGE_PREFIX.sub("", doc.splitlines()[0] if doc else "").rstrip(".")
    return line[:1].lower() + line[1:] if line[1:2].islower() else line


def usage() -> str:
    width = max(map(len, COMMANDS)) + 2
    rows = "\n".join(f"  {name:<{width}}{summary(module)}" for name, module in COMMANDS.items())
    return (
        f"usage: oceanplan {{{','.join(COMMANDS)}}} ...\n\ncommands:\n{rows}\n\n"
        "`oceanplan COMMAND --help` shows a command's options and exit codes:\n"
        "0 done, 1 a result short of success, 2 bad input, 3 an internal error.\n"
    )


@cli_main
def main(argv: list[str]) -> int:
    if argv[:1] in (["-h"], ["--help"]):
        print(usage(), end="")
        return 0
    if not argv or argv[0] not in COMMANDS:
        problem = f"unknown command {argv[0]!r}" if argv else "a command is required"
        print(f"{usage()}\nerror: {problem}; expected one of: {', '.join(COMMANDS)}", file=sys.stderr)
        return 2
    return importlib.import_module(COMMANDS[argv[0]]).main(argv[1:])


if __name__ == "__main__":
    sys.exit(main())
