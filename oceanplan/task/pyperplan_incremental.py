"""up-pyperplan for re-solves: convert a problem once, then only its initial state.

unified-planning's pyperplan engine rebuilds pyperplan's domain, objects and goal, expands every
grounding of the initial state and recomputes the problem kind on each call, which costs more than
the search at mission scale. Between two re-solves in a session only the initial state (and at times
the goal) changes, so this engine keeps what it converted for the problem object it last saw (the
goal for the goals it last saw), and reads the state from the explicitly true facts unless some
fluent defaults to true (a fluent without a default has every grounding explicit). Grounding, search
and heuristic are pyperplan's own, run on every call.
"""

from __future__ import annotations

from pyperplan.pddl.pddl import Predicate
from pyperplan.pddl.pddl import Problem as PyperplanProblem
from up_pyperplan.engine import EngineImpl


class IncrementalPyperplan(EngineImpl):
    """up-pyperplan's search and heuristic, with per-problem caching of the conversion."""

    def __init__(self, **options) -> None:
        super().__init__(**options)
        self._problem = None
        self._converted: tuple = ()
        self._actions: dict = {}

    @property
    def name(self) -> str:
        return "Pyperplan (incremental)"

    def solve(self, problem, heuristic=None, timeout=None, output_stream=None):
        """Solve without UP's per-call problem-kind computation: the session checked support once."""
        return self._solve(problem, heuristic, timeout, output_stream)

    def _convert_domain(self, problem):
        if self._problem is not problem:
            domain = super()._convert_domain(problem)
            self._problem, self._actions = problem, {}
            self._converted = (domain, self.pyp_types, self._has_object_type, None)
            return domain
        domain, self.pyp_types, self._has_object_type, _ = self._converted
        return domain

    def _convert_problem(self, domain, problem):
        cached = self._converted[3]
        goals = tuple(problem.goals)
        if cached is None or cached[2] != goals:
            converted = super()._convert_problem(domain, problem)
            self._converted = (*self._converted[:3], (converted.objects, converted.goal, goals))
            return converted
        objects, goal, _ = cached
        return PyperplanProblem(problem.name, domain, objects, self._convert_initial_values(problem), goal)

    def _convert_initial_values(self, problem):
        defaults = problem.fluents_defaults
        if any(f in defaults and not defaults[f].is_false() for f in problem.fluents):
            return super()._convert_initial_values(problem)
        return [
            Predicate(f.fluent().name, [(a.object().name, self._convert_type(a.object().type)) for a in f.args])
            for f, v in problem.explicit_initial_values.items()
            if v.is_true()
        ]

    def _convert_string_to_action_instance(self, string, problem):
        if string not in self._actions:
            self._actions[string] = super()._convert_string_to_action_instance(string, problem)
        return self._actions[string]
