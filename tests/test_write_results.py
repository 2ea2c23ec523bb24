"""benchmarks/write_results.py remakes docs/results.md's blocks from small fake JSON files (no benchmark runs)."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

_spec = importlib.util.spec_from_file_location(
    "write_results", Path(__file__).parents[1] / "benchmarks" / "write_results.py"
)
write_results = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(write_results)

STAGES = {
    "belief map": 0.01,
    "imports and config": 3.1,
    "world": 0.3,
    "task planner": 0.2,
    "perception": 0.1,
    "llm planner": 0.0,
    "motion": 0.0,
}
DOC = """# Results

Hand-written text stays.

<!-- results:bench_mission -->
old table
<!-- /results -->

Between the blocks.

<!-- results:mission3 -->
hand-written Mission 3 table
<!-- /results -->
"""


def _run(startup: float, wall: float) -> dict:
    return {
        "startup_s": startup,
        "startup_stages_s": STAGES,
        "first_heuristic_s": startup + 2,
        "wall_time_s": wall,
        "sim_time_s": 1414.2,
        "phases": 49,
        "collisions": 0,
        "success": True,
    }


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    (tmp_path / "results.md").write_text(DOC)
    (tmp_path / "results").mkdir()
    (tmp_path / "results" / "bench_mission.json").write_text(
        json.dumps(
            {
                "name": "bench_mission",
                "commit": "abc1234",
                "machine": "Linux x86_64, 2 CPUs, Python 3.11.9",
                "command": "python benchmarks/bench_mission.py --runs 3",
                "runs": [_run(3.9, 31.0), _run(3.8, 29.9), _run(4.5, 30.2)],
            }
        )
    )
    return tmp_path


def test_a_block_with_its_json_is_made_anew_and_stamped(folder: Path):
    assert write_results.main(["--doc", str(folder / "results.md"), "--results", str(folder / "results")]) == 0
    text = (folder / "results.md").read_text()
    assert "old table" not in text
    assert "Measured on commit abc1234 (Linux x86_64, 2 CPUs, Python 3.11.9)." in text
    assert (
        "| startup, until the first sense sweep | 3.90 s (imports and config 3.10, world 0.30, task planner 0.20, "
        "perception 0.10, llm planner 0.00, motion 0.00, belief map 0.01) | ≤ 5 s |"
    ) in text
    assert "| figure | median of 3 fresh processes | target |" in text
    assert "| first plan heuristic | 5.90 s | |" in text
    assert "| mission wall time | 30.2 s (max 31.0 s) | ≤ 60 s |" in text
    assert "49 phases, 1414 s simulated, 0 collisions, 3/3 successful" in text
    assert "python benchmarks/write_results.py --measure bench_mission" in text


def test_text_outside_the_blocks_and_blocks_without_json_are_kept(folder: Path):
    doc = (folder / "results.md").read_text()
    text, done, kept = write_results.regenerate(doc, folder / "results")
    assert (done, kept) == (["bench_mission"], ["mission3"])
    assert text.startswith("# Results\n\nHand-written text stays.\n\n<!-- results:bench_mission -->\n")
    assert "<!-- /results -->\n\nBetween the blocks.\n\n" in text
    assert text.endswith("<!-- results:mission3 -->\nhand-written Mission 3 table\n<!-- /results -->\n")


def test_regenerating_twice_changes_nothing(folder: Path):
    once, _, _ = write_results.regenerate(DOC, folder / "results")
    twice, _, _ = write_results.regenerate(once, folder / "results")
    assert once == twice


def test_experiment_summaries_make_the_mission_and_ablation_tables(tmp_path: Path):
    def variant(successes: int, mean: float | None, mean_all: float, ratio=None, ratio_all=None) -> dict:
        return {
            "runs": 10,
            "successes": successes,
            "mean_time_s": mean,
            "mean_time_all_s": mean_all,
            "median_time_s": mean,
            "mean_wall_s": 16.3,
            "collisions": 0,
            "runs_with_invalid_plan": 0,
            "runs_citing_knowledge": successes,
            "time_ratio_vs_full": ratio,
            "time_ratio_all_vs_full": ratio_all,
        }

    runs = [{"label": "full", "phases": p, "wall_time_s": w} for p, w in ((9, 12.0), (18, 33.1), (51, 20.0))]
    (tmp_path / "mission1.json").write_text(
        json.dumps(
            {
                "mission": 1,
                "commit": "abc1234",
                "machine": "m",
                "command": "python -m oceanplan.experiments mission1",
                "summary": {"variants": {"full": variant(10, 583.0, 583.0)}},
                "runs": runs,
            }
        )
    )
    (tmp_path / "mission2.json").write_text(
        json.dumps(
            {
                "mission": 2,
                "commit": "def5678",
                "machine": "m",
                "command": "python -m oceanplan.experiments mission2",
                "summary": {"variants": {"full": variant(9, 670.0, 1323.0)}},
                "runs": runs,
            }
        )
    )
    for m in (1, 2):
        (tmp_path / f"ablation-mission{m}.json").write_text(
            json.dumps(
                {
                    "mission": m,
                    "commit": "abc1234",
                    "machine": "m",
                    "command": f"ablation --mission {m}",
                    "summary": {
                        "variants": {
                            "full": variant(10, 556.0, 556.0),
                            "no-llm": variant(2, 308.0, 5822.0, 0.55, 10.47),
                        }
                    },
                    "runs": [],
                }
            )
        )
    doc = "<!-- results:missions -->\n<!-- /results -->\n<!-- results:ablation -->\n<!-- /results -->\n"
    text, done, _ = write_results.regenerate(doc, tmp_path)
    assert done == ["missions", "ablation"]
    assert "Measured on commit abc1234 (m) and commit def5678 (m)." in text
    assert (
        '| 1: "Search the aborted warship" | 10/10 | 0 | 583 s / 583 s | 18 (9-51) | 16.3 s / 33.1 s | 10/10 |' in text
    )
    assert '| 2: "Search the glider near coral reef" | 9/10 |' in text
    assert (
        "| Mission 1 mean time: successful runs / all runs | 556 s / 556 s | 308 s (0.55× full) / "
        "5822 s (10.47× full) | — | no LLM ≈ 3× |"
    ) in text
    assert "| Mission 2 runs with an invalid plan | 0/10 | 0/10 | — | 7/10 |" in text


def test_mission3_checks_make_the_recovery_table(tmp_path: Path):
    runs = [{"label": "obstacle", "collisions": 1}, {"label": "obstacle", "collisions": 0}]
    (tmp_path / "mission3.json").write_text(
        json.dumps(
            {
                "commit": "abc1234",
                "machine": "m",
                "command": "python -m oceanplan.experiments mission3 --seeds 100000-100001",
                "summary": {
                    "checks": {"speed_drop": {"runs": 2, "recovered": 2}, "obstacle": {"runs": 2, "recovered": 1}}
                },
                "runs": runs,
            }
        )
    )
    text, _, _ = write_results.regenerate("<!-- results:mission3 -->\n<!-- /results -->\n", tmp_path)
    assert "`python -m oceanplan.experiments mission3 --seeds 100000-100001`" in text
    assert "| 1: thrust drops to 15 % at 20 s | 2/2 | 0 | flag 2 (speed drop, no impact)" in text
    assert "| 3: a glider glides across the path 8 m ahead | 1/2 | 1 | flag 3 (laser return < 6 m)" in text


def test_an_unknown_block_is_refused(tmp_path: Path):
    with pytest.raises(SystemExit, match="unknown block results:nothing"):
        write_results.regenerate("<!-- results:nothing -->\n<!-- /results -->\n", tmp_path)


def test_a_search_summary_is_imported_and_makes_its_table(tmp_path: Path):
    row = {
        "runs": 4,
        "successes": 3,
        "success_rate": 0.75,
        "mean_time_s": 1800.0,
        "median_time_s": 1700.0,
        "par1_s": 3150.0,
        "par1_vs_oracle": 5.25,
        "par1_vs_lawnmower": 0.5,
        "recovered_fraction": 0.04,
        "collisions": 0,
        "mean_wall_s": 80.0,
        "errors": [],
    }
    runs = tmp_path / "runs"
    runs.mkdir()
    summary = {"summary": {"families": {"wreck": {"full": row}}, "table": "text"}, "runs": [{"label": "wreck/full"}]}
    (runs / "summary.json").write_text(json.dumps(summary))
    (tmp_path / "results.md").write_text("<!-- results:search-multibeam -->\nby hand\n<!-- /results -->\n")
    argv = ["--doc", str(tmp_path / "results.md"), "--results", str(tmp_path / "results"), "--seeds", "10004-10007"]
    assert write_results.main([*argv, "--import", f"search-multibeam={runs}"]) == 0
    text = (tmp_path / "results.md").read_text()
    assert (
        "`python -m oceanplan.experiments search --seeds 10004-10007 --family wreck,glider-reef --config "
        "benchmarks/multibeam.toml`" in text
    )
    assert "| wreck | full | 3/4 | 1800 | 3150 | 5.25 | 0.50 | 0.04 | 0 | 80 |" in text
    with pytest.raises(SystemExit):
        write_results.main([*argv, "--import", f"search-nothing={runs}"])
