"""The task planner's default limits, in a module that imports nothing: `python -m oceanplan.solve --help`
names them without paying for unified-planning's import."""

FIRST_DEPTH = 8
"""The first stack depth tried for a recursive hierarchy (no bound exists), doubled after each failure."""
LAST_DEPTH = 128
"""The deepest stack tried by default for a recursive hierarchy: beyond it, grounding dominates."""
MAX_INPUT_MB = 10.0
"""The largest PDDL/HDDL file read by default, in MB (10^6 bytes): the reader holds a file's whole parse
tree in memory, so a larger one is refused before parsing rather than exhausting memory."""
