"""``python -m sim``: list the shipped scenarios; ``python -m sim FILE...``: check scenario files
(exit status 2 with the error on stderr at the first invalid one)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from sim.scenario import ScenarioError, load, names


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m sim", description="List the shipped scenarios, or check files.")
    ap.add_argument("files", nargs="*", help="scenario files (TOML or JSON) to check")
    args = ap.parse_args(argv)
    if not args.files:
        for name in names():
            print(f"{name:<22}{load(name).description}")
        return 0
    for path in args.files:
        try:
            scen = load(Path(path))
        except ScenarioError as e:
            print(e, file=sys.stderr)
            return 2
        print(f"{path}: ok ({scen.name}, {scen.size_m:g} m, {len(scen.objects)} objects, {len(scen.faults)} faults)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
