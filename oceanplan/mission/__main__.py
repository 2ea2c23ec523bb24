"""`python -m oceanplan.mission "Search the aborted warship" --scenario mission1`: one whole mission.

Writes to the output folder: events.jsonl (flushed per event), report.json, trajectory.png (the
trajectory over the top-down map), camera.gif (the forward camera), photos/ and the report and
rescue records of the actions. Exit codes: 0 mission done, 1 mission ended without success,
2 bad input (an unknown scenario, a bad config value, a command naming nothing groundable).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from oceanplan.config import Config, load_config
from oceanplan.errors import OceanPlanError
from oceanplan.llm import encoder
from oceanplan.llm.planner import find_backend
from oceanplan.mission.console import Console
from sim.scenario import ScenarioError
from sim.seeds import seed_arg


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m oceanplan.mission", description=__doc__.splitlines()[0])
    parser.add_argument("command", help='the pilot\'s command, e.g. "Search the aborted warship"')
    parser.add_argument("--scenario", default="mission1", help="a shipped scenario name or a TOML/JSON file")
    parser.add_argument("--config", type=Path, help="TOML configuration file")
    parser.add_argument("--seed", type=seed_arg, help="world seed, 0 to 2**32-1 (default: the scenario's)")
    parser.add_argument("--out", type=Path, help="output folder (default: runs/<scenario>-<seed>)")
    parser.add_argument("--quiet", action="store_true", help="no live console view")
    parser.add_argument("--json", action="store_true", help="print report.json on stdout")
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


def run_mission(
    command: str,
    scenario: str,
    config_path: Path | None = None,
    seed: int | None = None,
    out: Path | None = None,
    console: Console | None = None,
    config: Config | None = None,
) -> dict:
    """Run one mission and write its outputs; returns the report."""
    started = time.perf_counter()
    source = str(config_path) if config is None and config_path else "config"
    config = config or load_config(config_path)
    if find_backend(config.llm.backend, where=f"{source} [llm]").embeds:
        encoder.start(config.llm.threads)  # the model loads on another core while the rest is checked and set up
    check_names(config, source)
    from oceanplan.mission.loop import Mission  # the heavy imports (torch, pybullet, unified-planning)
    from oceanplan.mission.report import build_report, write_media

    out = out or Path("runs") / f"{Path(scenario).stem}-{'default' if seed is None else seed}"
    mission = Mission(command, scenario, config, seed, out, on_event=console.event if console else None)
    startup_s = time.perf_counter() - started
    try:
        outcome = mission.run()
        first = (mission.first_heuristic_at - started) if mission.first_heuristic_at else None
        report = build_report(
            mission, outcome, wall_time_s=time.perf_counter() - started, startup_s=startup_s, first_heuristic_s=first
        )
        write_media(mission, report)
    finally:
        mission.close()
    return report


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    console = None if args.quiet or args.json else Console()
    try:
        report = run_mission(args.command, args.scenario, args.config, args.seed, args.out, console)
    except OceanPlanError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return exc.exit_code
    except ScenarioError as exc:
        print(f"error: scenario {exc}", file=sys.stderr)
        return 2
    finally:
        if console:
            console.close()
    if args.json:
        print(json.dumps(report, indent=2, sort_keys=True))
    else:
        verdict = (
            "DONE"
            if report["success"]
            else "REPORTED, BUT NOT VERIFIED AGAINST GROUND TRUTH"
            if report["reported"]
            else f"ENDED ({report['end']})"
        )
        print(
            f"{verdict}: sim {report['sim_time_s']:.0f} s, wall {report['wall_time_s']:.1f} s, "
            f"{report['distance_m']:.0f} m, {report['collisions']} collisions, replans {report['replans']}; "
            f"outputs in {report['out_dir']}"
        )
    return 0 if report["success"] else 1


if __name__ == "__main__":
    sys.exit(main())
