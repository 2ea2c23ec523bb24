"""Prompts for chat models: the domain, the knowledge file, three query-response examples.

The examples are made-up situations, one per decision the planner makes (survey a target in view; pick a
place by memory and knowledge; pass over an object that lacks what the command places it by), and none is a
shipped mission's command or scene: examples taken from the missions would hand the model the answers it is
measured on (tests/llm/test_prompts.py checks both). Their queries are written by `user_prompt`, the live
prompt's own function, and their s_init/s_goal by the embedded backend's templates, so both backends
structure heuristics alike.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

from openai.types.chat import ChatCompletionMessageParam, ChatCompletionUserMessageParam
from unified_planning.model import Problem

from oceanplan.llm.heuristic import explore_text, survey_text
from oceanplan.llm.knowledge import Knowledge
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.map.places import Place
from oceanplan.types import LandscapeDescriptor, Observation, SceneDescription


def _domain(problem: Problem) -> str:
    preds = []
    for f in problem.fluents:
        params = " ".join(f"?{p.name} - {p.type}" for p in f.signature)
        preds.append(f"({f.name}{' ' + params if params else ''})")
    types = sorted({o.type.name for o in problem.all_objects})
    objects = [f"{t}: {', '.join(o.name for o in problem.all_objects if o.type.name == t)}" for t in types]
    actions = ", ".join(a.name for a in problem.actions)
    return f"Predicates: {' '.join(preds)}\nObjects: {'; '.join(objects)}\nActions: {actions}"


def _knowledge(knowledge: Knowledge) -> str:
    lines = []
    for t in knowledge.targets:
        about = "; ".join(part for part in (t.description, *(h.text for h in t.hints)) if part)
        lines.append(f"- {t.name} ({t.label}; also called {', '.join(t.synonyms) or 'nothing else'}): {about}")
    lines += [f"- seabed: {kind}, {text}" for kind, text in knowledge.landscapes]
    return "\n".join(lines)


def _answer(heuristic: str, target: str, texts: tuple[str, str]) -> str:
    return json.dumps({"heuristic": heuristic, "target": target, "s_init": texts[0], "s_goal": texts[1]})


def _place(name: str, text: str, kind: str = "frontier") -> Place:
    """A candidate place as the map offers it; only its name and words reach the prompt."""
    return Place(name, 0.0, 0.0, kind, 0.0, 0.0, 0.0, 0.0, text)


def _view(objects: tuple[Observation, ...], landscape: str, area: str) -> SceneDescription:
    return SceneDescription(objects, (LandscapeDescriptor(landscape, area),))


@dataclass(frozen=True)
class Example:
    """One made-up phase: what the pilot typed, what the vehicle sees and remembers, and the answer."""

    command: str
    scene: SceneDescription
    semantic_map: SemanticMap
    answer: str

    @property
    def query(self) -> str:
        return user_prompt(self.command, self.scene, self.semantic_map)


def _example(
    command: str,
    scene: SceneDescription,
    places: tuple[Place, ...],
    answer: str,
    earlier: tuple[SceneDescription, ...] = (),
    explored: tuple[str, ...] = (),
) -> Example:
    """An example whose semantic map holds the `earlier` phases' scenes, then this one's with its places."""
    semantic_map = SemanticMap()
    for seen in earlier:
        semantic_map = semantic_map.update(seen)
    return Example(command, scene, semantic_map.update(scene, places, explored), answer)


CANYON = (
    "an unexplored narrow canyon on deepening seabed about 260 m north-west, 1.5 ha, 2.6 % of the target probability"
)
EXAMPLES = (
    _example(
        "Inspect the coral reef",
        _view((Observation("coral_reef", "center-far", 0.86),), "bright plain", "front"),
        (
            _place(
                "region_6_9", "a partly explored bright plain about 30 m north, 0.5 ha, 9.4 % of the target probability"
            ),
            _place(
                "region_5_8", "an unexplored dark rocky hill about 60 m west, 1 ha, 0.6 % of the target probability"
            ),
        ),
        _answer("Directly survey the coral reef", "coral_reef", survey_text("coral_reef")),
    ),
    _example(
        "Find the lost sea glider",
        _view((), "dark rocky hill", "front"),
        (
            _place("region_14_2", "the warship seen (confidence 0.78) about 90 m south-east", "sighting"),
            _place(
                "region_10_6",
                "an unexplored bright plain about 120 m north-west, 2 ha, 2.1 % of the target probability",
            ),
            _place("region_12_5", "a dark rocky hill about 40 m north, 0.5 ha, 0.3 % of the target probability"),
        ),
        _answer(
            "Search the warship seen about 90 m south-east for the glider: gliders are often deployed near wrecks "
            "and ships to monitor them",
            "glider",
            explore_text("glider", "region_14_2", ("region_12_5",)),
        ),
        earlier=(_view((Observation("warship", "right-far", 0.78),), "dark rocky hill", "right"),),
        explored=("region_12_5",),
    ),
    _example(
        "Look for the shipwreck with a glider beside it",
        _view((Observation("warship", "left-far", 0.74),), "bright plain", "left"),
        (
            _place("region_3_12", CANYON),
            _place("region_6_10", "the warship seen (confidence 0.74) about 40 m west", "sighting"),
        ),
        _answer(
            f"The warship in view has no glider beside it: search {CANYON} for another warship: warships and wrecks "
            "lie on the dark deep seabed and at the bottom of canyons",
            "warship",
            explore_text("warship", "region_3_12"),
        ),
    ),
)
"""Made-up phases, none a shipped mission's (see the module docstring)."""


def system_prompt(problem: Problem, knowledge: Knowledge) -> str:
    return (
        "You are the planner of an autonomous underwater vehicle. Given a pilot's command and what the "
        "vehicle sees, give the most probable way to achieve the command (a plan heuristic) and structure it "
        "as a symbolic initial state s_init and goal s_goal for a task planner.\n"
        f"{_domain(problem)}\n"
        "Use only these predicates and objects; write literals like (detected warship) or "
        "(not (approached warship)). To search an area, make (explored AREA) part of s_goal; an area listed as "
        "explored cannot be navigated into again.\n"
        f"Marine knowledge:\n{_knowledge(knowledge)}\n"
        'Answer with one JSON object only: {"heuristic": "...", "target": "...", "s_init": "...", "s_goal": "..."}.'
    )


def user_prompt(command: str, scene: SceneDescription, semantic_map: SemanticMap) -> str:
    objects = "; ".join(o.text for o in scene.objects) or "none"
    landscapes = "; ".join(d.text for d in scene.landscapes) or "none"
    return f"Command: {command}\nObjects in view: {objects}\nLandscapes in view: {landscapes}\n{semantic_map}"


def messages(
    problem: Problem, knowledge: Knowledge, command: str, scene: SceneDescription, semantic_map: SemanticMap
) -> list[ChatCompletionMessageParam]:
    out: list[ChatCompletionMessageParam] = [{"role": "system", "content": system_prompt(problem, knowledge)}]
    for example in EXAMPLES:
        out += [{"role": "user", "content": example.query}, {"role": "assistant", "content": example.answer}]
    out.append({"role": "user", "content": user_prompt(command, scene, semantic_map)})
    return out


def correction(error: Exception) -> ChatCompletionUserMessageParam:
    return {
        "role": "user",
        "content": f"That answer was rejected: {error}. Reply again with only the JSON object, "
        "using only the predicates and objects listed.",
    }
