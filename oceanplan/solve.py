"""`python -m oceanplan.solve [DOMAIN] [PROBLEM ...]`: solve PDDL or HDDL problems, print the validated plans.

One problem prints its plan (`solve_run`, `solve_output`); several, or a folder of them, are solved in
one process or a pool of them and printed as a table (`solve_batch`). An HDDL pair (a hierarchical
problem) is planned through its own hierarchy: natively by aries, through the STRIPS encoding by every
other engine. Exit codes: 0 a valid plan, 1 no plan, 2 bad input, 3 an internal error (e.g. a plan
that fails validation, or a bug: never 1); for a batch, the highest of its problems'.

Nothing here imports unified-planning before the arguments are parsed: `--help` and a bad flag are
answered at once.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from oceanplan.errors import add_debug
from oceanplan.solve_batch import run_batch
from oceanplan.solve_output import print_result
from oceanplan.solve_run import attempt
from oceanplan.task.limits import FIRST_DEPTH, LAST_DEPTH, MAX_INPUT_MB


def _positive(kind: type):
    def parse(text: str):
        value = kind(text)
        if not value > 0:
            raise argparse.ArgumentTypeError(f"expected a positive number, got {text}")
        return value

    return parse


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m oceanplan.solve", description=__doc__.splitlines()[0])
    parser.add_argument("domain", nargs="?", type=Path, help="PDDL or HDDL domain (default: the shipped AUV domain)")
    parser.add_argument(
        "problem",
        nargs="*",
        type=Path,
        help="PDDL or HDDL problem (default: Mission 1, phase 5); several, or a folder of them (its .pddl and "
        ".hddl files but the domain and those named *domain*), are solved as a batch and printed as a table",
    )
    parser.add_argument("--init", help='s_init literals, e.g. "(detected warship) (not (approached warship))"')
    parser.add_argument("--goal", help='s_goal literals, e.g. "(reported warship)"')
    parser.add_argument(
        "--htn",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="plan through the AUV HTN methods, or flat (default: the config's [planner] htn for the shipped "
        "AUV domain, flat for any other PDDL domain: the methods are the AUV domain's). HDDL input is always "
        "planned through its own hierarchy",
    )
    parser.add_argument(
        "--planner",
        help="engine name (overrides the config): pyperplan, fast-downward, aries, ..., or auto: the first engine "
        "that takes the problem (after compiling away what it lacks; for action costs, the first that minimises them)",
    )
    parser.add_argument(
        "--stack-depth",
        type=_positive(int),
        metavar="N",
        help="stack slots of the HTN encoding of HDDL input (default: the bound of a non-recursive hierarchy; "
        f"for a recursive one {FIRST_DEPTH}, doubled after each failure up to {LAST_DEPTH})",
    )
    parser.add_argument(
        "--timeout",
        type=_positive(float),
        metavar="S",
        help="seconds for the whole command (for each problem of a batch): reading, encoding and search together "
        "(a slower run ends as no plan, exit 1); the engines are given it too (pyperplan, whose integration "
        "ignores it, by an alarm)",
    )
    parser.add_argument(
        "--max-input-mb",
        type=_positive(float),
        default=MAX_INPUT_MB,
        metavar="MB",
        help=f"refuse a domain or problem file larger than this (default {MAX_INPUT_MB:g})",
    )
    parser.add_argument("--config", type=Path, help="TOML configuration file")
    parser.add_argument("--write-pddl", type=Path, metavar="DIR", help="also write the PDDL the engine solves")
    parser.add_argument(
        "--plan-file",
        type=Path,
        metavar="PATH",
        help="also write the plan in the IPC format, with its cost (for a batch: a folder, one PROBLEM.plan each)",
    )
    parser.add_argument(
        "--jobs", type=_positive(int), default=1, metavar="N", help="a batch's worker processes (default 1)"
    )
    parser.add_argument(
        "--table", type=Path, metavar="PATH", help="write a batch's table as CSV (.csv) or JSON (.json)"
    )
    parser.add_argument("--json", action="store_true", help="machine-readable output")
    add_debug(parser)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    problems = list(args.problem)
    if len(problems) > 1 or (problems and problems[0].is_dir()) or args.table is not None:
        return run_batch(args, problems)
    args.problem = problems[0] if problems else None
    outcome = attempt(args)
    if outcome.code:
        print(outcome.line, file=sys.stderr)
        if args.json:
            print(json.dumps(outcome.error))
        return outcome.code
    assert outcome.result is not None, "exit 0 comes with a result"
    print(json.dumps(outcome.result, indent=2)) if args.json else print_result(outcome.result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
