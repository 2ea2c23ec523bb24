"""The event log survives a kill: every event written before it is readable."""

from __future__ import annotations

import json
import math
import subprocess
import sys
import textwrap
import time

import pytest

from oceanplan.mission.events import EventLog, read_events


def test_events_are_plain_json_with_sequence_and_time(tmp_path):
    with EventLog(tmp_path / "events.jsonl") as log:
        log.write("phase", 1.5, heuristic="Directly survey the warship", plan=("approach(warship)",))
    (event,) = read_events(tmp_path / "events.jsonl")
    assert event == {
        "seq": 0,
        "kind": "phase",
        "sim_time_s": 1.5,
        "heuristic": "Directly survey the warship",
        "plan": ["approach(warship)"],
    }


def test_an_earlier_log_is_never_truncated_and_lines_are_strict_json(tmp_path):
    path = tmp_path / "events.jsonl"
    with EventLog(path) as log:
        log.write("phase", 2.0, budget=math.nan, drift=[1.0, math.inf])
    before = path.read_bytes()
    with pytest.raises(FileExistsError):
        EventLog(path)
    assert path.read_bytes() == before
    line = json.loads(before, parse_constant=lambda name: pytest.fail(f"{name} in the log"))
    assert line["budget"] is None and line["drift"] == [1.0, None]


def test_a_killed_writer_leaves_a_readable_log(tmp_path):
    path = tmp_path / "events.jsonl"
    script = textwrap.dedent(f"""
        import time
        from pathlib import Path
        from oceanplan.mission.events import EventLog
        log = EventLog(Path({str(path)!r}))
        for i in range(10**6):
            log.write("tick", i * 0.1, i=i)
            time.sleep(0.001)
    """)
    proc = subprocess.Popen([sys.executable, "-c", script])
    deadline = time.time() + 20
    while (not path.exists() or len(read_events(path)) < 20) and time.time() < deadline:
        time.sleep(0.05)
    proc.kill()
    proc.wait()
    events = read_events(path)
    assert len(events) >= 20
    assert [e["seq"] for e in events] == list(range(len(events)))


def test_the_judge_reads_a_commands_reference_by_name():
    from oceanplan.mission.report import command_reference

    assert command_reference("Search the glider near coral reef") == "coral_reef"
    assert command_reference("inspect the wreck beside the underwater glider") == "glider"
    assert command_reference("Search the aborted warship") is None


def test_a_full_disk_costs_the_later_events_never_the_mission(tmp_path, monkeypatch, caplog):
    log = EventLog(tmp_path / "events.jsonl")
    log.write("mission", 0.0)
    real = log._file.write

    def full(text: str) -> int:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(log._file, "write", full)
    with caplog.at_level("WARNING", "oceanplan.mission"):
        events = [log.write("phase", float(t)) for t in range(1, 4)]
    assert [e["seq"] for e in events] == [1, 2, 3] and log.count == 4 and log.lost == 3
    assert caplog.text.count("No space left on device") == 1  # warned once
    monkeypatch.setattr(log._file, "write", real)
    log.close()
    assert [e["seq"] for e in read_events(tmp_path / "events.jsonl")] == [0]
