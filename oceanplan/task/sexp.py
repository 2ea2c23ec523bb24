"""PDDL as s-expressions: enough to rewrite what unified-planning's reader cannot parse (`pddl_rewrite`)."""

from __future__ import annotations

import re

from oceanplan.errors import InputError

Sexp = str | list["Sexp"]
_TOKEN = re.compile(r";[^\n]*|\(|\)|[^\s()]+")


def parse(text: str, where: str) -> list[Sexp]:
    """The top-level s-expressions of `text`, in lower case, comments dropped; an unbalanced parenthesis
    is an InputError naming its line."""
    stack: list[list[Sexp]] = [[]]
    opened: list[int] = []
    for match in _TOKEN.finditer(text):
        token = match.group()
        if token.startswith(";"):
            continue
        if token == "(":
            stack.append([])
            opened.append(match.start())
        elif token == ")":
            if len(stack) == 1:
                raise InputError("unbalanced ')': nothing open to close", where=f"{where}:{_line(text, match.start())}")
            done = stack.pop()
            opened.pop()
            stack[-1].append(done)
        else:
            stack[-1].append(token.lower())
    if len(stack) != 1:
        raise InputError("unbalanced '(': a list opened here is not closed", where=f"{where}:{_line(text, opened[-1])}")
    return stack[0]


def _line(text: str, at: int) -> int:
    return text.count("\n", 0, at) + 1


def dump(sexp: Sexp) -> str:
    """`sexp` as PDDL text, each section of a `define` on a line of its own."""
    if isinstance(sexp, str):
        return sexp
    if sexp and sexp[0] == "define":
        return "(define " + "\n ".join(map(dump, sexp[1:])) + ")\n"
    return "(" + " ".join(map(dump, sexp)) + ")"


def define_of(tree: list[Sexp], where: str) -> list[Sexp]:
    found = [x for x in tree if isinstance(x, list) and x and x[0] == "define"]
    if len(found) != 1:
        raise InputError("expected one (define ...)", where=where)
    return found[0]


def sections(define: list[Sexp], key: str) -> list[list[Sexp]]:
    return [x for x in define if isinstance(x, list) and x and x[0] == key]


def typed(items: list[Sexp]) -> list[tuple[str, Sexp]]:
    """A typed list `a b - t c` as [(a, t), (b, t), (c, object)]."""
    pairs: list[tuple[str, Sexp]] = []
    pending: list[str] = []
    i = 0
    while i < len(items):
        item = items[i]
        if item == "-" and i + 1 < len(items):
            pairs += [(name, items[i + 1]) for name in pending]
            pending, i = [], i + 2
            continue
        pending.append(str(item))
        i += 1
    return pairs + [(name, "object") for name in pending]


def untyped(pairs: list[tuple[str, Sexp]]) -> list[Sexp]:
    out: list[Sexp] = []
    for name, kind in pairs:
        out += [name, "-", kind]
    return out
