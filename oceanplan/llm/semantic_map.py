"""The semantic map M_t: what has been seen where, and which areas have been explored.

Immutable: `update` returns the next map, so each phase's map can be logged and compared. It lets the
planner avoid re-exploring an area and steer toward where a target, or an object the knowledge file
relates to it, was seen before (the paper's "glider next to the warship" example).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from oceanplan.errors import InputError
from oceanplan.types import AREA_PHRASE, AREAS, SceneDescription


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
        return f"phase {self.phase}: {self.kind} {self.name.replace('_', ' ')} {where} " \
               f"(confidence {self.confidence:.2f}{heading})"


@dataclass(frozen=True)
class SemanticMap:
    """Sightings in the order they were made, and the areas explored so far."""

    sightings: tuple[Sighting, ...] = ()
    explored: frozenset[str] = frozenset()
    phase: int = 0

    def update(self, scene: SceneDescription, explored: Iterable[str] = ()) -> SemanticMap:
        """The map after one more phase: the scene's sightings appended, `explored` areas added."""
        phase = self.phase + 1
        new = [Sighting(phase, "object", o.label, o.area, o.confidence,
                        scene.heading_deg if o.heading_deg is None else o.heading_deg, o.position)
               for o in scene.objects]
        new += [Sighting(phase, "landscape", d.kind, d.area, d.confidence, scene.heading_deg)
                for d in scene.landscapes if d.distance_m == 0.0]  # remembered ones are sightings already
        areas = frozenset(explored)
        unknown = sorted(areas - set(AREAS))
        if unknown:
            raise InputError(f"unknown area {unknown[0]!r}; expected one of: {', '.join(AREAS)}", where="semantic map")
        return SemanticMap(self.sightings + tuple(new), self.explored | areas, phase)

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

    def unexplored(self) -> tuple[str, ...]:
        return tuple(a for a in AREAS if a not in self.explored)

    def relations(self) -> tuple[str, ...]:
        """'A glider is near the warship on the right': objects seen together in one area and phase."""
        lines = []
        for i, a in enumerate(self.sightings):
            for b in self.sightings[i + 1:]:
                if a.kind == b.kind == "object" and a.phase == b.phase and a.area == b.area and a.name != b.name:
                    lines.append(f"A {b.name.replace('_', ' ')} is near the {a.name.replace('_', ' ')} "
                                 f"{AREA_PHRASE[a.area]} (phase {a.phase})")
        return tuple(dict.fromkeys(lines))

    def __str__(self) -> str:
        lines = [f"semantic map after phase {self.phase}:"]
        lines += [f"  {s}" for s in self.sightings] or ["  nothing seen yet"]
        lines += [f"  {r}" for r in self.relations()]
        lines.append(f"  explored: {', '.join(a for a in AREAS if a in self.explored) or 'none'}")
        return "\n".join(lines)
