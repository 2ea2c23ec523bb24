"""A scripted navigate controller from the laser alone: the baseline beside the DQN and the
``[motion] policy = "scripted"`` fallback of the navigate executor.

It sees only what the forward laser says about the next few metres: climb when the seabed is close
ahead, turn away when climbing has not cleared it, turn back toward the reference heading once the
way is clear. It cannot tell which side a pass is on — that is what the camera policy learns.
"""

from __future__ import annotations

from dataclasses import dataclass

TURN_LEFT, TURN_RIGHT, FORWARD, UP = 0, 1, 2, 3


@dataclass
class ScriptedNavigator:
    """Call :meth:`act` once per control input with the current laser reading; one instance per episode."""

    block_m: float = 7.0
    """Laser range under which the way ahead counts as blocked."""
    max_climbs: int = 3
    """Climbs tried against one obstacle before turning."""
    turns_per_side: int = 3
    """Turns (30 degrees each) to one side before trying the other."""
    offset: int = 0
    climbs: int = 0
    side: int = 1
    clear_steps: int = 0

    def act(self, laser_range_m: float, laser_hit: bool) -> int:
        if laser_hit and laser_range_m < self.block_m:
            self.clear_steps = 0
            if self.climbs < self.max_climbs:
                self.climbs += 1
                return UP
            if abs(self.offset) >= self.turns_per_side and self.offset * self.side > 0:
                self.side = -self.side
            self.offset += self.side
            return TURN_LEFT if self.side > 0 else TURN_RIGHT
        self.clear_steps += 1
        if self.offset != 0 and self.clear_steps > 2:
            self.climbs = 0
            back = TURN_RIGHT if self.offset > 0 else TURN_LEFT
            self.offset -= 1 if self.offset > 0 else -1
            return back
        return FORWARD
