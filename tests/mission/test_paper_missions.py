"""The paper's Missions 1 and 2 end to end on the embedded defaults, at each scenario's own seed."""

from __future__ import annotations

import pytest

from oceanplan.mission.__main__ import run_mission


@pytest.mark.parametrize(
    ("command", "scenario", "cue"),
    [
        ("Search the aborted warship", "mission1", "narrow canyon"),  # the knowledge: wrecks lie in canyons
        ("Search the glider near coral reef", "mission2", "bright plain"),  # reefs grow on sunlit plains
    ],
)
def test_paper_mission_succeeds_following_the_knowledge_cue(tmp_path, command, scenario, cue):
    report = run_mission(command, scenario, out=tmp_path)
    assert report["success"] and report["verified"], report["end_detail"]
    assert report["collisions"] == 0
    heuristics = [p["heuristic"] for p in report["phases"]]
    assert any(cue in h for h in heuristics), heuristics  # the search followed the XML hint
    assert heuristics[-1].startswith("Directly survey the")
