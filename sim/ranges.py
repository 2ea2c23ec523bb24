"""What each number (or name) of a scenario may hold, declared in its dataclass field's metadata.

    x: float = field(metadata=inside())            # a coordinate inside the world square
    radius_m: float = field(metadata=positive())   # a finite number > 0
    heading: float = field(default=0.0, metadata=finite(key="heading_deg"))

:func:`sim.spec.validate` walks a :class:`~sim.spec.Scenario` and checks every field against its rule, so a
scenario file, a generated world and one built in code meet the same checks, as the config's keys meet theirs
(`oceanplan.config`, which :mod:`sim` does not import). ``key`` names the field as a scenario file writes it,
where that differs (``heading_deg``, ``world.size_m``), so errors name what a person can fix.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from typing import Any, cast

MAX_DEPTH_M = 11_000.0
"""The deepest ocean: no depth in a scenario, of the start or of an object, goes below it."""


@dataclass(frozen=True)
class Rule:
    """A finite number (an integer if ``integer``) from ``lo`` to ``hi`` (None: unbounded; each end included
    unless open), a coordinate of the world square if ``inside``, or one of ``choices``; ``text`` says what
    is expected where the bounds alone would not (a sign the seed draws)."""

    lo: float | None = None
    hi: float | None = None
    open_lo: bool = False
    open_hi: bool = False
    integer: bool = False
    inside: bool = False
    choices: tuple[str, ...] = ()
    text: str = ""

    def holds(self, value: Any, size_m: float) -> bool:
        if self.choices:
            return isinstance(value, str) and value in self.choices
        whole = isinstance(value, numbers.Integral)
        if isinstance(value, bool) or not isinstance(value, numbers.Real) or (self.integer and not whole):
            return False
        number = cast(float, value)  # an int or a float: both compare with the bounds, however large
        if not whole and not math.isfinite(number):
            return False
        lo, hi = (0.0, size_m) if self.inside else (self.lo, self.hi)
        above = lo is None or (number > lo if self.open_lo else number >= lo)
        return above and (hi is None or (number < hi if self.open_hi else number <= hi))

    def expected(self, size_m: float) -> str:
        if self.text:
            return self.text
        if self.choices:
            quoted = [f'"{c}"' for c in self.choices]
            return " or ".join(quoted) if len(quoted) == 2 else f"one of {list(self.choices)}"
        if self.inside:
            return f"a coordinate inside the {size_m:g} m world [0, {size_m:g}]"
        what = "an integer" if self.integer else "a finite number"
        lo, hi = (f"{x:g}" if isinstance(x, float) else str(x) for x in (self.lo, self.hi))
        if self.lo is not None and self.hi is not None:
            return f"{what} in {'(' if self.open_lo else '['}{lo}, {hi}{')' if self.open_hi else ']'}"
        if self.lo is not None:
            return f"{what} {'>' if self.open_lo else '>='} {lo}"
        if self.hi is not None:
            return f"{what} {'<' if self.open_hi else '<='} {hi}"
        return what


def _meta(rule: Rule, key: str | tuple[str, ...] | None) -> dict[str, Any]:
    return {"rule": rule} if key is None else {"rule": rule, "key": key}


def finite(key: str | None = None) -> dict[str, Any]:
    """Any finite number: an angle, a place that may lie outside the square."""
    return _meta(Rule(), key)


def at_least(lo: float, key: str | None = None, text: str = "") -> dict[str, Any]:
    """A magnitude from ``lo`` up: a standard deviation, a depth, a time."""
    return _meta(Rule(lo, text=text), key)


def positive(key: str | None = None) -> dict[str, Any]:
    """A length, duration or speed that must not be 0: something divides by it."""
    return _meta(Rule(0.0, open_lo=True), key)


def within(lo: float, hi: float, key: str | None = None, open_hi: bool = False) -> dict[str, Any]:
    """From ``lo`` to ``hi`` (``hi`` excluded if ``open_hi``)."""
    return _meta(Rule(lo, hi, open_hi=open_hi), key)


def integer(lo: int, hi: int, key: str | tuple[str, ...] | None = None) -> dict[str, Any]:
    """An integer from ``lo`` to ``hi``; a tuple ``key`` names each element of a tuple field."""
    return _meta(Rule(lo, hi, integer=True), key)


def inside() -> dict[str, Any]:
    """A coordinate (m) inside the world square [0, size_m]."""
    return _meta(Rule(inside=True), None)


def one_of(choices: tuple[str, ...]) -> dict[str, Any]:
    """A name from a fixed list (a kind, a side)."""
    return _meta(Rule(choices=choices), None)
