"""Parse a language model's answer into a validated task: JSON found amid chatter or code fences.

The answer must be one JSON object with string fields heuristic, target, s_init and s_goal; the
target must be a `target` object of the domain and the states pass the domain's own parser. Every
rejection is an InputError that quotes the offending token or names the missing field, so it can be
sent back to the model as is.

The answer comes from a remote model, so it is bounded before any JSON is decoded: at most
MAX_ANSWER_CHARS characters and MAX_JSON_DEPTH levels of `[`/`{` (counted outside JSON strings by one
linear scan from the first '{'). A valid answer nests one level, so the caps refuse only abuse, and no
answer can drive the recursive JSON decoder into a RecursionError; one that still slipped past the scan
is caught and refused the same way.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass

from unified_planning.model import Problem

from oceanplan.chat import MAX_JSON_DEPTH, check_answer_size, check_json_depth
from oceanplan.errors import InputError
from oceanplan.llm.heuristic import structured
from oceanplan.types import PlanningTask

FIELDS = ("heuristic", "target", "s_init", "s_goal")
_FENCE = re.compile(r"```[a-zA-Z]*\s*\n?(.*?)```", re.DOTALL)
WHERE = "llm answer"


@dataclass(frozen=True)
class Answer:
    heuristic: str
    target: str
    task: PlanningTask


def _snippet(text: str, at: int = 0) -> str:
    return text[max(at - 10, 0) : at + 30]


def extract_json(text: str) -> dict:
    """The first JSON object in `text`: a fenced block is preferred, else the first '{' that decodes."""
    if not text.strip():
        raise InputError(
            'the answer is empty; expected {"heuristic": ..., "target": ..., "s_init": ..., "s_goal": ...}', where=WHERE
        )
    check_answer_size(text, WHERE)
    check_json_depth(text, text.find("{"), WHERE)
    blocks = [m.group(1) for m in _FENCE.finditer(text)]
    decoder = json.JSONDecoder()
    first_error: json.JSONDecodeError | None = None
    for source in [*blocks, text]:
        start = source.find("{")
        while start != -1:
            try:
                value, _ = decoder.raw_decode(source, start)
            except json.JSONDecodeError as exc:
                first_error = first_error or exc
            except ValueError:  # a number of more digits than Python converts (sys.get_int_max_str_digits)
                raise InputError("the JSON holds a number too long to read", where=WHERE) from None
            except RecursionError:  # check_json_depth should make this unreachable
                raise InputError(f"JSON nested too deeply (at most {MAX_JSON_DEPTH} levels)", where=WHERE) from None
            else:
                if isinstance(value, dict):
                    return value
            start = source.find("{", start + 1)
    if first_error is not None:
        doc, pos = first_error.doc, first_error.pos
        raise InputError(
            f"invalid JSON at line {first_error.lineno} column {first_error.colno}: {first_error.msg} "
            f"(near {_snippet(doc, pos)!r})",
            where=WHERE,
        )
    raise InputError(
        f"no JSON object in the answer {_snippet(text)!r}; expected "
        '{"heuristic": ..., "target": ..., "s_init": ..., "s_goal": ...}',
        where=WHERE,
    )


def parse_answer(text: str, problem: Problem) -> Answer:
    """The model's answer as a validated Answer, or an InputError naming what is wrong."""
    data = extract_json(text)
    for key in FIELDS:
        if key not in data:
            raise InputError(f"the answer has no {key!r} field; expected fields: {', '.join(FIELDS)}", where=WHERE)
        if not isinstance(data[key], str):
            raise InputError(f"field {key!r} must be a string, got {data[key]!r}", where=WHERE)
    targets = [o.name for o in problem.all_objects if o.type.name == "target"]
    if data["target"] not in targets:
        raise InputError(f"unknown target {data['target']!r}; expected one of: {', '.join(targets)}", where=WHERE)
    if not data["heuristic"].strip():
        raise InputError(
            "field 'heuristic' is empty; expected a sentence such as 'Directly survey the warship'", where=WHERE
        )
    task = structured(problem, data["s_init"], data["s_goal"])
    if not any(data["target"] in lit.args for lit in task.s_goal):
        raise InputError(
            f"s_goal {data['s_goal']!r} does not mention the target {data['target']!r}; expected e.g. "
            f"(reported {data['target']})",
            where=WHERE,
        )
    return Answer(" ".join(data["heuristic"].split()), data["target"], task)
