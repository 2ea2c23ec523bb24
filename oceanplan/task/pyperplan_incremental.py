"""up-pyperplan for re-solves: convert the domain once, and the state from its explicit facts.

unified-planning's pyperplan engine rebuilds pyperplan's domain, expands every grounding of the
initial state and recomputes the problem kind on each call, which costs more than the search at
mission scale. Between two re-solves in a session only the initial state changes, so this engine
keeps the converted domain of the problem object it last saw, and reads the state from the
explicitly true facts unless some fluent defaults to true (a fluent without a default has every
grounding explicit). Search, heuristic and plan mapping are up-pyperplan's own.
"""

from __future__ import annotations

from pyperplan.pddl.pddl import Predicate
from up_pyperplan.engine import EngineImpl


class IncrementalPyperplan(EngineImpl):
    """up-pyperplan's weighted A* with h_add, with per-session caching of the conversion."""

    def __init__(self, **options) -> None:
        super().__init__(**options)
        self._cached: tuple | None = None

    @property
    def name(self) -> str:
        return "Pyperplan (incremental)"

    def solve(self, problem, heuristic=None, timeout=None, output_stream=None):
        """Solve without UP's per-call problem-kind computation: the session checked support once."""
        return self._solve(problem, heuristic, timeout, output_stream)

    def _convert_domain(self, problem):
        if self._cached is not None and self._cached[0] is problem:
            _, domain, self.pyp_types, self._has_object_type = self._cached
            return domain
        domain = super()._convert_domain(problem)
        self._cached = (problem, domain, self.pyp_types, self._has_object_type)
        return domain

    def _convert_initial_values(self, problem):
        defaults = problem.fluents_defaults
        if any(f in defaults and not defaults[f].is_false() for f in problem.fluents):
            return super()._convert_initial_values(problem)
        return [Predicate(f.fluent().name, [(a.object().name, self._convert_type(a.object().type)) for a in f.args])
                for f, v in problem.explicit_initial_values.items() if v.is_true()]
