"""The embedded offline LLM planner: sentence embeddings score where the command is most likely completed.

Steps (the paper's "Generalized LLM Planner"):
1. ground the command's target and reference (`grounding.py`);
2. if the target itself is in view (beside the reference, when the command names one), the heuristic
   is "Directly survey the <target>"; if only the reference is, "Approach the <reference>" (small
   targets such as a glider show only from close by, and the reference says where they are);
3. otherwise every candidate descriptor - objects and landscapes in view or in the semantic map, and
   each unexplored area - is scored by its best cosine similarity to the knowledge hints' `where`
   phrases (the reference's, when the command names one: "near coral reef" says where to look);
   an unseen area scores what an average landscape of the knowledge file would. Scores become
   probabilities by a softmax; the most probable descriptor is the heuristic, explained by its hint;
4. the heuristic is structured into s_init/s_goal text and parsed through the domain's parser.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from unified_planning.model import Problem

from oceanplan.config import LLMConfig
from oceanplan.llm.encoder import Encoder
from oceanplan.llm.grounding import Grounder, Grounding
from oceanplan.llm.heuristic import Heuristic, approach_text, explore_text, structured, survey_text
from oceanplan.llm.knowledge import Hint, Knowledge, check_against
from oceanplan.llm.semantic_map import SemanticMap, Sighting
from oceanplan.types import AREA_PHRASE, AREAS, SceneDescription, area_of

OPPOSITE = {"left": "right", "right": "left", "front": "back", "back": "front"}
ALONGSIDE = {"front": ("left", "right"), "back": ("left", "right"), "left": ("front", "back"),
             "right": ("front", "back")}
"""The areas that pass along an object close in an area, rather than into it."""
SEARCH_ORDER = ("left", "front", "right", "back")
"""Tie order among areas: turning left whenever the left is unexplored walks an expanding square."""
FOLLOW_ORDER = ("front", "left", "right", "back")
"""Tie order among areas of a favoured landscape: straight on covers the most new ground of it."""
# Below any real similarity difference: only breaks ties between equally scored unseen areas.
_TIE = 1e-3


@dataclass(frozen=True)
class Candidate:
    """One place the target may be: what describes it, its area, and the evidence behind its score."""

    descriptor: str
    area: str
    kind: str  # "landscape", "object", "unexplored", "revisit"
    score: float
    hint: str = ""
    phase: int = 0
    distance_m: float = 0.0
    """How far away a remembered landscape lies (0: in view now)."""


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
        self.grounder = Grounder(self.encoder, knowledge, self.config.ground_threshold)
        self.labels = {t.name: t.label for t in knowledge.targets}
        self._priors: dict[tuple[str, ...], float] = {}
        self.encoder.prefetch([h.where for t in knowledge.targets for h in t.hints]
                              + [kind for kind, _ in knowledge.landscapes] + list(self.labels.values()))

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
        mismatched = frozenset(o.area for o in in_view)
        candidates = self.candidates(g, scene, semantic_map, mismatched)
        probs = self._softmax([c.score for c in candidates])
        # Equal evidence is broken by the search pattern: straight on through a landscape the knowledge
        # favours (a canyon is followed), else an expanding square (keep the explored ground on the left).
        prior = self._prior(self._hints(g))
        order = FOLLOW_ORDER if max(c.score for c in candidates) > prior else SEARCH_ORDER
        ranked = sorted(zip(candidates, probs), key=lambda cp: (-round(float(cp[1]), 6), order.index(cp[0].area)))
        best = ranked[0][0]
        s_init, s_goal = explore_text(target, best.area, tuple(a for a in AREAS if a in semantic_map.explored))
        weak = best.kind in ("landscape", "object") and best.score < prior
        why = best.hint if best.hint and not weak else "no knowledge hint favours a seen place over an unseen one"
        return Heuristic(self._text(g, best, bool(mismatched), weak), target, structured(self.problem, s_init, s_goal),
                         best.area, ref, f"{why}; {g}", tuple((c.descriptor, float(p)) for c, p in ranked), self.name)

    def _survey(self, g: Grounding, seen) -> Heuristic:
        label = self.labels[g.target]
        s_init, s_goal = survey_text(g.target, approached=seen.position == "close")
        near = f" near the {self.labels[g.reference]}" if g.reference else ""
        return Heuristic(f"Directly survey the {label}", g.target, structured(self.problem, s_init, s_goal),
                         seen.area, g.reference,
                         f"the {label}{near} is in view ({seen.position}, confidence {seen.confidence:.2f}); {g}",
                         ((seen.text, 1.0),), self.name)

    def _approach(self, g: Grounding, seen) -> Heuristic:
        label, ref = self.labels[g.target], self.labels[g.reference]
        s_init, s_goal = approach_text(g.reference, g.target)
        return Heuristic(f"Approach the {ref} {AREA_PHRASE[seen.area]} to look for the {label} near it", g.target,
                         structured(self.problem, s_init, s_goal), seen.area, g.reference,
                         f"the {ref} is in view ({seen.position}, confidence {seen.confidence:.2f}) but no {label} "
                         f"near it yet; {g}", ((seen.text, 1.0),), self.name)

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

    def candidates(self, g: Grounding, scene: SceneDescription, semantic_map: SemanticMap,
                   mismatched: frozenset[str] = frozenset()) -> list[Candidate]:
        """Every place worth exploring, scored against the knowledge hints (see the module docstring)."""
        hints = self._hints(g)
        open_areas = [a for a in AREAS if a not in semantic_map.explored and a not in mismatched]
        if not open_areas:  # everything around was searched: allow a second look rather than stopping
            open_areas = [a for a in AREAS if a not in mismatched] or list(AREAS)
        out: list[Candidate] = []
        # a sighting from the last phase that this sweep does not repeat is worth one look back; older ones
        # had theirs (a false detection must not draw the vehicle back forever)
        recent = semantic_map.phase - 1
        revisit = [(s, self._area_now(s, scene)) for s in semantic_map.objects(g.target) if s.phase >= recent]
        revisit = [(s, area) for s, area in revisit if area not in mismatched]
        if revisit and g.reference is None:
            s, area = revisit[0]
            out.append(Candidate(f"where the {self.labels[g.target]} was seen {AREA_PHRASE[area]} in phase "
                                 f"{s.phase}", area, "revisit", s.confidence,
                                 f"the {self.labels[g.target]} was seen there in phase {s.phase}", s.phase))
        # in view: only open areas; remembered and unexplored: wherever they are, nearer ones first
        land = [d for d in scene.landscapes if d.distance_m > 0 or d.area in open_areas]
        cost = self.config.distance_cost / 100.0
        for d, (score, hint) in zip(land, self._match([d.kind for d in land], hints)):
            where = AREA_PHRASE[d.area] + (f", {d.distance_m:.0f} m away" if d.distance_m else "")
            out.append(Candidate(f"the {d.kind} {where}", d.area, "landscape", score - cost * d.distance_m, hint,
                                 d.seen_phase or semantic_map.phase, d.distance_m))
        objects = {(o.label, o.area): (semantic_map.phase, o.position == "close") for o in scene.objects}
        for s in reversed(semantic_map.objects()):
            if s.phase >= recent:
                objects.setdefault((s.name, self._area_now(s, scene)), (s.phase, s.position == "close"))
        # a close object is searched around, never driven into: along it, on a side where no view sees it
        # close (a wide view sees a close object in the next view's area too)
        blocked = {area for (_, area), (_, close) in objects.items() if close}
        objs = [(label, side, f"close {AREA_PHRASE[area]}, passing it {AREA_PHRASE[side]}", phase)
                if close else (label, area, AREA_PHRASE[area], phase)
                for (label, area), (phase, close) in objects.items() if label != g.target
                for side in (ALONGSIDE[area] if close else (area,))]
        objs = [o for o in objs if o[1] in open_areas and o[1] not in blocked]
        for (label, area, where, phase), (score, hint) in zip(objs, self._match(
                [self.labels.get(lb, lb.replace("_", " ")) for lb, *_ in objs], hints)):
            name = self.labels.get(label, label)
            out.append(Candidate(f"the {name} {where}", area, "object", score, hint, phase))
        described = {c.area for c in out if c.distance_m == 0.0}
        prior = self._prior(hints)
        for area in open_areas:
            if area not in described:
                bonus = _TIE if OPPOSITE[area] in mismatched else 0.0
                out.append(Candidate(f"the unexplored area {AREA_PHRASE[area]}", area, "unexplored", prior + bonus))
        return out

    @staticmethod
    def _area_now(sighting: Sighting, scene: SceneDescription) -> str:
        """Where an earlier sighting lies now: its view's compass heading against the current heading (the
        vehicle may have turned since; its area then is stale)."""
        if sighting.heading_deg is None or scene.heading_deg is None:
            return sighting.area
        return area_of(math.radians(sighting.heading_deg - scene.heading_deg))

    def _prior(self, hints: list[Hint]) -> float:
        """What an unseen area scores: the mean match of the knowledge file's landscape kinds (computed once
        per set of hints: the ranking and the candidates both ask, every phase)."""
        key = tuple(h.where for h in hints)
        if key not in self._priors:
            kinds = [kind for kind, _ in self.knowledge.landscapes]
            self._priors[key] = float(np.mean([score for score, _ in self._match(kinds, hints)])) if kinds else 0.0
        return self._priors[key]

    def _softmax(self, scores: list[float]) -> np.ndarray:
        z = np.asarray(scores) / max(self.config.temperature, 1e-6)
        e = np.exp(z - z.max())
        return e / e.sum()

    def _text(self, g: Grounding, best: Candidate, other: bool, weak: bool = False) -> str:
        label = self.labels[g.target]
        goal = f"the {'other ' if other else ''}{label}"
        if g.reference:
            goal += f" near the {self.labels[g.reference]}"
        area = f"the {best.area} area" if best.area != "front" else "the area in front"
        if best.kind == "revisit":
            return f"Return to {area}, where the {label} was seen in phase {best.phase}"
        if best.kind == "unexplored":
            return f"Search {area} for {goal}"
        if weak:  # what is around matches the knowledge worse than an unseen place would
            return f"Search {area} for {goal}: nothing around is where a {label} is likely to be"
        if best.kind == "object":
            return f"Search near {best.descriptor} for {goal}: {best.hint}"
        if g.reference:
            return f"Search {best.descriptor} for {goal}: {best.hint}"
        if best.distance_m:
            return f"Head for {best.descriptor}, seen in phase {best.phase}: {best.hint}"
        return f"Explore {best.descriptor}: {best.hint}"
