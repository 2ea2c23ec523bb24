"""A sense sweep into the map: footprints within what the seabed frame sees, landscapes, sightings."""

import math
from dataclasses import dataclass

import pytest

from oceanplan.map.belief import BeliefMap
from oceanplan.map.observe import detection, landscape_evidence, observe_views, reach_m
from oceanplan.types import LandscapeDescriptor, Observation, SceneDescription


@dataclass(frozen=True)
class View:
    heading: float
    scene: SceneDescription


def test_reach_is_bounded_by_visibility_and_by_the_seabed_frame():
    assert reach_m(30.0, 25.0) == 0.0  # the seabed is beyond the visibility
    assert reach_m(2.0, 25.0) == pytest.approx(20.0)  # close to the bottom: the level frame's reach
    assert reach_m(8.0, 25.0) == pytest.approx(8.0 / math.tan(math.radians(20.0)))  # the seabed frame's
    assert reach_m(18.0, 25.0) == pytest.approx(math.sqrt(25.0**2 - 18.0**2))  # then the visibility bounds it


def test_detection_fades_as_the_seabed_nears_the_visibility_limit():
    assert detection(0.8, 5.0, 25.0) == pytest.approx(0.8)
    assert detection(0.8, 20.0, 25.0) == pytest.approx(0.4)
    assert detection(0.8, 30.0, 25.0) == 0.0


def test_landscape_evidence_normalises_the_descriptors_of_a_view():
    scene = SceneDescription(
        (),
        (
            LandscapeDescriptor("narrow canyon", "front", confidence=0.6),
            LandscapeDescriptor("bright plain", "front", confidence=0.2),
        ),
    )
    evidence = landscape_evidence(scene, ("bright plain", "dark rocky hill", "narrow canyon"))
    assert evidence == pytest.approx({"bright plain": 0.25, "dark rocky hill": 0.0, "narrow canyon": 0.75})
    assert landscape_evidence(SceneDescription(), ("bright plain",)) is None


def test_a_sweep_covers_a_disc_once_and_places_sightings_along_their_bearing():
    belief = BeliefMap(1000.0)
    views = [View(2 * math.pi * k / 8, SceneDescription()) for k in range(8)]
    views[2] = View(math.pi / 2, SceneDescription((Observation("warship", "center-far", 0.9),)))
    before = belief.probability[belief.cell(500.0, 500.0)]
    observe_views(belief, views, 500.0, 500.0, altitude_m=6.0, visibility_m=25.0, fov_deg=80.0, time_s=10.0)
    assert belief.coverage(500.0, 500.0, 12.0) > 0.95 and belief.coverage(580.0, 500.0, 5.0) == 0.0
    # eight overlapping views of one sweep are one look per cell: the miss factor is (1 - pd) once
    after = belief.probability[belief.cell(500.0, 500.0)]
    assert after < before and belief.misses[belief.cell(500.0, 500.0)] == 1
    assert belief.survival[belief.cell(500.0, 500.0)] == pytest.approx(0.2)
    (s,) = belief.sightings
    assert s.label == "warship" and s.y > 505.0 and abs(s.x - 500.0) < 1.0
