"""The task planner: PDDL problems, the HTN model and its encoding, engines, and the re-solve session."""
