"""A mission's planners never read the truth: the world's oracle members raise while it runs.

Only the report's success judgement may read them, and `run_mission` judges after `Mission.run()`
returned, when the guard is lifted. The `oracle` search strategy and perception backend read the
truth by design (they are the lower bounds); the default config runs neither.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import pytest

from oceanplan.mission.__main__ import run_mission
from oceanplan.mission.loop import Mission
from sim.world import ORACLE_MEMBERS, OceanWorld

COMMAND = "Search the aborted warship"


class OracleTouched(AssertionError):
    """An oracle member of the world was read or called while the guard was on."""


@contextmanager
def oracle_guard(world: OceanWorld) -> Iterator[list[str]]:
    """Within it, every oracle member of this world raises; the names touched are also collected, in
    case something on the way catches the error."""
    touched: list[str] = []

    def refuse(name: str):
        def raising(*args, **kwargs):
            touched.append(name)
            raise OracleTouched(f"OceanWorld.{name} touched during the mission")

        return raising

    base = type(world)
    members = {
        name: property(refuse(name)) if isinstance(getattr(base, name), property) else refuse(name)
        for name in ORACLE_MEMBERS
    }
    world.__class__ = type(f"Guarded{base.__name__}", (base,), members)
    try:
        yield touched
    finally:
        world.__class__ = base


def test_the_guard_covers_every_oracle_member_and_lifts():
    world = OceanWorld("tiny")
    try:
        with oracle_guard(world) as touched:
            for name in ORACLE_MEMBERS:
                with pytest.raises(OracleTouched):
                    member = getattr(world, name)
                    member()
        assert touched == list(ORACLE_MEMBERS)
        assert world.ground_truth().objects and len(world.trajectory)
    finally:
        world.close()


def test_a_default_mission_reads_no_truth_until_it_is_judged(tmp_path, monkeypatch):
    run, seen = Mission.run, []

    def guarded(mission: Mission):
        with oracle_guard(mission.world) as touched:
            outcome = run(mission)
        seen.extend(touched)
        return outcome

    monkeypatch.setattr(Mission, "run", guarded)
    report = run_mission(COMMAND, "tiny", seed=3, out=tmp_path)
    assert seen == []
    assert report["success"] and report["verified"], report["end_detail"]
