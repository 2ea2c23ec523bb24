"""The LLM planner: command + scene + semantic map -> plan heuristic -> validated s_init/s_goal."""

EMBEDDING_BACKENDS = frozenset({"embedded", "openai", "no-task-planner"})
"""Backends that embed text with the shipped model (openai for its fallback): a mission starts the
model's worker process before anything else (`oceanplan.llm.encoder.start`)."""
