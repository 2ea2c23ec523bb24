"""benchmarks/bench_landscape_reach.py: the worlds' landscape correlation beside the belief map's spread."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np

_spec = importlib.util.spec_from_file_location(
    "bench_landscape_reach", Path(__file__).parents[1] / "benchmarks" / "bench_landscape_reach.py"
)
reach = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(reach)


def test_worlds_keep_plains_further_than_canyons_and_the_map_falls_back_on_a_third():
    worlds, base = reach.world_reach(["wreck"], [0, 1, 2], 2000)
    plain, canyon = (reach.REGION_KINDS.index(k) for k in ("plain", "canyon"))
    assert np.isclose(base.sum(), 1.0) and base[canyon] < base[plain]
    at = {d: i for i, d in enumerate(reach.DISTANCES_M)}
    assert worlds[canyon][at[25]] > worlds[canyon][at[100]] > worlds[canyon][at[300]]  # a canyon fades
    assert worlds[plain][at[100]] > worlds[canyon][at[100]]
    model = reach.map_reach()
    assert np.allclose(model[:, -1], 1 / 3, atol=0.01)  # 300 m from one sweep: no opinion
    assert (model[:, 0] > 0.6).all()
