"""The reference-image question-answer prompt for a vision chat model, and the validation of its answers.

As in the paper, the model sees reference images of each object with the answer for each (what, and in
which position category), then the current frame, and answers in JSON:

    {"objects": [{"label": "glider", "position": "right-far", "confidence": 0.8}],
     "landscapes": [{"kind": "bright plain", "area": "left"}]}

Answers may come wrapped in chatter or code fences; every label, position, kind and area is checked,
and the first bad token is named in the error that is sent back to the model. Before any JSON is
decoded the answer is bounded: at most MAX_ANSWER_CHARS characters and MAX_JSON_DEPTH levels of `[`/`{`
(outside JSON strings, one linear scan), so a remote model cannot drive the recursive decoder into a
RecursionError; a valid answer nests three levels.
"""

from __future__ import annotations

import base64
import json
import re

import cv2
import numpy as np
from openai.types.chat import ChatCompletionContentPartParam, ChatCompletionMessageParam, ChatCompletionUserMessageParam

from oceanplan.chat import MAX_JSON_DEPTH, check_answer_size, check_json_depth
from oceanplan.errors import InputError
from oceanplan.perception.classes import close_m, object_classes
from oceanplan.perception.geometry import category
from oceanplan.perception.landscape import KIND_WORDS, THIRDS
from oceanplan.perception.references import References, ReferenceView
from oceanplan.types import POSITIONS, LandscapeDescriptor, Observation, SceneDescription, object_name


def system(classes: tuple[str, ...]) -> str:
    """The system prompt for a model that tells `classes` apart."""
    return (
        "You are the vision module of an autonomous underwater vehicle. You look at one camera image and say "
        f"which of these objects it shows: {', '.join(c.replace('_', ' ') for c in classes)}; {_SYSTEM}"
    )


_SYSTEM = (
    "for each, its position relative to the vehicle: 'close' if it is near (it fills a large part of the image), "
    "otherwise 'left-far', 'right-far', 'center-far', 'top-far' or 'bottom-far' by where it appears in the image. "
    "Also describe the landscape in the left, front and right of the view as one of: "
    f"{', '.join(KIND_WORDS.values())}. "
    'Answer with JSON only: {"objects": [{"label": ..., "position": ..., "confidence": 0..1}], '
    '"landscapes": [{"kind": ..., "area": "left"|"front"|"right"}]}. '
    "Report only objects you can see; an empty list is a valid answer."
)
QUESTION = "Which objects does this image show, where, and what is the landscape?"
_FENCE = re.compile(r"```(?:json)?\s*(.*?)```", re.S)


def data_url(rgb: np.ndarray, size: int) -> str:
    """A PNG data URL of the frame resized to size x size."""
    image = cv2.resize(rgb, (size, size), interpolation=cv2.INTER_AREA if rgb.shape[1] > size else cv2.INTER_NEAREST)
    ok, png = cv2.imencode(".png", cv2.cvtColor(image, cv2.COLOR_RGB2BGR))
    if not ok:
        raise ValueError("could not encode the frame as PNG")
    return "data:image/png;base64," + base64.b64encode(png.tobytes()).decode()


SEABED_NOTE = (
    "The second image is the same view looking down at the seabed: describe the landscapes in its "
    "left, front and right thirds, and report an object only it shows as bottom-far (it lies below)."
)


def _user(
    rgb: np.ndarray, size: int, text: str = QUESTION, seabed: np.ndarray | None = None
) -> ChatCompletionUserMessageParam:
    """A question on one frame, or on a frame and its seabed frame (then the landscapes come from that)."""
    frames = [rgb] if seabed is None else [rgb, seabed]
    text = text if seabed is None else f"{text} {SEABED_NOTE}"
    content: list[ChatCompletionContentPartParam] = [{"type": "text", "text": text}]
    content += [{"type": "image_url", "image_url": {"url": data_url(f, size)}} for f in frames]
    return {"role": "user", "content": content}


def reference_examples(refs: References, per_class: int = 2) -> list[ReferenceView]:
    """For each class its nearest and its farthest reference view on the plain (up to `per_class`)."""
    chosen = []
    for kind in refs.names:
        views = sorted((v for v in refs.of(kind) if v.landscape == "plain"), key=lambda v: v.distance_m)
        chosen += [views[0], views[-1]][:per_class]
    return chosen


def messages(
    refs: References, rgb: np.ndarray, size: int, seabed: np.ndarray | None = None
) -> list[ChatCompletionMessageParam]:
    """System prompt, one question-answer pair per reference example, then the question on `rgb` (and on its
    `seabed` frame, when given, for the landscapes)."""
    out: list[ChatCompletionMessageParam] = [{"role": "system", "content": system(refs.names)}]
    for view in reference_examples(refs):
        answer = {
            "objects": [
                {
                    "label": view.kind.replace("_", " "),
                    "position": category(close_m(refs.classes, view.kind), view.bbox, refs.frame, view.distance_m),
                    "confidence": 1.0,
                }
            ],
            "landscapes": [{"kind": KIND_WORDS[view.landscape], "area": a} for a in ("left", "front", "right")],
        }
        out += [
            _user(view.rgb, size, f"Reference image. {QUESTION}"),
            {"role": "assistant", "content": json.dumps(answer)},
        ]
    out.append(_user(rgb, size, seabed=seabed))
    return out


def correction(error: InputError) -> ChatCompletionUserMessageParam:
    return {"role": "user", "content": f"That answer was rejected: {error}. Answer again with the JSON only."}


def redact(messages_: list[dict]) -> str:
    """The messages as JSON for the log, each image replaced by a short placeholder."""
    text = json.dumps(messages_)
    return re.sub(r"data:image/png;base64,[A-Za-z0-9+/=]+", "<png>", text)


def _json_object(text: str) -> dict:
    check_answer_size(text, "vision answer")
    fenced = _FENCE.search(text)
    body = fenced.group(1) if fenced else text
    start = body.find("{")
    if start < 0:
        raise InputError(f"no JSON object in the answer {text[:80]!r}", where="vision answer")
    check_json_depth(body, start, "vision answer")
    try:
        value, _ = json.JSONDecoder().raw_decode(body[start:])
    except json.JSONDecodeError as exc:
        raise InputError(f"malformed JSON ({exc.msg} at column {exc.colno})", where="vision answer") from None
    except ValueError:  # a number of more digits than Python converts (sys.get_int_max_str_digits)
        raise InputError("the JSON holds a number too long to read", where="vision answer") from None
    except RecursionError:  # check_json_depth should make this unreachable
        raise InputError(f"JSON nested too deeply (at most {MAX_JSON_DEPTH} levels)", where="vision answer") from None
    if not isinstance(value, dict):
        raise InputError("the answer is not a JSON object", where="vision answer")
    return value


def _confidence(item: dict) -> float:
    value = item.get("confidence", 1.0)
    if isinstance(value, bool) or not isinstance(value, int | float) or not 0.0 <= value <= 1.0:
        raise InputError(f"confidence {value!r} is not a number within [0, 1]", where="vision answer")
    return float(value)


def _items(answer: dict, key: str) -> list[dict]:
    items = answer.get(key, [])
    if not isinstance(items, list) or not all(isinstance(i, dict) for i in items):
        raise InputError(f"{key!r} must be a list of objects", where="vision answer")
    return items


_KINDS = {**{v: v for v in KIND_WORDS.values()}, **KIND_WORDS}
_AREA_WORDS = {"left": "left", "right": "right", "front": "front", "ahead": "front", "center": "front"}
_PHRASE = dict(THIRDS)


def parse_answer(text: str, heading_deg: float | None = None, classes: tuple[str, ...] = ()) -> SceneDescription:
    """A validated SceneDescription from the model's answer, whose labels are `classes` (empty: the shipped
    knowledge file's targets); InputError names the first bad token."""
    known = classes or tuple(c.name for c in object_classes())
    answer = _json_object(text)
    objects: dict[str, Observation] = {}
    for item in _items(answer, "objects"):
        label = object_name(str(item.get("label", "")))
        if label not in known:
            raise InputError(
                f"unknown object label {item.get('label')!r}; expected one of: {', '.join(known)}",
                where="vision answer",
            )
        position = str(item.get("position", "")).lower()
        if position not in POSITIONS:
            raise InputError(
                f"unknown position {item.get('position')!r}; expected one of: {', '.join(POSITIONS)}",
                where="vision answer",
            )
        objects.setdefault(label, Observation(label, position, _confidence(item), heading_deg))
    landscapes = []
    for item in _items(answer, "landscapes"):
        kind = _KINDS.get(str(item.get("kind", "")).lower().strip())
        if kind is None:
            raise InputError(
                f"unknown landscape {item.get('kind')!r}; expected one of: {', '.join(KIND_WORDS.values())}",
                where="vision answer",
            )
        area = _AREA_WORDS.get(str(item.get("area", "")).lower())
        if area is None:
            raise InputError(f"unknown area {item.get('area')!r}; expected left, front or right", where="vision answer")
        landscapes.append(LandscapeDescriptor(kind, area, f"a {kind} {_PHRASE[area]}", _confidence(item)))
    return SceneDescription(tuple(objects.values()), tuple(landscapes), heading_deg)
