"""The embedded offline LLM planner: sentence embeddings score where the command is most likely completed.

Steps (the paper's "Generalized LLM Planner"):
1. ground the command's target and reference (`grounding.py`);
2. if the target itself is in view (beside the reference, when the command names one), the heuristic
   is "Directly survey the <target>"; if only the reference is, "Approach the <reference>" (small
   targets such as a glider show only from close by, and the reference says where they are);
3. otherwise the search goes to the best of the semantic map's places (oceanplan/map, ranked by the
   search strategy: most target probability per unit of travel time). The language model's part there
   is the prior: `prior_weights` scores each class a map cell may have - a landscape kind, a depth
   trend - by its best cosine similarity to the knowledge hints' `where` phrases (the reference's, when
   the command names one: "near coral reef" says where to look); the heuristic quotes the hint the
   chosen place's words match best (what it is, not how far: `Place.words`). A place where the map
   saw the target (with a reference: the reference) before comes first, until the vehicle is there: a
   compound command's later target, seen while the mission searched for an earlier one, is looked for
   there again;
4. the heuristic is structured into s_init/s_goal text and parsed through the domain's parser.
"""

from __future__ import annotations

import math
from collections import Counter

from unified_planning.model import Problem

from oceanplan.config import LLMConfig
from oceanplan.errors import InputError
from oceanplan.llm.encoder import Encoder
from oceanplan.llm.grounding import Grounder, Grounding
from oceanplan.llm.heuristic import Heuristic, approach_text, explore_text, structured, survey_text
from oceanplan.llm.knowledge import Hint, Knowledge, check_against
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.map.places import Place
from oceanplan.task.places import with_places
from oceanplan.types import AREA_PHRASE, SceneDescription

CLOSE_SECTOR_DEG = 45.0
"""A place whose bearing lies within this of a view that sees an object close is behind that object."""


RETURNED_M = 15.0
"""A remembered sighting this close, out of view, is no longer searched for there."""
MAX_RETURNS = 4
"""Phases that may head for one remembered sighting (a place the vehicle cannot reach is given up)."""


def _behind_close_object(place: Place, scene: SceneDescription) -> bool:
    """Whether the way to `place` leads through an object in view close by (views carry ENU headings)."""
    for o in scene.objects:
        if o.position == "close" and o.heading_deg is not None:
            compass = (90.0 - o.heading_deg) % 360.0
            if abs((place.bearing_deg - compass + 180.0) % 360.0 - 180.0) <= CLOSE_SECTOR_DEG:
                return True
    return False


def _remembered(g: Grounding, semantic_map: SemanticMap) -> Place | None:
    """Where the map saw what the command asks for, out of view now: the target itself, or with a reference
    the reference (a target seen elsewhere may be another one, the decoy by the wreck)."""
    wanted = g.reference or g.target
    return next((p for p in semantic_map.places if p.kind == "sighting" and p.label == wanted), None)


def target_names(problem: Problem) -> tuple[str, ...]:
    return tuple(o.name for o in problem.all_objects if o.type.name == "target")


class EmbeddedPlanner:
    """Command + scene + semantic map -> Heuristic, with all-MiniLM-L6-v2 as the language model."""

    name = "embedded"

    def __init__(self, problem: Problem, knowledge: Knowledge, config: LLMConfig | None = None) -> None:
        self.problem = problem
        self.knowledge = knowledge
        self.config = config or LLMConfig()
        check_against(knowledge, target_names(problem))
        self.encoder = Encoder(self.config.threads)
        self.grounder = Grounder(self.encoder, knowledge, self.config.ground_threshold, self.config.ground_margin)
        self.labels = {t.name: t.label for t in knowledge.targets}
        self._returns: Counter[tuple[str, str]] = Counter()
        """Phases sent to each (target, place) of a remembered sighting."""
        self.encoder.prefetch(
            [h.where for t in knowledge.targets for h in t.hints]
            + [kind for kind, _ in knowledge.landscapes]
            + list(self.labels.values())
        )

    @property
    def load_s(self) -> float:
        """Seconds the model took to load in its worker process (waits for it)."""
        return self.encoder.load_s

    def ground(self, command: str) -> Grounding:
        return self.grounder.ground(command)

    def plan(self, command: str, scene: SceneDescription, semantic_map: SemanticMap) -> Heuristic:
        g = self.ground(command)
        target, ref = g.target, g.reference
        in_view = scene.seen(target)
        refs = scene.seen(ref) if ref else ()
        near = any(o.position == "close" for o in refs)
        matching = scene.seen_near(target, ref)
        if matching:
            return self._survey(g, max(matching, key=lambda o: o.confidence))
        if refs and not near:
            return self._approach(g, max(refs, key=lambda o: o.confidence))
        return self._explore(g, scene, semantic_map, other=bool(in_view))

    def prior_weights(self, command: str, classes: tuple[str, ...]) -> dict[str, float]:
        """The knowledge prior of the belief map: each descriptor class a map cell may have (a landscape
        kind, a depth trend) scored by its best match to the hints of where the target lies, as weights
        exp((similarity - best) / temperature): the best-matching class weighs 1."""
        scores = [score for score, _ in self._match(list(classes), self._hints(self.ground(command)))]
        best = max(scores, default=0.0)
        t = max(self.config.prior_temperature, 1e-6)
        return {c: math.exp((sc - best) / t) for c, sc in zip(classes, scores)}

    def _explore(self, g: Grounding, scene: SceneDescription, semantic_map: SemanticMap, other: bool) -> Heuristic:
        """Nothing to survey in view: search the map's best place (most target probability per unit of travel
        time, as the search strategy ranked them), explained by the hint its words match best (they recur
        from phase to phase, its distance and probability do not: the encoder has them cached). A place
        beyond an object seen close is passed over for the next: navigate would drive into it."""
        places = semantic_map.unexplored() or semantic_map.places
        if not places:
            raise InputError("the semantic map offers no place to search", where="llm planner")
        best = next((p for p in places if not _behind_close_object(p, scene)), places[0])
        back = _remembered(g, semantic_map)
        if back is not None and back.distance_m > RETURNED_M and self._returns[g.target, back.name] < MAX_RETURNS:
            self._returns[g.target, back.name] += 1  # a few phases at most: it may have moved on
            best = back
        total = sum(max(p.score, 0.0) for p in places) or 1.0
        ranked = tuple((f"{p.name}: {p.text}", max(p.score, 0.0) / total) for p in places)
        score, hint = self._match([best.about], self._hints(g))[0]
        s_init, s_goal = explore_text(g.target, best.name, tuple(sorted(semantic_map.explored - {best.name})))
        label = self.labels[g.target]
        goal = f"the {'other ' if other else ''}{label}"
        if g.reference:
            goal += f" near the {self.labels[g.reference]}"
        text = f"Search {best.text} for {goal}" + (f": {hint}" if hint and best.kind != "waypoint" else "")
        problem = with_places(self.problem, [p.name for p in semantic_map.places])
        return Heuristic(
            text,
            g.target,
            structured(problem, s_init, s_goal),
            best.name,
            g.reference,
            f"{best.kind} place {best.name} holds probability {best.probability:.3f}, "
            f"{best.distance_m:.0f} m away (match {score:.2f}); {g}",
            ranked,
            self.name,
        )

    def _survey(self, g: Grounding, seen) -> Heuristic:
        label = self.labels[g.target]
        s_init, s_goal = survey_text(g.target, approached=seen.position == "close")
        near = f" near the {self.labels[g.reference]}" if g.reference else ""
        return Heuristic(
            f"Directly survey the {label}",
            g.target,
            structured(self.problem, s_init, s_goal),
            seen.area,
            g.reference,
            f"the {label}{near} is in view ({seen.position}, confidence {seen.confidence:.2f}); {g}",
            ((seen.text, 1.0),),
            self.name,
        )

    def _approach(self, g: Grounding, seen) -> Heuristic:
        assert g.reference is not None  # approached only when the reference is in view
        label, ref = self.labels[g.target], self.labels[g.reference]
        s_init, s_goal = approach_text(g.reference, g.target)
        return Heuristic(
            f"Approach the {ref} {AREA_PHRASE[seen.area]} to look for the {label} near it",
            g.target,
            structured(self.problem, s_init, s_goal),
            seen.area,
            g.reference,
            f"the {ref} is in view ({seen.position}, confidence {seen.confidence:.2f}) but no {label} near it yet; {g}",
            ((seen.text, 1.0),),
            self.name,
        )

    def _hints(self, g: Grounding) -> list[Hint]:
        """Where to look: the reference itself and its habitat when the command names one, else the target's."""
        if g.reference is None:
            return list(self.knowledge.target(g.target).hints)
        label = self.labels[g.reference]
        own = Hint(f"near a {label}", f"the command asks for the {self.labels[g.target]} near the {label}")
        return [own, *self.knowledge.target(g.reference).hints]

    def _match(self, subjects: list[str], hints: list[Hint]) -> list[tuple[float, str]]:
        if not subjects or not hints:
            return [(0.0, "")] * len(subjects)
        sims = self.encoder.similarity(subjects, [h.where for h in hints])
        return [(float(row.max()), hints[int(row.argmax())].text) for row in sims]
