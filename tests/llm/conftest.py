"""LLM-planner fixtures: the embedded model is loaded once per test session (about 5 s)."""

from __future__ import annotations

import pytest

from oceanplan.config import LLMConfig
from oceanplan.llm.knowledge import load_knowledge
from oceanplan.task.session import PlanningSession


@pytest.fixture(scope="session")
def knowledge():
    return load_knowledge()


@pytest.fixture(scope="session")
def embedded(auv_problem, knowledge):
    from oceanplan.llm.embedded import EmbeddedPlanner

    return EmbeddedPlanner(auv_problem, knowledge, LLMConfig())


@pytest.fixture(scope="session")
def session(auv_problem):
    with PlanningSession(auv_problem) as s:
        yield s
