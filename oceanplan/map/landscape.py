"""The landscape belief: what kind of seabed each cell is, from perception's per-view descriptors.

Each camera frame's class probabilities are fused by summed log-likelihoods in the cells it covered;
cells never seen get a Gaussian spread of the nearby observed ones, so a canyon seen at its edge is
believed to go on a little beyond it, and far from any observation there is no opinion.
"""

from __future__ import annotations

from collections.abc import Mapping

import cv2
import numpy as np

from oceanplan.errors import InputError

LANDSCAPE_FLOOR = 0.02
"""No frame's class probability counts below this: one odd frame cannot veto a kind for good."""
LANDSCAPE_PSEUDO = 0.02
"""Pseudo-weight of the uniform landscape in the spread: beyond ~2 spreads from any observation, no opinion."""


class Landscape:
    """Fused landscape evidence over an n x n grid of `cell_m` cells, and the belief it gives."""

    def __init__(self, n: int, cell_m: float, kinds: tuple[str, ...], spread_m: float = 60.0) -> None:
        self.n, self.cell_m, self.kinds, self.spread_m = n, float(cell_m), tuple(kinds), spread_m
        self.loglik = np.zeros((n, n, len(kinds)), np.float32)
        self.frames = np.zeros((n, n), np.int32)
        """Frames whose landscape evidence was fused into each cell."""
        self._belief: np.ndarray | None = None
        self._grid: tuple | None = None

    def add(self, win: tuple[slice, slice], mask: np.ndarray, landscape: Mapping[str, float]) -> None:
        """One frame's class probabilities into the cells `mask` of window `win`."""
        self.loglik[win][mask] += self._log_evidence(landscape)
        self.frames[win][mask] += 1
        self._belief = None

    def _log_evidence(self, landscape: Mapping[str, float]) -> np.ndarray:
        """Class probabilities as log-likelihoods over the kinds; the mass not given is shared by the kinds
        not named ({'narrow canyon': 0.7} leaves 0.15 to each of two others)."""
        unknown = sorted(set(landscape) - set(self.kinds))
        if unknown:
            raise InputError(
                f"unknown landscape {unknown[0]!r}; expected one of: {', '.join(self.kinds)}", where="belief map"
            )
        p = np.array([max(float(landscape.get(k, 0.0)), 0.0) for k in self.kinds])
        missing = [i for i, k in enumerate(self.kinds) if k not in landscape]
        if missing:
            p[missing] = max(1.0 - p.sum(), 0.0) / len(missing)
        if p.sum() <= 0:
            return np.zeros(len(self.kinds), np.float32)
        p = np.maximum(p / p.sum(), LANDSCAPE_FLOOR)
        return np.log(p / p.sum()).astype(np.float32)

    def belief(self) -> np.ndarray:
        """(n, n, K) P(kind | cell): the fused evidence where a frame saw the cell, elsewhere the observed
        cells' beliefs spread by a Gaussian of `landscape_spread_m` (uniform far from any)."""
        if self._belief is not None:
            return self._belief
        k, n = len(self.kinds), self.n
        iy, ix = np.nonzero(self.frames)
        ll = self.loglik[iy, ix]
        obs = np.exp(ll - ll.max(axis=1, keepdims=True))
        obs /= obs.sum(axis=1, keepdims=True)
        f = max(1, round(self.spread_m / self.cell_m / 3.0))  # blur ~3 px wide on a coarser grid
        nc = -(-n // f)
        where = (iy // f) * nc + ix // f
        sigma = self.spread_m / (self.cell_m * f)
        if self._grid is None or self._grid[0] != f:
            # coarse cell centres sit at (j + 0.5) * f - 0.5 fine cells: sample them bilinearly there
            t = np.clip((np.arange(n) + 0.5) / f - 0.5, 0, nc - 1).astype(np.float32)
            self._grid = (f, *np.meshgrid(t, t))
        fine = []
        for i in range(k):
            coarse = np.bincount(where, obs[:, i], nc * nc).astype(np.float32).reshape(nc, nc) / (f * f)
            fine.append(
                cv2.remap(cv2.GaussianBlur(coarse, (0, 0), sigma), self._grid[1], self._grid[2], cv2.INTER_LINEAR)
            )
        # the observed share nearby is the sum of the spread beliefs (each observed cell's sums to 1)
        weight = sum(fine) + np.float32(LANDSCAPE_PSEUDO)
        belief = np.stack([(p + np.float32(LANDSCAPE_PSEUDO / k)) / weight for p in fine], axis=2)
        belief[iy, ix] = obs
        self._belief = belief
        return belief
