"""Flag 0, the mission's: the target is reported, and no other goal of the command is open: the mission is done."""

from __future__ import annotations

from collections.abc import Sequence, Set

from oceanplan.replan.flags import Flag, Trigger
from oceanplan.types import Literal


def mission_done(state: Set[Literal], target: str, time_s: float, others: Sequence[str] = ()) -> Trigger | None:
    """Flag 0 once `target` is reported and `others` (the command's open goals' targets) is empty."""
    if Literal("reported", (target,)) not in state or others:
        return None
    return Trigger(Flag.DONE, "mission_done", f"(reported {target}) holds", time_s)
