"""A compound command end to end on the shipped Mission 2 at its own seed: both targets reported in the
command's order, over one map, one report section each, flag 0 once, after the last (about 40 s)."""

from __future__ import annotations

import pytest

from oceanplan.mission.__main__ import main, run_mission
from oceanplan.mission.events import read_events

COMMAND = "Find the glider near the coral reef, then survey the warship"


def test_a_compound_mission_reports_both_targets_in_order(tmp_path):
    report = run_mission(COMMAND, "mission2", out=tmp_path)
    assert report["success"] and report["ordered"], report["end_detail"]
    glider, warship = report["goals"]
    assert (glider["goal"], glider["target"], glider["reference"]) == (
        "Find the glider near the coral reef",
        "glider",
        "coral_reef",
    )
    assert (warship["target"], warship["reference"]) == ("warship", None)
    assert report["unreported"] == [] and all(g["reported"] and g["verified"] for g in (glider, warship))
    assert glider["started_s"] < glider["reported_s"] <= warship["started_s"] < warship["reported_s"]
    for g in (glider, warship):  # photos and a report record per target
        assert len(g["photos"]) == 3 and all(p.startswith(f"photos/{g['target']}_") for p in g["photos"])
        assert (tmp_path / g["record"]).is_file()
    assert report["replans"]["0"] == 1 and report["collisions"] == 0

    events = read_events(tmp_path / "events.jsonl")
    outline = next(e for e in events if e["kind"] == "outline")
    missions = [m for m in outline["methods"] if m.startswith("mission_")]
    assert missions == ["mission_search(glider)", "mission_search(warship)"]  # mission(t1), then mission(t2)
    assert [e["target"] for e in events if e["kind"] == "goal_reported"] == ["glider", "warship"]
    done = [e for e in events if e["kind"] == "flag" and e["flag"] == "0"]
    assert len(done) == 1 and done[0]["sim_time_s"] == warship["reported_s"]
    turned = [e for e in events if e["kind"] == "flag" and e["cause"] == "goal_reported"]
    assert len(turned) == 1 and turned[0]["sim_time_s"] == glider["reported_s"]
    # one map for both: the warship seen at the start is remembered when its turn comes, coverage only grows
    phases = [e for e in events if e["kind"] == "phase"]
    first_warship = next(e for e in phases if e["goal"] == "survey the warship")
    assert "phase 1: object warship" in first_warship["semantic_map"]
    covered = [e["belief"]["covered_ha"] for e in phases]
    assert covered == sorted(covered)


@pytest.mark.parametrize(
    ("command", "fragment"),
    [
        ("survey the warship, then find the airplane", "part 2 of 2 of the command"),
        ("survey the warship or the glider", "joins its targets with 'or'"),
        ("find the glider near the reef and the glider by the wreck", "both name the glider"),
    ],
)
def test_a_refused_compound_command_starts_no_mission(tmp_path, capsys, command, fragment):
    out = tmp_path / "out"
    assert main([command, "--scenario", "mission2", "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert fragment in err and "Traceback" not in err
    assert not out.exists()  # refused before the output folder is claimed
