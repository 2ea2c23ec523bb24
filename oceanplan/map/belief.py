"""The belief map M_t: what the vehicle knows of the seabed, and where the target may still be.

World coordinates (ENU metres: x east, y north, the mission square [0, size_m]^2, dead-reckoned), over
square cells; arrays are indexed [iy, ix] (row = north). Bayesian search as search theory has it
(Koopman, Stone): a prior over cells from what the language model makes of the knowledge hints, each
look that saw nothing multiplying a cell's probability by (1 - pd), renormalised over the map.

What the prior reads, per cell: the landscape belief (`map/landscape.py`) and the depth trend
(`map/bathymetry.py`): on the continental slope the seabed deepens toward canyon axes over hundreds
of metres, a cue far beyond the 25 m camera. The sonar's swath is searched like a camera's footprint;
its contacts (things standing off the seabed) raise their spot's probability by a likelihood ratio
until a camera looks at them.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Mapping
from dataclasses import dataclass

import numpy as np

from oceanplan.errors import InputError
from oceanplan.map.bathymetry import Bathymetry
from oceanplan.map.landscape import Landscape

LANDSCAPE_KINDS = ("bright plain", "dark rocky hill", "narrow canyon")
"""The knowledge file's landscape kinds (the default; the mission passes the file's own)."""
DEPTH_TRENDS = ("deeper seabed", "shallower seabed", "level seabed")
"""The depth-trend classes the language model weighs beside the landscape kinds."""
SONAR_REPEAT_S = 30.0
"""A sonar ping looks at a cell afresh only this long after the last ping that covered it: the pings of
one pass overlap (0.75 m apart against 5 m cells) and are not independent chances."""
CONTACT_MERGE_M = 10.0
"""Sonar returns standing off the seabed this close to a contact are the same contact."""
CONTACT_CONFIRM = 2
"""Pings a contact needs before it counts (one odd return is not an object)."""
CONTACT_RADIUS_M = 5.0
"""A confirmed contact raises the target probability of the cells this close to it."""


@dataclass(frozen=True)
class Contact:
    """Something a sonar saw standing off the seabed, unclassified: a camera must look to say what."""

    x: float
    y: float
    height_m: float
    time_s: float
    """When it was first seen."""
    pings: int
    """Pings that saw it (several returns of one ping count once)."""
    last_s: float

    @property
    def confirmed(self) -> bool:
        return self.pings >= CONTACT_CONFIRM


@dataclass(frozen=True)
class Sighting:
    """An object perception reported, at its estimated (dead-reckoned) position."""

    label: str
    x: float
    y: float
    confidence: float
    time_s: float


class BeliefMap:
    """Coverage, landscape and depth belief, sightings and the target posterior over one mission square."""

    def __init__(
        self,
        size_m: float,
        cell_m: float = 5.0,
        kinds: tuple[str, ...] = LANDSCAPE_KINDS,
        pd: float = 0.8,
        *,
        recovered_after_s: float = 120.0,
        landscape_spread_m: float = 60.0,
        trend_radius_m: float = 400.0,
        trend_reach_m: float = 150.0,
        level_m: float = 3.0,
        trend_scale_m: float = 1.5,
        prior_floor: float = 0.05,
    ) -> None:
        if not (size_m > 0 and cell_m > 0 and cell_m <= size_m):
            raise InputError(f"a map of {size_m!r} m with {cell_m!r} m cells", where="belief map")
        if not 0.0 < pd < 1.0:
            raise InputError(f"pd {pd!r} is not within (0, 1)", where="belief map")
        if not kinds or len(set(kinds)) != len(kinds):
            raise InputError(f"landscape kinds {kinds!r} must be distinct and at least one", where="belief map")
        self.size_m, self.cell_m, self.pd = float(size_m), float(cell_m), float(pd)
        self.kinds = tuple(kinds)
        self.recovered_after_s = recovered_after_s
        self.prior_floor = prior_floor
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
        """When any sensor first covered each cell."""
        self.camera_at = np.full((n, n), -np.inf)
        """When a camera frame last covered each cell."""
        self.pings = np.zeros((n, n), np.int32)
        """Sonar pings whose swath covered each cell."""
        self._sonar_at = np.full((n, n), -np.inf)
        self.echo = np.ones((n, n), np.float32)
        """The sonar contacts' likelihood ratio per cell: P(contact | target there) / P(contact | not)."""
        self.contacts: tuple[Contact, ...] = ()
        self._sweep = np.full((n, n), -1, np.int64)
        self._sweep_ids: dict[Hashable, int] = {}
        self.landscape = Landscape(n, cell_m, self.kinds, landscape_spread_m)
        self.bathymetry = Bathymetry(
            n,
            cell_m,
            trend_radius_m=trend_radius_m,
            trend_reach_m=trend_reach_m,
            level_m=level_m,
            trend_scale_m=trend_scale_m,
        )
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
    def look(
        self,
        x: float,
        y: float,
        heading_rad: float,
        fov_deg: float,
        range_m: float,
        landscape: Mapping[str, float] | None = None,
        time_s: float = 0.0,
        *,
        sweep: Hashable | None = None,
        near_m: float = 0.0,
        pd: float | None = None,
    ) -> int:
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
        self.camera_at[win][mask] = time_s
        self.echo[win][mask] = 1.0  # the camera's look replaces what the sonar's contact suggested
        miss = mask
        if sweep is not None:
            sid = self._sweep_ids.setdefault(sweep, len(self._sweep_ids))
            seen = self._sweep[win]
            miss = mask & (seen != sid)
            seen[mask] = sid
        self._searched(win, mask, miss, time_s, self.pd if pd is None else pd)
        if landscape:
            self.landscape.add(win, mask, landscape)
        return count

    def _searched(self, win: tuple[slice, slice], mask: np.ndarray, miss: np.ndarray, time_s: float, pd: float) -> None:
        """Book cells `mask` of window `win` as covered, and `miss` of them as an independent look that saw
        nothing of the target (detecting it with probability `pd`)."""
        first = self.first_look[win]
        first[mask] = np.minimum(first[mask], time_s)
        self.misses[win][miss] += 1
        self.survival[win][miss] *= np.float32(1.0 - pd)
        self._posterior = None

    def look_swath(
        self,
        x0: float,
        y0: float,
        x1: float,
        y1: float,
        time_s: float,
        pd: float,
        clear: tuple[tuple[float, float], ...] = (),
    ) -> int:
        """One sonar ping's swath: the seabed strip from (x0, y0) to (x1, y1) (its outermost returns) looked
        at, the target not seen there, except within CONTACT_RADIUS_M of the points in `clear` (what the
        ping saw standing off the seabed: the contact's own evidence, :meth:`contact`). Returns the cells."""
        c = self.cell_m
        k = max(2, math.ceil(math.hypot(x1 - x0, y1 - y0) / (0.5 * c)) + 1)
        t = np.linspace(0.0, 1.0, k)
        px, py = x0 + (x1 - x0) * t, y0 + (y1 - y0) * t
        inside = (px >= 0) & (px < self.size_m) & (py >= 0) & (py < self.size_m)
        if not inside.any():
            return 0
        ix, iy = (px[inside] // c).astype(int), (py[inside] // c).astype(int)
        ix0, ix1, iy0, iy1 = ix.min(), ix.max() + 1, iy.min(), iy.max() + 1
        win = (slice(iy0, iy1), slice(ix0, ix1))
        mask = np.zeros((iy1 - iy0, ix1 - ix0), bool)
        mask[iy - iy0, ix - ix0] = True
        for cx, cy in clear:
            dx = self.centres[ix0:ix1][None, :] - cx
            dy = self.centres[iy0:iy1][:, None] - cy
            mask &= dx * dx + dy * dy > CONTACT_RADIUS_M**2
        self.pings[win][mask] += 1
        last = self._sonar_at[win]
        miss = mask & (last <= time_s - SONAR_REPEAT_S)
        last[mask] = time_s
        self._searched(win, mask, miss, time_s, pd)
        self.x, self.y, self.time_s = 0.5 * (x0 + x1), 0.5 * (y0 + y1), max(self.time_s, time_s)
        return int(mask.sum())

    def contact(self, x: float, y: float, height_m: float, time_s: float, gain: float) -> Contact:
        """A sonar return standing `height_m` off the seabed at (x, y): merged into the contact within
        CONTACT_MERGE_M (its position the mean of its pings'), else a new one. When a contact is confirmed,
        the cells near it gain the likelihood ratio `gain` (P(contact | target) / P(contact | no target))."""
        old_pings = 0
        for i, old in enumerate(self.contacts):
            if math.hypot(old.x - x, old.y - y) <= CONTACT_MERGE_M:
                old_pings = old.pings
                k, again = old.pings, time_s != old.last_s
                new = Contact(
                    (k * old.x + x) / (k + 1),
                    (k * old.y + y) / (k + 1),
                    max(old.height_m, height_m),
                    old.time_s,
                    k + again,
                    time_s,
                )
                self.contacts = (*self.contacts[:i], new, *self.contacts[i + 1 :])
                break
        else:
            new = Contact(float(x), float(y), float(height_m), float(time_s), 1, float(time_s))
            self.contacts += (new,)
        if new.pings == CONTACT_CONFIRM and new.pings > old_pings:
            near = (self.centres[None, :] - new.x) ** 2 + (self.centres[:, None] - new.y) ** 2 <= CONTACT_RADIUS_M**2
            self.echo[near] *= np.float32(gain)
            self._posterior = None
        return new

    def inspected(self, contact: Contact) -> bool:
        """Whether a camera frame covered the contact's cell after the contact was first seen."""
        return bool(self.camera_at[self.cell(contact.x, contact.y)] >= contact.time_s)

    def pending(self) -> tuple[Contact, ...]:
        """Confirmed contacts no camera has looked at yet, oldest first."""
        return tuple(c for c in self.contacts if c.confirmed and not self.inspected(c))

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
        """A seabed depth sample under the vehicle (seabed_z = -(depth + altitude)); it marks where the
        vehicle is, around which the depth trend is fitted."""
        self.x, self.y = x, y
        self.bathymetry.sound(x, y, seabed_z)

    def sound_swath(self, x: np.ndarray, y: np.ndarray, seabed_z: np.ndarray) -> None:
        """Seabed heights across a sonar swath."""
        self.bathymetry.sound_swath(x, y, seabed_z)

    @property
    def soundings(self) -> np.ndarray:
        """(m, 3) rows of (x, y, seabed z): the track's samples, then the swath's per-cell means."""
        return self.bathymetry.soundings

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
        """Cells a camera frame or a sonar swath covered."""
        return (self.looks > 0) | (self.pings > 0)

    def landscape_belief(self) -> np.ndarray:
        """(n, n, K) P(kind | cell) (:meth:`Landscape.belief`)."""
        return self.landscape.belief()

    def depth_belief(self) -> np.ndarray:
        """(n, n, 3) P(deeper, shallower, level seabed | cell) than the seabed the vehicle has crossed, from
        the soundings around it (:meth:`Bathymetry.trend`)."""
        return self.bathymetry.trend(self.x, self.y)

    def set_prior(self, weights: Mapping[str, float]) -> None:
        """The target prior from the language model's weight per class (landscape kinds, depth trends):
        proportional to (sum_k P(kind_k) w_k) * (sum_d P(trend_d) w_d), a group without positive weights
        contributing nothing, mixed with `prior_floor` of uniform (the target may be anywhere); uniform
        for empty weights. Recomputed each phase from the current beliefs; the looks are kept."""
        unknown = sorted(set(weights) - set(self.classes))
        if unknown:
            raise InputError(
                f"unknown class {unknown[0]!r}; expected one of: {', '.join(self.classes)}", where="belief map prior"
            )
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
            raise InputError(
                f"a cell prior must be ({self.n}, {self.n}), finite, >= 0 and not all 0", where="belief map prior"
            )
        self._prior = prior / prior.sum()
        self._posterior = None

    @property
    def prior(self) -> np.ndarray:
        return self._prior

    @property
    def probability(self) -> np.ndarray:
        """The normalised target posterior: prior * survival * the contacts' echo over the map."""
        if self._posterior is None:
            post = self._prior * self.survival * self.echo
            self._posterior = post / post.sum()
            self._posterior.flags.writeable = False
        return self._posterior

    def mass_near(self, x: float, y: float, radius_m: float) -> float:
        """Posterior mass of the cells centred within `radius_m` of (x, y)."""
        near = (self.centres[None, :] - x) ** 2 + (self.centres[:, None] - y) ** 2 <= radius_m**2
        return float(self.probability[near].sum())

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
            return float(self.looks[self.cell(x, y)] > 0 or self.pings[self.cell(x, y)] > 0)
        win = (slice(iy0, iy1), slice(ix0, ix1))
        return float(((self.looks[win] > 0) | (self.pings[win] > 0))[disc].mean())

    def explored(self, x: float, y: float, radius_m: float, threshold: float = 0.6) -> bool:
        """Whether at least `threshold` of the disc was covered."""
        return self.coverage(x, y, radius_m) >= threshold

    def state(self) -> dict:
        """A small JSON-able summary for the event log."""
        p = self.probability
        nz = p[p > 0]
        survive = self.survival
        return {
            "covered_ha": round(float(self.covered.sum()) * self.cell_m**2 / 1e4, 2),
            "track_m": round(self.track_m, 1),
            "recovered_fraction": round(self.recovered_fraction, 3),
            "entropy_bits": round(float(-(nz * np.log2(nz)).sum()), 2),
            "max_probability": float(f"{float(p.max()):.3g}"),
            "pod": round(float(1.0 - (self._prior * survive).sum()), 4),
            "sightings": len(self.sightings),
            "contacts": sum(c.confirmed for c in self.contacts),
            "contacts_pending": len(self.pending()),
            "looks": self.n_looks,
        }
