"""Ground a command's target and reference: the head noun of each phrase, judged by embedding similarity.

`phrases.parse` finds the object phrase ("the sunken *airplane*") and the reference phrase, the
place to look ("near the coral *reef*"). Each head is embedded with the 1-3 word spans that end at
it ("reef", "coral reef") and compared with every target's names and synonyms, and with the
knowledge file's non-target things. A pilot's worst outcome is a confident report of the wrong
object, so the grounder refuses rather than guesses:

1. The head alone decides. It grounds the target it matches best when that similarity reaches
   `[llm] ground_threshold` and neither another target nor a non-target comes within
   `[llm] ground_margin` of it: "the airplane" is refused (a non-target), and so is a near-tie of
   two targets (ambiguous; both are named).
2. The longer spans only support the head: they may raise its score ("aborted warship" 1.00) but
   never pick another target, and one closer to a non-target than to the head's target refuses
   it ("the airplane wreck" is no warship). An attribute never grounds a target by itself: a word
   the names use only as one ("sunken" of "sunken ship") is no head ("the airplane sunken by the reef").
3. A head that matches nothing (no target and no non-target reaches the threshold) is read as the
   known name it is spelled like ("warshp", "glidr": difflib ratio >= 0.8, same first letter, five
   letters or more; a non-target name wins a tie), or grounded by a span whose other words name a
   target ("the coral colony"); else it is refused as unknown ("my keys").
4. The reference is judged by the same rules. One that is no known target refuses the command too:
   the reference says which of several objects is meant (Mission 2's glider near the reef, not the
   one by the wreck), so searching without it could report the wrong one.

A refusal raises UngroundableCommand (an InputError: exit 2 from every CLI) naming the phrase, why,
and the known targets closest to its head.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from typing import NoReturn

import numpy as np

from oceanplan.config import LLMConfig
from oceanplan.errors import InputError
from oceanplan.llm.encoder import Encoder
from oceanplan.llm.knowledge import Knowledge, load_knowledge
from oceanplan.llm.phrases import Phrase, parse

SPELLING_RATIO = 0.8
"""Least difflib ratio at which an unknown head is read as the known name it is spelled like."""
SPELLING_MIN_LETTERS = 5
"""Shorter words have too many real neighbours ("coal" is one letter from "coral") to be read as typos."""


class UngroundableCommand(InputError):
    """The command's object or reference is no target the knowledge file describes, or is ambiguous."""


@dataclass(frozen=True)
class Grounding:
    """The command's target, the reference it should be near, and the evidence for each."""

    command: str
    target: str
    span: str
    score: float
    reference: str | None = None
    reference_span: str = ""
    reference_score: float = 0.0
    runner_up: str = ""
    """The target's closest rival for the head: another target's name or a non-target thing."""
    runner_up_score: float = 0.0
    typed: str = ""
    """The head as typed, when it was read as a known name by its spelling ("warshp")."""

    def __str__(self) -> str:
        typed = f" (typed {self.typed!r})" if self.typed else ""
        text = f"grounded {self.span!r}{typed} as {self.target} ({self.score:.2f})"
        if self.reference:
            text += f", {self.reference_span!r} as {self.reference} ({self.reference_score:.2f})"
        return text


@dataclass(frozen=True)
class _Verdict:
    """A phrase's target (or why there is none) and the known targets by similarity to its head."""

    closest: tuple[tuple[str, float], ...]
    target: str = ""
    span: str = ""
    score: float = 0.0
    rival: str = ""
    rival_score: float = 0.0
    typed: str = ""
    why: str = ""


class Grounder:
    """Target classes and their names, embedded once; `ground(command)` is cached per command."""

    def __init__(self, encoder: Encoder, knowledge: Knowledge, threshold: float, margin: float = 0.05) -> None:
        self.encoder = encoder
        self.threshold, self.margin = threshold, margin
        self.targets = knowledge.names()
        self.labels = {t.name: t.label for t in knowledge.targets}
        self.names: list[str] = []
        owner: list[int] = []
        for k, t in enumerate(knowledge.targets):
            for name in (t.label, *t.synonyms):
                self.names.append(name.lower())
                owner.append(k)
        self._owner = np.array(owner)
        self.others = [o.lower() for o in knowledge.others]
        heads = {n.split()[-1]: self.targets[k] for n, k in zip(self.names, owner)}
        self._nouns: dict[str, str] = {o.split()[-1]: "" for o in self.others} | heads
        """The head noun of every name, with the target it names ("" for a non-target)."""
        self._attributes = {w for n in self.names for w in n.split()[:-1]} - set(self._nouns)
        encoder.prefetch(self.names + self.others)
        self._cache: dict[str, Grounding] = {}

    def ground(self, command: str) -> Grounding:
        """The command's target and reference; raises UngroundableCommand when either is refused."""
        cached = self._cache.get(command)
        if cached is not None:
            return cached
        parsed = parse(command)
        known = ", ".join(self.labels.values())
        if parsed.object is None:
            what = "names no object to look for" if parsed.words else "has no words to ground"
            raise UngroundableCommand(f"the command {command!r} {what}; known targets: {known}", where="llm")
        target = self._judge(parsed.object)
        if target.why:
            self._refuse(command, f"its object {str(parsed.object)!r}", target)
        reference = self._judge(parsed.reference) if parsed.reference else None
        if parsed.reference and reference and reference.why:
            where = f"its reference {str(parsed.reference)!r} (after {parsed.reference.relation!r})"
            self._refuse(command, where, reference, "; a reference must be a known target too")
        if reference is not None and reference.target == target.target:
            reference = None
        grounding = Grounding(
            command,
            target.target,
            target.span,
            target.score,
            reference.target if reference else None,
            reference.span if reference else "",
            reference.score if reference else 0.0,
            target.rival,
            target.rival_score,
            target.typed,
        )
        if len(self._cache) > 10_000:
            self._cache.clear()
        self._cache[command] = grounding
        return grounding

    def _scores(self, spans: list[str]) -> tuple[np.ndarray, np.ndarray, list[str]]:
        """Per span: the best similarity to each target's names, to any non-target, and that non-target."""
        sims = self.encoder.similarity(spans, self.names)
        per_target = np.stack([sims[:, self._owner == k].max(axis=1) for k in range(len(self.targets))], axis=1)
        if not self.others:
            return per_target, np.full(len(spans), -1.0), [""] * len(spans)
        rivals = self.encoder.similarity(spans, self.others)
        return per_target, rivals.max(axis=1), [self.others[int(j)] for j in rivals.argmax(axis=1)]

    def _judge(self, phrase: Phrase, typed: str = "") -> _Verdict:
        """The phrase's target by its head, or why it has none (rules 1-3 of the module docstring)."""
        words = phrase.words
        while len(words) > 1 and words[-1] in self._attributes:
            words = words[:-1]
        phrase = Phrase(words, phrase.relation)
        spans = phrase.spans()
        t, o, thing = self._scores(spans)
        order = np.argsort(-t[0], kind="stable")
        closest = tuple((self.labels[self.targets[k]], float(t[0, k])) for k in order[:3])
        x, best = int(order[0]), float(t[0, order[0]])
        second = float(t[0, order[1]]) if len(order) > 1 else -1.0
        label, head = self.labels[self.targets[x]], spans[0]
        if phrase.head in self._attributes:
            return _Verdict(closest, why=f"{head!r} describes a target but names no object")
        if max(best, o[0]) < self.threshold:
            spelt = "" if typed else self._spelling(head)
            if spelt:
                return self._judge(Phrase((*words[:-1], spelt), phrase.relation), typed=head)
            return self._compound(spans, t, o, thing, closest) or _Verdict(
                closest,
                why=f"{head!r} matches no target and no known thing: its closest target, the {label}, "
                f"scores only {best:.2f} (threshold {self.threshold:.2f})",
            )
        if o[0] >= best - self.margin:
            near = "is closest to" if o[0] >= best else f"is within {self.margin:.2f} of"
            return _Verdict(closest, why=f"{head!r} {near} {thing[0]!r} ({o[0]:.2f}), which is not a target")
        if second >= best - self.margin:
            other = self.labels[self.targets[int(order[1])]]
            return _Verdict(
                closest,
                why=f"{head!r} is ambiguous: the {label} ({best:.2f}) and the {other} ({second:.2f}) are within "
                f"{self.margin:.2f} of each other; say which one",
            )
        for i in range(1, len(spans)):
            if o[i] > t[i, x]:
                return _Verdict(
                    closest,
                    why=f"{spans[i]!r} is closer to {thing[i]!r} ({o[i]:.2f}), which is not a target, "
                    f"than to the {label} ({t[i, x]:.2f})",
                )
        i = max(range(len(spans)), key=lambda i: (round(float(t[i, x]), 3), i))  # on a tie the longest span
        rival, score = self._rival(order, second, thing[0], float(o[0]))
        return _Verdict(closest, self.targets[x], spans[i], float(t[i, x]), rival, score, typed)

    def _rival(self, order: np.ndarray, second: float, thing: str, other: float) -> tuple[str, float]:
        """The closer of the second-best target and the best non-target."""
        return (thing, other) if len(order) < 2 or other > second else (self.targets[int(order[1])], second)

    def _compound(
        self, spans: list[str], t: np.ndarray, o: np.ndarray, thing: list[str], closest: tuple[tuple[str, float], ...]
    ) -> _Verdict | None:
        """An unknown head grounded by a longer span that is a name or whose other words name its target
        ("coral colony", "reef system"); an attribute ("sunken car") names none."""
        found = None
        for i in range(1, len(spans)):
            order = np.argsort(-t[i], kind="stable")
            x, score = int(order[0]), float(t[i, order[0]])
            second = float(t[i, order[1]]) if len(order) > 1 else -1.0
            named = spans[i] in self.names or any(self._nouns.get(w) == self.targets[x] for w in spans[i].split())
            clear = score >= self.threshold and max(o[i], second) < score - self.margin
            if named and clear and (found is None or score > found.score):
                rival, rival_score = self._rival(order, second, thing[i], float(o[i]))
                found = _Verdict(closest, self.targets[x], spans[i], score, rival, rival_score)
        return found

    def _spelling(self, word: str) -> str:
        """The known name `word` is spelled like (rule 3), or ""; on a tie a non-target's name wins."""
        if len(word) < SPELLING_MIN_LETTERS:
            return ""
        ratios = [
            (difflib.SequenceMatcher(None, word, noun).ratio(), not owner, noun)
            for noun, owner in self._nouns.items()
            if noun[0] == word[0]
        ]
        ratio, _, noun = max(ratios, default=(0.0, False, ""))
        return noun if ratio >= SPELLING_RATIO else ""

    def _refuse(self, command: str, what: str, verdict: _Verdict, note: str = "") -> NoReturn:
        closest = ", ".join(f"{label} ({score:.2f})" for label, score in verdict.closest)
        raise UngroundableCommand(
            f"cannot ground the command {command!r}: {what}: {verdict.why}{note}; the closest known targets: {closest}",
            where="llm",
        )


def make_grounder(config: LLMConfig) -> Grounder:
    """The grounder of the config's knowledge file and thresholds, as the embedded planner builds it: a
    mission grounds its command with it before it touches its output folder, so a misread command never
    starts one."""
    knowledge = load_knowledge(config.knowledge or None)
    return Grounder(Encoder(config.threads), knowledge, config.ground_threshold, config.ground_margin)
