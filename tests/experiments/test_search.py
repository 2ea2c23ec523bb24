"""The search benchmark: specs per family x planner x seed, PAR-1 summaries on hand-made reports, the CLI's
exit codes. No mission runs here: run_all is replaced by fakes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from oceanplan.errors import InputError
from oceanplan.experiments import __main__ as cli
from oceanplan.experiments import search
from oceanplan.experiments.search import DEFAULT_BUDGET_S, PLANNERS, par1, selection, specs_for, summarize_search


def test_specs_for_two_families_and_three_planners(tmp_path):
    sel = selection(["wreck,glider-reef"], ["oracle", "lawnmower", "no-llm"], [7, 8])
    specs = specs_for(sel, tmp_path, "c.toml")
    assert len(specs) == 2 * 3 * 2
    assert len({(s.label, s.seed) for s in specs}) == len(specs)  # run_all keys runs by (label, seed)
    by = {(s.label, s.seed): s for s in specs}
    wreck = by[("wreck/oracle", 7)]
    assert wreck.command == "Search the aborted warship" and wreck.scenario == "procedural:wreck"
    assert wreck.overrides == (("search", "strategy", "oracle"), ("llm", "seed", 7))
    assert wreck.out == str(tmp_path / "wreck" / "oracle-7") and wreck.config_path == "c.toml"
    glider = by[("glider-reef/no-llm", 8)]
    assert glider.command == "Search the glider near coral reef" and glider.scenario == "procedural:glider-reef"
    assert glider.overrides == (("llm", "backend", "no-llm"), ("search", "strategy", "random"), ("llm", "seed", 8))
    assert by[("glider-reef/lawnmower", 7)].overrides == (("search", "strategy", "lawnmower"), ("llm", "seed", 7))
    assert len({s.out for s in specs}) == len(specs)


def test_selection_defaults_and_refusals():
    sel = selection(None, None, [1])
    assert sel.families == ("wreck",) and sel.planners == tuple(PLANNERS)
    assert selection(["against-knowledge"], ["full", "full,uniform"], [1]).planners == ("full", "uniform")
    assert (
        specs_for(selection(["against-knowledge"], ["uniform"], [3]), Path("o"))[0].command
        == "Search the aborted warship"
    )
    with pytest.raises(InputError, match="empty"):
        selection(None, None, [])
    with pytest.raises(InputError, match=r"--planner.*'astar'"):
        selection(None, ["astar"], [1])
    with pytest.raises(InputError, match="--family"):
        selection(["reef"], None, [1])


def test_empty_seed_range_exits_2(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(cli, "run_all", lambda *a, **k: pytest.fail("no runs for an empty selection"))
    assert cli.main(["search", "--family", "wreck", "--seeds", "5-3", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "--seeds" in err and "empty" in err
    assert not (tmp_path / "summary.json").exists()


def _run(label: str, seed: int, **fields) -> dict:
    return {"label": label, "seed": seed, "budget_s": 1000.0, "collisions": 0, "wall_time_s": 2.0, **fields}


def _fake_reports() -> list[dict]:
    return [
        _run("wreck/oracle", 1, success=True, sim_time_s=100.0, search={"oracle_s": 100.0}),
        _run("wreck/oracle", 2, success=True, sim_time_s=200.0, search={"oracle_s": 200.0}),
        _run("wreck/lawnmower", 1, success=True, sim_time_s=600.0, search={"recovered_fraction": 0.0}),
        _run("wreck/lawnmower", 2, success=False, sim_time_s=1000.0, search={"recovered_fraction": 0.2}),
        # the failed run reported the wrong target after 50 s: it counts its whole 1000 s budget
        _run(
            "wreck/full",
            1,
            success=True,
            sim_time_s=150.0,
            collisions=1,
            search={"oracle_s": 100.0, "recovered_fraction": 0.1},
        ),
        _run("wreck/full", 2, success=False, sim_time_s=50.0, end="reported"),
        # an errored run has no budget in its report: it counts the default one
        {
            "label": "glider-reef/full",
            "seed": 1,
            "success": False,
            "end": "error",
            "end_detail": "boom\nline 2",
            "sim_time_s": None,
            "collisions": None,
        },
        _run("glider-reef/full", 2, success=True, sim_time_s=400.0),
    ]


def test_summary_par1_ratios_success_and_recovered_fraction():
    assert par1({"success": False}) == DEFAULT_BUDGET_S == 7200.0
    summary = summarize_search(_fake_reports())
    wreck = summary["families"]["wreck"]
    assert list(wreck) == ["oracle", "lawnmower", "full"]
    assert wreck["oracle"]["par1_s"] == 150.0 and wreck["oracle"]["time_vs_oracle_bound"] == 1.0
    assert wreck["lawnmower"]["par1_s"] == 800.0 and wreck["lawnmower"]["successes"] == 1
    assert wreck["lawnmower"]["recovered_fraction"] == 0.1
    full = wreck["full"]
    assert full["par1_s"] == 575.0 and full["success_rate"] == 0.5
    assert full["mean_time_s"] == 150.0 and full["median_time_s"] == 150.0
    assert full["par1_vs_oracle"] == round(575 / 150, 2) and full["par1_vs_lawnmower"] == round(575 / 800, 2)
    assert full["time_vs_oracle_bound"] == 1.5 and full["recovered_fraction"] == 0.1 and full["collisions"] == 1
    assert wreck["oracle"]["par1_vs_oracle"] == 1.0
    glider = summary["families"]["glider-reef"]["full"]
    assert glider["par1_s"] == (7200.0 + 400.0) / 2 and glider["errors"] == ["boom\nline 2"]
    # no oracle or lawnmower ran for this family: no ratios, and none borrowed from the other family
    assert glider["par1_vs_oracle"] is None and glider["par1_vs_lawnmower"] is None
    assert glider["recovered_fraction"] is None and glider["time_vs_oracle_bound"] is None
    assert glider["mean_wall_s"] == 2.0
    assert not summary["all_errored"]
    table = summary["table"]
    assert "PAR-1 s" in table and "glider-reef/full: 1 errored, first: boom" in table and "line 2" not in table


def _fake_run_all(make):
    def run_all(specs, jobs, runner="process", progress=lambda r: None, address=None):
        reports = [make(s) for s in specs]
        for r in reports:
            progress(r)
        return reports

    return run_all


def test_all_errored_runs_exit_1(tmp_path, capsys, monkeypatch):
    error = {
        "success": False,
        "end": "error",
        "end_detail": "AttributeError: 'Config' object has no attribute 'search'",
        "sim_time_s": None,
        "collisions": None,
    }
    monkeypatch.setattr(cli, "run_all", _fake_run_all(lambda s: {"label": s.label, "seed": s.seed, **error}))
    assert (
        cli.main(["search", "--family", "wreck", "--planner", "full,oracle", "--seeds", "1-2", "--out", str(tmp_path)])
        == 1
    )
    captured = capsys.readouterr()
    assert "all 4 runs errored" in captured.err and "AttributeError" in captured.out
    saved = json.loads((tmp_path / "summary.json").read_text())
    assert saved["summary"]["all_errored"] and len(saved["runs"]) == 4


def test_one_errored_run_of_four_exits_1(tmp_path, capsys, monkeypatch):
    ok = {"success": True, "end": "reported", "sim_time_s": 300.0, "budget_s": 7200.0, "collisions": 0}
    error = {"success": False, "end": "error", "end_detail": "ZeroDivisionError: division by zero\n  at line 2"}

    def make(spec):
        return {
            "label": spec.label,
            "seed": spec.seed,
            **(error if spec.label == "wreck/full" and spec.seed == 2 else ok),
        }

    monkeypatch.setattr(cli, "run_all", _fake_run_all(make))
    argv = ["search", "--family", "wreck", "--planner", "full,oracle", "--seeds", "1-2", "--out", str(tmp_path)]
    assert cli.main(argv) == 1
    err = capsys.readouterr().err
    assert "error: 1 of 4 runs errored, first: ZeroDivisionError: division by zero (all in " in err
    assert "line 2" not in err and len(json.loads((tmp_path / "summary.json").read_text())["runs"]) == 4


def test_json_output_and_default_out(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    ok = {"success": True, "end": "reported", "sim_time_s": 300.0, "budget_s": 7200.0, "collisions": 0}
    monkeypatch.setattr(cli, "run_all", _fake_run_all(lambda s: {"label": s.label, "seed": s.seed, **ok}))
    assert (
        cli.main(
            [
                "search",
                "--family",
                "wreck,glider-reef",
                "--planner",
                "lawnmower",
                "--planner",
                "full",
                "--seeds",
                "3,4",
                "--json",
                "--jobs",
                "1",
            ]
        )
        == 0
    )
    printed = json.loads(capsys.readouterr().out)
    assert set(printed["families"]) == {"wreck", "glider-reef"}
    assert printed["families"]["wreck"]["full"]["par1_vs_lawnmower"] == 1.0
    assert (tmp_path / search.default_out(("wreck", "glider-reef")) / "summary.json").is_file()


def test_other_subcommands_still_parse(tmp_path):
    args = cli._parser().parse_args(["ablation", "--mission", "2", "--runs", "2", "--seeds", "1-3"])
    assert args.experiment == "ablation" and args.mission == 2 and args.runs == 2
    args.out = tmp_path
    assert {s.label for s in cli.specs_for(args)} == {"full", "no-llm", "no-task-planner"}
    assert cli._parser().parse_args(["mission1", "--jobs", "3"]).jobs == 3
