"""Shared fixtures: the shipped AUV domain, parsed once per test session."""

from __future__ import annotations

import pytest

from oceanplan.task import pddl_io


@pytest.fixture(scope="session")
def auv_problem():
    """Mission 1, phase 5 (the warship is detected); tests clone it through `with_task`."""
    return pddl_io.read_problem(pddl_io.default_domain(), pddl_io.default_problem())
