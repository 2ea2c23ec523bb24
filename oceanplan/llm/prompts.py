"""Prompts for chat models: the domain, the knowledge file, the paper's query-response examples.

The examples' s_init/s_goal are built by the same functions as the embedded backend's, so both
backends structure heuristics alike.
"""

from __future__ import annotations

import json

from openai.types.chat import ChatCompletionMessageParam, ChatCompletionUserMessageParam
from unified_planning.model import Problem

from oceanplan.llm.heuristic import explore_text, survey_text
from oceanplan.llm.knowledge import Knowledge
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.types import SceneDescription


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


EXAMPLES = (
    (
        "Command: Search the aborted warship\nObjects in view: a warship center-far\nLandscapes in view: none",
        _answer("Directly survey the warship", "warship", survey_text("warship")),
    ),
    (
        "Command: Search the coral reef\nObjects in view: none\n"
        "Landscapes in view: a bright plain on the left; a dark rocky hill on the right",
        _answer(
            "Explore the bright plain on the left: coral reefs grow on bright shallow plains with ample sunlight",
            "coral_reef",
            explore_text("coral_reef", "left"),
        ),
    ),
    (
        "Command: Search the glider near coral reef\nObjects in view: a warship right-far; a glider right-far\n"
        "Landscapes in view: none",
        _answer(
            "Search the left area for the other glider near the coral reef", "glider", explore_text("glider", "left")
        ),
    ),
)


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
    for query, response in EXAMPLES:
        out += [{"role": "user", "content": query}, {"role": "assistant", "content": response}]
    out.append({"role": "user", "content": user_prompt(command, scene, semantic_map)})
    return out


def correction(error: Exception) -> ChatCompletionUserMessageParam:
    return {
        "role": "user",
        "content": f"That answer was rejected: {error}. Reply again with only the JSON object, "
        "using only the predicates and objects listed.",
    }
