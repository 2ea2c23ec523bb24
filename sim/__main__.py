"""``python -m sim``: list, check and preview the simulator's scenarios.

``python -m sim`` lists the scenarios; ``python -m sim SCENARIO... [--seed N]`` checks scenario files or
names; ``python -m sim preview SCENARIO [--seed N] [--out FILE.png]`` writes its top-down map.

A file or name is checked as a mission checks it (:func:`sim.scenario.load`: every key's type, range and
finiteness) and then for usability (:func:`sim.scenario.check`). Exit codes: 0 all valid; 2 bad input, with
one line on stderr naming the file, the key and what was expected (at the first invalid one); 3 an internal
error. ``--debug`` prints the traceback as well.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from sim.exits import BadInput, add_debug, cli_main
from sim.pictures import map_image, map_px, save_png
from sim.scenario import check, load, names, names_help
from sim.seeds import seed_arg


@cli_main
def preview(argv: list[str]) -> int:
    """Write the map of a scenario (a name, ``procedural:<family>`` or a file) as it starts."""
    ap = argparse.ArgumentParser(prog="python -m sim preview", description="Write a scenario's top-down map (PNG).")
    ap.add_argument("scenario", help=f"{names_help()} or a scenario file")
    ap.add_argument("--seed", type=seed_arg, help="world seed (picks the whole world for generated ones)")
    ap.add_argument("--out", type=Path, help="PNG file (default: <scenario name>_map.png here)")
    ap.add_argument("--px", type=map_px, default=800, help="map width and height in pixels, 16 to 8192")
    add_debug(ap)
    args = ap.parse_args(argv)
    from sim.world import OceanWorld

    scen = load(args.scenario, args.seed)
    out = args.out or Path(f"{scen.name}_map.png")
    if out.suffix.lower() != ".png":
        raise BadInput(f"{out}: expected a .png file for --out")
    with OceanWorld(scen) as world:
        image = map_image(world, args.px)
    try:
        print(save_png(out, image))
    except OSError as exc:
        raise BadInput(f"{out}: cannot write the map: {exc.strerror or exc}") from None
    return 0


@cli_main
def main(argv: list[str]) -> int:
    if argv[:1] == ["preview"]:
        return preview(argv[1:])
    ap = argparse.ArgumentParser(
        prog="python -m sim",
        description="List the scenarios, or check scenario files or names. "
        "'python -m sim preview SCENARIO' writes a map.",
        epilog="Exit codes: 0 valid, 2 bad input (one line naming the file and key), 3 an internal error.",
    )
    ap.add_argument("files", nargs="*", help="scenario files (TOML or JSON) or names to check")
    ap.add_argument("--seed", type=seed_arg, help="seed to check them with (generated worlds: the world itself)")
    add_debug(ap)
    args = ap.parse_args(argv)
    if not args.files:
        for name in names():
            print(f"{name:<30}{load(name).description}")
        return 0
    for path in args.files:
        scen = check(load(path if path in names() else Path(path), args.seed))
        print(f"{path}: ok ({scen.name}, {scen.size_m:g} m, {len(scen.objects)} objects, {len(scen.faults)} faults)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
