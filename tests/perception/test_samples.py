"""The training and benchmark samples: where the camera is put for a sense view."""

from __future__ import annotations

import numpy as np
import pytest

from oceanplan.perception.samples import CRUISE_Z_M, sense_views
from sim import OceanWorld


@pytest.mark.parametrize("altitude", [12.0, 0.0])
def test_sense_views_are_taken_at_the_survey_altitude_over_deep_seabed(monkeypatch, altitude):
    """With a survey altitude, a view over seabed deeper than the cruise depth plus that altitude is taken
    that far above it (as navigate holds it); without, at the cruise depth."""
    placed = []
    real = OceanWorld.set_pose

    def spy(self, x, y, z, *args, **kwargs):
        placed.append((z, float(self.heights.height_at(x, y))))
        return real(self, x, y, z, *args, **kwargs)

    monkeypatch.setattr(OceanWorld, "set_pose", spy)
    rng = np.random.default_rng(0)
    views = list(
        sense_views(9, range(2000, 2001), rng, scenarios=(), generated="procedural:wreck", altitude_m=altitude)
    )
    assert len(views) == 9 and len(placed) == 9
    for z, seabed in placed:
        assert z == pytest.approx(min(-CRUISE_Z_M, seabed + altitude) if altitude else -CRUISE_Z_M)
    if altitude:
        assert any(z < -CRUISE_Z_M - 1 for z, _ in placed)  # the warship's canyon floor lies deep
