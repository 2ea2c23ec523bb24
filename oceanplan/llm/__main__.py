"""Ground a pilot command into a plan heuristic and s_init/s_goal, without a simulator.

A compound command ("survey the warship, then find the glider near the reef") is shown part by part: its
order (`ordered`: the pilot's, else the mission's to choose) and each part's heuristic for the same scene.

    python -m oceanplan.llm ground "COMMAND" [--seen "warship center-far"] [--landscape "bright plain left"]
                                   [--explored AREA] [--backend NAME] [--config FILE] [--log FILE] [--json]

Exit codes: 0 done, 2 bad input or a command naming nothing the planner can ground, 3 an internal error;
each error ends with one line on stderr (`--debug`: its traceback as well).
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import json
import sys
from pathlib import Path

from oceanplan.errors import InputError, add_debug, cli_main
from oceanplan.types import AREAS


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m oceanplan.llm", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    ground = sub.add_parser("ground", help="ground a command into a plan heuristic and s_init/s_goal")
    ground.add_argument("text", metavar="COMMAND", help='a pilot command, e.g. "Search the aborted warship"')
    ground.add_argument(
        "--seen",
        action="append",
        default=[],
        metavar="'LABEL POSITION'",
        help="an object in view, e.g. 'warship center-far' (positions: left-far right-far "
        "center-far top-far bottom-far close); repeatable",
    )
    ground.add_argument(
        "--landscape",
        action="append",
        default=[],
        metavar="'KIND AREA'",
        help="a landscape in view, e.g. 'bright plain left' (areas: left right front back); repeatable",
    )
    ground.add_argument(
        "--explored", action="append", default=[], metavar="AREA", help="an area explored in earlier phases; repeatable"
    )
    ground.add_argument("--backend", help="LLM backend (overrides the config): embedded, openai, no-task-planner")
    ground.add_argument("--config", type=Path, help="TOML configuration file")
    ground.add_argument("--log", type=Path, metavar="FILE", help="append the model's prompts and responses here")
    ground.add_argument("--json", action="store_true", help="machine-readable output")
    add_debug(ground)
    return parser


def run(args: argparse.Namespace, closing: contextlib.ExitStack) -> dict:
    """Ground the command as the arguments say; returns the JSON-ready result."""
    from oceanplan.config import load_config
    from oceanplan.llm.goals import ground_goals, split_goals
    from oceanplan.llm.grounding import make_grounder
    from oceanplan.llm.knowledge import load_knowledge
    from oceanplan.llm.observations import parse_landscape, parse_seen
    from oceanplan.llm.planner import default_problem, find_backend, make_planner
    from oceanplan.llm.semantic_map import SemanticMap
    from oceanplan.types import SceneDescription

    if not args.text.strip():
        raise InputError("the command is empty; expected e.g. 'Search the aborted warship'", where="COMMAND")
    config = load_config(args.config)
    find_backend(
        args.backend or config.llm.backend,  # before any work, naming where the name came from
        where="--backend" if args.backend else f"{args.config or 'config'} [llm]",
    )
    scene = SceneDescription(tuple(parse_seen(s) for s in args.seen), tuple(parse_landscape(s) for s in args.landscape))
    log = None
    if args.log:
        try:
            stream = args.log.open("a", encoding="utf-8")
        except OSError as exc:
            raise InputError(f"cannot open the log file: {exc.strerror}", where=str(args.log)) from None
        closing.callback(stream.close)
        log = functools.partial(print, file=stream, flush=True)
    problem = default_problem(load_knowledge(config.llm.knowledge or None))
    known = {o.name for o in problem.all_objects if o.type.name == "target"}
    for obs in scene.objects:
        if obs.label not in known:
            raise InputError(
                f"unknown object {obs.label!r}; expected one of: {', '.join(sorted(known))}", where="--seen"
            )
    unknown = sorted(set(args.explored) - set(AREAS))
    if unknown:
        raise InputError(f"unknown area {unknown[0]!r}; expected one of: {', '.join(AREAS)}", where="--explored")
    backend = args.backend or config.llm.backend
    grounded = find_backend(backend).embeds
    goals = ground_goals(args.text, make_grounder(config.llm)) if grounded else split_goals(args.text)
    planner = make_planner(config.llm, problem, log=log, backend=args.backend)
    results = []
    for goal in goals.parts:
        places = _places_around(planner, goal.text, scene)
        semantic_map = SemanticMap().update(scene, places, explored=args.explored)
        results.append({"part": goal.text, **planner.plan(goal.text, scene, semantic_map).as_dict()})
    if not goals.compound:
        return {k: v for k, v in results[0].items() if k != "part"}
    return {"command": args.text, "ordered": goals.ordered, "parts": results}


def _places_around(planner, command: str, scene) -> tuple:
    """Without a map, the four areas around the vehicle are the places: each one leg away, described by the
    landscape given for it, and ranked by the planner's knowledge prior of that landscape."""
    from oceanplan.map.belief import LANDSCAPE_KINDS
    from oceanplan.map.places import Place
    from oceanplan.types import AREA_PHRASE

    kinds = {d.area: d.kind for d in scene.landscapes}
    weights = planner.prior_weights(command, tuple(dict.fromkeys([*LANDSCAPE_KINDS, *kinds.values()])))
    unseen = sum(weights.values()) / len(weights) if weights else 1.0

    def text(area: str) -> str:
        return f"the {kinds[area]} {AREA_PHRASE[area]}" if area in kinds else f"the unexplored area {AREA_PHRASE[area]}"

    places = [
        Place(area, 0.0, 0.0, "frontier", 0.0, 0.0, 36.0, 0.0, text(area), weights.get(kinds.get(area, ""), unseen))
        for area in AREAS
    ]
    return tuple(sorted(places, key=lambda p: -p.score))


@cli_main
def main(argv: list[str]) -> int:
    args = _parser().parse_args(argv)
    with contextlib.ExitStack() as closing:
        result = run(args, closing)
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    if "parts" in result:
        order = "in this order" if result["ordered"] else "in an order the mission chooses"
        print(f"{len(result['parts'])} goals, {order}:")
        for k, part in enumerate(result["parts"], start=1):
            print(f"\n{k}. {part['part']}")
            _show(part)
        return 0
    _show(result)
    return 0


def _show(result: dict) -> None:
    print(f"heuristic: {result['heuristic']}")
    print(f"target: {result['target']}")
    print(f"s_init = {result['s_init'] or '()'}")
    print(f"s_goal = {result['s_goal']}")
    print(f"backend: {result['backend']}")
    if result.get("explanation"):
        print(f"because: {result['explanation']}")
    if "proposal" in result:
        p = result["proposal"]
        verdict = "valid" if p["valid"] else p["reason"]
        print(f"proposed plan (no task planner, by the {p['proposer']}): {p['plan']} -> {verdict}")


if __name__ == "__main__":
    sys.exit(main())
