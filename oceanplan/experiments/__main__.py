"""`python -m oceanplan.experiments EXPERIMENT`: run the paper's experiments and the search benchmark.

    python -m oceanplan.experiments mission1 --seeds 100-119
    python -m oceanplan.experiments mission2 --seeds 100-119
    python -m oceanplan.experiments mission3 --seeds 100-119
    python -m oceanplan.experiments ablation --mission 1 --runs 10 [--seeds A-B] [--json]
    python -m oceanplan.experiments search --family wreck[,glider-reef,against-knowledge] --seeds A-B
        [--planner full|no-llm|uniform|lawnmower|expanding-square|oracle ...] [--json]

Runs are independent processes (`--jobs` at once, default the CPU count), or Ray tasks with `--runner ray`:
on the cluster at `--address HOST:PORT` or $RAY_ADDRESS, else on a new local instance.
Each run writes its own folder under `--out` (default runs/experiments/<name>, search-<family> for
the search benchmark); the summary table is printed and saved as summary.json (and ablation.png for
the ablation). `search` runs each planner (all six unless `--planner`, repeatable or a comma list)
on the procedural worlds `procedural:<family>` and scores them by PAR-1 (a failed run counts its whole
budget), against the oracle and the lawnmower. Every experiment exits 1 when any run errored (the summary is
still written), 2 on bad input (a seed outside 0 to 2**32-1, an empty selection, an `--out` that cannot be
written), 3 on an internal error; each error ends with one line on stderr (`--debug`: its traceback as well).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Sequence
from pathlib import Path

from oceanplan.config import load_config
from oceanplan.errors import InputError, add_debug, cli_main
from oceanplan.experiments import search
from oceanplan.experiments.runner import RUNNERS, RunSpec, run_all
from oceanplan.experiments.summary import ablation_chart, mission3_checks, summarize
from oceanplan.files import replacing
from sim.seeds import SEED_MAX, seed_arg

COMMANDS = {1: ("Search the aborted warship", "mission1"), 2: ("Search the glider near coral reef", "mission2")}
SITUATIONS = {"speed_drop": "mission3_speed_drop", "gust": "mission3_gust", "obstacle": "mission3_obstacle"}
VARIANTS = {
    "full": (),
    "no-llm": (("llm", "backend", "no-llm"), ("search", "strategy", "random")),
    "no-task-planner": (("llm", "backend", "no-task-planner"),),
}
MISSION3_BUDGET = (("mission", "max_sim_time_s", 120.0),)


def seed_range(text: str) -> list[int]:
    """`--seeds`: A-B (both included) or a comma list, each a seed from 0 to SEED_MAX (`seed_arg`); none
    is refused."""
    try:
        if "-" in text:
            first, last = (seed_arg(x) for x in text.split("-", 1))
            seeds = list(range(first, last + 1))
        else:
            seeds = [seed_arg(x) for x in text.split(",")]
    except argparse.ArgumentTypeError:
        raise InputError(
            f"seeds {text!r}: expected A-B or a comma list of integers from 0 to {SEED_MAX}", where="--seeds"
        ) from None
    if not seeds:
        raise InputError("the seed selection is empty (A-B needs A <= B)", where="--seeds")
    return seeds


def default_out(experiment: str, mission: int = 1, families: Sequence[str] = search.DEFAULT_FAMILIES) -> Path:
    """The folder an experiment writes without `--out` (the help shows these)."""
    if experiment == "search":
        return search.default_out(families)
    return search.OUT / (f"ablation-mission{mission}" if experiment == "ablation" else experiment)


OUT_HELP = {
    "ablation": f"{search.OUT}/ablation-mission<N> for --mission N, e.g. {default_out('ablation')}",
    "search": f"{search.OUT}/search-<the families joined by +>, e.g. {default_out('search')}",
}


def _common(experiment: str) -> argparse.ArgumentParser:
    """The options every experiment takes (after its name)."""
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--seeds", default="100-119", help="world seeds, A-B or a,b,c (ranges: CONTRIBUTING.md)")
    common.add_argument("--config", help="TOML configuration applied to every run")
    common.add_argument(
        "--jobs", type=int, default=os.cpu_count() or 1, help="runs at once (default: the CPU count, %(default)s)"
    )
    common.add_argument(
        "--runner",
        choices=RUNNERS,
        default="process",
        help="process: one process per run here; ray: Ray tasks on a cluster (default: %(default)s)",
    )
    common.add_argument(
        "--address",
        help="--runner ray: the cluster to join, HOST:PORT (default: $RAY_ADDRESS, else a new local instance)",
    )
    out = OUT_HELP.get(experiment, str(default_out(experiment)))
    common.add_argument("--out", type=Path, help=f"output folder, one sub-folder per run (default: {out})")
    common.add_argument("--json", action="store_true", help="print the summary as JSON, not the table")
    add_debug(common)
    return common


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m oceanplan.experiments", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="experiment", required=True, metavar="experiment")
    for name in ("mission1", "mission2", "mission3", "ablation"):
        p = sub.add_parser(name, parents=[_common(name)], help=f"the paper's {name}")
        p.add_argument("--mission", type=int, choices=[1, 2], default=1, help="ablation: which mission")
        p.add_argument("--runs", type=int, default=10, help="ablation: runs per variant (seeds from --seeds)")
    p = sub.add_parser("search", parents=[_common("search")], help="search strategies on procedural worlds, by PAR-1")
    p.add_argument(
        "--family",
        action="append",
        help=f"procedural world family, repeatable or a comma list ({', '.join(search.FAMILIES)}; "
        f"default {','.join(search.DEFAULT_FAMILIES)})",
    )
    p.add_argument(
        "--planner", action="append", help=f"repeatable or a comma list ({', '.join(search.PLANNERS)}; default all)"
    )
    return parser


def specs_for(args) -> list[RunSpec]:
    seeds = seed_range(args.seeds)
    out = args.out
    if args.experiment in ("mission1", "mission2"):
        command, scenario = COMMANDS[int(args.experiment[-1])]
        return [RunSpec("full", command, scenario, s, str(out / f"full-{s}"), args.config) for s in seeds]
    if args.experiment == "mission3":
        return [
            RunSpec(
                name, "Search the aborted warship", scenario, s, str(out / f"{name}-{s}"), args.config, MISSION3_BUDGET
            )
            for name, scenario in SITUATIONS.items()
            for s in seeds
        ]
    if args.runs > len(seeds):
        raise InputError(f"--runs {args.runs} needs as many seeds, got {len(seeds)}", where="--seeds")
    command, scenario = COMMANDS[args.mission]
    # an openai config's no-task-planner runs keep its chat model to order the actions (LLMConfig.with_backend)
    proposer = load_config(args.config).llm.with_backend("no-task-planner").proposer
    variants = {**VARIANTS, "no-task-planner": (*VARIANTS["no-task-planner"], ("llm", "proposer", proposer))}
    # each run's random choices (the no-LLM directions, the sampled sequences) follow its world seed
    return [
        RunSpec(name, command, scenario, s, str(out / f"{name}-{s}"), args.config, (*overrides, ("llm", "seed", s)))
        for name, overrides in variants.items()
        for s in seeds[: args.runs]
    ]


def _progress(report: dict) -> None:
    verdict = "ok" if report.get("success") else report.get("end")
    print(
        f"  {report['label']:<16} seed {report['seed']:<5} {verdict:<20} sim {report.get('sim_time_s')} s",
        file=sys.stderr,
    )


def errored_exit(reports: list[dict], out: Path) -> int:
    """The exit status of a batch: 1, saying how many, when any run errored (a crash or a bad setup, not a
    mission that failed), so that no error reads as a result; else 0."""
    errors = [r for r in reports if r.get("end") == "error"]
    if not errors:
        return 0
    many = f"all {len(reports)}" if len(errors) == len(reports) else f"{len(errors)} of {len(reports)}"
    first = (str(errors[0].get("end_detail") or "").splitlines() or [""])[0][:200]
    print(f"error: {many} runs errored, first: {first} (all in {out / 'summary.json'})", file=sys.stderr)
    return 1


def out_folder(out: Path) -> Path:
    """`out`, made with its parents before any run starts: an `--out` that cannot be a folder (a file, under a
    file, read-only) is bad input, found before the runs rather than after them."""
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot make the output folder: {exc.strerror or exc}", where=str(out)) from None
    return out


def write_summary(out: Path, summary: dict, reports: list[dict]) -> None:
    with replacing(out / "summary.json") as tmp:  # a rerun never leaves half a summary
        tmp.write_text(json.dumps({"summary": summary, "runs": reports}, indent=2) + "\n")


def check_runner(args) -> None:
    if args.address and args.runner != "ray":
        raise InputError("the Ray cluster's address needs --runner ray", where="--address")


def search_main(args) -> int:
    """The search benchmark."""
    selection = search.selection(args.family, args.planner, seed_range(args.seeds))
    out = out_folder(args.out or default_out("search", families=selection.families))
    specs = search.specs_for(selection, out, args.config)
    reports = run_all(specs, args.jobs, args.runner, _progress, address=args.address)
    summary = search.summarize_search(reports)
    write_summary(out, summary, reports)
    print(json.dumps(summary, indent=2) if args.json else summary["table"])
    return errored_exit(reports, out)


@cli_main
def main(argv: list[str]) -> int:
    args = _parser().parse_args(argv)
    check_runner(args)
    if args.experiment == "search":
        return search_main(args)
    args.out = args.out or default_out(args.experiment, args.mission)
    specs = specs_for(args)
    out_folder(args.out)
    reports = run_all(specs, args.jobs, args.runner, _progress, address=args.address)
    summary = summarize(reports)
    if args.experiment == "mission3":
        summary["checks"] = mission3_checks(reports)
        summary["table"] += "\n\nrecovered (paper's Mission 3 behaviour):\n" + "\n".join(
            f"  {name:<12} {row['recovered']}/{row['runs']}" for name, row in summary["checks"].items()
        )
    if args.experiment == "ablation":
        summary["chart"] = str(ablation_chart(summary, args.mission, args.out / "ablation.png"))
    write_summary(args.out, summary, reports)
    print(json.dumps(summary, indent=2) if args.json else summary["table"])
    return errored_exit(reports, args.out)


if __name__ == "__main__":
    sys.exit(main())
