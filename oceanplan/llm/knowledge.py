"""The marine-knowledge XML file f_c: target classes, their synonyms, habitat hints, landscapes.

Parsed with defusedxml and any DTD forbidden, so entity-expansion bombs and external entities are
rejected before anything expands; every error names the file.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from xml.etree.ElementTree import Element, ParseError

import defusedxml
import defusedxml.ElementTree as SafeET

from oceanplan.errors import InputError

MAX_BYTES = 1_000_000


@dataclass(frozen=True)
class Hint:
    """A fact about where a target is found: `where` is the kind of place, `text` the sentence."""

    where: str
    text: str


@dataclass(frozen=True)
class TargetKnowledge:
    name: str
    label: str
    description: str
    synonyms: tuple[str, ...]
    hints: tuple[Hint, ...]
    sonar_pd: float | None = None
    """How often a downward multibeam passing over one marks it as a contact (None: not known)."""
    perception: tuple[tuple[str, str], ...] = ()
    """The attributes of its <perception> element, as written: the perception package reads them
    (oceanplan/perception/classes.py)."""


@dataclass(frozen=True)
class Knowledge:
    targets: tuple[TargetKnowledge, ...]
    landscapes: tuple[tuple[str, str], ...]  # (kind, description)
    others: tuple[str, ...]
    source: str

    def target(self, name: str) -> TargetKnowledge:
        for t in self.targets:
            if t.name == name:
                return t
        raise InputError(f"no knowledge about target {name!r}; known: {', '.join(self.names())}", where=self.source)

    def names(self) -> tuple[str, ...]:
        return tuple(t.name for t in self.targets)

    def named_in(self, command: str) -> tuple[str, ...]:
        """The targets a command names word for word (name, label or synonym), in the order it names them:
        the grounding of the baselines, which have no language model."""
        text = command.lower()
        first: dict[str, int] = {}
        for t in self.targets:
            at = [
                text.find(w)
                for w in (t.name.replace("_", " "), t.label.lower(), *(s.lower() for s in t.synonyms))
                if w in text
            ]
            if at:
                first[t.name] = min(at)
        return tuple(sorted(first, key=first.__getitem__))


def default_knowledge_path() -> Path:
    return Path(str(resources.files("oceanplan") / "data" / "marine_knowledge.xml"))


def _text(element: Element, where: str) -> str:
    text = " ".join((element.text or "").split())
    if not text:
        raise InputError(f"<{element.tag}> is empty", where=where)
    return text


def _attr(element: Element, name: str, where: str) -> str:
    value = " ".join(element.get(name, "").split())
    if not value:
        raise InputError(f"<{element.tag}> needs a non-empty {name!r} attribute", where=where)
    return value


def _target(element: Element, where: str) -> TargetKnowledge:
    name = _attr(element, "name", where)
    description, synonyms, hints = "", [], []
    perception: tuple[tuple[str, str], ...] = ()
    for child in element:
        if child.tag == "description":
            description = _text(child, where)
        elif child.tag == "synonym":
            synonyms.append(_text(child, where))
        elif child.tag == "hint":
            hints.append(Hint(_attr(child, "where", where), _text(child, where)))
        elif child.tag == "perception":
            perception = tuple(sorted(child.attrib.items()))
        else:
            raise InputError(
                f"unexpected <{child.tag}> in <target name={name!r}>; expected description, synonym, hint, perception",
                where=where,
            )
    label = element.get("label") or name.replace("_", " ")
    sonar = element.get("sonar_pd")
    try:
        sonar_pd = None if sonar is None else float(sonar)
    except ValueError:
        sonar_pd = -1.0
    if sonar_pd is not None and not 0.0 < sonar_pd < 1.0:
        raise InputError(f"<target name={name!r}> sonar_pd={sonar!r}: expected a probability in (0, 1)", where=where)
    return TargetKnowledge(name, label, description, tuple(synonyms), tuple(hints), sonar_pd, perception)


def parse_knowledge(data: bytes | str, where: str = "knowledge") -> Knowledge:
    """Parse knowledge XML text; anything hostile, malformed or off-schema raises InputError."""
    if len(data) > MAX_BYTES:
        raise InputError(f"file is larger than {MAX_BYTES} bytes", where=where)
    try:
        root = SafeET.fromstring(data, forbid_dtd=True)
    except defusedxml.DTDForbidden:
        raise InputError(
            "rejected: the XML declares a DTD; entity declarations are not allowed (they enable "
            "entity-expansion bombs and external-entity reads)",
            where=where,
        ) from None
    except defusedxml.DefusedXmlException as exc:
        raise InputError(f"rejected unsafe XML: {exc}", where=where) from None
    except ParseError as exc:
        line, col = exc.position
        raise InputError(f"not well-formed XML: {exc}", where=f"{where}:{line}:{col}") from None
    if root.tag != "marine_knowledge":
        raise InputError(f"root element is <{root.tag}>, expected <marine_knowledge>", where=where)
    targets, landscapes, others = [], [], []
    for child in root:
        if child.tag == "target":
            targets.append(_target(child, where))
        elif child.tag == "landscape":
            landscapes.append((_attr(child, "kind", where), _text(child, where)))
        elif child.tag == "other":
            others.append(_text(child, where))
        else:
            raise InputError(f"unexpected <{child.tag}>; expected target, landscape, other", where=where)
    if not targets:
        raise InputError("no <target> elements", where=where)
    names = [t.name for t in targets]
    if len(set(names)) != len(names):
        raise InputError(f"a target is listed twice: {', '.join(names)}", where=where)
    # a file that makes a thing a target (a buoy) while still listing it among the others means the target
    words = {w.lower() for t in targets for w in (t.name.replace("_", " "), t.label, *t.synonyms)}
    others = [o for o in others if o.lower() not in words]
    return Knowledge(tuple(targets), tuple(landscapes), tuple(others), where)


def load_knowledge(path: Path | str | None = None) -> Knowledge:
    """Read the knowledge file (default: the shipped `oceanplan/data/marine_knowledge.xml`)."""
    path = Path(path) if path else default_knowledge_path()
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise InputError(f"cannot read the knowledge file: {exc.strerror}", where=str(path)) from None
    return parse_knowledge(data, str(path))


def check_against(knowledge: Knowledge, targets: tuple[str, ...]) -> None:
    """Every target the file describes must be a `target` object of the planning problem."""
    unknown = [n for n in knowledge.names() if n not in targets]
    if unknown:
        raise InputError(
            f"target {unknown[0]!r} is not an object of the domain; expected one of: {', '.join(targets)}",
            where=knowledge.source,
        )
