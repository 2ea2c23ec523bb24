"""Flag 0, the mission's: the target is reported, so the mission is done."""

from __future__ import annotations

from collections.abc import Set

from oceanplan.replan.flags import Flag, Trigger
from oceanplan.types import Literal


def mission_done(state: Set[Literal], target: str, time_s: float) -> Trigger | None:
    if Literal("reported", (target,)) not in state:
        return None
    return Trigger(Flag.DONE, "mission_done", f"(reported {target}) holds", time_s)
