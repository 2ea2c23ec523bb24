"""Places: stable block names, frontiers, words, and the rate that trades mass against distance."""

from __future__ import annotations

import numpy as np
import pytest

from oceanplan.errors import InputError
from oceanplan.map.belief import BeliefMap
from oceanplan.map.places import BLOCK_M, Place, candidates, explored_blocks, place, place_at

NEIGHBOURS = {f"region_{i}_{j}" for i in (3, 4, 5) for j in (3, 4, 5)} - {"region_4_4"}


def swept(size_m: float = 500.0) -> BeliefMap:
    """One full-circle look of 40 m at (225, 225): block region_4_4 (200-250 m) covered whole."""
    bm = BeliefMap(size_m)
    bm.look(225.0, 225.0, 0.0, 360.0, 40.0, {"narrow canyon": 0.9}, 0.0)
    return bm


def test_place_names_resolve_to_block_centres():
    assert place("region_12_7") == (12.5 * BLOCK_M, 7.5 * BLOCK_M)
    assert place("region_1_1", size_m=80.0) == (65.0, 65.0)  # the part of the block inside the map
    for bad in ("region_1", "area_left", "region_-1_2"):
        with pytest.raises(InputError):
            place(bad)
    with pytest.raises(InputError, match="outside"):
        place("region_9_0", size_m=400.0)


def test_frontier_detection():
    bm = swept()
    assert explored_blocks(bm) == ("region_4_4",)
    found = candidates(bm, 225.0, 225.0, k=20)
    frontier = {p.name for p in found if p.kind == "frontier"}
    assert frontier == NEIGHBOURS  # each neighbour in its own compass octant
    assert "region_4_4" not in {p.name for p in found}
    east = next(p for p in found if p.name == "region_5_4")
    # a visit goes to the block's unseen probability: past its centre, away from the swept block
    assert east.bearing_deg == pytest.approx(90.0) and 50.0 < east.distance_m < 75.0
    assert "east" in east.text and "partly explored" in east.text


def test_names_are_stable_across_calls_and_phases():
    bm = swept()
    first = candidates(bm, 225.0, 225.0)
    assert [p.name for p in first] == [p.name for p in candidates(bm, 225.0, 225.0)]
    for p in first:
        if p.kind != "sighting":
            cx, cy = place(p.name, size_m=bm.size_m)  # the block's centre; the visit point lies inside it
            assert abs(p.x - cx) <= 25.0 and abs(p.y - cy) <= 25.0
            assert place_at(bm, p.x, p.y, 225.0, 225.0, "waypoint").name == p.name
    bm.set_prior({"narrow canyon": 1.0})
    bm.look(400.0, 400.0, 0.0, 360.0, 20.0, None, 50.0)  # a later phase elsewhere
    again = {p.name: p for p in candidates(bm, 225.0, 225.0, k=20)}
    for p in first:
        if p.name in again:
            assert (again[p.name].x, again[p.name].y) == pytest.approx((p.x, p.y), abs=5.0)  # follows the posterior


def test_words_name_the_landscape_and_depth_trend():
    bm = swept()
    for x in np.arange(125.0, 226.0, 3.0):  # the seabed deepens 10 cm per metre eastward
        bm.sound(x, 225.0, -40.0 - 0.1 * (x - 125.0))
    east = next(p for p in candidates(bm, 225.0, 225.0, k=20) if p.name == "region_5_4")
    assert "narrow canyon" in east.text and "deepening seabed" in east.text and "0.25 ha" in east.text
    west = place_at(bm, 75.0, 225.0, 225.0, 225.0, "waypoint")  # upslope of the median sounding (x = 175)
    assert "rising seabed" in west.text


def test_words_say_what_a_place_is_and_stay_the_same_as_the_vehicle_moves():
    bm = swept()
    bm.sight("warship", 310.0, 310.0, 0.8, 5.0)
    here, there = candidates(bm, 225.0, 225.0, k=20), candidates(bm, 240.0, 200.0, k=20)
    assert {p.kind for p in here} == {"frontier", "landscape", "sighting"}
    for p in here:
        assert p.text.startswith(f"{p.words} about ") and p.about == p.words and "%" not in p.words
    east = next(p for p in here if p.name == "region_5_4")
    assert east.words == "a partly explored narrow canyon"
    moved = {p.name: p for p in there}
    same = [p for p in here if p.name in moved]
    assert same and all(moved[p.name].words == p.words for p in same)
    assert any(moved[p.name].text != p.text for p in same)  # the distances changed, the words did not
    seen = next(p for p in here if p.kind == "sighting")
    assert seen.words == "the warship seen (confidence 0.80)"
    given = Place("region_1_1", 0.0, 0.0, "frontier", 0.0, 0.0, 0.0, 0.0, "an unexplored plain here")
    assert given.about == given.text  # a place built without words is matched by its text


def test_best_candidate_trades_mass_against_distance():
    def best(far_factor: float):
        bm = BeliefMap(1000.0)
        prior = np.ones((bm.n, bm.n))
        near, far = np.zeros_like(prior, bool), np.zeros_like(prior, bool)
        near[100:110, 110:120] = True  # region_11_10, about 80 m from (500, 500)
        far[20:30, 20:30] = True  # region_2_2, about 530 m away
        prior[near] = 3.0
        prior[far] = far_factor
        bm.set_prior_cells(prior)
        return candidates(bm, 500.0, 500.0, k=6)

    def near_block(place, cx: float, cy: float) -> bool:  # the block or a neighbour: heading toward it
        return abs(place.x - cx) <= 75.0 and abs(place.y - cy) <= 75.0

    found = best(10.0)
    assert near_block(found[0], 575.0, 525.0)  # toward region_11_10
    assert [p.score for p in found] == sorted((p.score for p in found), reverse=True)
    assert all(p.score > 0 for p in found)
    assert near_block(best(100.0)[0], 125.0, 125.0)  # toward region_2_2: far, but rich enough to be worth the trip


def test_explored_ground_only_on_revisit():
    bm = BeliefMap(100.0)
    bm.look(50.0, 50.0, 0.0, 360.0, 80.0)
    assert len(explored_blocks(bm)) == 4
    assert candidates(bm, 50.0, 50.0) == ()
    again = candidates(bm, 50.0, 50.0, revisit=True)
    assert again and {p.kind for p in again} == {"landscape"} and "an explored" in again[0].text


def test_sightings_are_offered():
    bm = swept()
    bm.sight("warship", 310.0, 310.0, 0.8, 5.0)
    bm.sight("glider", 300.0, 180.0, 0.6, 6.0)
    bm.sight("warship", 320.0, 320.0, 0.7, 4.0)  # older: the newer sighting of the warship is offered
    found = candidates(bm, 225.0, 225.0, k=4)
    seen = {p.name: p for p in found if p.kind == "sighting"}
    assert set(seen) == {"region_6_6", "region_6_3"} and len(found) == 4
    assert seen["region_6_6"].text.startswith("the warship seen (confidence 0.80) about 120 m north-east")
    assert (seen["region_6_6"].x, seen["region_6_6"].y) == (310.0, 310.0)
