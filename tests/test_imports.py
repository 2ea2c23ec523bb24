"""The import graph of oceanplan/, sim/ and policies/ (imports inside functions included): the contracts in
.importlinter hold, and no module imports itself through others."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import grimp

ROOT = Path(__file__).resolve().parents[1]
CONTRACTS = ROOT / ".importlinter"
PACKAGES = ("oceanplan", "sim", "policies")


def test_import_contracts_are_kept():
    lint = Path(sys.executable).with_name("lint-imports")  # installed by pip install -e '.[test]'
    result = subprocess.run(
        [str(lint), "--config", str(CONTRACTS), "--no-cache"], cwd=ROOT, capture_output=True, text=True
    )
    assert result.returncode == 0, result.stdout + result.stderr


def test_no_module_is_part_of_a_cycle():
    """acyclic_siblings compares the children of one package, so it cannot see a package's __init__ in a
    cycle with its own modules, nor a cycle between the root packages: the module graph itself can."""
    graph = grimp.build_graph(*PACKAGES, cache_dir=None)
    cycles = [
        " -> ".join((a, *graph.find_shortest_chain(importer=b, imported=a)))
        for a in sorted(graph.modules)
        for b in sorted(graph.find_modules_directly_imported_by(a))
        if graph.chain_exists(importer=b, imported=a)
    ]
    assert not cycles, "\n".join(cycles)
