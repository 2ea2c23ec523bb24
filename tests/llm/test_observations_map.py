"""Perception's input type and the semantic map M_t."""

from __future__ import annotations

import pytest

from oceanplan.errors import InputError
from oceanplan.llm.observations import parse_landscape, parse_seen
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.map.places import Place
from oceanplan.types import AREA_PHRASE, LandscapeDescriptor, Observation, SceneDescription


def test_parse_seen_and_landscape():
    assert parse_seen("coral reef close") == Observation("coral_reef", "close")
    assert parse_seen("warship center-far").area == "front"
    land = parse_landscape("bright plain ahead")
    assert (land.kind, land.area, land.text) == ("bright plain", "front", "a bright plain in front")


@pytest.mark.parametrize(
    ("call", "fragment"),
    [
        (lambda: parse_seen("warship"), "expected 'LABEL POSITION'"),
        (lambda: parse_seen("warship far-away"), "unknown position 'far-away'"),
        (lambda: parse_landscape("bright plain upstairs"), "got 'bright plain upstairs'"),
        (lambda: Observation("warship", "close", confidence=1.5), "confidence 1.5"),
        (lambda: LandscapeDescriptor("plain", "north"), "unknown area 'north'"),
    ],
)
def test_bad_observations_are_rejected(call, fragment):
    with pytest.raises(InputError, match=fragment):
        call()


def test_map_update_records_sightings_relations_and_explored_areas():
    phase1 = SceneDescription(
        (Observation("warship", "right-far", 0.8), Observation("glider", "right-far", 0.7)),
        (LandscapeDescriptor("narrow canyon", "right"),),
        heading_deg=90.0,
    )
    m1 = SemanticMap().update(phase1)
    assert m1.phase == 1 and len(m1.sightings) == 3
    assert m1.relations() == ("A glider is near the warship on the right (phase 1)",)
    assert m1.unexplored() == () and m1.places == ()
    places = (
        Place("region_1_2", 75.0, 125.0, "frontier", 2500.0, 0.2, 60.0, 45.0, "an unexplored narrow canyon"),
        Place("region_2_2", 125.0, 125.0, "frontier", 2500.0, 0.1, 80.0, 90.0, "a partly explored plain"),
    )
    m2 = m1.update(
        SceneDescription((), (LandscapeDescriptor("bright plain", "right"),)), places, explored=["region_2_2"]
    )
    assert m2.phase == 2 and m2.explored == {"region_2_2"} and m2.unexplored() == places[:1]
    assert m2.landscapes()["right"].name == "bright plain"  # the newest landscape per area wins
    assert m2.objects("glider")[0].phase == 1 and m1.explored == frozenset()  # m1 is unchanged
    text = str(m2)
    assert "phase 1: object warship right-far (confidence 0.80, heading 90 deg)" in text
    assert "A glider is near the warship on the right" in text
    assert "region_1_2: an unexplored narrow canyon" in text
    assert "region_2_2: a partly explored plain (explored)" in text


def _all_pairs_relations(m: SemanticMap) -> tuple[str, ...]:
    """The relations as every pair of sightings gives them: the reference `relations` must match."""
    lines = []
    for i, a in enumerate(m.sightings):
        for b in m.sightings[i + 1 :]:
            if a.kind == b.kind == "object" and a.phase == b.phase and a.area == b.area and a.name != b.name:
                lines.append(
                    f"A {b.name.replace('_', ' ')} is near the {a.name.replace('_', ' ')} "
                    f"{AREA_PHRASE[a.area]} (phase {a.phase})"
                )
    return tuple(dict.fromkeys(lines))


def test_relations_pair_objects_of_one_phase_and_area_in_sighting_order():
    o = Observation
    scenes = [
        SceneDescription(  # areas interleaved, classes seen twice in one area (duplicate pairs), a landscape
            (
                o("warship", "right-far"),
                o("glider", "center-far"),
                o("glider", "right-far"),
                o("warship", "right-far"),
                o("glider", "right-far"),
            ),
            (LandscapeDescriptor("narrow canyon", "right"),),
        ),
        SceneDescription((o("coral_reef", "center-far"), o("glider", "center-far"), o("warship", "right-far"))),
        SceneDescription((o("glider", "right-far"),)),  # alone in its area: no relation
        SceneDescription((o("glider", "center-far"), o("coral_reef", "center-far"), o("glider", "center-far"))),
    ]
    m = SemanticMap()
    for scene in scenes:
        m = m.update(scene)
    assert m.relations() == _all_pairs_relations(m)
    assert m.relations() == (
        "A glider is near the warship on the right (phase 1)",
        "A warship is near the glider on the right (phase 1)",
        "A glider is near the coral reef in front (phase 2)",
        "A coral reef is near the glider in front (phase 4)",
        "A glider is near the coral reef in front (phase 4)",
    )


def test_object_heading_overrides_the_scenes_even_when_zero():
    scene = SceneDescription((Observation("glider", "close", heading_deg=0.0),), heading_deg=90.0)
    assert SemanticMap().update(scene).sightings[0].heading_deg == 0.0


def test_labels_are_stored_as_domain_objects():
    assert Observation("Coral Reef", "close").label == "coral_reef"
