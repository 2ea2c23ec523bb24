"""PDDL that unified-planning's reader cannot parse, rewritten into PDDL that it can, with the same plans.

- `either` types: a predicate or function argument of type `(either a b)` is widened to the nearest
  type above both (an atom's argument types only say which atoms can exist; the actions decide which
  do); an action parameter of such a type splits the action into one copy per alternative, each
  named apart and mapped back to the action's own name in the plan; a quantified variable of such a
  type splits the quantifier (`forall` into a conjunction, `exists` into a disjunction).
- derived predicates (`:derived`): inlined where they are used (`pddl_derived`), exact for a
  non-recursive one; a recursive one is refused in one line.
- a type that shares its name with an object, constant, predicate or action (`cart - cart`): the type
  is renamed, since no plan names a type.

Everything else passes through unchanged. PDDL is case-insensitive, and so is the rewritten text
(lower case, as unified-planning reads it).
"""

from __future__ import annotations

import itertools
import re
from dataclasses import dataclass, field

from oceanplan.errors import InputError
from oceanplan.task.pddl_derived import Derived
from oceanplan.task.sexp import Sexp, define_of, dump, parse, sections, typed, untyped

NEEDS_REWRITE = re.compile(r"\(\s*either\b|\(\s*:derived\b|:derived-predicates", re.IGNORECASE)
"""A domain this module must rewrite before unified-planning can read it (a name clash shows itself
in the reader's own error instead)."""


@dataclass(frozen=True)
class Rewritten:
    """The rewritten domain and problem text, what was rewritten, and each split action's own name."""

    domain: str
    problem: str | None
    features: tuple[str, ...]
    actions: dict[str, str] = field(default_factory=dict)


def _is_either(kind: Sexp) -> bool:
    return isinstance(kind, list) and bool(kind) and kind[0] == "either"


class _Types:
    """The domain's type hierarchy, for the nearest common supertype of an `either`."""

    def __init__(self, define: list[Sexp]) -> None:
        self.parent: dict[str, str] = {}
        for section in sections(define, ":types"):
            for name, kind in typed(section[1:]):
                if _is_either(kind):
                    raise InputError(f"type {name} is declared a subtype of {dump(kind)}", where=":types")
                self.parent[name] = str(kind)

    def above(self, name: str) -> list[str]:
        chain = [name]
        while chain[-1] in self.parent and self.parent[chain[-1]] not in chain:
            chain.append(self.parent[chain[-1]])
        return [*chain, "object"] if chain[-1] != "object" else chain

    def join(self, kind: Sexp) -> Sexp:
        """`kind`, or for `(either a b ...)` the nearest type above all of them."""
        if not _is_either(kind):
            return kind
        chains = [self.above(str(k)) for k in kind[1:]]
        return next((t for t in chains[0] if all(t in c for c in chains[1:])), "object")


def _alternatives(pairs: list[tuple[str, Sexp]]) -> list[list[tuple[str, Sexp]]]:
    """Each way of choosing one type for every `either` of a typed list."""
    options = [[(n, k) for k in kind[1:]] if _is_either(kind) else [(n, kind)] for n, kind in pairs]
    return [list(combo) for combo in itertools.product(*options)]


def _split_quantifiers(expr: Sexp) -> Sexp:
    """Each `forall`/`exists` over an `either` variable as a conjunction/disjunction of one per type."""
    if isinstance(expr, str) or not expr:
        return expr
    expr = [_split_quantifiers(x) for x in expr]
    if expr[0] in ("forall", "exists") and len(expr) == 3 and isinstance(expr[1], list):
        pairs = typed(expr[1])
        if any(_is_either(k) for _, k in pairs):
            parts: list[Sexp] = [[expr[0], untyped(combo), expr[2]] for combo in _alternatives(pairs)]
            return ["and" if expr[0] == "forall" else "or", *parts]
    return expr


def _widened(declaration: Sexp, types: _Types) -> Sexp:
    """A predicate or function declaration with each `either` argument widened to a common supertype."""
    if isinstance(declaration, str) or not declaration:
        return declaration
    return [declaration[0], *untyped([(n, types.join(k)) for n, k in typed(declaration[1:])])]


def _rewrite_either(define: list[Sexp], types: _Types, actions: dict[str, str]) -> list[Sexp]:
    out: list[Sexp] = []
    taken = {str(x[1]) for x in sections(define, ":action")}
    for section in define:
        if not isinstance(section, list) or not section:
            out.append(section)
        elif section[0] in (":predicates", ":functions"):
            out.append([section[0], *(_widened(x, types) for x in section[1:])])
        elif section[0] == ":constants" and any(_is_either(k) for _, k in typed(section[1:])):
            raise InputError("a constant of an (either ...) type: give it one type", where=":constants")
        elif section[0] in (":task", ":method") and "either" in dump(section):
            raise InputError("(either ...) types in an HDDL task or method are not supported", where=section[0])
        elif section[0] == ":action":
            out += _split_action(section, taken, actions)
        else:
            out.append(_split_quantifiers(section))
    if actions and sections(define, ":method"):
        split = ", ".join(sorted(set(actions.values())))
        raise InputError(
            f"an (either ...) parameter of {split}, which HDDL methods name: not supported", where=":action"
        )
    return out


def _split_action(action: list[Sexp], taken: set[str], actions: dict[str, str]) -> list[Sexp]:
    """One copy of `action` per choice of its parameters' `either` types (itself when it has none)."""
    name, body = str(action[1]), [_split_quantifiers(x) for x in action[2:]]
    keys = [str(k) for k in body[0::2]]
    if ":parameters" not in keys:
        return [[":action", name, *body]]
    at = 2 * keys.index(":parameters") + 1
    params = body[at]
    if not isinstance(params, list):
        raise InputError(f"action {name}: expected a parameter list, got {params}", where=":parameters")
    pairs = typed(params)
    combos = _alternatives(pairs)
    if len(combos) == 1:
        return [[":action", name, *body]]
    copies: list[Sexp] = []
    for combo in combos:
        chosen = [str(k) for (_, k), (_, was) in zip(combo, pairs) if _is_either(was)]
        copy_name = "_".join([name, *chosen])
        while copy_name in taken:
            copy_name += "_"
        taken.add(copy_name)
        actions[copy_name] = name
        copies.append([":action", copy_name, *body[:at], untyped(combo), *body[at + 1 :]])
    return copies


# ---- a type named like an object, constant, predicate or action -----------------------------------


def _retype(expr: Sexp, renamed: dict[str, str], in_types: bool = False) -> Sexp:
    """`expr` with each type of `renamed` renamed wherever a type is written: after `-` in a typed list,
    inside `(either ...)`, and throughout `(:types ...)`."""
    if isinstance(expr, str):
        return renamed.get(expr, expr) if in_types else expr
    if not expr:
        return expr
    if expr[0] == ":types":
        return [":types", *(_retype(x, renamed, True) for x in expr[1:])]
    if expr[0] == "either":
        return ["either", *(renamed.get(str(x), x) for x in expr[1:])]
    out = list(expr)
    for i, item in enumerate(out):
        if i > 1 and out[i - 1] == "-":
            out[i] = _retype(item, renamed, True)
        elif isinstance(item, list):
            out[i] = _retype(item, renamed)
    return out


def _clashing_types(domain: list[Sexp], problem: list[Sexp] | None) -> dict[str, str]:
    types = {n for s in sections(domain, ":types") for n, k in typed(s[1:])} | {
        str(k) for s in sections(domain, ":types") for _, k in typed(s[1:]) if isinstance(k, str)
    }
    names = {n for s in sections(domain, ":constants") for n, _ in typed(s[1:])}
    names |= {n for s in sections(problem or [], ":objects") for n, _ in typed(s[1:])}
    names |= {
        str(p[0])
        for s in sections(domain, ":predicates") + sections(domain, ":functions")
        for p in s[1:]
        if isinstance(p, list) and p
    }
    names |= {str(a[1]) for a in sections(domain, ":action")}
    renamed = {}
    for t in sorted(types & names - {"object"}):
        new = f"{t}_type"
        while new in types | names:
            new += "_"
        renamed[t] = new
    return renamed


def rewrite(domain_text: str, problem_text: str | None, domain_where: str, problem_where: str) -> Rewritten | None:
    """The pair rewritten so that unified-planning can read it; None when nothing here applies."""
    domain = define_of(parse(domain_text, domain_where), domain_where)
    problem = None if problem_text is None else define_of(parse(problem_text, problem_where), problem_where)
    try:
        return _rewrite(domain, problem)
    except InputError as exc:
        raise InputError(str(exc), where=domain_where) from exc


def _rewrite(domain: list[Sexp], problem: list[Sexp] | None) -> Rewritten | None:
    features: list[str] = []
    actions: dict[str, str] = {}
    if sections(domain, ":derived") or any(":derived-predicates" in s for s in sections(domain, ":requirements")):
        derived = Derived(domain)
        domain = derived.rewrite_domain(domain)
        problem = None if problem is None else derived.rewrite_problem(problem)
        features.append("derived predicates inlined")
    if "(either " in dump(domain):
        domain = _rewrite_either(domain, _Types(domain), actions)
        features.append("either types")
    renamed = _clashing_types(domain, problem)
    if renamed:
        domain = [_retype(x, renamed) for x in domain]
        problem = None if problem is None else [_retype(x, renamed) for x in problem]
        features.append(f"type{'s' if len(renamed) > 1 else ''} {', '.join(renamed)} renamed apart")
    if not features:
        return None
    return Rewritten(dump(domain), None if problem is None else dump(problem), tuple(features), actions)
