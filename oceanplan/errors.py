"""One family of errors, each carrying what a person needs to fix the input, and the CLI exit code."""

from __future__ import annotations


class OceanPlanError(Exception):
    """Base class. `exit_code` is what a CLI returns when this error ends it."""

    exit_code = 3


class InputError(OceanPlanError):
    """Bad input: a malformed file, an unknown token, a bad config value. Says where and what was expected."""

    exit_code = 2

    def __init__(self, message: str, *, where: str | None = None) -> None:
        self.where = where
        super().__init__(f"{where}: {message}" if where else message)


class EngineUnavailable(InputError):
    """A configured engine whose package is not installed; names the pip extra that brings it."""


class NoPlanError(OceanPlanError):
    """The planner returned no plan. `proven` says whether unsolvability was proven or search gave up."""

    exit_code = 1

    def __init__(self, message: str, *, proven: bool) -> None:
        self.proven = proven
        super().__init__(message)


class InvalidPlanError(OceanPlanError):
    """A planner returned a plan that the validator rejects: a bug, never a result."""

    exit_code = 3
