"""`python -m oceanplan.mission "Search the aborted warship" --scenario mission1`: run one whole mission.

Writes to the output folder: events.jsonl (flushed per event), report.json, report.html (the mission on
one self-contained page; `--open` opens it in a web browser), trajectory.png (the trajectory over the
top-down map), map.png (the belief map), camera.mp4 (the forward camera; `[mission] video` picks webm or
gif instead), photos/ and the report and rescue records of the actions. Exit codes: 0 mission done,
1 mission ended without success, 2 bad input (an unknown or invalid scenario, a bad config value, a
missing or corrupt policy, a command naming nothing groundable, an output folder in use, holding an
earlier run, or not writable), 3 an internal error; each error ends with one line on stderr (`--debug`:
its traceback as well).

Output folders: one run owns its folder (a lock; a second run on it is refused), and an earlier run's
files are never truncated. `--out DIR` holding an earlier run is refused unless `--overwrite`, which
deletes that run's files first; without `--out` the run writes to runs/<scenario>-<seed>, or to the
next free runs/<scenario>-<seed>-2, -3, ... (printed; `--overwrite` reuses runs/<scenario>-<seed>).
The config and scenario are checked before the folder is touched. Pictures and reports are written
whole or not at all; one that cannot be written (a full disk) is a warning, listed in the report's
`missing_media`, and the exit code stays the mission's.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import webbrowser
from pathlib import Path

from oceanplan.config import Config, check_config, load_config
from oceanplan.errors import InputError, add_debug, cli_main
from oceanplan.llm import encoder
from oceanplan.llm.goals import Command, ground_goals, split_goals
from oceanplan.llm.grounding import make_grounder
from oceanplan.llm.planner import find_backend
from oceanplan.mission.console import Console
from oceanplan.mission.folder import claim, run_files
from sim.scenario import ScenarioError, names_help, resolve
from sim.seeds import seed_arg

DEFAULT_SCENARIO = "mission1"
RUNS = Path("runs")
"""Where the runs without `--out` go, each in its own folder."""


def default_out(scenario: str, seed: int | None) -> Path:
    """The output folder of a run without `--out` (`folder.claim` takes the next free one beside it)."""
    return RUNS / f"{Path(scenario).stem}-{'default' if seed is None else seed}"


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m oceanplan.mission",
        description=__doc__.splitlines()[0],
        epilog="One run at a time owns an output folder (a second run on it exits 2), and an earlier run's "
        "files are never truncated: see --out and --overwrite. Exit codes: 0 mission done, 1 ended without "
        "success, 2 bad input, 3 an internal error.",
    )
    parser.add_argument("command", help='the pilot\'s command, e.g. "Search the aborted warship"')
    parser.add_argument(
        "--scenario", default=DEFAULT_SCENARIO, help=f"{names_help()} or a TOML/JSON file (default: %(default)s)"
    )
    parser.add_argument("--config", type=Path, help="TOML configuration file")
    parser.add_argument("--seed", type=seed_arg, help="world seed, 0 to 2**32-1 (default: the scenario's)")
    parser.add_argument(
        "--out",
        type=Path,
        help=f"output folder (default: {RUNS}/<scenario>-<seed>, e.g. {default_out(DEFAULT_SCENARIO, None)} "
        "without --seed (a scenario file: its stem), or, when that holds an earlier run or is in use, the next "
        "free one with -2, -3, ... appended); a given folder holding an earlier run is refused unless --overwrite",
    )
    parser.add_argument(
        "--overwrite",
        action="store_true",
        help="write to --out (or the default folder) even if it holds an earlier run: that run's files are "
        "deleted first, other files stay",
    )
    parser.add_argument("--quiet", action="store_true", help="no live console view")
    parser.add_argument("--json", action="store_true", help="print report.json on stdout")
    parser.add_argument("--open", action="store_true", help="open report.html in a web browser after the run")
    add_debug(parser)
    return parser


def check_names(config: Config, source: str = "config") -> None:
    """Refuse a name that no registry knows (the LLM and perception backends, the engine, the search strategy)
    before the mission builds a world or writes an output: the config's sections know no registry, so the
    wiring asks them. Errors name `source` (the config file) and the section."""
    from oceanplan.perception.backends import find_backend as find_perception
    from oceanplan.search import find_strategy
    from oceanplan.task.engines import spec

    find_backend(config.llm.backend, where=f"{source} [llm]")
    find_perception(config.vlm.backend, where=f"{source} [vlm]")
    spec(config.planner.engine, where=f"{source} [planner]")
    find_strategy(config.search.strategy, where=f"{source} [search]")
    policy = config.motion.policy
    if policy not in ("", "scripted"):  # its contents are checked when torch loads it, after the folder is claimed
        missing = [p for p in (Path(policy), Path(policy).with_suffix(".json")) if not p.is_file()]
        if missing:  # the loader's own words, before anything is opened
            raise InputError(f"navigate policy file not found: {missing[0]}", where="[motion] policy")


def command_goals(command: str, config: Config) -> Command:
    """The command's goals, grounded part by part where the backend has the embedding model, else split by
    their words (each part's target is then the planner's to name)."""
    if find_backend(config.llm.backend).embeds:
        return ground_goals(command, make_grounder(config.llm))
    return split_goals(command)


def run_mission(
    command: str,
    scenario: str,
    config_path: Path | None = None,
    seed: int | None = None,
    out: Path | None = None,
    console: Console | None = None,
    config: Config | None = None,
    overwrite: bool = False,
) -> dict:
    """Run one mission and write its outputs; returns the report. The config, the names it picks and the
    scenario are checked before the output folder is claimed (`folder.claim`), so bad input leaves an
    earlier run's files as they were."""
    started = time.perf_counter()
    source = str(config_path) if config is None and config_path else "config"
    config = load_config(config_path) if config is None else check_config(config, source)
    if find_backend(config.llm.backend, where=f"{source} [llm]").embeds:
        encoder.start(config.llm.threads)  # the model loads on another core while the rest is checked and set up
    check_names(config, source)
    try:  # what OceanWorld would build, checked as `python -m sim` checks it: a bad scenario stops here
        scen = resolve(scenario, seed)
    except ScenarioError as exc:
        raise InputError(f"scenario {exc}") from None
    goals = command_goals(command, config)  # a command naming no known target, or two alike, starts nothing
    default = default_out(scenario, seed)
    with claim(out, default, overwrite) as folder:  # a folder in use is refused before the heavy imports
        if folder.path != (out or default):
            print(f"output folder {folder.path} ({default} holds an earlier run or is in use)", file=sys.stderr)
        from oceanplan.mission.loop import Mission  # the heavy imports (torch, pybullet, unified-planning)
        from oceanplan.mission.report import build_report, write_media

        on_event = console.event if console else None
        mission = Mission(command, scen, config, seed, folder.path, on_event=on_event, goals=goals)
        startup_s = time.perf_counter() - started
        try:
            outcome = mission.run()
            first = (mission.first_heuristic_at - started) if mission.first_heuristic_at else None
            report = build_report(
                mission,
                outcome,
                wall_time_s=time.perf_counter() - started,
                startup_s=startup_s,
                first_heuristic_s=first,
            )
            if console:
                console.writing(folder.path)
            report = write_media(mission, report)
            if console:
                console.wrote(folder.path, run_files(folder.path), report["missing_media"])
        finally:
            mission.close()
    return report


def open_page(page: Path) -> None:
    """Open the report page in a web browser, or say in one line on stderr why not."""
    if not page.is_file():
        print(f"{page} was not written: nothing to open", file=sys.stderr)
    elif not webbrowser.open(page.resolve().as_uri()):
        print(f"no web browser found to open {page}", file=sys.stderr)


def _state(goal: dict) -> str:
    return "verified" if goal["verified"] and goal["reported"] else "reported" if goal["reported"] else "NOT reported"


@cli_main
def main(argv: list[str]) -> int:
    args = _parser().parse_args(argv)
    console = None if args.quiet or args.json else Console()
    try:
        report = run_mission(
            args.command, args.scenario, args.config, args.seed, args.out, console, overwrite=args.overwrite
        )
    finally:
        if console:
            console.close()
    if args.open:
        open_page(Path(report["out_dir"]) / "report.html")
    if args.json:
        print(json.dumps(report, indent=2, sort_keys=True, allow_nan=False))
    else:
        verdict = (
            "DONE"
            if report["success"]
            else "REPORTED, BUT NOT VERIFIED AGAINST GROUND TRUTH"
            if report["reported"]
            else f"ENDED ({report['end']})"
        )
        if len(report["goals"]) > 1:  # which goal failed, for a compound command
            verdict += "; goals " + ", ".join(f"{g['target'] or g['goal']!r} {_state(g)}" for g in report["goals"])
        print(
            f"{verdict}: sim {report['sim_time_s']:.0f} s, wall {report['wall_time_s']:.1f} s, "
            f"{report['distance_m']:.0f} m, {report['collisions']} collisions, replans {report['replans']}; "
            f"outputs in {report['out_dir']}"
        )
    return 0 if report["success"] else 1


if __name__ == "__main__":
    sys.exit(main())
