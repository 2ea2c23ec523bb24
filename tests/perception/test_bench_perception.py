"""The perception benchmark's landscape placements: cruise-depth seabed frames and the mission starts' sweeps."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np

from oceanplan.perception.landscape import KIND_WORDS

_spec = importlib.util.spec_from_file_location(
    "bench_perception", Path(__file__).parents[2] / "benchmarks" / "bench_perception.py"
)
bench = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(bench)


def test_cruise_frames_hold_a_cruise_depth_over_every_landscape():
    seen = [
        (a, rgb.shape, truth) for a, rgb, truth in bench.cruise_frames(9, range(200, 201), np.random.default_rng(0))
    ]
    assert len(seen) == 9
    assert all(a >= bench.CRUISE_MIN_ALTITUDE_M for a, _, _ in seen)
    assert {shape for _, shape, _ in seen} == {(s, s, 3) for s in bench.SIZES}
    assert {kind for _, _, truth in seen for kind in truth if kind} == set(KIND_WORDS)


def test_mission_sweeps_take_the_start_sweep_of_each_world():
    sweep = list(bench.mission_sweeps("mission2", range(100, 102)))
    assert len(sweep) == 16 and all(rgb.shape == (128, 128, 3) for rgb, _ in sweep)
    assert sweep[0][1][1] == "canyon"  # Mission 2 starts over a canyon, heading north


def test_score_thirds_skips_thirds_that_meet_no_seabed(embedded):
    table = bench.Counter()
    rgb = np.zeros((64, 64, 3), np.uint8)
    said = [d.kind for d in embedded.seabed.describe(rgb)]
    right, scored = bench.score_thirds(embedded.seabed, rgb, (None, "plain", None), table)
    assert scored == 1 and right == (said[1] == "bright plain")
    assert sum(table.values()) == 1 and table["bright plain", said[1]] == 1


def test_sense_views_hold_the_cruise_depth_and_label_both_frames():
    views = list(bench.sense_views(6, range(200, 201), np.random.default_rng(0)))
    assert len(views) == 6
    assert all(rgb.shape == seabed.shape and not np.array_equal(rgb, seabed) for rgb, seabed, _, _ in views)
    assert any("warship" in below and "warship" not in level for _, _, level, below in views)  # Mission 1's wreck
    assert all(level | below <= {"coral_reef", "glider", "warship"} for _, _, level, below in views)
