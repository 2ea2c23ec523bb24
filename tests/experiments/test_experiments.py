"""The experiments harness: seeds, run specs, summaries, Mission 3 checks, a real parallel batch, and a
rerun into the folders of an earlier one."""

from __future__ import annotations

import argparse
import fcntl
import json
from pathlib import Path

import pytest

from oceanplan.errors import InputError
from oceanplan.experiments import __main__ as cli
from oceanplan.experiments.__main__ import main, seed_range, specs_for
from oceanplan.experiments.runner import RunSpec, run_all, run_one
from oceanplan.experiments.summary import recovered, summarize
from oceanplan.mission.events import EventLog, read_events
from oceanplan.mission.folder import LOCK


def test_seed_ranges():
    assert seed_range("5-7") == [5, 6, 7] and seed_range("1,4") == [1, 4]
    assert seed_range(f"{2**32 - 2}-{2**32 - 1}") == [2**32 - 2, 2**32 - 1]
    for text in ("a-b", "-1-3", "-1", "1,-2", f"0-{2**32}", "1e23", "1.5"):
        with pytest.raises(
            InputError, match=r"--seeds: .*expected A-B or a comma list of integers from 0 to 4294967295"
        ):
            seed_range(text)
    with pytest.raises(InputError, match="--seeds: the seed selection is empty"):
        seed_range("7-5")


def _fake_run_all(make):
    def run_all(specs, jobs, runner="process", progress=lambda r: None, address=None):
        reports = [make(s) for s in specs]
        for r in reports:
            progress(r)
        return reports

    return run_all


ERROR = {"success": False, "end": "error", "end_detail": "ValueError: boom", "sim_time_s": None, "collisions": None}
DONE = {"success": True, "end": "reported", "sim_time_s": 100.0, "budget_s": 7200.0, "collisions": 0}


@pytest.mark.parametrize(
    ("errored", "code", "message"),
    [((), 0, None), ((4,), 1, "error: 1 of 2 runs errored, first: ValueError: boom"), ((3, 4), 1, "error: all 2 runs")],
)
def test_a_batch_with_an_errored_run_exits_1(tmp_path, capsys, monkeypatch, errored, code, message):
    """No mission runs: the runner is a fake whose runs error on the seeds given."""
    monkeypatch.setattr(
        cli,
        "run_all",
        _fake_run_all(lambda s: {"label": s.label, "seed": s.seed, **(ERROR if s.seed in errored else DONE)}),
    )
    assert cli.main(["mission1", "--seeds", "3-4", "--jobs", "1", "--out", str(tmp_path)]) == code
    err = capsys.readouterr().err
    assert (message in err) if message else "errored" not in err
    saved = json.loads((tmp_path / "summary.json").read_text())  # the summary is written either way
    assert saved["summary"]["variants"]["full"]["errors"] == ["ValueError: boom"] * len(errored)


@pytest.mark.parametrize("seeds", ["-1", "0-4294967296", "9-3"])
def test_a_bad_seed_selection_exits_2_before_any_run(tmp_path, capsys, monkeypatch, seeds):
    monkeypatch.setattr(cli, "run_all", lambda *a, **k: pytest.fail("no runs for a bad selection"))
    assert cli.main(["ablation", "--runs", "1", "--seeds", seeds, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: --seeds: ") and "Traceback" not in err and not (tmp_path / "summary.json").exists()


@pytest.mark.parametrize("experiment", ["mission1", "search"])
def test_an_out_that_cannot_be_a_folder_exits_2_before_any_run(tmp_path, capsys, monkeypatch, experiment):
    monkeypatch.setattr(cli, "run_all", lambda *a, **k: pytest.fail("no runs into an impossible --out"))
    file = tmp_path / "file.txt"
    file.write_text("keep")
    assert cli.main([experiment, "--seeds", "3", "--out", str(file / "sub")]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: {file / 'sub'}: cannot make the output folder: ") and err.count("\n") == 1


@pytest.mark.parametrize(
    ("argv", "folder"),
    [
        (["mission1"], "runs/experiments/mission1"),
        (["mission3"], "runs/experiments/mission3"),
        (["ablation", "--runs", "1"], "runs/experiments/ablation-mission1"),
        (["search", "--planner", "oracle"], "runs/experiments/search-wreck"),
    ],
)
def test_the_out_default_in_the_help_is_the_folder_written(tmp_path, capsys, monkeypatch, argv, folder):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(cli, "run_all", _fake_run_all(lambda s: {"label": s.label, "seed": s.seed, **DONE}))
    assert cli.main([*argv, "--seeds", "3", "--jobs", "1"]) == 0
    assert (tmp_path / folder / "summary.json").is_file()
    capsys.readouterr()
    with pytest.raises(SystemExit):
        cli._parser().parse_args([argv[0], "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert f"(default: {folder})" in text or f", e.g. {folder})" in text


def test_an_address_without_the_ray_runner_is_bad_input(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(cli, "run_all", lambda *a, **k: pytest.fail("no runs"))
    assert cli.main(["mission1", "--seeds", "3", "--address", "127.0.0.1:1", "--out", str(tmp_path)]) == 2
    assert capsys.readouterr().err == "error: --address: the Ray cluster's address needs --runner ray\n"


def test_an_internal_error_is_exit_3_in_one_line(tmp_path, capsys, monkeypatch):
    def broken(*args, **kwargs):
        raise MemoryError("no room for the pool")

    monkeypatch.setattr(cli, "run_all", broken)
    assert cli.main(["mission1", "--seeds", "3", "--out", str(tmp_path)]) == 3
    assert capsys.readouterr().err == (
        "internal error: MemoryError: no room for the pool; rerun with --debug for the traceback\n"
    )


def test_ablation_runs_every_variant_on_the_same_seeds(tmp_path):
    args = argparse.Namespace(experiment="ablation", mission=2, runs=3, seeds="10-19", config=None, out=tmp_path)
    specs = specs_for(args)
    assert {s.label for s in specs} == {"full", "no-llm", "no-task-planner"}
    assert {s.label: [x.seed for x in specs if x.label == s.label] for s in specs}["no-llm"] == [10, 11, 12]
    assert all(s.scenario == "mission2" for s in specs)
    no_llm = next(s for s in specs if s.label == "no-llm").config()
    assert no_llm.llm.backend == "no-llm"
    assert [s.config().llm.seed for s in specs if s.label == "no-llm"] == [10, 11, 12]  # independent draws


def test_an_openai_configs_ablation_has_the_chat_model_order_the_actions(tmp_path):
    config = tmp_path / "c.toml"
    config.write_text('[llm]\nbackend = "openai"\n')
    args = argparse.Namespace(experiment="ablation", mission=1, runs=1, seeds="5", config=str(config), out=tmp_path)
    llm = {s.label: s.config().llm for s in specs_for(args)}
    assert (llm["full"].backend, llm["no-task-planner"].backend) == ("openai", "no-task-planner")
    assert llm["no-task-planner"].proposer == "openai"
    args.config = None
    assert {s.label: s.config().llm.proposer for s in specs_for(args)}["no-task-planner"] == "embedded"


def test_summary_ratios_and_invalid_plan_counts():
    reports = [
        {
            "label": "full",
            "seed": 1,
            "success": True,
            "sim_time_s": 100.0,
            "budget_s": 1000.0,
            "wall_time_s": 5.0,
            "collisions": 0,
            "replans": {"1": 2},
            "invalid_plans": 0,
        },
        {
            "label": "no-llm",
            "seed": 1,
            "success": True,
            "sim_time_s": 300.0,
            "budget_s": 1000.0,
            "wall_time_s": 9.0,
            "collisions": 1,
            "replans": {"1": 7},
            "invalid_plans": 0,
        },
        {
            "label": "no-task-planner",
            "seed": 1,
            "success": False,
            "sim_time_s": 50.0,
            "wall_time_s": 2.0,
            "collisions": 0,
            "replans": {},
            "invalid_plans": 2,
        },
    ]
    # a wrong report ends a run early: it counts its whole budget, not the 90 s it took
    reports.append(
        {"label": "no-llm", "seed": 2, "success": False, "sim_time_s": 90.0, "budget_s": 900.0, "collisions": 0}
    )
    reports.append(
        {
            "label": "full",
            "seed": 2,
            "success": True,
            "sim_time_s": 100.0,
            "budget_s": 1000.0,
            "collisions": 0,
            "phases": [
                {
                    "heuristic": "Explore the bright plain in front: coral reefs grow on bright shallow "
                    "plains with ample sunlight"
                }
            ],
        }
    )
    rows = summarize(reports)["variants"]
    assert rows["no-llm"]["time_ratio_vs_full"] == 3.0  # successful runs only
    assert rows["no-llm"]["time_ratio_all_vs_full"] == 6.0  # the failed run counts its 900 s budget
    assert rows["no-task-planner"]["runs_with_invalid_plan"] == 1 and rows["no-task-planner"]["success_rate"] == 0
    assert rows["full"]["runs_citing_knowledge"] == 1 and rows["no-llm"]["runs_citing_knowledge"] == 0


def test_mission3_recovery_reads_the_event_log(tmp_path):
    with EventLog(tmp_path / "events.jsonl") as log:
        log.write(
            "flag",
            15.5,
            flag="3",
            cause="lateral_acceleration",
            detail="",
            direction="left",
            handled_by="motion planner: turn right (-35 deg)",
        )
    report = {"out_dir": str(tmp_path), "collisions": 0}
    assert recovered("gust", report)
    assert not recovered("obstacle", report)


def test_a_parallel_batch_of_real_missions(tmp_path):
    config = tmp_path / "short.toml"
    config.write_text("[mission]\nmax_phases = 2\nvideo_frames = 0\n")
    specs = [
        RunSpec("full", "Search the aborted warship", "tiny", seed, str(tmp_path / str(seed)), str(config))
        for seed in (1, 2)
    ]
    reports = run_all(specs, jobs=2)
    assert [r["seed"] for r in reports] == [1, 2]
    assert all(r["end"] != "error" for r in reports), [r.get("end_detail") for r in reports]


def test_cli_writes_the_summary(tmp_path, capsys):
    config = tmp_path / "short.toml"
    config.write_text("[mission]\nmax_phases = 1\nvideo_frames = 0\n")
    assert main(["mission1", "--seeds", "3-3", "--config", str(config), "--jobs", "1", "--out", str(tmp_path)]) == 0
    summary = json.loads(Path(tmp_path / "summary.json").read_text())
    assert summary["summary"]["variants"]["full"]["runs"] == 1
    assert "variant" in capsys.readouterr().out


def test_a_rerun_replaces_each_runs_earlier_files_and_a_busy_folder_is_an_errored_run(tmp_path):
    config = tmp_path / "short.toml"
    config.write_text("[mission]\nmax_phases = 1\nvideo_frames = 0\n")
    out = tmp_path / "full-3"
    (out / "photos").mkdir(parents=True)
    for name in ("events.jsonl", "report.json", "photos/warship_9.png"):
        (out / name).write_text("earlier run\n")
    (out / "notes.txt").write_text("mine")
    spec = RunSpec("full", "Search the aborted warship", "tiny", 3, str(out), str(config))
    report = run_one(spec)
    assert report["end"] != "error", report.get("end_detail")
    assert read_events(out / "events.jsonl")[0]["kind"] == "mission"
    assert not (out / "photos" / "warship_9.png").exists() and (out / "notes.txt").read_text() == "mine"
    with (out / LOCK).open("a") as lock:  # another batch writing this folder
        fcntl.flock(lock, fcntl.LOCK_EX)
        busy = run_one(spec)
    assert busy["end"] == "error" and "is in use by another run" in busy["end_detail"]
