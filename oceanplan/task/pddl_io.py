"""Reading PDDL files into unified-planning problems, with errors that name the file and line."""

from __future__ import annotations

import re
from importlib import resources
from pathlib import Path

from pyparsing.exceptions import ParseBaseException
from unified_planning.io import PDDLReader, PDDLWriter
from unified_planning.model import Problem

from oceanplan.errors import InputError
from oceanplan.task.up_env import quiet_environment

_LINE = re.compile(r"line:? ?(\d+)(?:, col:? ?(\d+))?")
_CONSTANTS = re.compile(r"(\(:constants\n)(.*?)(\n \)\n)", re.DOTALL)
MAX_INPUT_MB = 10.0
"""The largest PDDL/HDDL file read by default, in MB (10^6 bytes): the reader holds a file's whole parse
tree in memory, so a larger one is refused before parsing rather than exhausting memory."""


def data_dir() -> Path:
    """The shipped `pddl/` folder: `oceanplan/pddl` in an installed wheel, `pddl/` beside it in a checkout."""
    package = Path(str(resources.files("oceanplan")))
    for candidate in (package / "pddl", package.parent / "pddl"):
        if (candidate / "auv_domain.pddl").is_file():
            return candidate
    raise InputError("the shipped PDDL files are missing; reinstall oceanplan", where=str(package / "pddl"))


def default_domain() -> Path:
    return data_dir() / "auv_domain.pddl"


def default_problem() -> Path:
    """Mission 1, phase 5 of the paper: the warship is in view and must be reported."""
    return data_dir() / "problems" / "mission1_phase5.pddl"


def _located(path: str, exc: Exception) -> InputError:
    """Turn a parser exception into an InputError naming `path:line:col` and what was wrong."""
    if isinstance(exc, ParseBaseException):
        return InputError(exc.msg, where=f"{path}:{exc.lineno}:{exc.col}")
    text = str(exc).replace("\n", " ")
    match = _LINE.search(text)
    where = f"{path}:{match.group(1)}" + (f":{match.group(2)}" if match.group(2) else "") if match else path
    detail = re.sub(r"\s*(Error )?[Ff]rom line.*$|\s*found at line.*$", "", text)
    return InputError(detail or type(exc).__name__, where=where)


def _check_readable(path: Path, max_mb: float) -> None:
    if not path.is_file():
        raise InputError("no such file (expected a PDDL domain or problem file)", where=str(path))
    size_mb = path.stat().st_size / 1e6
    if size_mb > max_mb:
        raise InputError(f"the file is {size_mb:.1f} MB, over the {max_mb:g} MB input limit", where=str(path))


def read_problem(domain: Path, problem: Path | None = None, max_mb: float = MAX_INPUT_MB) -> Problem:
    """Parse a domain (and optionally a problem) file, PDDL or HDDL (then a HierarchicalProblem); a file
    over `max_mb` and any syntax or semantic error become an InputError."""
    _check_readable(domain, max_mb)
    if problem is not None:
        _check_readable(problem, max_mb)
    reader = PDDLReader(environment=quiet_environment())
    try:
        if problem is None:
            return reader.parse_problem(str(domain))
        return reader.parse_problem(str(domain), str(problem))
    except Exception as exc:  # UP's reader raises pyparsing errors, SyntaxError and plain exceptions
        if problem is None:
            raise _located(str(domain), exc) from exc
        try:
            reader.parse_problem(str(domain))
        except Exception as domain_exc:
            raise _located(str(domain), domain_exc) from exc
        raise _located(str(problem), exc) from exc


def write_pddl(problem: Problem, domain_path: Path, problem_path: Path) -> None:
    """Write a problem as a readable PDDL domain/problem pair, the same problem always the same way."""
    writer = PDDLWriter(problem)
    domain_path.write_text(_sorted_constants(writer.get_domain()))
    writer.write_problem(str(problem_path))


def _sorted_constants(domain: str) -> str:
    """The domain with each line of its `(:constants ...)` in name order: unified-planning's writer lists
    them in the order of a set, which changes from one process to the next."""

    def sort_line(line: str) -> str:
        names, sep, kind = line.strip().partition(" - ")
        return f"   {' '.join(sorted(names.split(), key=_natural))}{sep}{kind}"

    def sort_block(match: re.Match) -> str:
        return match.group(1) + "\n".join(sort_line(x) for x in match.group(2).split("\n")) + match.group(3)

    return _CONSTANTS.sub(sort_block, domain, count=1)


def _natural(name: str) -> tuple:
    """s2 before s10."""
    return tuple(int(part) if part.isdigit() else part for part in re.split(r"(\d+)", name))
