"""The end-to-end mission: the one place that wires command → planners → executors → replanner."""
