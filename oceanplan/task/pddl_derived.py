"""Derived predicates (`:derived`), inlined: each use of a derived atom, in a precondition, an effect's
condition or the goal, becomes the rule's body (the disjunction of the bodies when several rules derive
it), its bound variables renamed apart; a variable of the body that is no parameter is quantified
existentially. unified-planning has no derived predicates (axioms); inlining is exact for a
non-recursive one, and a recursive one (a transitive closure, say) is refused in one line. The types of
the rule's parameters are not checked against a derived atom's arguments: the body decides, as it does
for arguments of those types.
"""

from __future__ import annotations

import itertools
import re
from dataclasses import dataclass

from oceanplan.errors import InputError
from oceanplan.task.sexp import Sexp, dump, sections, typed


@dataclass(frozen=True)
class _Rule:
    params: tuple[str, ...]
    body: Sexp


def _variables(expr: Sexp) -> set[str]:
    if isinstance(expr, str):
        return {expr} if expr.startswith("?") else set()
    return set().union(*map(_variables, expr)) if expr else set()


def _substitute(expr: Sexp, mapping: dict[str, str]) -> Sexp:
    if isinstance(expr, str):
        return mapping.get(expr, expr)
    return [_substitute(x, mapping) for x in expr]


class Derived:
    """The derived predicates of a domain, inlined into the expressions that use them."""

    def __init__(self, define: list[Sexp]) -> None:
        self.rules: dict[str, list[_Rule]] = {}
        for rule in sections(define, ":derived"):
            if len(rule) != 3 or not isinstance(rule[1], list) or not rule[1]:
                raise InputError(f"expected (:derived (name ?x ...) condition), got {dump(rule)}", where=":derived")
            head = rule[1]
            params = tuple(n for n, _ in typed(head[1:]))
            body = rule[2]
            free = sorted(_variables(body) - set(params) - _bound(body))
            if free:  # a variable of the body only: some object makes it true (as Fast Downward reads it)
                body = ["exists", list(free), body]
            self.rules.setdefault(str(head[0]), []).append(_Rule(params, body))
        self._fresh = itertools.count(1)
        self._check_acyclic()

    def _check_acyclic(self) -> None:
        uses = {name: _atoms(dump([r.body for r in rules])) & set(self.rules) for name, rules in self.rules.items()}
        done: set[str] = set()

        def visit(name: str, path: tuple[str, ...]) -> None:
            if name in path:
                cycle = " -> ".join((*path[path.index(name) :], name))
                raise InputError(
                    f"derived predicate {name} is recursive ({cycle}); unified-planning has no derived predicates "
                    "and only a non-recursive one can be inlined, so no engine here takes it "
                    "(Fast Downward does, run on the files directly)",
                    where=":derived",
                )
            if name not in done:
                for used in uses[name]:
                    visit(used, (*path, name))
                done.add(name)

        for name in self.rules:
            visit(name, ())

    def inline(self, expr: Sexp) -> Sexp:
        """`expr` with every derived atom replaced by its definition."""
        if isinstance(expr, str) or not expr:
            return expr
        head = expr[0]
        if isinstance(head, str) and head in self.rules:
            bodies = [self._instance(rule, [str(a) for a in expr[1:]]) for rule in self.rules[head]]
            return self.inline(bodies[0] if len(bodies) == 1 else ["or", *bodies])
        return [self.inline(x) for x in expr]

    def _instance(self, rule: _Rule, args: list[str]) -> Sexp:
        if len(args) != len(rule.params):
            raise InputError(f"a derived atom takes {len(rule.params)} argument(s), got {args}", where=":derived")
        n = next(self._fresh)
        mapping = {v: f"{v}_d{n}" for v in _bound(rule.body)}
        mapping.update(zip(rule.params, args))
        return _substitute(rule.body, mapping)

    def rewrite_domain(self, define: list[Sexp]) -> list[Sexp]:
        out: list[Sexp] = []
        for section in define:
            if isinstance(section, list) and section and section[0] == ":derived":
                continue
            if isinstance(section, list) and section and section[0] == ":requirements":
                kept = [r for r in section[1:] if r != ":derived-predicates"]
                out.append([":requirements", *(kept or [":strips"])])
            elif isinstance(section, list) and section and section[0] == ":predicates":
                out.append([p for p in section if not (isinstance(p, list) and p and p[0] in self.rules)])
            elif isinstance(section, list) and section and section[0] in (":action", ":method"):
                out.append(self._in_conditions(section))
            else:
                out.append(section)
        return out

    def _in_conditions(self, section: list[Sexp]) -> list[Sexp]:
        out = list(section)
        for i in range(2, len(out) - 1):
            if out[i] == ":precondition":
                out[i + 1] = self.inline(out[i + 1])
            elif out[i] == ":effect":
                out[i + 1] = self._in_effect(out[i + 1])
        return out

    def _in_effect(self, effect: Sexp) -> Sexp:
        if isinstance(effect, str) or not effect:
            return effect
        if effect[0] == "when" and len(effect) == 3:
            return ["when", self.inline(effect[1]), self._in_effect(effect[2])]
        return [self._in_effect(x) for x in effect]

    def rewrite_problem(self, define: list[Sexp]) -> list[Sexp]:
        return [[":goal", self.inline(s[1])] if isinstance(s, list) and s[:1] == [":goal"] else s for s in define]


def _bound(expr: Sexp) -> set[str]:
    """The variables some `forall`/`exists` of `expr` binds."""
    if isinstance(expr, str) or not expr:
        return set()
    found = set().union(*map(_bound, expr))
    if expr[0] in ("forall", "exists") and len(expr) == 3 and isinstance(expr[1], list):
        found |= {n for n, _ in typed(expr[1])}
    return found


def _atoms(text: str) -> set[str]:
    return set(re.findall(r"\(\s*([^\s()]+)", text))
