"""A pilot command's object phrase and reference phrase, found by word classes alone (no model).

What a command asks for is its head noun phrase, so that an attribute ("sunken") never stands for
the thing it describes ("airplane"). The rule, word by word:

- Clauses end at punctuation and at "and", "then", "or", "but".
- A proximity word ("near", "close to", "beside", ...) starts the reference phrase, where to look;
  what follows that one phrase is back in the object's role ("near the reef there is a glider").
- Any other preposition ("in", "on", "from", "with", ...), and after a noun a relative word or
  participle ("that", "is", "lying", "seen"), start a description, which is ignored.
- A command verb ("find", "survey", ...) or "for" goes back to the object; a preposition right after
  a verb is its particle ("check on the glider").
- Determiners, pronouns, possessives, numbers and filler ("the", "my", "the ship's", "please", "-ly"
  adverbs) end a phrase: "the ship's bell" is a bell. Every other word belongs to a phrase, whose
  last word is its head.
- The object is the first clause's last object phrase before anything else is described: in
  "bake a cake" or "serch the warship" the words before it are a verb that is not listed here.
- Place words at the end of a phrase are no object ("the wreck site" is the wreck, "the area"
  alone names nothing); "of" after a word for a place, a part or a picture passes on ("the remains
  of the ship", "pictures of the reef").
- A command with no object phrase ("look around the reef") takes its first reference as the object.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

RELATIONS = (
    "near", "nearby", "close to", "next to", "beside", "besides", "by", "around", "alongside", "adjacent to",
    "beneath", "under", "underneath", "above", "over", "below", "behind", "among", "amid", "at", "on top of",
    "in front of",
)  # fmt: skip
RELATION = re.compile(r"\b(?:" + "|".join(sorted(RELATIONS, key=len, reverse=True)) + r")\b")
"""A proximity word: what follows it names the reference (also how the mission report judges one)."""


def _words(text: str) -> frozenset[str]:
    return frozenset(text.split())


_TOKEN = re.compile(r"[a-z0-9]+(?:['_-][a-z0-9]+)*|[,;:.!?()\[\]\"—–]")
_BREAKS = frozenset(',;:.!?()[]"—–') | {"and", "then", "or", "but", "so"}
_PREPOSITIONS = _words(
    "in inside within into on onto from off along across through throughout with without via past beyond "
    "toward towards during since until like against between upon outside opposite of"
)
RELATIVE = _words(
    "that which who whom whose where when while if because is are was were be been has have had "
    "lying resting sitting floating drifting located found seen spotted sighted reported deployed sunk last"
)
"""After a noun, words that start a description of it (a comma piece starting with one describes the last)."""
_VERBS = _words(
    "search find locate look survey inspect photograph report check explore scan map image examine investigate "
    "identify detect spot track seek hunt approach visit navigate go head move reach observe monitor study view "
    "watch record film capture document get bring show take tell help try start begin continue keep sweep patrol "
    "scout discover pinpoint verify confirm assess analyse analyze mark tag see come return drive sail dive swim "
    "steer proceed travel circle follow retrieve recover collect sample measure for"
)
_FILLER = _words(
    "a an the some any this these those my our your its their his her it them me us you i we he she they "
    "there here please kindly now again also too just only first all every each both another other same can "
    "could would will should must may might shall do does did let lets want need what how ok okay hey up out "
    "down to asap soon"
)
_INDEFINITE = _words("something anything everything nothing someone anyone somebody anybody")
PLACE_WORDS = _words(
    "area areas region zone vicinity surroundings site location position whereabouts seabed seafloor bottom"
)
"""Words for where something is: a phrase ending in them names what precedes them, or nothing."""
_PASSING = PLACE_WORDS | _words(
    "remains wreck wreckage debris hull piece pieces part parts rest picture pictures photo photos images "
    "video videos footage sign signs trace traces"
)


@dataclass(frozen=True)
class Phrase:
    """The content words of a noun phrase, its head last; `relation` is the proximity word before a reference."""

    words: tuple[str, ...]
    relation: str = ""

    @property
    def head(self) -> str:
        return self.words[-1]

    def spans(self, longest: int = 3) -> list[str]:
        """The 1- to `longest`-word spans that end at the head, the head alone first."""
        return [" ".join(self.words[-n:]) for n in range(1, min(longest, len(self.words)) + 1)]

    def __str__(self) -> str:
        return " ".join(self.words)


@dataclass(frozen=True)
class Parse:
    """A command's words, its object phrase and its reference phrase (None: it names none)."""

    words: tuple[str, ...]
    object: Phrase | None
    reference: Phrase | None


def tokens(command: str) -> list[str]:
    """Lower-case words and punctuation, a multiword proximity word one token."""
    text = command.lower().replace("’", "'").replace("_", " ")
    text = re.sub(r"\s-+\s|--", " , ", text)
    text = RELATION.sub(lambda m: m.group(0).replace(" ", "_"), text)
    return _TOKEN.findall(text)


def _kind(token: str, in_phrase: bool, after_verb: bool) -> str:
    if token in _BREAKS:
        return "break"
    if token.replace("_", " ") in RELATIONS:
        return "relation"
    if token in _PREPOSITIONS and after_verb:
        return "filler"
    if token == "of":
        return "of"
    if token in _PREPOSITIONS or (in_phrase and token in RELATIVE):
        return "description"
    if token in _VERBS:
        return "verb"
    adverb = len(token) >= 6 and token.endswith("ly")
    if token in _FILLER or token in RELATIVE or token.isdigit() or token.endswith("'s") or adverb:
        return "filler"
    return "indefinite" if token in _INDEFINITE else "word"


class _Reader:
    """The state of `parse`: the phrase being read, its role, and the phrases found so far."""

    def __init__(self) -> None:
        self.clauses: list[list[Phrase]] = [[]]
        self.references: list[Phrase] = []
        self.role, self.relation = "object", ""
        self.closed = False  # the clause's object is followed by a description: later phrases are not it
        self.words: list[str] = []
        self.held: list[str] = []  # a place or part word before "of", kept if nothing follows
        self.after_verb = False

    def end(self) -> None:
        words = self.words or self.held
        self.words, self.held = [], []
        while words and words[-1] in PLACE_WORDS:
            words = words[:-1]
        if not words:
            return
        if self.role == "reference":
            self.references.append(Phrase(tuple(words), self.relation.replace("_", " ")))
            self.role = "object"
        elif self.role == "object" and not self.closed:
            self.clauses[-1].append(Phrase(tuple(words)))

    def go(self, role: str) -> None:
        self.closed = self.closed or (role != "object" and bool(self.clauses[-1]))
        self.role = role

    def read(self, token: str) -> None:
        kind = _kind(token, bool(self.words), self.after_verb)
        self.after_verb = kind == "verb"
        if kind in ("word", "indefinite"):
            self.words.append(token)
            if kind == "indefinite":  # "something sunken": what follows describes it
                self.end()
                self.go("ignored")
        elif kind == "filler":
            if self.words:
                self.end()
        elif kind == "of" and self.words and self.words[-1] in _PASSING:
            self.held, self.words = self.words, []
        else:
            self.end()
            if kind == "break":
                self.clauses.append([])
                self.role, self.closed = "object", False
            elif kind == "relation":
                self.relation = token
                self.go("reference")
            else:
                self.go("object" if kind == "verb" else "ignored")


def parse(command: str) -> Parse:
    """The command's object and reference phrases, by the rule in the module docstring."""
    reader = _Reader()
    words = tokens(command)
    for token in words:
        reader.read(token)
    reader.end()
    words = [w for w in words if w[0].isalnum()]
    objects = next((c for c in reader.clauses if c), [])
    refs = reader.references
    if objects:
        return Parse(tuple(words), objects[-1], refs[0] if refs else None)
    return Parse(tuple(words), refs[0] if refs else None, refs[1] if len(refs) > 1 else None)
