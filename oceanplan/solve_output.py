"""What `python -m oceanplan.solve` prints for one problem, and the IPC plan file it writes.

The IPC plan format is what the competitions' validators (VAL, the IPC scripts) read: one
`(action arg ...)` per line, then `; cost = N (unit cost)` for a problem without an action-cost
metric (N the number of steps) or `; cost = N (general cost)` for one with.
"""

from __future__ import annotations

from pathlib import Path

from oceanplan.files import write_text


def ipc_plan(result: dict) -> str:
    """The plan of a solve result in the IPC plan format."""
    lines = [f"({' '.join([step['action'], *step['args']])})" for step in result["steps"]]
    kind = "general cost" if result["cost_metric"] else "unit cost"
    return "\n".join([*lines, f"; cost = {result['cost']} ({kind})"]) + "\n"


def write_plan_file(result: dict, path: Path) -> Path:
    """The IPC plan file, written whole or not at all."""
    return write_text(path, ipc_plan(result))


def print_result(result: dict) -> None:
    """The human-readable report of one solve."""
    if result["hierarchical"]:
        depth = result["stack_depth"]
        mode = "HDDL hierarchy, " + ("natively" if depth is None else f"encoded with {depth} stack slots")
    else:
        mode = "HTN" if result["htn"] else "flat"
    print(f"domain   {result['domain']}\nproblem  {result['problem']}")
    if result["rewritten"]:
        print("read     " + "; ".join(result["rewritten"]) + " (rewritten for unified-planning's reader)")
    print(f"planner  {result['planner']} ({mode})")
    if result["chosen"]:
        print(f"chosen   {result['chosen']}")
    print(f"plan     {len(result['plan'])} step(s), {'valid' if result['valid'] else 'INVALID'}")
    for i, step in enumerate(result["plan"], 1):
        print(f"  {i}. {step}")
    print(f"cost     {result['cost']} ({'action costs' if result['cost_metric'] else 'unit cost: the steps'})")
    if result["methods"]:
        print("methods  " + ", ".join(result["methods"]))
    if result["compiled"]:
        print("compiled away " + ", ".join(result["compiled"]) + f" (for {result['planner']})")
    for note in result["notes"]:
        print(f"note     {note}")
    t = result["timings_ms"]
    print(
        f"timings  parse {t['parse_s']:.1f} ms · compile {t['compile_s']:.1f} ms · "
        f"search {t['search_s']:.1f} ms · validate {t['validate_s']:.1f} ms"
    )
    for path in result["written"]:
        print(f"wrote    {path}")
