"""Ground a command's target (and an optional reference object) by embedding similarity.

Each word span of the command (1-3 words) is embedded and compared with every target's names and
synonyms from the knowledge file, and with the file's open vocabulary of non-target things. A span
grounds a target when its best similarity reaches the threshold and beats every non-target thing
(so "the submarine" is not taken for the nearest target, the warship). The part of the command after
a spatial preposition ("near", "close to", ...) names the reference, the place to look: "the glider
near the coral reef".
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import NoReturn

import numpy as np

from oceanplan.errors import InputError
from oceanplan.llm.encoder import Encoder
from oceanplan.llm.knowledge import Knowledge

_WORD = re.compile(r"[a-z0-9]+(?:['-][a-z0-9]+)*")
RELATION = re.compile(
    r"\b(?:near|close to|next to|beside|besides|by|around|alongside|nearby|adjacent to|"
    r"beneath|under|above|among|at)\b"
)
MAX_SPAN = 3


class UngroundableCommand(InputError):
    """The command names nothing the knowledge file describes as a target."""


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

    def __str__(self) -> str:
        text = f"grounded {self.span!r} as {self.target} ({self.score:.2f})"
        if self.reference:
            text += f", {self.reference_span!r} as {self.reference} ({self.reference_score:.2f})"
        return text


def spans(text: str) -> list[str]:
    words = _WORD.findall(text.lower())
    return [" ".join(words[i : i + n]) for n in range(1, MAX_SPAN + 1) for i in range(len(words) - n + 1)]


@dataclass(frozen=True)
class _Match:
    target: str
    span: str
    score: float
    rival: str  # the best non-target thing for that span
    rival_score: float


class Grounder:
    """Target classes and their names, embedded once; `ground(command)` is cached per command."""

    def __init__(self, encoder: Encoder, knowledge: Knowledge, threshold: float) -> None:
        self.encoder = encoder
        self.threshold = threshold
        self.names: list[str] = []
        self.owner: list[str] = []
        for t in knowledge.targets:
            for name in (t.label, *t.synonyms):
                self.names.append(name.lower())
                self.owner.append(t.name)
        self.others = [o.lower() for o in knowledge.others]
        self.targets = knowledge.names()
        self.labels = {t.name: t.label for t in knowledge.targets}
        encoder.prefetch(self.names + self.others)
        self._cache: dict[str, Grounding] = {}

    def _best(self, text: str) -> tuple[_Match | None, _Match | None]:
        """The best grounded span of `text`, and the closest miss (for the error message)."""
        candidates = spans(text)
        if not candidates:
            return None, None
        sims = self.encoder.similarity(candidates, self.names)
        rivals = self.encoder.similarity(candidates, self.others) if self.others else np.zeros((len(candidates), 1))
        best = miss = None
        for i, span in enumerate(candidates):
            j = int(sims[i].argmax())
            k = int(rivals[i].argmax())
            rival = self.others[k] if self.others else ""
            match = _Match(self.owner[j], span, float(sims[i, j]), rival, float(rivals[i, k]))
            if match.score >= self.threshold and match.score > match.rival_score:
                if best is None or match.score > best.score:
                    best = match
            elif miss is None or match.score > miss.score:
                miss = match
        return best, miss

    def ground(self, command: str) -> Grounding:
        """The command's target and reference; raises UngroundableCommand when there is no target."""
        cached = self._cache.get(command)
        if cached is not None:
            return cached
        parts = RELATION.split(command.lower(), maxsplit=1)
        head, tail = parts[0], (parts[1] if len(parts) > 1 else "")
        target, miss = self._best(head)
        reference, tail_miss = self._best(tail)
        if target is None:  # "near the reef, find the glider": the target may follow the preposition
            target, reference = reference, None
        if target is None:
            misses = [m for m in (miss, tail_miss) if m is not None]
            self._fail(command, max(misses, key=lambda m: m.score) if misses else None)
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
        )
        if len(self._cache) > 10_000:
            self._cache.clear()
        self._cache[command] = grounding
        return grounding

    def _fail(self, command: str, miss: _Match | None) -> NoReturn:
        known = ", ".join(self.labels[t] for t in self.targets)
        if miss is None:
            raise UngroundableCommand(
                f"the command {command!r} has no words to ground; known targets: {known}", where="llm"
            )
        if miss.rival_score >= miss.score:
            why = (
                f"{miss.span!r} is closest to {miss.rival!r} ({miss.rival_score:.2f}), which is not a target "
                f"(best target {self.labels[miss.target]!r} only {miss.score:.2f})"
            )
        else:
            why = (
                f"the closest target is {self.labels[miss.target]!r} for {miss.span!r} with similarity "
                f"{miss.score:.2f}, below the threshold {self.threshold:.2f}"
            )
        raise UngroundableCommand(f"cannot ground the command {command!r}: {why}; known targets: {known}", where="llm")
