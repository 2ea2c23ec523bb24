"""Compare two sets of mission outputs field by field, wall-clock fields aside: a refactor's proof.

Each folder holds one sub-folder per run (as `python -m oceanplan.mission --out` writes them); their
report.json and events.jsonl are compared recursively. Fields that measure the machine (wall times,
startup, versions, the output folder) are skipped; `--ignore KEY` skips more (a field a change added,
say); `config_hash` differences are listed as notes, since a new config key changes the hash alone.

    python benchmarks/compare_runs.py REF_DIR NEW_DIR [--ignore contacts --ignore contacts_pending]

Exit code 0 when every run is identical, 1 otherwise.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Iterator
from pathlib import Path

WALL = frozenset({"wall_time_s", "startup_s", "startup_stages_s", "first_heuristic_s", "out_dir", "versions"})
NOTES = frozenset({"config_hash"})


def diff(a: object, b: object, skip: frozenset[str], path: str = "") -> Iterator[str]:
    """Where `a` and `b` differ, as 'path: a != b' lines."""
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(set(a) | set(b)):
            if key in skip:
                continue
            if key not in a or key not in b:
                yield f"{path}.{key}: only in {'new' if key in b else 'ref'}"
            else:
                yield from diff(a[key], b[key], skip, f"{path}.{key}")
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            yield f"{path}: {len(a)} != {len(b)} items"
        for i, (x, y) in enumerate(zip(a, b)):
            yield from diff(x, y, skip, f"{path}[{i}]")
    elif a != b:
        yield f"{path}: {str(a)[:100]!r} != {str(b)[:100]!r}"


def compare(ref: Path, new: Path, skip: frozenset[str]) -> tuple[list[str], list[str]]:
    """(differences, notes) between one run's two folders."""
    found = list(
        diff(
            json.loads((ref / "report.json").read_text()), json.loads((new / "report.json").read_text()), skip, "report"
        )
    )
    events = [[json.loads(line) for line in (d / "events.jsonl").read_text().splitlines()] for d in (ref, new)]
    found += diff(events[0], events[1], skip, "events")
    notes = [f for f in found if any(f".{k}:" in f for k in NOTES)]
    return [f for f in found if f not in notes], notes


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("ref", type=Path)
    ap.add_argument("new", type=Path)
    ap.add_argument("--ignore", action="append", default=[], help="a field name to skip as well (repeatable)")
    args = ap.parse_args(argv)
    skip = WALL | frozenset(args.ignore)
    bad = False
    for run in sorted(p for p in args.ref.iterdir() if p.is_dir()):
        other = args.new / run.name
        if not (other / "report.json").is_file():
            print(f"{run.name}: missing in {args.new}")
            bad = True
            continue
        found, notes = compare(run, other, skip)
        print(f"{run.name}: {'DIFFERENT' if found else 'IDENTICAL'}" + (f" ({notes[0]})" if notes else ""))
        for line in found[:20]:
            print("   ", line)
        bad |= bool(found)
    return int(bad)


if __name__ == "__main__":
    raise SystemExit(main())
