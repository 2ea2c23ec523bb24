"""The belief-map picture: a PNG of the documented size, with every overlay drawn."""

from __future__ import annotations

import math

import cv2
import numpy as np

from oceanplan.map.belief import BeliefMap
from oceanplan.map.picture import Truth, save_picture, scale
from oceanplan.map.places import candidates


def mapped(size_m: float) -> BeliefMap:
    bm = BeliefMap(size_m)
    x, t = 0.3 * size_m, 0.0
    for _ in range(4):
        for v in range(8):
            bm.look(x, 0.5 * size_m, 2 * math.pi * v / 8, 80.0, 25.0, {"bright plain": 0.8}, t, sweep=t)
        bm.move(x, 0.5 * size_m, x + 40.0, 0.5 * size_m, t + 27.0)
        bm.sound(x, 0.5 * size_m, -50.0 - 0.02 * x)
        x, t = x + 40.0, t + 27.0
    bm.sight("warship", x, 0.5 * size_m + 10.0, 0.9, t)
    bm.set_prior({"narrow canyon": 1.0, "deeper seabed": 1.0})
    return bm


def test_picture_writes_a_png_of_the_right_size(tmp_path):
    bm = mapped(400.0)
    found = candidates(bm, *bm.track[-1])
    truth = Truth(track=((120.0, 200.0), (290.0, 205.0)), objects=(("warship", 300.0, 215.0),))
    path = save_picture(bm, tmp_path / "pics" / "map.png", places=found, chosen=found[0].name, truth=truth)
    img = cv2.imread(str(path))
    s = scale(bm)
    assert s == 7 and img.shape == (bm.n * s, 2 * bm.n * s, 3)
    assert (img[..., 1] > 200).any() and (img[..., 2] > 200).any()  # the truth (green) and the chosen place (red)
    left, right = img[:, : bm.n * s], img[:, bm.n * s + 1 :]
    assert not np.array_equal(left, right[:, : left.shape[1]])


def test_picture_of_a_full_size_map(tmp_path):
    bm = mapped(3000.0)
    found = candidates(bm, *bm.track[-1])
    path = save_picture(bm, tmp_path / "big.png", places=found, chosen=found[0])
    assert cv2.imread(str(path)).shape == (600, 1200, 3)
