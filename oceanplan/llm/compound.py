"""A pilot command split into its parts, one target each, and whether the pilot fixed their order (no model).

The words that join parts:

- in order: "then", "and then", "after that", "afterwards", "followed by", ";", "X before Y", and
  "X after Y" (Y first); a leading "before X, Y" is Y first, a leading "after X, Y" is X first;
- in any order: "and", "as well as", "along with" ("both X and Y"): the mission chooses the order;
- "or", "either", "nor": alternatives, which a pilot must choose between: `Split.alternative` says so,
  and the grounder refuses the command;
- a comma or a dash: a list ("survey the warship, the reef and the glider"). A comma piece without an
  object of its own belongs to its neighbour: a reference before the object ("near the reef, find the
  glider"), a description after it ("find the glider, which lies near the reef"), or a pronoun ("the
  warship - go survey it"). "Between X and Y" keeps its "and".

Any sequencing word makes the whole command ordered, in the order the words give; parts joined by
"and" then keep the order they are written in, which is one of the orders the pilot allowed. A list
of commas alone is read in order too: a pilot listing "survey the warship, find the glider" means
that order as often as not, and an order the pilot did not ask for is one the command allows.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from oceanplan.llm.phrases import RELATIVE, parse, tokens

_JOINS = (
    (r";", "then"),
    (r"\band then\b|\band after that\b|\bafter that\b|\bafterwards\b|\bthen\b|\bfollowed by\b", "then"),
    (r"\bbefore\b", "before"),
    (r"\bafter\b", "after"),
    (r"\band\b|\bas well as\b|\balong with\b", "and"),
    (r"\bor\b|\beither\b|\bnor\b", "or"),
    (r",|\s[-—–]+\s|[—–]|--", "comma"),
)
_JOIN = re.compile("|".join(f"(?P<{kind}{i}>{pattern})" for i, (pattern, kind) in enumerate(_JOINS)), re.IGNORECASE)
_STRENGTH = {"comma": 0, "and": 1, "or": 2, "after": 3, "before": 3, "then": 3}
"""When joins follow each other with nothing between ("and, after that,"), the strongest stands for them."""
SEQUENCING = frozenset({"then", "before", "after"})
_PARTICIPLES = ("ed", "en")
"""A comma piece starting with a past participle ("sunken near the reef") describes what came before; one
starting with a gerund is a command ("surveying the warship"), unless a relative word ("lying")."""


@dataclass(frozen=True)
class Split:
    """The command's parts in the order they are to be done, whether that order is the pilot's, and
    whether some parts are alternatives ("or")."""

    parts: tuple[str, ...]
    ordered: bool
    alternative: bool = False


def _own_object(piece: str) -> bool:
    """Whether the piece names an object of its own: not only a reference or a pronoun, and not a
    description of what came before ("which lies near the reef", "sunken by the wreck", "lying there")."""
    words = tokens(piece)
    if not words or words[0] in RELATIVE or (len(words[0]) > 4 and words[0].endswith(_PARTICIPLES)):
        return False
    found = parse(piece).object
    return found is not None and not found.relation


def _join(chunks: list[str], joins: list[tuple[str, str]], i: int) -> None:
    """Merge chunk i into chunk i - 1 across the join between them, as the command wrote it."""
    chunks[i - 1] = f"{chunks[i - 1]}{joins[i - 1][1]}{chunks[i]}".strip()
    del chunks[i], joins[i - 1]


def _chunks(command: str) -> tuple[list[str], list[tuple[str, str]], str]:
    """The text between joins, the joins (kind, text as written) between them, and a leading
    "before"/"after" ("" if none); a join with nothing on one side is folded into its neighbour."""
    chunks, joins, start = [], [], 0
    for m in _JOIN.finditer(command):
        chunks.append(command[start : m.start()])
        joins.append(((m.lastgroup or "").rstrip("0123456789"), m.group()))
        start = m.end()
    chunks.append(command[start:])
    lead = ""
    while len(chunks) > 1 and not chunks[0].strip():  # "Before you find the glider, ..."
        kind, _ = joins.pop(0)
        lead = kind if kind in ("before", "after") else lead
        del chunks[0]
    while len(chunks) > 1 and not chunks[-1].strip():
        del chunks[-1], joins[-1]
    i = 1
    while i < len(chunks) - 1:  # two joins in a row ("and, after that,"): the stronger stands for both
        if chunks[i].strip():
            i += 1
            continue
        joins[i - 1] = max(joins[i - 1], joins[i], key=lambda j: _STRENGTH[j[0]])
        del chunks[i], joins[i]
    return chunks, joins, lead


def split(command: str) -> Split:
    """The command's parts, in the order they are to be done, by the rules of the module docstring."""
    chunks, joins, lead = _chunks(command)
    i = 1
    while i < len(chunks):  # "between the reef and the wreck" is one place
        if joins[i - 1][0] == "and" and re.search(r"\bbetween\b(?!.*\band\b)", chunks[i - 1], re.IGNORECASE):
            _join(chunks, joins, i)
        else:
            i += 1
    merged = True
    while merged and len(chunks) > 1:  # a comma piece without an object belongs to its neighbour
        merged = False
        for i, chunk in enumerate(chunks):
            if _own_object(chunk):
                continue
            if i > 0 and joins[i - 1][0] == "comma":
                _join(chunks, joins, i)
            elif i + 1 < len(chunks) and joins[i][0] == "comma":
                _join(chunks, joins, i + 1)
            else:
                continue
            merged = True
            break
    if lead and joins and joins[0][0] == "comma":  # "before X, Y" is Y first; "after X, Y" is X first
        joins[0] = ("after" if lead == "before" else "then", joins[0][1])
    elif lead:
        chunks[0] = f"{lead} {chunks[0]}"
    chunks = [c.strip() for c in chunks]
    kinds = [kind for kind, _ in joins]
    ordered = bool(SEQUENCING.intersection(kinds)) or ("comma" in kinds and "and" not in kinds)
    order = _order(len(chunks), kinds) if ordered else list(range(len(chunks)))
    return Split(tuple(chunks[k] for k in order), ordered and len(chunks) > 1, "or" in kinds)


def _order(n: int, kinds: list[str]) -> list[int]:
    """The pieces' indices in an order every join allows, the written order where joins allow any."""
    before: dict[int, set[int]] = {k: set() for k in range(n)}  # k: the pieces that must come before it
    for i, kind in enumerate(kinds, start=1):
        if kind == "after":
            before[i - 1].add(i)
        elif kind != "and":
            before[i].add(i - 1)
    order: list[int] = []
    while len(order) < n:
        order.append(min(k for k in range(n) if k not in order and before[k] <= set(order)))
    return order
