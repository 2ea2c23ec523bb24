"""Shared fixtures: the shipped AUV domain, parsed once per test session; a private cache folder."""

from __future__ import annotations

import pytest

from oceanplan.task import pddl_io


@pytest.fixture(scope="session")
def auv_problem():
    """Mission 1, phase 5 (the warship is detected); tests clone it through `with_task`."""
    return pddl_io.read_problem(pddl_io.default_domain(), pddl_io.default_problem())


@pytest.fixture(scope="session", autouse=True)
def private_cache(tmp_path_factory):
    """Fitted models go to this session's folder, not the user's cache; the subprocesses tests start inherit it."""
    patch = pytest.MonkeyPatch()
    patch.setenv("OCEANPLAN_CACHE", str(tmp_path_factory.mktemp("cache")))
    yield
    patch.undo()
