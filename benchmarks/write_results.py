"""Regenerate the measured tables of docs/results.md from the benchmarks' JSON outputs.

    python benchmarks/write_results.py                          # tables from the docs/results/*.json present
    python benchmarks/write_results.py --measure bench_mission  # run it, write its JSON, then the tables
    python benchmarks/write_results.py --measure mission1 --measure mission2 --seeds 10000-10019
    python benchmarks/write_results.py --import search-multibeam=runs/experiments/X --seeds 10004-10007

Each generated table sits in docs/results.md between `<!-- results:BLOCK -->` and `<!-- /results -->`
and is made from the JSON files BLOCKS names: the main job's reports (`oceanplan.mission`'s report.json,
as `bench_mission.py` reads them) and the experiments' summary.json (`python -m oceanplan.experiments`).
A JSON file is stamped with the commit (`git rev-parse --short HEAD`, `-dirty` when tracked files differ
from it) and the machine (platform and CPU count) it was measured on, and the table says both. A block
whose JSON files are not all present keeps the text written there by hand. Figures measured by a
benchmark that prints no JSON are hand-written in docs/results.md with their command and commit.

`--measure` takes minutes: bench_mission about 1.5 min (3 missions), each experiment 20 or 30 missions
run `--jobs` at a time. Its default seeds are validation seeds (10000-10019, see CONTRIBUTING.md).
"""

from __future__ import annotations

import argparse
import functools
import importlib.util
import json
import os
import platform
import re
import statistics
import subprocess
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path

from oceanplan.experiments.__main__ import COMMANDS

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "results.md"
RESULTS = ROOT / "docs" / "results"
VALIDATION_SEEDS = "10000-10019"
"""Default seeds of `--measure` for the experiments: validation seeds (10000-19999), not tuned on."""

BLOCK = re.compile(r"(?P<open><!-- results:(?P<name>[\w-]+) -->\n)(?P<body>.*?)(?P<close><!-- /results -->)", re.S)

SITUATIONS = {
    "speed_drop": (
        "1: thrust drops to 15 % at 20 s",
        "flag 2 (speed drop, no impact) → state rewritten with `replanned` → re-solved → "
        "`[rescue(ecomapper)]` → surfaced, rescue record written",
    ),
    "gust": ("2: 3 m/s leftward gust at 15 s", 'flag 3 (radical leftward acceleration) → "turn right" correction'),
    "obstacle": (
        "3: a glider glides across the path 8 m ahead",
        "flag 3 (laser return < 6 m) → turn away, climb and slow",
    ),
}
VARIANTS = {
    "full": "full",
    "no-llm": "no LLM planner (random direction)",
    "no-task-planner": "no task planner (embedded sampler: one action per word)",
}
PAPER = {1: {"ratio": "no LLM ≈ 3×", "invalid": "6/10"}, 2: {"ratio": "no LLM ≈ 2×", "invalid": "7/10"}}
"""The paper's figures beside the ablation (as in oceanplan/experiments/summary.py)."""


# --- stamps ------------------------------------------------------------------------------------------


def commit(where: Path = ROOT) -> str:
    """The short commit of the checkout holding `where`, `-dirty` when a tracked file differs from it."""

    def git(*args: str) -> str:
        return subprocess.run(["git", *args], cwd=where, capture_output=True, text=True, check=True).stdout.strip()

    try:
        head = git("rev-parse", "--short", "HEAD")
        return head + ("-dirty" if git("status", "--porcelain", "--untracked-files=no") else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def machine() -> str:
    return f"{platform.system()} {platform.machine()}, {os.cpu_count()} CPUs, Python {platform.python_version()}"


def stamp(data: dict) -> str:
    return f"commit {data.get('commit', 'unknown')} ({data.get('machine', 'machine not recorded')})"


# --- measuring ---------------------------------------------------------------------------------------

RUN_KEYS = (
    "label",
    "seed",
    "success",
    "end",
    "sim_time_s",
    "budget_s",
    "wall_time_s",
    "collisions",
    "invalid_plans",
    "startup_s",
    "startup_stages_s",
    "first_heuristic_s",
)


def _trim(report: dict) -> dict:
    """What the tables need from one mission report (its phases as a count)."""
    run = {k: report[k] for k in RUN_KEYS if k in report}
    run["phases"] = len(report.get("phases") or [])
    return run


@functools.cache
def _bench_mission():
    """benchmarks/bench_mission.py as a module (a script, not a package): its run_once and STAGES."""
    spec = importlib.util.spec_from_file_location("bench_mission", ROOT / "benchmarks" / "bench_mission.py")
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    return bench


def measure_bench_mission(args: argparse.Namespace) -> dict:
    bench = _bench_mission()
    command, scenario = COMMANDS[1]
    with tempfile.TemporaryDirectory() as tmp:
        runs = [_trim(bench.run_once(command, scenario, None, Path(tmp) / str(i))) for i in range(args.runs)]
    return {"command": f"python benchmarks/bench_mission.py --runs {args.runs}", "runs": runs}


def _experiment(argv: list[str], args: argparse.Namespace) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "oceanplan.experiments", *argv, "--jobs", str(args.jobs), "--out", tmp]
        subprocess.run(cmd, cwd=ROOT, check=True)
        saved = json.loads((Path(tmp) / "summary.json").read_text())
    return _from_summary(saved, argv)


def _from_summary(saved: dict, argv: list[str]) -> dict:
    """What a table needs from an experiment's summary.json, with the command that made it."""
    summary = {k: v for k, v in saved["summary"].items() if k in ("variants", "checks", "families")}
    return {
        "command": "python -m oceanplan.experiments " + " ".join(argv),
        "summary": summary,
        "runs": [_trim(r) for r in saved["runs"]],
    }


def measure_mission(number: int) -> Callable[[argparse.Namespace], dict]:
    def measure(args: argparse.Namespace) -> dict:
        return {"mission": number, **_experiment([f"mission{number}", "--seeds", args.seeds], args)}

    return measure


def measure_mission3(args: argparse.Namespace) -> dict:
    return _experiment(["mission3", "--seeds", args.seeds], args)


def measure_ablation(number: int) -> Callable[[argparse.Namespace], dict]:
    def measure(args: argparse.Namespace) -> dict:
        return {
            "mission": number,
            **_experiment(["ablation", "--mission", str(number), "--runs", "10", "--seeds", args.seeds], args),
        }

    return measure


SEARCH_ARGV: dict[str, list[str]] = {
    "search-multibeam": ["--family", "wreck,glider-reef", "--config", "benchmarks/multibeam.toml"],
    "search-cameras": ["--family", "wreck", "--planner", "full"],
}
"""The search benchmark's blocks: every planner with the multibeam; the full planner without it on the
wreck family, the one the multibeam's contacts serve."""


def search_argv(name: str, seeds: str) -> list[str]:
    return ["search", "--seeds", seeds, *SEARCH_ARGV[name]]


def measure_search(name: str) -> Callable[[argparse.Namespace], dict]:
    def measure(args: argparse.Namespace) -> dict:
        return _experiment(search_argv(name, args.seeds), args)

    return measure


MEASURES: dict[str, Callable[[argparse.Namespace], dict]] = {
    "bench_mission": measure_bench_mission,
    "mission1": measure_mission(1),
    "mission2": measure_mission(2),
    "mission3": measure_mission3,
    "ablation-mission1": measure_ablation(1),
    "ablation-mission2": measure_ablation(2),
    "search-multibeam": measure_search("search-multibeam"),
    "search-cameras": measure_search("search-cameras"),
}


# --- tables ------------------------------------------------------------------------------------------


def _s(value: float | None, digits: int = 0) -> str:
    return "—" if value is None else f"{value:.{digits}f} s"


def _median(runs: list[dict], key: str) -> float | None:
    values = [r[key] for r in runs if r.get(key) is not None]
    return statistics.median(values) if values else None


def table_bench_mission(data: dict) -> str:
    runs = data["runs"]
    seen = {k for r in runs for k in r.get("startup_stages_s", {})}
    stages = _bench_mission().STAGES
    order = [k for k in stages if k in seen] + sorted(seen - set(stages))
    stages = ", ".join(f"{k} {statistics.median(r['startup_stages_s'].get(k, 0.0) for r in runs):.2f}" for k in order)
    walls = [r["wall_time_s"] for r in runs]
    sims = sorted({round(r["sim_time_s"]) for r in runs})
    phases = sorted({r["phases"] for r in runs})
    return "\n".join(
        [
            f"| figure | median of {len(runs)} fresh process{'es' if len(runs) != 1 else ''} | target |",
            "|---|---|---|",
            f"| startup, until the first sense sweep | {_s(_median(runs, 'startup_s'), 2)} ({stages}) | ≤ 5 s |",
            f"| first plan heuristic | {_s(_median(runs, 'first_heuristic_s'), 2)} | |",
            f"| mission wall time | {_s(statistics.median(walls), 1)} (max {max(walls):.1f} s) | ≤ 60 s |",
            f"| each run | {'/'.join(map(str, phases))} phases, {'/'.join(map(str, sims))} s simulated, "
            f"{sum(r.get('collisions') or 0 for r in runs)} collisions, "
            f"{sum(bool(r.get('success')) for r in runs)}/{len(runs)} successful | |",
        ]
    )


def table_missions(*datas: dict) -> str:
    lines = [
        "| mission | success (verified against ground truth) | collisions | sim time: mean / median | "
        "phases: median (range) | wall time per run: mean / max | runs whose heuristic cites the XML |",
        "|---|---|---|---|---|---|---|",
    ]
    for data in datas:
        row = data["summary"]["variants"]["full"]
        phases = [r["phases"] for r in data["runs"]]
        walls = [r["wall_time_s"] for r in data["runs"] if r.get("wall_time_s") is not None]
        title = f'{data["mission"]}: "{COMMANDS[data["mission"]][0]}"'
        lines.append(
            f"| {title} | {row['successes']}/{row['runs']} | {row['collisions']} | "
            f"{_s(row['mean_time_s'])} / {_s(row['median_time_s'])} | "
            f"{statistics.median(phases):g} ({min(phases)}-{max(phases)}) | "
            f"{_s(row['mean_wall_s'], 1)} / {_s(max(walls) if walls else None, 1)} | "
            f"{row['runs_citing_knowledge']}/{row['runs']} |"
        )
    return "\n".join(lines)


def table_mission3(data: dict) -> str:
    lines = ["| situation | recovered | collisions | how |", "|---|---|---|---|"]
    for name, check in data["summary"]["checks"].items():
        what, how = SITUATIONS.get(name, (name, ""))
        collisions = sum(r.get("collisions") or 0 for r in data["runs"] if r.get("label") == name)
        lines.append(f"| {what} | {check['recovered']}/{check['runs']} | {collisions} | {how} |")
    return "\n".join(lines)


def table_ablation(*datas: dict) -> str:
    lines = ["| | " + " | ".join(VARIANTS.values()) + " | paper |", "|---|" + "---|" * (len(VARIANTS) + 1)]

    def times(name: str, r: dict) -> str:
        def part(time: float | None, ratio: float | None) -> str:
            return _s(time) + (f" ({ratio:.2f}× full)" if name != "full" and ratio else "")

        return (
            f"{part(r['mean_time_s'], r.get('time_ratio_vs_full'))} / "
            f"{part(r['mean_time_all_s'], r.get('time_ratio_all_vs_full'))}"
        )

    for data in datas:
        m, rows = data["mission"], data["summary"]["variants"]

        def each(fmt: Callable[[str, dict], str], rows: dict = rows) -> str:
            return " | ".join("—" if rows.get(v) is None else fmt(v, rows[v]) for v in VARIANTS)

        lines += [
            f"| Mission {m} success | " + each(lambda _, r: f"{r['successes']}/{r['runs']}") + " | |",
            f"| Mission {m} mean time: successful runs / all runs | " + each(times) + f" | {PAPER[m]['ratio']} |",
            f"| Mission {m} runs with an invalid plan | "
            + each(lambda _, r: f"{r['runs_with_invalid_plan']}/{r['runs']}")
            + f" | {PAPER[m]['invalid']} |",
            f"| Mission {m} collisions | " + each(lambda _, r: str(r["collisions"])) + " | |",
        ]
    return "\n".join(lines)


PLANNER_NAMES = {
    "full": "full",
    "no-llm": "no-llm (random direction)",
    "uniform": "uniform prior",
    "lawnmower": "lawnmower",
    "expanding-square": "expanding square",
    "oracle": "oracle",
}


def table_search(data: dict) -> str:
    """One row per family and planner, as `python -m oceanplan.experiments search` prints them."""

    def ratio(value: float | None) -> str:
        return "—" if value is None else f"{value:.2f}"

    lines = [
        "| family | planner | success | mean s (successes) | PAR-1 s | PAR-1 ÷ oracle | PAR-1 ÷ lawnmower "
        "| re-covered | collisions | wall s per run |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for family, planners in data["summary"]["families"].items():
        for planner, row in planners.items():
            mean = "—" if row["mean_time_s"] is None else f"{row['mean_time_s']:.0f}"
            lines.append(
                f"| {family} | {PLANNER_NAMES.get(planner, planner)} | {row['successes']}/{row['runs']} | {mean} "
                f"| {row['par1_s']:.0f} | {ratio(row['par1_vs_oracle'])} | {ratio(row['par1_vs_lawnmower'])} "
                f"| {row['recovered_fraction']:.2f} | {row['collisions']} | {row['mean_wall_s']:.0f} |"
            )
    return "\n".join(lines)


BLOCKS: dict[str, tuple[tuple[str, ...], Callable[..., str]]] = {
    "bench_mission": (("bench_mission",), table_bench_mission),
    "missions": (("mission1", "mission2"), table_missions),
    "mission3": (("mission3",), table_mission3),
    "ablation": (("ablation-mission1", "ablation-mission2"), table_ablation),
    "search-multibeam": (("search-multibeam",), table_search),
    "search-cameras": (("search-cameras",), table_search),
}
"""Block name in docs/results.md → the JSON files (docs/results/NAME.json) it is made from, and how."""


def render(block: str, datas: list[dict]) -> str:
    names, table = BLOCKS[block]
    commands = "; ".join(f"`{d['command']}`" for d in datas)
    stamps = sorted({stamp(d) for d in datas})
    remeasure = " ".join(f"--measure {n}" for n in names)
    return (
        f"{commands} (`python benchmarks/write_results.py {remeasure}` measures "
        f"{'them' if len(names) > 1 else 'it'} again).\n\n"
        f"Measured on {' and '.join(stamps)}.\n\n{table(*datas)}\n"
    )


def regenerate(doc: str, results: Path) -> tuple[str, list[str], list[str]]:
    """The document with every block whose JSON files are present made anew; which were, which were not."""
    done: list[str] = []
    kept: list[str] = []

    def replace(match: re.Match) -> str:
        block = match["name"]
        if block not in BLOCKS:
            raise SystemExit(f"docs/results.md: unknown block results:{block} (known: {', '.join(BLOCKS)})")
        paths = [results / f"{name}.json" for name in BLOCKS[block][0]]
        if not all(p.is_file() for p in paths):
            kept.append(block)
            return match[0]
        done.append(block)
        body = render(block, [json.loads(p.read_text()) for p in paths])
        return match["open"] + body + match["close"]

    return BLOCK.sub(replace, doc), done, kept


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--measure",
        action="append",
        choices=list(MEASURES),
        default=[],
        help="run this measurement and write docs/results/NAME.json first (repeatable)",
    )
    parser.add_argument(
        "--import",
        dest="imports",
        action="append",
        default=[],
        metavar="NAME=DIR",
        help="a search block from runs already made: DIR holds the summary.json of "
        "`python -m oceanplan.experiments` run as NAME runs it with --seeds, stamped with DIR's commit",
    )
    parser.add_argument("--seeds", default=VALIDATION_SEEDS, help="world seeds, A-B (the ablation uses 10)")
    parser.add_argument("--runs", type=int, default=3, help="bench_mission: fresh processes")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="experiments: missions at a time")
    parser.add_argument("--doc", type=Path, default=DOC)
    parser.add_argument("--results", type=Path, default=RESULTS, help="folder of the JSON files")
    args = parser.parse_args(argv)
    for name in args.measure:
        print(f"measuring {name} ...", file=sys.stderr)
        data = {
            "name": name,
            "commit": commit(),
            "machine": machine(),
            "load_average": round(os.getloadavg()[0], 2),
            **MEASURES[name](args),
        }
        args.results.mkdir(parents=True, exist_ok=True)
        (args.results / f"{name}.json").write_text(json.dumps(data, indent=2, ensure_ascii=False) + "\n")
    for item in args.imports:
        name, _, folder = item.partition("=")
        if name not in SEARCH_ARGV or not (Path(folder) / "summary.json").is_file():
            parser.error(
                f"--import {item}: expected NAME=DIR with NAME one of {', '.join(SEARCH_ARGV)} and "
                "DIR/summary.json present"
            )
        saved = json.loads((Path(folder) / "summary.json").read_text())
        data = {
            "name": name,
            "commit": commit(Path(folder)),
            "machine": machine(),
            **_from_summary(saved, search_argv(name, args.seeds)),
        }
        args.results.mkdir(parents=True, exist_ok=True)
        (args.results / f"{name}.json").write_text(json.dumps(data, indent=2, ensure_ascii=False) + "\n")
    text, done, kept = regenerate(args.doc.read_text(), args.results)
    args.doc.write_text(text)
    print(
        f"{args.doc}: regenerated {', '.join(done) or 'nothing'}"
        + (f"; kept as written (no JSON yet): {', '.join(kept)}" if kept else "")
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
