"""`python -m oceanplan.solve [DOMAIN] [PROBLEM]`: solve a PDDL problem, print the validated plan.

Exit codes: 0 a valid plan, 1 no plan, 2 bad input, 3 an internal error (e.g. a plan that fails validation).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path

from oceanplan.config import load_config
from oceanplan.errors import NoPlanError, OceanPlanError


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m oceanplan.solve", description=__doc__.splitlines()[0])
    parser.add_argument("domain", nargs="?", type=Path, help="PDDL domain (default: the shipped AUV domain)")
    parser.add_argument("problem", nargs="?", type=Path, help="PDDL problem (default: Mission 1, phase 5)")
    parser.add_argument("--init", help='s_init literals, e.g. "(detected warship) (not (approached warship))"')
    parser.add_argument("--goal", help='s_goal literals, e.g. "(reported warship)"')
    parser.add_argument(
        "--htn",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="plan through the AUV HTN methods, or flat (default: the config's [planner] htn for the shipped "
        "AUV domain, flat for any other domain: the methods are the AUV domain's)",
    )
    parser.add_argument("--planner", help="engine name (overrides the config): pyperplan, fast-downward, aries, ...")
    parser.add_argument("--config", type=Path, help="TOML configuration file")
    parser.add_argument("--write-pddl", type=Path, metavar="DIR", help="also write the PDDL the engine solves")
    parser.add_argument("--json", action="store_true", help="machine-readable output")
    return parser


def _load(args, domain: Path):
    """The base problem (and seconds spent parsing) from the files and --init/--goal."""
    from oceanplan.task import pddl_io
    from oceanplan.task.problem import with_task
    from oceanplan.task.statetext import parse_task

    t0 = time.perf_counter()
    problem_path = args.problem or pddl_io.default_problem()
    base = pddl_io.read_problem(domain, problem_path)
    if args.init is not None or args.goal is not None:
        base = with_task(base, parse_task(args.init or "", args.goal or "", base))
    return base, problem_path, time.perf_counter() - t0


def _write_pddl(session, directory: Path) -> list[str]:
    from oceanplan.task.pddl_io import write_pddl

    prepared = session._prepared
    directory.mkdir(parents=True, exist_ok=True)
    stem = "htn_encoded" if session.htn else "flat"
    written = []
    for name, problem in ((stem, prepared.source), (f"{stem}_strips", prepared.problem)):
        if problem is prepared.source and name.endswith("_strips"):
            continue
        if problem.kind.has_hierarchical():
            continue
        dom, prob = directory / f"{name}_domain.pddl", directory / f"{name}_problem.pddl"
        write_pddl(problem, dom, prob)
        written += [str(dom), str(prob)]
    return written


def run(args: argparse.Namespace) -> dict:
    """Solve as the arguments say; returns the JSON-ready result."""
    from oceanplan.task import engines, pddl_io
    from oceanplan.task.session import PlanningSession

    config = load_config(args.config)
    planner = args.planner or config.planner.engine
    engines.spec(planner, where="--planner" if args.planner else f"{args.config or 'config'} [planner]")
    domain = args.domain or (Path(config.planner.domain) if config.planner.domain else pddl_io.default_domain())
    shipped = domain.resolve() == pddl_io.default_domain().resolve()
    htn = (config.planner.htn and shipped) if args.htn is None else args.htn
    base, problem_path, parse_s = _load(args, domain)
    with PlanningSession(base, planner, htn, parse_s=parse_s) as session:
        plan = session.solve()
        written = _write_pddl(session, args.write_pddl) if args.write_pddl else []
    return {
        "domain": str(domain),
        "problem": str(problem_path),
        "planner": plan.engine,
        "htn": htn,
        "valid": plan.valid,
        "plan": [str(s) for s in plan.steps],
        "steps": [{"action": s.action, "args": list(s.args)} for s in plan.steps],
        "methods": list(plan.methods),
        "timings_ms": {k: round(v * 1000, 3) for k, v in dataclasses.asdict(plan.timings).items()},
        "written": written,
    }


def _print(result: dict) -> None:
    mode = "HTN" if result["htn"] else "flat"
    print(f"domain   {result['domain']}\nproblem  {result['problem']}\nplanner  {result['planner']} ({mode})")
    print(f"plan     {len(result['plan'])} step(s), {'valid' if result['valid'] else 'INVALID'}")
    for i, step in enumerate(result["plan"], 1):
        print(f"  {i}. {step}")
    if result["methods"]:
        print("methods  " + ", ".join(result["methods"]))
    t = result["timings_ms"]
    print(
        f"timings  parse {t['parse_s']:.1f} ms · compile {t['compile_s']:.1f} ms · "
        f"search {t['search_s']:.1f} ms · validate {t['validate_s']:.1f} ms"
    )
    for path in result["written"]:
        print(f"wrote    {path}")


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        result = run(args)
    except OceanPlanError as exc:
        kind = "no plan" if isinstance(exc, NoPlanError) else "error"
        print(f"{kind}: {exc}", file=sys.stderr)
        if args.json:
            extra = {"proven_unsolvable": exc.proven} if isinstance(exc, NoPlanError) else {}
            print(json.dumps({"error": str(exc), "exit_code": exc.exit_code, **extra}))
        return exc.exit_code
    print(json.dumps(result, indent=2)) if args.json else _print(result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
