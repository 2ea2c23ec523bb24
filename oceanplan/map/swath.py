"""A multibeam ping into the belief map: soundings across the track, the swath searched, and contacts.

The fan's returns are placed on the dead-reckoned track (across the compass heading, the ping's lever
arm under the depth sensor). What stands well above the seabed around it — a line fitted across the fan
nearby, so slopes and canyon walls do not count — is a contact: an object to be classified by a camera.
An object has a top: seabed on both sides of it within the fan, and no more than MAX_CONTACT_M of
height; a run of high returns reaching the fan's edge, or a wall far taller, is terrain. Everything
else is seabed: a sounding, and ground where the target is not (seen with the sonar's pd).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from oceanplan.errors import InputError
from oceanplan.map.belief import CONTACT_MERGE_M, BeliefMap, Contact
from sim.multibeam import REACH_M, MultibeamPing

WINDOW_M = 15.0
"""Across-track width of the local seabed fit: wider than the objects sought across the fan, narrower
than the seabed's curves."""

MAX_CONTACT_M = 12.0
"""Taller than anything sought (a wreck stands up to ~7 m): a return this far above the fit is a wall."""
OUTLIER_M = 0.5
"""Returns this far above a round's fit are left out of the next: the seabed's own roughness is less."""


@dataclass(frozen=True)
class SonarSettings:
    """How the map reads the sonar (the `[search]` section's sonar fields)."""

    pd: float
    """P(the target makes a contact | the swath covered its cell)."""
    false_rate: float
    """P(a contact | no target) per spot the swath covered."""
    standing_m: float
    """A return this far above the local seabed is something standing on it."""

    def __post_init__(self) -> None:
        if not (0.0 < self.pd < 1.0 and 0.0 < self.false_rate < self.pd and self.standing_m > 0.0):
            raise InputError(
                f"sonar_pd {self.pd!r} must lie in (0, 1), contact_false_rate {self.false_rate!r} in "
                f"(0, sonar_pd) and contact_m {self.standing_m!r} be > 0",
                where="[search]",
            )

    @property
    def gain(self) -> float:
        """The likelihood ratio a confirmed contact gives its spot: P(contact | target) / P(contact | none)."""
        return self.pd / self.false_rate


def swath_m(half_angle_deg: float, altitude_m: float, reach_m: float = REACH_M, overlap: float = 0.2) -> float:
    """The fan's width on level seabed `altitude_m` below, less `overlap` of it (lanes that meet leave gaps
    where the altitude dips)."""
    return (1.0 - overlap) * 2.0 * min(reach_m, altitude_m * math.tan(math.radians(half_angle_deg)))


def seabed_points(
    angles: np.ndarray, ranges: np.ndarray, below_m: float, x: float, y: float, z: float, heading: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(across, x, y, z) of the beams that returned, ordered from starboard to port (across + to port)."""
    ok = np.isfinite(ranges)
    a, r = angles[ok], ranges[ok]
    across = r * np.sin(a)
    px, py = x - across * math.sin(heading), y + across * math.cos(heading)
    order = np.argsort(across)
    return across[order], px[order], py[order], (z - below_m - r * np.cos(a))[order]


def standing(across: np.ndarray, pz: np.ndarray, window_m: float = WINDOW_M, rounds: int = 4) -> np.ndarray:
    """Each return's height above the local seabed: a line fitted to the returns within `window_m` across
    the fan (so a slope or a wall stands nowhere, even at the fan's edges), refitted without the returns
    that stood out (an object must not lift its own seabed)."""
    inside = (np.abs(across[:, None] - across[None, :]) <= 0.5 * window_m).astype(float)
    w = inside
    for _ in range(rounds):
        sw = np.maximum(w.sum(axis=1), 1e-9)
        ma, mz = (w @ across) / sw, (w @ pz) / sw
        da, dz = across[None, :] - ma[:, None], pz[None, :] - mz[:, None]
        slope = (w * da * dz).sum(axis=1) / np.maximum((w * da * da).sum(axis=1), 1e-9)
        height = pz - (mz + slope * (across - ma))
        w = inside * (height[None, :] < OUTLIER_M)  # refit on what did not stand out
    return height


def observe_ping(
    belief: BeliefMap,
    ping: MultibeamPing,
    x: float,
    y: float,
    z: float,
    heading: float,
    time_s: float,
    settings: SonarSettings,
) -> tuple[Contact, ...]:
    """Fold one ping taken at the dead-reckoned (x, y, z) and compass `heading` into the map; returns the
    contacts it added to or made."""
    across, px, py, pz = seabed_points(ping.angles, ping.ranges, ping.below_m, x, y, z, heading)
    if len(across) < 3:
        return ()
    height = standing(across, pz)
    up = height >= settings.standing_m
    belief.sound_swath(px[~up], py[~up], pz[~up])
    tops: list[int] = []
    k = 0
    while k < len(up):  # runs of adjacent standing returns are one object; its top marks it
        if not up[k]:
            k += 1
            continue
        end = k
        while end + 1 < len(up) and up[end + 1]:
            end += 1
        top = k + int(np.argmax(height[k : end + 1]))
        if k == 0 or end == len(up) - 1 or height[top] > MAX_CONTACT_M:  # a rise or a wall, not an object
            k = end + 1
            continue
        if tops and across[top] - across[tops[-1]] <= CONTACT_MERGE_M:  # one object, a wall's return between
            top = max(top, tops.pop(), key=lambda i: height[i])
        tops.append(top)
        k = end + 1
    found = tuple(belief.contact(float(px[i]), float(py[i]), float(height[i]), time_s, settings.gain) for i in tops)
    belief.look_swath(
        float(px[0]),
        float(py[0]),
        float(px[-1]),
        float(py[-1]),
        time_s,
        settings.pd,
        clear=tuple((c.x, c.y) for c in found),
    )
    return found
