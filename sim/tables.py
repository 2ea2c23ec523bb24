"""A table of a scenario file read key by key: types checked as they are read, leftovers reported.

Every read key is ticked off, so :meth:`Table.done` can name an unknown key with the allowed ones; every
error is a :class:`~sim.spec.ScenarioError` naming the file, the key's dotted path, what was expected and
what was there. Ranges are not checked here but by :func:`sim.spec.validate`.
"""

from __future__ import annotations

from typing import Any

from sim.spec import ScenarioError, shown

NUM = (int, float)
NAMES = {NUM: "a number", int: "an integer", str: "a string", list: "a list"}
PAIR = "a list of two numbers [x, y]"


def is_number(value: Any) -> bool:
    """A JSON/TOML number (true and false are not)."""
    return isinstance(value, NUM) and not isinstance(value, bool)


class Table:
    """Typed access to one table of a scenario file; every read key is ticked off so leftovers can
    be reported as unknown."""

    def __init__(self, source: str, path: str, data: Any):
        if not isinstance(data, dict):
            what = f"'{path}' must be a table" if path else "the file must hold a table of keys"
            raise ScenarioError(f"{source}: {what}, got {type(data).__name__}")
        self.source, self.path, self.data = source, path, data
        self.used: set[str] = set()

    def _key(self, key: str) -> str:
        return f"{self.path}.{key}" if self.path else key

    def fail(self, key: str, expected: str, got: Any = None) -> ScenarioError:
        tail = "" if got is None else f", got {shown(got)}"
        return ScenarioError(f"{self.source}: key '{self._key(key)}': expected {expected}{tail}")

    def get(self, key: str, types: Any, default: Any = ..., check: Any = None, expected: str = "") -> Any:
        self.used.add(key)
        if key not in self.data:
            if default is ...:
                raise ScenarioError(f"{self.source}: missing key '{self._key(key)}' ({expected or 'required'})")
            return default
        value = self.data[key]
        wanted = types if isinstance(types, tuple) else (types,)
        if (isinstance(value, bool) and bool not in wanted) or not isinstance(value, types):
            raise self.fail(key, expected or NAMES.get(types, str(types)), value)
        if check is not None and not check(value):
            raise self.fail(key, expected, value)
        return self.number(key, value) if types is NUM else value

    def number(self, key: str, value: int | float) -> float:
        try:
            return float(value)
        except OverflowError:  # a JSON integer of hundreds of digits
            raise self.fail(key, "a finite number", value) from None

    def _pair(self, key: str, value: Any) -> tuple[float, float]:
        if not isinstance(value, list) or len(value) != 2 or not all(is_number(a) for a in value):
            raise self.fail(key, PAIR, value)
        return self.number(key, value[0]), self.number(key, value[1])

    def section(self, key: str) -> Table:
        self.used.add(key)
        return Table(self.source, self._key(key), self.data.get(key, {}))

    def point(self, key: str, default: list[float]) -> tuple[float, float]:
        return self._pair(key, self.get(key, list, default, expected=PAIR))

    def points(self, key: str) -> tuple[tuple[float, float], ...]:
        """A list of [x, y] waypoints, each checked: ``path = [[1, "a"]]`` names ``path[0]``."""
        value = self.get(key, list, [], expected="a list of [x, y] waypoints")
        return tuple(self._pair(f"{key}[{k}]", q) for k, q in enumerate(value))

    def done(self) -> None:
        extra = sorted(set(self.data) - self.used)
        if extra:
            raise ScenarioError(
                f"{self.source}: unknown key '{self._key(extra[0])}' (allowed: {', '.join(sorted(self.used))})"
            )
