"""The embedded offline LLM planner: sentence embeddings score where the command is most likely completed.

Steps (the paper's "Generalized LLM Planner"):
1. ground the command's target and reference (`grounding.py`);
2. if the target itself is in view (beside the reference, when the command names one), the heuristic
   is "Directly survey the <target>";
3. otherwise every candidate descriptor - objects and landscapes in view or in the semantic map, and
   each unexplored area - is scored by its best cosine similarity to the knowledge hints' `where`
   phrases (the reference's, when the command names one: "near coral reef" says where to look);
   an unseen area scores what an average landscape of the knowledge file would. Scores become
   probabilities by a softmax; the most probable descriptor is the heuristic, explained by its hint;
4. the heuristic is structured into s_init/s_goal text and parsed through the domain's parser.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from unified_planning.model import Problem

from oceanplan.config import LLMConfig
from oceanplan.llm.encoder import Encoder
from oceanplan.llm.grounding import Grounder, Grounding
from oceanplan.llm.heuristic import Heuristic, explore_text, structured, survey_text
from oceanplan.llm.knowledge import Hint, Knowledge, check_against
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.types import AREA_PHRASE, AREAS, SceneDescription

OPPOSITE = {"left": "right", "right": "left", "front": "back", "back": "front"}
SEARCH_ORDER = ("left", "front", "right", "back")
"""Tie order among areas: turning left whenever the left is unexplored walks an expanding square."""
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
        self.load_s = self.encoder.load_s
        self.grounder = Grounder(self.encoder, knowledge, self.config.ground_threshold)
        self.labels = {t.name: t.label for t in knowledge.targets}
        self.encoder.embed([h.where for t in knowledge.targets for h in t.hints]
                           + [kind for kind, _ in knowledge.landscapes] + list(self.labels.values()))

    def ground(self, command: str) -> Grounding:
        return self.grounder.ground(command)

    def plan(self, command: str, scene: SceneDescription, semantic_map: SemanticMap) -> Heuristic:
        g = self.ground(command)
        target, ref = g.target, g.reference
        in_view = scene.seen(target)
        ref_areas = {o.area for o in scene.objects if o.label == ref}
        matching = [o for o in in_view if ref is None or o.area in ref_areas]
        if matching:
            return self._survey(g, max(matching, key=lambda o: o.confidence))
        mismatched = frozenset(o.area for o in in_view)
        candidates = self.candidates(g, scene, semantic_map, mismatched)
        probs = self._softmax([c.score for c in candidates])
        # Equal evidence is broken by an expanding-square search: keep the explored ground on the left.
        ranked = sorted(zip(candidates, probs),
                        key=lambda cp: (-round(float(cp[1]), 6), SEARCH_ORDER.index(cp[0].area)))
        best = ranked[0][0]
        s_init, s_goal = explore_text(target, best.area, tuple(a for a in AREAS if a in semantic_map.explored))
        why = best.hint or "no knowledge hint favours a seen place over an unseen one"
        return Heuristic(self._text(g, best, bool(mismatched)), target, structured(self.problem, s_init, s_goal),
                         best.area, ref, f"{why}; {g}", tuple((c.descriptor, float(p)) for c, p in ranked), self.name)

    def _survey(self, g: Grounding, seen) -> Heuristic:
        label = self.labels[g.target]
        s_init, s_goal = survey_text(g.target, approached=seen.position == "close")
        near = f" near the {self.labels[g.reference]}" if g.reference else ""
        return Heuristic(f"Directly survey the {label}", g.target, structured(self.problem, s_init, s_goal),
                         seen.area, g.reference,
                         f"the {label}{near} is in view ({seen.position}, confidence {seen.confidence:.2f}); {g}",
                         ((seen.text, 1.0),), self.name)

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
        revisit = [s for s in semantic_map.objects(g.target) if s.area not in mismatched]
        if revisit and g.reference is None:
            s = revisit[0]
            out.append(Candidate(f"where the {self.labels[g.target]} was seen {AREA_PHRASE[s.area]} in phase "
                                 f"{s.phase}", s.area, "revisit", s.confidence,
                                 f"the {self.labels[g.target]} was seen there in phase {s.phase}", s.phase))
        landscapes = {a: (s.name, s.phase) for a, s in semantic_map.landscapes().items()}
        landscapes.update({d.area: (d.kind, semantic_map.phase) for d in scene.landscapes})
        land = [(a, kind, phase) for a, (kind, phase) in landscapes.items() if a in open_areas]
        for (area, kind, phase), (score, hint) in zip(land, self._match([k for _, k, _ in land], hints)):
            out.append(Candidate(f"the {kind} {AREA_PHRASE[area]}", area, "landscape", score, hint, phase))
        objects = {(o.label, o.area): semantic_map.phase for o in scene.objects}
        for s in reversed(semantic_map.objects()):
            objects.setdefault((s.name, s.area), s.phase)
        objs = [(label, area, phase) for (label, area), phase in objects.items()
                if label != g.target and area in open_areas]
        for (label, area, phase), (score, hint) in zip(objs, self._match(
                [self.labels.get(lb, lb.replace("_", " ")) for lb, _, _ in objs], hints)):
            name = self.labels.get(label, label)
            out.append(Candidate(f"the {name} {AREA_PHRASE[area]}", area, "object", score, hint, phase))
        described = {c.area for c in out}
        prior = self._prior(hints)
        for area in open_areas:
            if area not in described:
                bonus = _TIE if OPPOSITE[area] in mismatched else 0.0
                out.append(Candidate(f"the unexplored area {AREA_PHRASE[area]}", area, "unexplored", prior + bonus))
        return out

    def _prior(self, hints: list[Hint]) -> float:
        """What an unseen area scores: the mean match of the knowledge file's landscape kinds."""
        kinds = [kind for kind, _ in self.knowledge.landscapes]
        if not kinds:
            return 0.0
        return float(np.mean([score for score, _ in self._match(kinds, hints)]))

    def _softmax(self, scores: list[float]) -> np.ndarray:
        z = np.asarray(scores) / max(self.config.temperature, 1e-6)
        e = np.exp(z - z.max())
        return e / e.sum()

    def _text(self, g: Grounding, best: Candidate, other: bool) -> str:
        label = self.labels[g.target]
        goal = f"the {'other ' if other else ''}{label}"
        if g.reference:
            goal += f" near the {self.labels[g.reference]}"
        area = f"the {best.area} area" if best.area != "front" else "the area in front"
        if best.kind == "revisit":
            return f"Return to {area}, where the {label} was seen in phase {best.phase}"
        if best.kind == "unexplored":
            return f"Search {area} for {goal}"
        if best.kind == "object":
            return f"Search near {best.descriptor} for {goal}: {best.hint}"
        if g.reference:
            return f"Search {best.descriptor} for {goal}: {best.hint}"
        return f"Explore {best.descriptor}: {best.hint}"
