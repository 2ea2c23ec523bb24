"""A command's goals: its parts (`compound.split`), each grounded with the same refusing care as one command.

A pilot who typed two targets and sees one of them read as another must never find out from the
report, so the whole command is refused (UngroundableCommand: exit 2, before a mission starts) when:

- its parts are alternatives ("survey the warship or the glider"): which one is meant is the pilot's
  choice, not the planner's;
- any part is refused by `Grounder.ground` ("find the warship then the airplane"): the error names the
  part and why, as for a single command;
- two parts name the same target class ("the warship and the frigate", "the glider near the reef and
  the glider by the wreck"): a mission reports one object of each class, so the second part would
  only repeat the first report, and a pilot who meant two objects would be told both were found.
  A command thus has at most one part per target class of the knowledge file.

A command of one part is grounded as written: the single-target path, unchanged.
"""

from __future__ import annotations

from dataclasses import dataclass

from oceanplan.llm.compound import split
from oceanplan.llm.grounding import Grounder, Grounding, UngroundableCommand


@dataclass(frozen=True)
class Goal:
    """One part of a command: its words and, when a model grounded it, its target and reference."""

    text: str
    grounding: Grounding | None = None

    @property
    def target(self) -> str:
        """The part's target class; "" until a planner names it (no model grounded the command)."""
        return self.grounding.target if self.grounding else ""


@dataclass(frozen=True)
class Command:
    """A pilot command's goals in the order they are to be done; `ordered` when the pilot fixed that
    order ("then"), else the mission chooses it ("and")."""

    text: str
    parts: tuple[Goal, ...]
    ordered: bool

    @property
    def compound(self) -> bool:
        return len(self.parts) > 1

    def as_dict(self) -> dict:
        return {
            "command": self.text,
            "ordered": self.ordered,
            "parts": [
                {"part": g.text, "target": g.target, "reference": g.grounding.reference if g.grounding else None}
                for g in self.parts
            ],
        }


def split_goals(command: str) -> Command:
    """The goals by their words alone (for the backends without the embedding model): the parts and their
    order, alternatives refused; each part's target is the planner's to name."""
    found = split(command)
    if found.alternative:
        raise UngroundableCommand(
            f"cannot ground the command {command!r}: it joins its targets with 'or', and which one is meant is "
            "the pilot's choice; name one, or join them with 'and' (the mission chooses the order) or 'then'",
            where="llm",
        )
    parts = found.parts if len(found.parts) > 1 else (command,)
    return Command(command, tuple(Goal(p) for p in parts), found.ordered)


def ground_goals(command: str, grounder: Grounder) -> Command:
    """The goals, each part grounded; raises UngroundableCommand as the module docstring says."""
    words = split_goals(command)
    if not words.compound:
        return Command(command, (Goal(command, grounder.ground(command)),), False)
    goals: list[Goal] = []
    for k, part in enumerate(words.parts, start=1):
        try:
            grounding = grounder.ground(part.text)
        except UngroundableCommand as exc:
            raise UngroundableCommand(
                f"part {k} of {len(words.parts)} of the command {command!r} is refused: "
                + str(exc).removeprefix("llm: "),
                where="llm",
            ) from None
        twin = next((g for g in goals if g.target == grounding.target), None)
        if twin is not None:
            label = grounder.labels[grounding.target]
            raise UngroundableCommand(
                f"cannot ground the command {command!r}: {twin.text!r} and {part.text!r} both name the {label}; "
                "a mission reports one object of each kind, so a second part for it would only repeat the first",
                where="llm",
            )
        goals.append(Goal(part.text, grounding))
    return Command(command, tuple(goals), words.ordered)
