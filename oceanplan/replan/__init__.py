"""The holistic replanner: sensor feedback → a replanning flag with a named cause, for the planner that owns it."""
