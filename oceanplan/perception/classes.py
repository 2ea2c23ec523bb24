"""The object classes perception knows: the knowledge file's targets, with what each <perception> says.

Nothing in perception is keyed to a class name: every per-class fact is an attribute of the target's
<perception> element in the knowledge file (oceanplan/data/marine_knowledge.xml ships the paper's three),
and one a target leaves out takes the default below:

    <perception close_m="10" prior="0.005" smooth_px="3" min_area="0.006" min_fill="0.12"
                part_of="coral_reef:0 glider:0.12" references="my_refs" view_range_m="12 34" aim_m="2.5"/>

The classes are in name order, the order of the colour models' rows and of the verifier's inputs.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from oceanplan.errors import InputError
from oceanplan.llm.knowledge import TargetKnowledge, load_knowledge


@dataclass(frozen=True)
class ObjectClass:
    """One class the detector labels, and how it is told apart."""

    name: str
    close_m: float = 5.0
    """Distance (to the nearest visible surface) within which it counts as 'close': where the approach
    action stops and capture begins; a few vehicle lengths suit most objects."""
    prior: float = 0.03
    """Prior probability that a pixel shows it; an object whose colours the seabed has (grey) needs less."""
    smooth_px: int = 1
    """Its colour scores are averaged over this many pixels square (1: not), so lone specks of its colour
    in the seabed do not make detections (the wreck's 3: far seabed is grey like it)."""
    min_area: float = 0.0
    """Without a verifier for it, the least share of the frame a detection covers."""
    min_fill: float = 0.0
    """Without a verifier for it, the least share of its box a detection's pixels fill."""
    part_of: tuple[tuple[str, float], ...] = ()
    """(bigger class, share): a detection of this class is a part of one of the bigger class (a wreck's
    rust) when more than the share of the ring around it shows the bigger one; unlisted pairs never are."""
    references: Path | None = None
    """Folder of its reference images (`<name>.png` and `references.json`, see references.py); None: the
    configured references folder (the shipped classes' own)."""
    view_range_m: tuple[float, float] = (2.0, 25.0)
    """Ranges (m, from its origin) that make_references renders its views over: close to the visibility limit."""
    aim_m: float = 0.0
    """Height above its origin that make_references aims the camera at."""


_NUMBERS = {"close_m": (0.5, 1000.0), "prior": (1e-6, 0.5), "min_area": (0.0, 1.0), "min_fill": (0.0, 1.0)}


def object_class(target: TargetKnowledge, source: str) -> ObjectClass:
    """The class of one knowledge-file target; a bad value is an InputError naming the file and target."""
    attrs = dict(target.perception)
    where = f"{source}: <target name={target.name!r}> <perception>"

    def number(key: str, text: str, lo: float, hi: float) -> float:
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not lo <= value <= hi:
            raise InputError(f"{key}={text!r}: expected a number from {lo:g} to {hi:g}", where=where)
        return value

    fields: dict[str, Any] = {}  # each key's type is checked as it is read
    for key, text in attrs.items():
        if key in _NUMBERS:
            fields[key] = number(key, text, *_NUMBERS[key])
        elif key == "aim_m":
            fields[key] = number(key, text, -100.0, 100.0)
        elif key == "smooth_px":
            fields[key] = int(number(key, text, 1, 15)) | 1  # odd: a box centred on the pixel
        elif key == "view_range_m":
            parts = text.split()
            near, far = (number(key, t, 0.5, 1000.0) for t in parts) if len(parts) == 2 else (1.0, 0.0)
            if near >= far:
                raise InputError(f"view_range_m={text!r}: expected two ranges, nearest first", where=where)
            fields[key] = (near, far)
        elif key == "part_of":
            pairs = [item.partition(":") for item in text.split()]
            if any(not name or not sep for name, sep, _ in pairs):
                raise InputError(f"part_of={text!r}: expected CLASS:SHARE pairs", where=where)
            fields[key] = tuple((name, number(key, share, 0.0, 1.0)) for name, _, share in pairs)
        elif key == "references":
            fields[key] = Path(source).parent / text
        else:
            known = sorted([*_NUMBERS, "aim_m", "smooth_px", "view_range_m", "part_of", "references"])
            raise InputError(f"unknown attribute {key!r}; expected one of: {', '.join(known)}", where=where)
    return ObjectClass(target.name, **fields)


@functools.cache
def object_classes(knowledge: str = "") -> tuple[ObjectClass, ...]:
    """The classes of the knowledge file at `knowledge` (empty: the shipped one), in name order (cached)."""
    known = load_knowledge(knowledge or None)
    classes = tuple(sorted((object_class(t, known.source) for t in known.targets), key=lambda c: c.name))
    if sum(c.prior for c in classes) >= 1.0:
        raise InputError(
            "the targets' <perception prior> add up to 1 or more: each is a share of pixels", where=known.source
        )
    names = {c.name for c in classes}
    for c in classes:
        for other, _ in c.part_of:
            if other not in names:
                raise InputError(
                    f"<target name={c.name!r}> <perception part_of>: {other!r} is not a target", where=known.source
                )
    return classes


def close_m(classes: tuple[ObjectClass, ...], kind: str) -> float:
    """The 'close' distance of the class named `kind`."""
    return next(c.close_m for c in classes if c.name == kind)
