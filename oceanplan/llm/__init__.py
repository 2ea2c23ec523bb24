"""The LLM planner: command + scene + semantic map -> plan heuristic -> validated s_init/s_goal."""
