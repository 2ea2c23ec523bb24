"""One quiet unified-planning environment for the whole process."""

from __future__ import annotations

from unified_planning.environment import Environment, get_environment


def quiet_environment() -> Environment:
    """The global UP environment with its engine-credits banner silenced (it would pollute stdout)."""
    env = get_environment()
    env.credits_stream = None
    return env
