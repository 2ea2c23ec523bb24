"""Reading PDDL files into unified-planning problems, with errors that name the file and line."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from pyparsing.exceptions import ParseBaseException
from unified_planning.io import PDDLReader, PDDLWriter
from unified_planning.model import Problem

from oceanplan.errors import InputError
from oceanplan.task import pddl_rewrite
from oceanplan.task.limits import MAX_INPUT_MB
from oceanplan.task.up_env import quiet_environment

_CLASH = re.compile(r"Name \S+ already defined")
_LINE = re.compile(r"line:? ?(\d+)(?:, col:? ?(\d+))?")
_CONSTANTS = re.compile(r"(\(:constants\n)(.*?)(\n \)\n)", re.DOTALL)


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


@dataclass(frozen=True)
class Read:
    """A problem as read, with what was rewritten for unified-planning's reader (`pddl_rewrite`) and the
    name in the file of each action that an `either` parameter split."""

    problem: Problem
    rewritten: tuple[str, ...] = ()
    actions: dict[str, str] = field(default_factory=dict)

    def action_name(self, name: str) -> str:
        return self.actions.get(name, name)


def read_problem(domain: Path, problem: Path | None = None, max_mb: float = MAX_INPUT_MB) -> Problem:
    """Parse a domain (and optionally a problem) file, PDDL or HDDL (then a HierarchicalProblem); a file
    over `max_mb` and any syntax or semantic error become an InputError."""
    return read(domain, problem, max_mb).problem


def read(domain: Path, problem: Path | None = None, max_mb: float = MAX_INPUT_MB) -> Read:
    """`read_problem`, rewriting what unified-planning's reader cannot parse (`either` types, derived
    predicates, a type named like an object) into PDDL it can."""
    _check_readable(domain, max_mb)
    if problem is not None:
        _check_readable(problem, max_mb)
    domain_text = domain.read_text(encoding="utf-8", errors="replace")
    if pddl_rewrite.NEEDS_REWRITE.search(domain_text):  # (or a comment that looks like it: then as it is)
        rewritten = _read_rewritten(domain, problem, domain_text)
        if rewritten is not None:
            return rewritten
    reader = PDDLReader(environment=quiet_environment())
    try:
        if problem is None:
            return Read(reader.parse_problem(str(domain)))
        return Read(reader.parse_problem(str(domain), str(problem)))
    except Exception as exc:  # UP's reader raises pyparsing errors, SyntaxError and plain exceptions
        rewritten = _read_rewritten(domain, problem, domain_text) if _CLASH.search(str(exc)) else None
        if rewritten is not None:
            return rewritten
        if problem is None:
            raise _located(str(domain), exc) from exc
        try:
            reader.parse_problem(str(domain))
        except Exception as domain_exc:
            raise _located(str(domain), domain_exc) from exc
        raise _located(str(problem), exc) from exc


def _read_rewritten(domain: Path, problem: Path | None, domain_text: str) -> Read | None:
    """The pair read through `pddl_rewrite` (None when it rewrites nothing); an error in the rewritten text
    names the domain file and the rewriting."""
    problem_text = None if problem is None else problem.read_text(encoding="utf-8", errors="replace")
    done = pddl_rewrite.rewrite(domain_text, problem_text, str(domain), str(problem))
    if done is None:
        return None
    reader = PDDLReader(environment=quiet_environment())
    try:
        parsed = reader.parse_problem_string(done.domain, done.problem)
    except Exception as exc:
        located = _located(f"{domain} (as rewritten: {'; '.join(done.features)})", exc)
        raise located from exc
    return Read(parsed, done.features, done.actions)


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
