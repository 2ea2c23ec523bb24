"""The semantic map M_t as the LLM planner reads it: what was seen, and the places worth searching.

Immutable: `update` returns the next map, so each phase's map can be logged and compared. The numbers
live in the georeferenced belief map (oceanplan/map): coverage, landscape and depth belief, target
probability. This is its language side: the sightings in the order they were made (the paper's "a
glider is near the warship on the right"), and this phase's candidate places, each a named patch of
seabed described in words ("an unexplored narrow canyon about 300 m north-east, 2 ha").
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from oceanplan.map.places import Place
from oceanplan.types import AREA_PHRASE, SceneDescription


@dataclass(frozen=True)
class Sighting:
    """One thing seen in one phase: an object (a domain target) or a landscape kind, in an area."""

    phase: int
    kind: str  # "object" or "landscape"
    name: str
    area: str
    confidence: float
    heading_deg: float | None = None
    position: str = ""

    def __str__(self) -> str:
        where = self.position or AREA_PHRASE[self.area]
        heading = "" if self.heading_deg is None else f", heading {self.heading_deg:.0f} deg"
        return (
            f"phase {self.phase}: {self.kind} {self.name.replace('_', ' ')} {where} "
            f"(confidence {self.confidence:.2f}{heading})"
        )


@dataclass(frozen=True)
class SemanticMap:
    """Sightings in the order they were made, this phase's places (best first) and those explored."""

    sightings: tuple[Sighting, ...] = ()
    explored: frozenset[str] = frozenset()
    """Names of this phase's places whose ground the cameras have covered."""
    phase: int = 0
    places: tuple[Place, ...] = ()
    """Candidate places (PDDL area objects of this phase), best first by the search strategy."""

    def update(
        self, scene: SceneDescription, places: Iterable[Place] = (), explored: Iterable[str] = ()
    ) -> SemanticMap:
        """The map after one more phase: the scene's sightings appended, this phase's places and those explored."""
        phase = self.phase + 1
        new = [
            Sighting(
                phase,
                "object",
                o.label,
                o.area,
                o.confidence,
                scene.heading_deg if o.heading_deg is None else o.heading_deg,
                o.position,
            )
            for o in scene.objects
        ]
        new += [
            Sighting(phase, "landscape", d.kind, d.area, d.confidence, scene.heading_deg)
            for d in scene.landscapes
            if d.distance_m == 0.0
        ]  # remembered ones are sightings already
        return SemanticMap(self.sightings + tuple(new), frozenset(explored), phase, tuple(places))

    def objects(self, name: str | None = None) -> tuple[Sighting, ...]:
        """Object sightings, newest first (optionally of one class)."""
        return tuple(s for s in reversed(self.sightings) if s.kind == "object" and name in (None, s.name))

    def landscapes(self) -> dict[str, Sighting]:
        """The latest landscape seen in each area."""
        latest: dict[str, Sighting] = {}
        for s in self.sightings:
            if s.kind == "landscape":
                latest[s.area] = s
        return latest

    def unexplored(self) -> tuple[Place, ...]:
        return tuple(p for p in self.places if p.name not in self.explored)

    def relations(self) -> tuple[str, ...]:
        """'A glider is near the warship on the right': objects seen together in one area and phase, each pair
        once with the earlier sighting as the reference, in the order the sightings were made. Only sightings
        of one (phase, area) are paired: a long mission holds thousands, one view a few."""
        groups: dict[tuple[int, str], list[Sighting]] = {}
        members: list[tuple[Sighting, list[Sighting], int]] = []  # a sighting, its group, its index there
        for s in self.sightings:
            if s.kind == "object":
                group = groups.setdefault((s.phase, s.area), [])
                members.append((s, group, len(group)))
                group.append(s)
        lines = [
            f"A {b.name.replace('_', ' ')} is near the {a.name.replace('_', ' ')} "
            f"{AREA_PHRASE[a.area]} (phase {a.phase})"
            for a, group, at in members
            for b in group[at + 1 :]
            if b.name != a.name
        ]
        return tuple(dict.fromkeys(lines))

    def __str__(self) -> str:
        lines = [f"semantic map after phase {self.phase}:"]
        lines += [f"  {s}" for s in self.sightings] or ["  nothing seen yet"]
        lines += [f"  {r}" for r in self.relations()]
        lines += ["places to search (PDDL areas), best first:"]
        lines += [f"  {p.name}: {p.text}" + (" (explored)" if p.name in self.explored else "") for p in self.places]
        if not self.places:
            lines.append("  none")
        return "\n".join(lines)
