"""Parse s_init / s_goal text into literals checked against a domain.

The same parser reads `--init/--goal` on the command line and the LLM planner's output, so a
language model can never hand the task planner a predicate, object or arity the domain lacks.

The text may come from a remote model, so it is bounded before it is tokenized: at most MAX_CHARS
characters and MAX_DEPTH levels of parentheses, checked by one linear scan. A valid state needs three
levels at most ((and (not (p a)))), so the caps refuse only abuse, and no answer can drive the
recursive reading of `(and ...)` into a RecursionError or the token list into memory blow-up.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from unified_planning.model import Problem

from oceanplan.errors import InputError
from oceanplan.types import Literal, PlanningTask

_TOKEN = re.compile(r"\(|\)|[^\s()]+")
_PAREN = re.compile(r"[()]")
MAX_CHARS = 64 * 1024
MAX_DEPTH = 32


def check_bounds(text: str, role: str) -> None:
    """Refuse text longer than MAX_CHARS or nested deeper than MAX_DEPTH parentheses, before any parsing."""
    if len(text) > MAX_CHARS:
        raise InputError(f"the text is {len(text)} characters long; at most {MAX_CHARS} are accepted", where=role)
    depth = 0
    for m in _PAREN.finditer(text):
        if m.group() == "(":
            depth += 1
            if depth > MAX_DEPTH:
                raise InputError(
                    f"parentheses nested deeper than {MAX_DEPTH} levels (at column {m.start() + 1})", where=role
                )
        elif depth:
            depth -= 1


class _Tokens:
    """A cursor over `(`, `)` and symbol tokens, remembering each token's column for messages."""

    def __init__(self, text: str, role: str) -> None:
        self.items = [(m.group(), m.start() + 1) for m in _TOKEN.finditer(text)]
        self.pos = 0
        self.role = role

    def peek(self) -> str | None:
        return self.items[self.pos][0] if self.pos < len(self.items) else None

    def take(self, expected: str) -> tuple[str, int]:
        if self.pos >= len(self.items):
            raise InputError(f"unexpected end of text, expected {expected}", where=self.role)
        token = self.items[self.pos]
        self.pos += 1
        return token

    def fail(self, token: tuple[str, int], message: str) -> InputError:
        return InputError(f"{message} (token {token[0]!r} at column {token[1]})", where=self.role)

    def expect(self, value: str, expected: str) -> None:
        token = self.take(expected)
        if token[0] != value:
            raise self.fail(token, f"expected {expected}")


def _parse_atom(tokens: _Tokens) -> tuple[tuple[str, int], list[tuple[str, int]]]:
    tokens.expect("(", "'(' opening an atom")
    head = tokens.take("a predicate name")
    if head[0] in "()":
        raise tokens.fail(head, "expected a predicate name")
    args = []
    while tokens.peek() not in (")", None):
        arg = tokens.take("an object name")
        if arg[0] == "(":
            raise tokens.fail(arg, "nested atoms are not allowed; expected an object name or ')'")
        args.append(arg)
    tokens.expect(")", "')' closing the atom")
    return head, args


def _parse_items(tokens: _Tokens) -> list[tuple[bool, tuple[str, int], list[tuple[str, int]]]]:
    """Read `(p a b)` and `(not (p a b))` items; one optional `(and ...)` wrapper is accepted."""
    if tokens.peek() == "(" and tokens.pos + 1 < len(tokens.items) and tokens.items[tokens.pos + 1][0] == "and":
        tokens.take("'('"), tokens.take("'and'")
        items = _parse_items(tokens)
        tokens.expect(")", "')' closing (and ...)")
        return items
    items = []
    while tokens.peek() == "(":
        if tokens.pos + 1 < len(tokens.items) and tokens.items[tokens.pos + 1][0] == "not":
            tokens.take("'('"), tokens.take("'not'")
            head, args = _parse_atom(tokens)
            tokens.expect(")", "')' closing (not ...)")
            items.append((False, head, args))
        else:
            head, args = _parse_atom(tokens)
            items.append((True, head, args))
    return items


def parse_literals(text: str, problem: Problem, role: str = "s_init") -> tuple[Literal, ...]:
    """Parse literals and check each predicate, arity, object and type against `problem`."""
    check_bounds(text, role)
    tokens = _Tokens(text, role)
    try:
        items = _parse_items(tokens)
    except RecursionError:  # check_bounds makes this unreachable; kept so no answer can crash a mission
        raise InputError(f"parentheses nested too deeply (at most {MAX_DEPTH} levels)", where=role) from None
    if tokens.peek() is not None:
        raise tokens.fail(tokens.take(""), "expected '(' starting a literal")
    fluents = {f.name: f for f in problem.fluents if f.type.is_bool_type()}
    objects = {o.name: o for o in problem.all_objects}
    literals = []
    for positive, (name, col), args in items:
        fluent = fluents.get(name)
        if fluent is None:
            allowed = ", ".join(sorted(fluents)) or "none"
            raise InputError(f"unknown predicate {name!r} at column {col}; expected one of: {allowed}", where=role)
        if len(args) != fluent.arity:
            sig = " ".join(f"?{p.name} - {p.type}" for p in fluent.signature)
            raise InputError(
                f"predicate {name!r} at column {col} takes {fluent.arity} argument(s) ({name} {sig}), got {len(args)}",
                where=role,
            )
        for (arg, arg_col), param in zip(args, fluent.signature):
            obj = objects.get(arg)
            if obj is None:
                allowed = ", ".join(o.name for o in problem.objects(param.type)) or "none"
                raise InputError(
                    f"unknown object {arg!r} at column {arg_col}; expected a {param.type}: {allowed}", where=role
                )
            if not param.type.is_compatible(obj.type):
                allowed = ", ".join(o.name for o in problem.objects(param.type))
                raise InputError(
                    f"object {arg!r} at column {arg_col} is a {obj.type}, but {name} expects a {param.type}: {allowed}",
                    where=role,
                )
        literals.append(Literal(name, tuple(a for a, _ in args), positive))
    return tuple(literals)


def _check_consistent(literals: Iterable[Literal], role: str) -> None:
    seen: dict[tuple[str, tuple[str, ...]], bool] = {}
    for lit in literals:
        key = (lit.predicate, lit.args)
        if seen.get(key, lit.positive) != lit.positive:
            raise InputError(f"{lit.atom()} is stated both true and false", where=role)
        seen[key] = lit.positive


def parse_task(s_init: str, s_goal: str, problem: Problem) -> PlanningTask:
    """Parse and check a whole s_init/s_goal pair; an empty goal is an error (nothing to plan for)."""
    init = parse_literals(s_init, problem, "s_init")
    goal = parse_literals(s_goal, problem, "s_goal")
    if not goal:
        raise InputError("the goal is empty; expected at least one literal such as (reported warship)", where="s_goal")
    _check_consistent(init, "s_init")
    _check_consistent(goal, "s_goal")
    return PlanningTask(init, goal)
