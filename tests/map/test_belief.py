"""BeliefMap: the posterior under looks, footprints, landscape fusion, the depth trend, the prior, the track."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from oceanplan.errors import InputError
from oceanplan.map.belief import DEPTH_TRENDS, LANDSCAPE_KINDS, BeliefMap, Sighting


def cell(bm: BeliefMap, x: float, y: float) -> tuple[int, int]:
    return bm.cell(x, y)


def sweep(bm: BeliefMap, x: float, y: float, t: float, landscape=None, range_m: float = 25.0) -> None:
    for v in range(8):
        bm.look(x, y, 2 * math.pi * v / 8, 80.0, range_m, landscape, t, sweep=(x, y, t))


def test_look_lowers_footprint_by_one_minus_pd_and_raises_the_rest():
    bm = BeliefMap(200.0, pd=0.8)
    before = bm.probability.copy()
    assert np.allclose(before, before.flat[0])
    assert bm.look(100.0, 100.0, 0.0, 80.0, 25.0) > 0
    after = bm.probability
    ratio = after / before
    inside = bm.looks > 0
    assert np.allclose(ratio[inside] / ratio[~inside].mean(), 0.2)  # exactly (1 - pd) relative to the rest
    assert (ratio[~inside] > 1.0).all()  # renormalised: probability moved to ground not looked at
    assert after.sum() == pytest.approx(1.0)
    assert bm.misses[inside].max() == 1


def test_footprint_is_a_sector_ahead():
    bm = BeliefMap(200.0)
    bm.look(100.0, 100.0, 0.0, 80.0, 25.0)  # heading east (ENU: 0 = east)
    covered = bm.looks > 0
    assert covered[cell(bm, 120.0, 100.0)]  # 20 m ahead
    assert not covered[cell(bm, 135.0, 100.0)]  # beyond the range
    assert not covered[cell(bm, 100.0 + 20 * math.cos(1.2), 100.0 + 20 * math.sin(1.2))]  # 69 deg off the axis
    _, xs = np.nonzero(covered)
    assert (bm.centres[xs] > 100.0).all()  # nothing behind or abeam
    north = BeliefMap(200.0)
    north.look(100.0, 100.0, math.pi / 2, 80.0, 25.0)
    assert north.looks[cell(north, 100.0, 120.0)] and not north.looks[cell(north, 120.0, 100.0)]


def test_sweep_counts_one_look_per_cell():
    bm = BeliefMap(200.0)
    sweep(bm, 100.0, 100.0, 0.0)
    seen = bm.looks > 0
    assert bm.looks.max() >= 2  # the 8 views of 80 deg overlap
    assert bm.misses[seen].max() == 1 and bm.misses[seen].min() == 1
    assert bm.coverage(100.0, 100.0, 20.0) > 0.95 and bm.explored(100.0, 100.0, 20.0)
    assert not bm.explored(100.0, 160.0, 20.0)


def test_landscape_fusion_converges_and_spreads():
    bm = BeliefMap(400.0)
    evidence = {"narrow canyon": 0.5, "bright plain": 0.3, "dark rocky hill": 0.2}
    for t in range(10):
        bm.look(200.0, 200.0, 0.0, 80.0, 25.0, evidence, float(t))
    belief = bm.landscape_belief()
    k = LANDSCAPE_KINDS.index("narrow canyon")
    assert belief[cell(bm, 215.0, 200.0)][k] > 0.95
    near, far = belief[cell(bm, 200.0, 240.0)], belief[cell(bm, 200.0, 390.0)]
    assert near.argmax() == k and near[k] > 0.5  # unseen but 40 m away: predicted from its neighbours
    assert np.allclose(far, 1 / 3, atol=0.05)  # 190 m away: no opinion
    assert np.allclose(belief.sum(axis=2), 1.0, atol=1e-5)
    one = BeliefMap(400.0)
    one.look(200.0, 200.0, 0.0, 80.0, 25.0, {"bright plain": 0.7})  # unnamed kinds share the rest
    assert one.landscape_belief()[cell(one, 215.0, 200.0)] == pytest.approx([0.7, 0.15, 0.15], abs=1e-5)


def test_depth_trend_marks_downslope_deeper():
    bm = BeliefMap(1000.0)
    for x in np.arange(400.0, 600.0, 3.0):  # a straight track east, the seabed deepening 5 cm per metre eastward
        bm.sound(x, 500.0, -60.0 - 0.05 * (x - 400.0))
    d = bm.depth_belief()
    deep, shallow, level = (DEPTH_TRENDS.index(t) for t in ("deeper seabed", "shallower seabed", "level seabed"))
    # against the median sounding (x = 500): a reference that does not move with the vehicle
    assert d[cell(bm, 500.0, 500.0)].argmax() == level
    assert d[cell(bm, 700.0, 500.0)][deep] > d[cell(bm, 600.0, 500.0)][deep] > 0.5  # downslope, and further
    assert np.allclose(d[cell(bm, 600.0, 950.0)], 1 / 3, atol=0.1)  # far beyond the trend's reach: no opinion
    assert d[cell(bm, 400.0, 500.0)].argmax() == shallow
    across, under = d[cell(bm, 600.0, 620.0)], d[cell(bm, 600.0, 500.0)]
    assert np.allclose(across, under, atol=0.05)  # across the track: the track fixes no slope there
    assert np.allclose(d.sum(axis=2), 1.0, atol=1e-5)
    assert len(bm.soundings) == 67
    bm.sound(598.0, 500.0, -70.0)  # closer than half a cell to the last one: dropped
    assert len(bm.soundings) == 67
    bm.sound_swath(np.array([600.0, 601.0, 640.0]), np.array([520.0, 521.0, 520.0]), np.array([-70.0, -72.0, -71.0]))
    assert len(bm.soundings) == 69 and bm.soundings[-2:, 2].tolist() == [-71.0, -71.0]  # one per cell, averaged


def test_uniform_prior_without_weights():
    bm = BeliefMap(300.0)
    bm.look(150.0, 150.0, 0.0, 80.0, 25.0, {"narrow canyon": 0.9})
    bm.set_prior({})
    assert np.allclose(bm.prior, 1.0 / bm.n**2)
    bm.set_prior({"narrow canyon": 0.0})  # no positive weight: nothing to prefer
    assert np.allclose(bm.prior, 1.0 / bm.n**2)


def test_prior_weights_favour_the_weighted_class():
    bm = BeliefMap(600.0)
    for t in range(3):
        sweep(bm, 150.0, 300.0, float(t), {"narrow canyon": 0.8})
        sweep(bm, 450.0, 300.0, float(t), {"bright plain": 0.8})
    bm.set_prior({"narrow canyon": 1.0, "bright plain": 0.1})
    canyon, plain = bm.prior[cell(bm, 150.0, 300.0)], bm.prior[cell(bm, 450.0, 300.0)]
    assert canyon > 5 * plain
    assert bm.prior[cell(bm, 150.0, 340.0)] > bm.prior[cell(bm, 450.0, 340.0)]  # unseen, beside each
    assert bm.prior.min() > 0  # the floor: the target may be anywhere
    post = bm.probability.copy()
    bm.set_prior({"narrow canyon": 1.0, "bright plain": 0.1})  # idempotent, the looks kept
    assert np.array_equal(post, bm.probability)
    assert post[cell(bm, 150.0, 300.0)] < bm.prior[cell(bm, 150.0, 300.0)]


def test_prior_depth_weights():
    bm = BeliefMap(1000.0)
    for x in np.arange(400.0, 600.0, 2.0):
        bm.sound(x, 500.0, -60.0 - 0.05 * (x - 400.0))
    bm.set_prior({"deeper seabed": 1.0, "level seabed": 0.2})
    assert bm.prior[cell(bm, 800.0, 500.0)] > 3 * bm.prior[cell(bm, 400.0, 500.0)]


def test_bad_input_is_refused():
    bm = BeliefMap(200.0)
    with pytest.raises(InputError, match="unknown landscape"):
        bm.look(100.0, 100.0, 0.0, 80.0, 25.0, {"sandy plain": 1.0})
    with pytest.raises(InputError, match="unknown class"):
        bm.set_prior({"warship": 1.0})
    with pytest.raises(InputError, match=">= 0"):
        bm.set_prior({"narrow canyon": -1.0})
    with pytest.raises(InputError):
        BeliefMap(200.0, pd=1.0)
    assert bm.classes == LANDSCAPE_KINDS + DEPTH_TRENDS


def test_recovered_fraction_zero_on_a_line_and_positive_doubling_back():
    bm = BeliefMap(1000.0)
    x, t = 100.0, 0.0
    for _ in range(15):  # sweep, then 40 m east at 1.5 m/s, in 1 s steps
        sweep(bm, x, 500.0, t)
        for _ in range(27):
            bm.move(x, 500.0, x + 1.5, 500.0, t + 1.0)
            x, t = x + 1.5, t + 1.0
    assert bm.track_m == pytest.approx(15 * 27 * 1.5)
    assert bm.recovered_fraction == 0.0
    for _ in range(300):  # back west over the ground swept minutes ago (the last 2 minutes' does not count)
        bm.move(x, 500.0, x - 1.5, 500.0, t + 1.0)
        x, t = x - 1.5, t + 1.0
    assert 0.25 < bm.recovered_fraction < 450 / (607.5 + 450)
    assert bm.track[-1] == (x, 500.0)


def test_sightings_and_state():
    bm = BeliefMap(200.0)
    s = bm.sight("warship", 120.0, 80.0, 0.9, 12.0)
    assert bm.sightings == (s,) and isinstance(s, Sighting)
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.x = 0.0  # type: ignore[misc]
    sweep(bm, 100.0, 100.0, 0.0)
    bm.move(100.0, 100.0, 110.0, 100.0, 5.0)
    state = bm.state()
    json.dumps(state)
    assert state["sightings"] == 1 and state["track_m"] == 10.0
    assert 0.1 < state["covered_ha"] < 0.25  # a 25 m disc: 0.196 ha
    assert 0 < state["pod"] < 1 and state["max_probability"] > 1.0 / bm.n**2
