"""The oracle backend: ground truth from the simulator, labelled as such."""

from __future__ import annotations

import pytest

from oceanplan.config import VLMConfig
from oceanplan.errors import InputError
from oceanplan.perception.backends import BACKENDS, make_perception
from oceanplan.perception.geometry import category
from oceanplan.perception.make_references import aim, target_point


def test_oracle_reports_what_the_segmentation_shows(tiny):
    oracle = make_perception(VLMConfig(backend="oracle"), world=tiny)
    aim(tiny, target_point(tiny, "glider"), 6.0, 200, 20, 0, 1.0)
    truth = tiny.objects_in_view(64, 64)
    scene = oracle.describe(tiny.camera(64, 64).rgb, heading_deg=12.0)
    assert [(o.label, o.position) for o in scene.objects] == [
        (v.kind, category(v.kind, v.bbox, (64, 64), v.distance_m)) for v in truth]
    assert scene.objects[0].position == "right-far"
    assert all(o.confidence == 1.0 and o.heading_deg == 12.0 for o in scene.objects)
    assert oracle.source == "simulator ground truth"
    assert all(d.text.endswith("(ground truth)") and d.kind == "bright plain" for d in scene.landscapes)


def test_oracle_ignores_the_pixels(tiny):
    import numpy as np

    oracle = make_perception(VLMConfig(backend="oracle"), world=tiny)
    aim(tiny, target_point(tiny, "reef"), 10.0, 200, 0, 0, 1.0)
    assert [o.label for o in oracle.detect(np.zeros((64, 64, 3), np.uint8))] == ["coral_reef"]


def test_oracle_needs_the_world_and_unknown_backends_are_named():
    with pytest.raises(InputError, match="needs the world"):
        make_perception(VLMConfig(backend="oracle"))
    with pytest.raises(InputError, match="embedded, oracle, openai"):
        make_perception(VLMConfig(backend="sonar"))
    assert list(BACKENDS) == ["embedded", "oracle", "openai"]
