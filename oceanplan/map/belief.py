"""The belief map M_t: what the vehicle knows of the seabed, and where the target may still be.

World coordinates (ENU metres: x east, y north, the mission square [0, size_m]^2, dead-reckoned), over
square cells; arrays are indexed [iy, ix] (row = north). Bayesian search as search theory has it
(Koopman, Stone): a prior over cells from what the language model makes of the knowledge hints, each
look that saw nothing multiplying a cell's probability by (1 - pd), renormalised over the map.

What the prior reads, per cell:
* the landscape belief: perception's per-frame class probabilities fused by summed log-likelihoods in
  the cells a frame covered, and for cells never seen a Gaussian spread of the nearby observed ones;
* the depth trend: a weighted least-squares plane through the seabed soundings near the vehicle, as
  P(deeper | shallower | level seabed) than under the vehicle now. On the continental slope the
  seabed deepens toward canyon axes over hundreds of metres: the one cue beyond the 25 m camera.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Mapping
from dataclasses import dataclass

import cv2
import numpy as np

from oceanplan.errors import InputError

LANDSCAPE_KINDS = ("bright plain", "dark rocky hill", "narrow canyon")
"""The knowledge file's landscape kinds (the default; the mission passes the file's own)."""
DEPTH_TRENDS = ("deeper seabed", "shallower seabed", "level seabed")
"""The depth-trend classes the language model weighs beside the landscape kinds."""
LANDSCAPE_FLOOR = 0.02
"""No frame's class probability counts below this: one odd frame cannot veto a kind for good."""
LANDSCAPE_PSEUDO = 0.02
"""Pseudo-weight of the uniform landscape in the spread: beyond ~2 spreads from any observation, no opinion."""
RIDGE_M = 40.0
"""The depth plane's slope is shrunk unless the soundings spread well beyond this (a straight track
fixes no slope across it)."""


@dataclass(frozen=True)
class Sighting:
    """An object perception reported, at its estimated (dead-reckoned) position."""

    label: str
    x: float
    y: float
    confidence: float
    time_s: float


def _sigmoid(z: np.ndarray) -> np.ndarray:
    return 0.5 * (1 + np.tanh(0.5 * z))


class BeliefMap:
    """Coverage, landscape and depth belief, sightings and the target posterior over one mission square."""

    def __init__(self, size_m: float, cell_m: float = 5.0, kinds: tuple[str, ...] = LANDSCAPE_KINDS,
                 pd: float = 0.8, *, recovered_after_s: float = 120.0, landscape_spread_m: float = 60.0,
                 trend_radius_m: float = 400.0, trend_reach_m: float = 150.0, level_m: float = 3.0,
                 trend_scale_m: float = 1.5,
                 prior_floor: float = 0.05) -> None:
        if not (size_m > 0 and cell_m > 0 and cell_m <= size_m):
            raise InputError(f"a map of {size_m!r} m with {cell_m!r} m cells", where="belief map")
        if not 0.0 < pd < 1.0:
            raise InputError(f"pd {pd!r} is not within (0, 1)", where="belief map")
        if not kinds or len(set(kinds)) != len(kinds):
            raise InputError(f"landscape kinds {kinds!r} must be distinct and at least one", where="belief map")
        self.size_m, self.cell_m, self.pd = float(size_m), float(cell_m), float(pd)
        self.kinds = tuple(kinds)
        self.recovered_after_s = recovered_after_s
        self.landscape_spread_m, self.trend_radius_m = landscape_spread_m, trend_radius_m
        self.trend_reach_m = trend_reach_m
        self.level_m, self.trend_scale_m, self.prior_floor = level_m, trend_scale_m, prior_floor
        self.n = n = math.ceil(size_m / cell_m - 1e-9)
        self.centres = (np.arange(n) + 0.5) * cell_m
        """Cell centre coordinates along either axis (m)."""
        self.looks = np.zeros((n, n), np.int32)
        """Camera frames whose footprint covered each cell."""
        self.misses = np.zeros((n, n), np.int32)
        """Independent looks that saw nothing (frames of one sweep count once)."""
        self.survival = np.ones((n, n), np.float32)
        """P(not detected yet | target in the cell): the product of (1 - pd) over those looks."""
        self.first_look = np.full((n, n), np.inf)
        self._sweep = np.full((n, n), -1, np.int64)
        self._sweep_ids: dict[Hashable, int] = {}
        self.loglik = np.zeros((n, n, len(kinds)), np.float32)
        self.frames = np.zeros((n, n), np.int32)
        """Frames whose landscape evidence was fused into each cell."""
        self._soundings = np.zeros((0, 3))
        self._n_sound = 0
        self.sightings: tuple[Sighting, ...] = ()
        self.n_looks = 0
        """Frames that covered some cell."""
        self.track: list[tuple[float, float]] = []
        self.track_m = self.recovered_m = 0.0
        self.x = self.y = 0.5 * size_m
        self.time_s = 0.0
        self.weights: dict[str, float] = {}
        self._prior = np.full((n, n), 1.0 / (n * n))
        self._posterior: np.ndarray | None = None
        self._landscape: np.ndarray | None = None
        self._depth: tuple[tuple, np.ndarray] | None = None
        self._grid: tuple | None = None

    # ---- what the classes are ----------------------------------------------------------------------
    @property
    def classes(self) -> tuple[str, ...]:
        """The descriptor classes the language model weighs: the landscape kinds, then the depth trends."""
        return self.kinds + DEPTH_TRENDS

    def cell(self, x: float, y: float) -> tuple[int, int]:
        """(iy, ix) of the cell holding (x, y), clipped into the map."""
        c, top = self.cell_m, self.n - 1
        return min(max(int(y // c), 0), top), min(max(int(x // c), 0), top)

    # ---- evidence in -------------------------------------------------------------------------------
    def look(self, x: float, y: float, heading_rad: float, fov_deg: float, range_m: float,
             landscape: Mapping[str, float] | None = None, time_s: float = 0.0, *,
             sweep: Hashable | None = None, near_m: float = 0.0, pd: float | None = None) -> int:
        """One camera frame's seabed footprint (the sector of half-angle fov/2 about `heading_rad`, ENU: 0 =
        east, counter-clockwise, from `near_m` out to the horizontal `range_m`) looked at, seeing nothing of
        the target. Frames with the same `sweep` key count one look per cell: overlapping views of one
        sweep are not independent chances. `pd` overrides the map's detection probability for this look (a
        seabed near the edge of the visibility is seen worse). Returns the number of cells covered."""
        self.x, self.y, self.time_s = x, y, max(self.time_s, time_s)
        c, n = self.cell_m, self.n
        r = max(float(range_m), 0.0)
        ix0, ix1 = max(int((x - r) // c), 0), min(int((x + r) // c) + 1, n)
        iy0, iy1 = max(int((y - r) // c), 0), min(int((y + r) // c) + 1, n)
        if ix0 >= ix1 or iy0 >= iy1:
            return 0
        dx = self.centres[ix0:ix1][None, :] - x
        dy = self.centres[iy0:iy1][:, None] - y
        d2 = dx * dx + dy * dy
        mask = (d2 <= r * r) & (d2 >= near_m * near_m)
        if fov_deg < 360.0:
            along = dx * math.cos(heading_rad) + dy * math.sin(heading_rad)
            mask &= along >= np.sqrt(d2) * math.cos(math.radians(fov_deg) / 2)
        count = int(mask.sum())
        if not count:
            return 0
        self.n_looks += 1
        win = (slice(iy0, iy1), slice(ix0, ix1))
        self.looks[win][mask] += 1
        first = self.first_look[win]
        first[mask] = np.minimum(first[mask], time_s)
        miss = mask
        if sweep is not None:
            sid = self._sweep_ids.setdefault(sweep, len(self._sweep_ids))
            seen = self._sweep[win]
            miss = mask & (seen != sid)
            seen[mask] = sid
        self.misses[win][miss] += 1
        self.survival[win][miss] *= np.float32(1.0 - (self.pd if pd is None else pd))
        if landscape:
            self.loglik[win][mask] += self._log_evidence(landscape)
            self.frames[win][mask] += 1
            self._landscape = None
        self._posterior = None
        return count

    def _log_evidence(self, landscape: Mapping[str, float]) -> np.ndarray:
        """Class probabilities as log-likelihoods over the kinds; the mass not given is shared by the kinds
        not named ({'narrow canyon': 0.7} leaves 0.15 to each of two others)."""
        unknown = sorted(set(landscape) - set(self.kinds))
        if unknown:
            raise InputError(f"unknown landscape {unknown[0]!r}; expected one of: {', '.join(self.kinds)}",
                             where="belief map")
        p = np.array([max(float(landscape.get(k, 0.0)), 0.0) for k in self.kinds])
        missing = [i for i, k in enumerate(self.kinds) if k not in landscape]
        if missing:
            p[missing] = max(1.0 - p.sum(), 0.0) / len(missing)
        if p.sum() <= 0:
            return np.zeros(len(self.kinds), np.float32)
        p = np.maximum(p / p.sum(), LANDSCAPE_FLOOR)
        return np.log(p / p.sum()).astype(np.float32)

    def move(self, x0: float, y0: float, x1: float, y1: float, time_s: float) -> float:
        """Book one dead-reckoned track segment; returns its metres over ground a look covered more than
        `recovered_after_s` before (going back over seen ground, not onto what the last sweep just saw)."""
        self.x, self.y, self.time_s = x1, y1, max(self.time_s, time_s)
        if not self.track or self.track[-1] != (x0, y0):
            self.track.append((x0, y0))
        self.track.append((x1, y1))
        length = math.hypot(x1 - x0, y1 - y0)
        if length <= 0:
            return 0.0
        self.track_m += length
        k = max(1, math.ceil(length / (0.5 * self.cell_m)))
        t = (np.arange(k) + 0.5) / k
        px, py = x0 + (x1 - x0) * t, y0 + (y1 - y0) * t
        inside = (px >= 0) & (px < self.size_m) & (py >= 0) & (py < self.size_m)
        ix = np.clip((px // self.cell_m).astype(int), 0, self.n - 1)
        iy = np.clip((py // self.cell_m).astype(int), 0, self.n - 1)
        old = inside & (self.first_look[iy, ix] <= time_s - self.recovered_after_s)
        recovered = length * float(old.mean())
        self.recovered_m += recovered
        return recovered

    @property
    def recovered_fraction(self) -> float:
        """Share of the track flown over ground seen long before: the waste a search should avoid."""
        return self.recovered_m / self.track_m if self.track_m > 0 else 0.0

    def sound(self, x: float, y: float, seabed_z: float) -> None:
        """A seabed depth sample under the vehicle (seabed_z = -(depth + altitude)); samples closer than half
        a cell to the last kept one are dropped (a hovering sweep adds nothing to the slope)."""
        self.x, self.y = x, y
        if not math.isfinite(seabed_z):
            return
        if self._n_sound:
            lx, ly, _ = self._soundings[self._n_sound - 1]
            if math.hypot(x - lx, y - ly) < 0.5 * self.cell_m:
                return
        if self._n_sound == len(self._soundings):
            grown = np.zeros((max(64, 2 * self._n_sound), 3))
            grown[:self._n_sound] = self._soundings[:self._n_sound]
            self._soundings = grown
        self._soundings[self._n_sound] = (x, y, seabed_z)
        self._n_sound += 1

    @property
    def soundings(self) -> np.ndarray:
        """(m, 3) array of kept (x, y, seabed_z) samples."""
        return self._soundings[:self._n_sound]

    def sight(self, label: str, x: float, y: float, confidence: float, time_s: float = 0.0) -> Sighting:
        """Record an object seen at an estimated position (a detection: the posterior is the caller's to end)."""
        if not 0.0 <= confidence <= 1.0:
            raise InputError(f"confidence {confidence!r} is not within [0, 1]", where="belief map")
        s = Sighting(label, float(x), float(y), float(confidence), float(time_s))
        self.sightings += (s,)
        return s

    # ---- beliefs out -------------------------------------------------------------------------------
    @property
    def covered(self) -> np.ndarray:
        return self.looks > 0

    def landscape_belief(self) -> np.ndarray:
        """(n, n, K) P(kind | cell): the fused evidence where a frame saw the cell, elsewhere the observed
        cells' beliefs spread by a Gaussian of `landscape_spread_m` (uniform far from any)."""
        if self._landscape is not None:
            return self._landscape
        k, n = len(self.kinds), self.n
        iy, ix = np.nonzero(self.frames)
        ll = self.loglik[iy, ix]
        obs = np.exp(ll - ll.max(axis=1, keepdims=True))
        obs /= obs.sum(axis=1, keepdims=True)
        f = max(1, round(self.landscape_spread_m / self.cell_m / 3.0))  # blur ~3 px wide on a coarser grid
        nc = -(-n // f)
        where = (iy // f) * nc + ix // f
        sigma = self.landscape_spread_m / (self.cell_m * f)
        if self._grid is None or self._grid[0] != f:
            # coarse cell centres sit at (j + 0.5) * f - 0.5 fine cells: sample them bilinearly there
            t = np.clip((np.arange(n) + 0.5) / f - 0.5, 0, nc - 1).astype(np.float32)
            self._grid = (f, *np.meshgrid(t, t))
        fine = []
        for i in range(k):
            coarse = np.bincount(where, obs[:, i], nc * nc).astype(np.float32).reshape(nc, nc) / (f * f)
            fine.append(cv2.remap(cv2.GaussianBlur(coarse, (0, 0), sigma), self._grid[1], self._grid[2],
                                  cv2.INTER_LINEAR))
        # the observed share nearby is the sum of the spread beliefs (each observed cell's sums to 1)
        weight = sum(fine) + np.float32(LANDSCAPE_PSEUDO)
        belief = np.stack([(p + np.float32(LANDSCAPE_PSEUDO / k)) / weight for p in fine], axis=2)
        belief[iy, ix] = obs
        self._landscape = belief
        return belief

    def depth_belief(self) -> np.ndarray:
        """(n, n, 3) P(deeper, shallower, level seabed | cell) than the median of all soundings so far (a
        reference that moves slowly, so a place does not turn "deeper" because the vehicle climbed), from a
        weighted least-squares plane through the soundings within `trend_radius_m` of the vehicle; logistic
        in the predicted depth difference (`level_m` either side counts as level, `trend_scale_m` wide),
        fading to no opinion beyond `trend_reach_m` of the vehicle: a plane extrapolated far would put the
        deepest place always at the edge of its reach, a goal that recedes as the vehicle moves."""
        key = (self.x, self.y, self._n_sound)
        if self._depth is not None and self._depth[0] == key:
            return self._depth[1]
        n, big_r = self.n, self.trend_radius_m
        out = np.full((n, n, 3), 1.0 / 3.0, np.float32)
        s = self.soundings
        dx, dy = s[:, 0] - self.x, s[:, 1] - self.y
        r2 = dx * dx + dy * dy
        near = r2 <= big_r * big_r
        if near.sum() >= 3:
            w = np.exp(-r2[near] / (2 * (0.5 * big_r) ** 2))
            a = np.stack([np.ones_like(w), dx[near], dy[near]], axis=1)
            normal = (a * w[:, None]).T @ a + np.diag([0.0, 1.0, 1.0]) * w.sum() * RIDGE_M**2
            z0, gx, gy = np.linalg.solve(normal + 1e-9 * np.eye(3), (a * w[:, None]).T @ s[near, 2])
            c = self.centres.astype(np.float32)
            cx, cy = c[None, :] - np.float32(self.x), c[:, None] - np.float32(self.y)
            below = np.float32(np.median(s[:, 2]) - z0)  # how much deeper than the median the seabed is here
            deeper = below - (np.float32(gx) * cx + np.float32(gy) * cy)  # seabed_z falls as it deepens
            sc, lv = np.float32(self.trend_scale_m), np.float32(self.level_m)
            reach = np.float32(self.trend_reach_m)
            fade = np.exp(-np.maximum(np.sqrt(cx * cx + cy * cy) - reach, 0) / reach)
            p_deep, p_shallow = _sigmoid((deeper - lv) / sc), _sigmoid((-deeper - lv) / sc)
            rest = (1 - fade) / 3
            out = np.stack([fade * p_deep + rest, fade * p_shallow + rest, fade * (1 - p_deep - p_shallow) + rest],
                           axis=2)
        self._depth = (key, out)
        return out

    def set_prior(self, weights: Mapping[str, float]) -> None:
        """The target prior from the language model's weight per class (landscape kinds, depth trends):
        proportional to (sum_k P(kind_k) w_k) * (sum_d P(trend_d) w_d), a group without positive weights
        contributing nothing, mixed with `prior_floor` of uniform (the target may be anywhere); uniform
        for empty weights. Recomputed each phase from the current beliefs; the looks are kept."""
        unknown = sorted(set(weights) - set(self.classes))
        if unknown:
            raise InputError(f"unknown class {unknown[0]!r}; expected one of: {', '.join(self.classes)}",
                             where="belief map prior")
        bad = [k for k, v in weights.items() if not (math.isfinite(v) and v >= 0)]
        if bad:
            raise InputError(f"weight of {bad[0]!r} is {weights[bad[0]]!r}; expected >= 0", where="belief map prior")
        self.weights = dict(weights)
        n = self.n
        prior = np.ones((n, n))
        for names, belief in ((self.kinds, self.landscape_belief), (DEPTH_TRENDS, self.depth_belief)):
            w = np.array([float(weights.get(k, 0.0)) for k in names], np.float32)
            if w.sum() > 0:
                prior *= belief() @ w
        total = prior.sum()
        prior = prior / total if total > 0 else np.full((n, n), 1.0 / (n * n))
        self._prior = (1.0 - self.prior_floor) * prior + self.prior_floor / (n * n)
        self._posterior = None

    def set_prior_cells(self, prior: np.ndarray) -> None:
        """A prior given cell by cell (from elsewhere, or a test's), normalised; the looks are kept."""
        prior = np.asarray(prior, float)
        if prior.shape != (self.n, self.n) or not np.isfinite(prior).all() or prior.min() < 0 or prior.sum() <= 0:
            raise InputError(f"a cell prior must be ({self.n}, {self.n}), finite, >= 0 and not all 0",
                             where="belief map prior")
        self._prior = prior / prior.sum()
        self._posterior = None

    @property
    def prior(self) -> np.ndarray:
        return self._prior

    @property
    def probability(self) -> np.ndarray:
        """The normalised target posterior: prior * survival over the map."""
        if self._posterior is None:
            post = self._prior * self.survival
            self._posterior = post / post.sum()
            self._posterior.flags.writeable = False
        return self._posterior

    def coverage(self, x: float, y: float, radius_m: float) -> float:
        """Share of the cells centred within `radius_m` of (x, y) that some frame covered (0 off the map)."""
        c = self.cell_m
        ix0, ix1 = max(int((x - radius_m) // c), 0), min(int((x + radius_m) // c) + 1, self.n)
        iy0, iy1 = max(int((y - radius_m) // c), 0), min(int((y + radius_m) // c) + 1, self.n)
        if ix0 >= ix1 or iy0 >= iy1:
            return 0.0
        dx = self.centres[ix0:ix1][None, :] - x
        dy = self.centres[iy0:iy1][:, None] - y
        disc = dx * dx + dy * dy <= radius_m * radius_m
        if not disc.any():
            return float(self.looks[self.cell(x, y)] > 0)
        return float((self.looks[iy0:iy1, ix0:ix1] > 0)[disc].mean())

    def explored(self, x: float, y: float, radius_m: float, threshold: float = 0.6) -> bool:
        """Whether at least `threshold` of the disc was covered."""
        return self.coverage(x, y, radius_m) >= threshold

    def state(self) -> dict:
        """A small JSON-able summary for the event log."""
        p = self.probability
        nz = p[p > 0]
        survive = self.survival
        return {"covered_ha": round(float(self.covered.sum()) * self.cell_m**2 / 1e4, 2),
                "track_m": round(self.track_m, 1),
                "recovered_fraction": round(self.recovered_fraction, 3),
                "entropy_bits": round(float(-(nz * np.log2(nz)).sum()), 2),
                "max_probability": float(f"{float(p.max()):.3g}"),
                "pod": round(float(1.0 - (self._prior * survive).sum()), 4),
                "sightings": len(self.sightings),
                "looks": self.n_looks}
