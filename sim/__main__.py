"""``python -m sim``: list the scenarios; ``python -m sim SCENARIO... [--seed N]``: check scenario files or
names (exit status 2 with the error on stderr at the first invalid one); ``python -m sim preview SCENARIO
[--seed N] [--out FILE.png]``: write its top-down map."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from sim.scenario import ScenarioError, check, load, names
from sim.seeds import seed_arg


def preview(argv: list[str]) -> int:
    """Write the map of a scenario (a name, ``procedural:<family>`` or a file) as it starts."""
    ap = argparse.ArgumentParser(prog="python -m sim preview", description="Write a scenario's top-down map (PNG).")
    ap.add_argument("scenario", help="a shipped name, procedural:<family> or a scenario file")
    ap.add_argument("--seed", type=seed_arg, help="world seed (picks the whole world for generated ones)")
    ap.add_argument("--out", type=Path, help="PNG file (default: <scenario name>_map.png here)")
    ap.add_argument("--px", type=int, default=800, help="map width and height in pixels")
    args = ap.parse_args(argv)
    from sim.pictures import map_image, save_png
    from sim.world import OceanWorld

    try:
        scen = load(args.scenario, args.seed)
    except ScenarioError as e:
        print(e, file=sys.stderr)
        return 2
    with OceanWorld(scen) as world:
        print(save_png(args.out or Path(f"{scen.name}_map.png"), map_image(world, args.px)))
    return 0


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ["preview"]:
        return preview(argv[1:])
    ap = argparse.ArgumentParser(
        prog="python -m sim",
        description="List the scenarios, or check scenario files or names. "
        "'python -m sim preview SCENARIO' writes a map.",
    )
    ap.add_argument("files", nargs="*", help="scenario files (TOML or JSON) or names to check")
    ap.add_argument("--seed", type=seed_arg, help="seed to check them with (generated worlds: the world itself)")
    args = ap.parse_args(argv)
    if not args.files:
        for name in names():
            print(f"{name:<30}{load(name).description}")
        return 0
    for path in args.files:
        try:
            scen = check(load(path if path in names() else Path(path), args.seed))
        except ScenarioError as e:
            print(e, file=sys.stderr)
            return 2
        print(f"{path}: ok ({scen.name}, {scen.size_m:g} m, {len(scen.objects)} objects, {len(scen.faults)} faults)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
