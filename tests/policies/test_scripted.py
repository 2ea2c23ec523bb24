"""The scripted laser navigator's rules."""

from __future__ import annotations

from policies.scripted import FORWARD, TURN_LEFT, TURN_RIGHT, UP, ScriptedNavigator

CLEAR, BLOCKED = (20.0, False), (3.0, True)


def test_forward_when_clear_climb_then_turn_when_blocked():
    nav = ScriptedNavigator(max_climbs=2)
    assert nav.act(*CLEAR) == FORWARD
    assert [nav.act(*BLOCKED) for _ in range(3)] == [UP, UP, TURN_LEFT]


def test_turns_back_to_the_reference_heading_once_clear():
    nav = ScriptedNavigator(max_climbs=0)
    assert [nav.act(*BLOCKED) for _ in range(2)] == [TURN_LEFT, TURN_LEFT]
    actions = [nav.act(*CLEAR) for _ in range(6)]
    assert actions == [FORWARD, FORWARD, TURN_RIGHT, TURN_RIGHT, FORWARD, FORWARD]
    assert nav.offset == 0


def test_tries_the_other_side_after_turns_per_side():
    nav = ScriptedNavigator(max_climbs=0, turns_per_side=2)
    assert [nav.act(*BLOCKED) for _ in range(4)] == [TURN_LEFT, TURN_LEFT, TURN_RIGHT, TURN_RIGHT]
