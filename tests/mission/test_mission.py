"""Whole missions on small scenarios: end to end, determinism, flag 2, kills, config swaps, bad input, and
the output folder seen from the command line (in use, an earlier run, a file, a full disk)."""

from __future__ import annotations

import dataclasses
import json
import logging
import subprocess
import sys
import time
from pathlib import Path
from types import SimpleNamespace

import cv2
import pytest

import sim
from oceanplan.config import Config, LLMConfig, MissionConfig, MotionConfig, RemoteConfig, SearchConfig
from oceanplan.errors import InputError
from oceanplan.files import TEMPORARY
from oceanplan.mission import __main__ as mission_main
from oceanplan.mission.__main__ import main, run_mission
from oceanplan.mission.events import read_events
from oceanplan.mission.folder import claim
from oceanplan.task.engines import ENGINES
from tests.hostile_server import hostile_server

COMMAND = "Search the aborted warship"


def short(**sections) -> Config:
    """The defaults with a small phase budget and the given sections replaced."""
    return dataclasses.replace(Config(), mission=MissionConfig(max_phases=2, video_frames=20), **sections)


def test_tiny_mission_end_to_end(tmp_path):
    report = run_mission(COMMAND, "tiny", seed=3, out=tmp_path)
    assert report["success"], report["end_detail"]
    assert report["collisions"] == 0
    assert report["phases"][-1]["plan"] == ["approach(warship)", "capture(warship)", "report(warship)"]
    for key in ("sim_time_s", "wall_time_s", "distance_m", "energy_wh", "replans", "versions", "config_hash"):
        assert key in report
    stages = report["startup_stages_s"]
    assert {"imports and config", "world", "perception", "llm planner", "motion"} <= set(stages)
    assert sum(stages.values()) == pytest.approx(report["startup_s"], abs=0.02) and min(stages.values()) >= 0
    assert report["startup_s"] < report["first_heuristic_s"] < report["wall_time_s"]
    for name in ("events.jsonl", "report.json", "report.html", "trajectory.png", "camera.mp4", "report_warship.json"):
        assert (tmp_path / name).is_file(), name
    assert len(list((tmp_path / "photos").glob("warship_*.png"))) == 3
    events = read_events(tmp_path / "events.jsonl")
    kinds = [e["kind"] for e in events]
    assert kinds[0] == "mission" and kinds[-1] == "end" and "flag" in kinds
    # the search goes through named places of the belief map, logged with the map's state
    search = report["search"]
    assert search["strategy"] == "belief" and 0 <= search["recovered_fraction"] <= 1 and search["oracle_s"] > 0
    assert search["map_drift_max_m"] >= search["map_drift_end_m"] >= 0
    assert (tmp_path / "map.png").is_file()
    phases = [e for e in events if e["kind"] == "phase"]
    assert all(e["places"] and "covered_ha" in e["belief"] for e in phases)
    page = (tmp_path / "report.html").read_text()  # tests/mission/test_html_report.py looks at it in a browser
    assert COMMAND in page and all(f'id="phase-{e["phase"]}"' in page for e in phases)
    navigated = [a for p in report["phases"] for a in p["plan"] if a.startswith("navigate")]
    assert navigated and all(a.startswith("navigate(ecomapper, region_") for a in navigated)


def test_the_multibeam_widens_what_the_map_covers(tmp_path):
    cameras = run_mission(COMMAND, "tiny", seed=3, out=tmp_path / "cameras", config=short())
    sonar = run_mission(
        COMMAND,
        "tiny",
        seed=3,
        out=tmp_path / "sonar",
        config=dataclasses.replace(short(), search=SearchConfig(multibeam=True)),
    )
    assert sonar["end"] != "error" and sonar["config_hash"] != cameras["config_hash"]
    assert sonar["search"]["belief"]["covered_ha"] > cameras["search"]["belief"]["covered_ha"]


def test_same_seed_and_config_give_the_same_report(tmp_path):
    reports = [run_mission(COMMAND, "tiny", seed=5, out=tmp_path / str(i), config=short()) for i in range(2)]
    for r in reports:
        for key in ("wall_time_s", "startup_s", "startup_stages_s", "first_heuristic_s", "out_dir"):
            r.pop(key)
    assert reports[0] == reports[1]


def test_recording_the_video_does_not_change_the_mission(tmp_path):
    """The video's frames draw their own noise: with it off, the sensors read exactly the same."""
    with_video, without = (
        run_mission(
            COMMAND,
            "tiny",
            seed=5,
            out=tmp_path / str(n),
            config=dataclasses.replace(short(), mission=MissionConfig(max_phases=2, video_frames=n, video="gif")),
        )
        for n in (20, 0)
    )
    assert (tmp_path / "20" / "camera.gif").is_file() and not (tmp_path / "0" / "camera.gif").exists()
    for r in (with_video, without):
        for key in ("wall_time_s", "startup_s", "startup_stages_s", "first_heuristic_s", "out_dir", "config_hash"):
            r.pop(key)
    assert with_video == without


def test_speed_drop_ends_in_rescue_through_a_re_solve(tmp_path):
    report = run_mission(COMMAND, "mission3_speed_drop", out=tmp_path)
    assert not report["success"] and report["end"] == "speed_drop"
    assert report["replans"]["2"] == 1
    events = read_events(tmp_path / "events.jsonl")
    replans = [e for e in events if e["kind"] == "plan" and e.get("cause") == "speed_drop"]
    assert replans and replans[0]["plan"] == ["rescue(ecomapper)"]
    assert json.loads((tmp_path / "rescue.json").read_text())


SWAPS = {
    "planner aries": {"planner": dataclasses.replace(Config().planner, engine="aries", htn=True)},
    "planner fast-downward": {"planner": dataclasses.replace(Config().planner, engine="fast-downward")},
    "llm no-llm": {
        "llm": dataclasses.replace(Config().llm, backend="no-llm"),
        "search": SearchConfig(strategy="random"),
    },
    "search lawnmower": {"search": SearchConfig(strategy="lawnmower")},
    "search uniform prior": {"search": SearchConfig(prior="uniform")},
    "search oracle": {"search": SearchConfig(strategy="oracle")},
    "vlm oracle": {"vlm": dataclasses.replace(Config().vlm, backend="oracle")},
    "vlm rules verifier": {"vlm": dataclasses.replace(Config().vlm, verifier="rules")},
    "scripted navigate": {"motion": MotionConfig(policy="scripted")},
}


@pytest.mark.parametrize("swap", list(SWAPS))
def test_config_swaps_each_run_a_short_mission(tmp_path, swap):
    engine = SWAPS[swap].get("planner")
    if engine is not None and not ENGINES[engine.engine].available():
        pytest.skip(f"{engine.engine} not installed")
    report = run_mission(COMMAND, "tiny", seed=3, out=tmp_path, config=short(**SWAPS[swap]))
    events = read_events(tmp_path / "events.jsonl")
    assert [e for e in events if e["kind"] == "plan"], "no plan was made"
    assert report["end"] != "error"


def test_a_killed_mission_leaves_a_readable_log(tmp_path):
    proc = subprocess.Popen(
        [sys.executable, "-m", "oceanplan.mission", COMMAND, "--scenario", "tiny", "--out", str(tmp_path), "--quiet"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    path, deadline = tmp_path / "events.jsonl", time.time() + 120
    while time.time() < deadline and (not path.exists() or len(read_events(path)) < 6):
        time.sleep(0.2)
    proc.kill()
    proc.wait()
    events = read_events(path)
    assert len(events) >= 6 and events[0]["kind"] == "mission"
    assert [e["seq"] for e in events] == list(range(len(events)))


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        ([COMMAND, "--scenario", "atlantis"], "scenario"),
        (["bake a cake", "--scenario", "tiny"], "cake"),
    ],
)
def test_bad_input_exits_2_with_a_message(capsys, tmp_path, argv, fragment):
    assert main([*argv, "--out", str(tmp_path), "--quiet"]) == 2
    assert fragment in capsys.readouterr().err


def test_the_scenario_help_lists_the_shipped_names_and_the_generated_forms():
    shipped = sorted(p.stem for p in (Path(sim.__file__).parent / "scenarios").glob("*.toml"))
    text = " ".join(mission_main._parser().format_help().split())
    assert f"a shipped scenario ({', '.join(shipped)}), random, procedural:<family> (wreck, " in text
    assert "or a TOML/JSON file (default: mission1)" in text


@pytest.mark.parametrize(("argv", "folder"), [([], "runs/mission1-default"), (["--seed", "7"], "runs/mission1-7")])
def test_the_out_default_in_the_help_is_the_folder_a_run_takes(tmp_path, capsys, monkeypatch, argv, folder):
    """The help's example is where a run without --out goes (claimed, then stopped before the mission)."""
    claimed = []

    def stop(out, default, overwrite=False):
        claimed.append((out, default))
        raise InputError("stopped at the claim")

    monkeypatch.setattr(mission_main, "claim", stop)
    monkeypatch.chdir(tmp_path)
    (tmp_path / "c.toml").write_text('[llm]\nbackend = "no-llm"\n')
    assert main([COMMAND, "--config", "c.toml", "--quiet", *argv]) == 2
    assert claimed == [(None, Path(folder))] and not list(tmp_path.glob("runs"))
    text = " ".join(mission_main._parser().format_help().split())
    assert "output folder (default: runs/<scenario>-<seed>, e.g. runs/mission1-default without --seed" in text


EARLIER = {"events.jsonl": b'{"seq": 0, "kind": "mission"}\n', "report.json": b'{"success": true}\n'}


def test_a_folder_in_use_is_refused_at_once_in_one_line(tmp_path, capsys):
    out = tmp_path / "out"
    with claim(out, tmp_path / "default"):
        assert main([COMMAND, "--scenario", "tiny", "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: output folder {out} is in use by another run") and err.count("\n") == 1
    assert not (out / "events.jsonl").exists()


def test_bad_input_or_an_earlier_run_leaves_its_files_byte_identical(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    for name, data in EARLIER.items():
        (out / name).write_bytes(data)
    for argv, fragment in (
        (["--scenario", "atlantis", "--overwrite"], "scenario atlantis"),
        (["--scenario", "tiny"], "holds an earlier run"),
    ):
        assert main([COMMAND, *argv, "--out", str(out), "--quiet"]) == 2
        assert fragment in capsys.readouterr().err
    assert {p.name: p.read_bytes() for p in out.iterdir() if p.name != ".lock"} == EARLIER
    nan = dataclasses.replace(Config(), mission=MissionConfig(max_sim_time_s=float("nan")))
    with pytest.raises(InputError, match="max_sim_time_s must be a finite number"):
        run_mission(COMMAND, "tiny", out=tmp_path / "new", config=nan)
    assert not (tmp_path / "new").exists()


@pytest.mark.parametrize("under", [False, True])
def test_out_onto_or_under_a_file_exits_2_in_one_line(tmp_path, capsys, under):
    file = tmp_path / "file.txt"
    file.write_text("keep")
    assert main([COMMAND, "--scenario", "tiny", "--out", str(file / "sub" if under else file), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{file} is a file" in err and file.read_text() == "keep"


def test_a_rerun_takes_the_next_folder_and_a_full_disk_costs_pictures_not_the_result(
    tmp_path, monkeypatch, caplog, capsys
):
    """One tiny mission: its default folder holds an earlier run, no photo nor the video can be written, and
    `--open` finds no web browser: it says so, and the exit code stays the mission's."""
    from oceanplan.mission import report as report_module
    from oceanplan.motion import records

    def disk_full(path, *args, **kwargs):
        Path(path).write_bytes(b"GIF89a, half")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(report_module, "save_video", disk_full)
    opened: list[str] = []
    monkeypatch.setattr("webbrowser.open", lambda url: opened.append(url) or False)
    monkeypatch.setattr(
        records,
        "cv2",
        SimpleNamespace(imwrite=lambda *a: False, cvtColor=cv2.cvtColor, COLOR_RGB2BGR=cv2.COLOR_RGB2BGR),
    )
    monkeypatch.chdir(tmp_path)
    earlier = tmp_path / "runs" / "tiny-3"
    earlier.mkdir(parents=True)
    for name, data in EARLIER.items():
        (earlier / name).write_bytes(data)
    (tmp_path / "short.toml").write_text("[mission]\nmax_phases = 2\nvideo_frames = 20\n")
    with caplog.at_level(logging.WARNING):
        assert main([COMMAND, "--scenario", "tiny", "--seed", "3", "--config", "short.toml", "--open"]) == 0
    err = capsys.readouterr().err  # the console, on a stream that is no terminal: plain lines
    assert "output folder runs/tiny-3-2 (runs/tiny-3 holds an earlier run" in err and "\r" not in err
    assert "\nwriting outputs to runs/tiny-3-2/ ...\nwrote events.jsonl, report.json, " in err
    assert "not written: photos/warship_0.png, photos/warship_1.png, photos/warship_2.png, camera.mp4" in err
    page = tmp_path / "runs" / "tiny-3-2" / "report.html"
    assert opened == [page.as_uri()] and f"no web browser found to open {page.relative_to(tmp_path)}" in err
    assert {p.name: p.read_bytes() for p in earlier.iterdir() if p.name != ".lock"} == EARLIER
    out = tmp_path / "runs" / "tiny-3-2"
    report = json.loads((out / "report.json").read_text())
    photos = [f"photos/warship_{k}.png" for k in range(3)]
    assert report["success"] and report["missing_media"] == [*photos, "camera.mp4"]
    assert "camera.mp4 not written" in caplog.text and f"photo {out.relative_to(tmp_path)}/{photos[0]}" in caplog.text
    assert {"map.png", "trajectory.png", "report_warship.json"} <= {p.name for p in out.iterdir()}
    assert not (out / "camera.mp4").exists() and not list(out.rglob(TEMPORARY)) and not list(out.rglob("*.png.*"))


def test_a_remote_planner_whose_plans_are_blocked_is_distrusted(tmp_path, monkeypatch):
    """The model's answer is well formed, but it claims the warship detected while nothing is in view: each
    phase its plan is blocked by a violated precondition, and after two the embedded planner takes over."""
    monkeypatch.setenv("NO_PROXY", "127.0.0.1")
    lie = json.dumps(
        {
            "heuristic": "Directly survey the warship",
            "target": "warship",
            "s_init": "(not (approached warship)) (detected warship) (not (reported warship))",
            "s_goal": "(reported warship)",
        }
    )
    with hostile_server("lie", content=lie) as server:
        remote = RemoteConfig(base_url=server.url, api_key_env="OCEANPLAN_UNSET_KEY", max_failures=2)
        config = dataclasses.replace(
            short(llm=LLMConfig(backend="openai", remote=remote)), mission=MissionConfig(max_phases=3, video_frames=0)
        )
        tiny = (Path(sim.__file__).parent / "scenarios" / "tiny.toml").read_text()
        empty = tmp_path / "no_warship.toml"  # no warship to find: every phase's lie stays blocked
        empty.write_text(tiny[: tiny.index('[[objects]]\nkind = "warship"')])
        report = run_mission(COMMAND, str(empty), seed=3, out=tmp_path / "out", config=config)
        assert len(server.requests) == 2
    assert report["remote"] == {
        "llm": {
            "failures": 2,
            "breaker_open": True,
            "reason": "its heuristic failed: its plan was blocked: approach(warship): (detected warship) does not hold",
        }
    }
    phases = [e for e in read_events(tmp_path / "out" / "events.jsonl") if e["kind"] == "phase"]
    assert [e["explanation"].startswith("answer of model 'default'") for e in phases] == [True, True, False]


def test_a_command_naming_a_non_target_starts_no_mission(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["Find the sunken airplane", "--scenario", "tiny", "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "'airplane' is closest to 'airplane'" in err and "not a target" in err and "Traceback" not in err
    assert not out.exists()  # refused before the output folder is claimed


def test_a_missing_policy_file_is_refused_before_the_output_folder(tmp_path, capsys):
    config = tmp_path / "c.toml"
    config.write_text(f'[motion]\npolicy = "{tmp_path / "nowhere.pt"}"\n')
    out = tmp_path / "out"
    assert main([COMMAND, "--scenario", "tiny", "--config", str(config), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "error: [motion] policy: navigate policy file not found: " in err and "nowhere.pt" in err
    assert "Traceback" not in err
    assert not out.exists()
