"""A downward multibeam echosounder, as survey AUVs carry: one fan of beams across the track per ping.

The fan lies in the vertical plane across the vehicle's heading and is motion-compensated (it stays
vertical whatever the roll and pitch, as real heads stabilised by the vehicle's INS do). Each beam
reports the slant range to the first surface it meets — seabed or object — with noise growing with
range, or nothing within its reach. It reports ranges only: what stands above the seabed is for the
planner to make out, as with a real sonar.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim._bullet import p

REACH_M = 46.0
"""No beam looks further across the track than this: the 3 x 3 seabed tiles around the vehicle (48 m
each) hold the seabed the rays can meet."""


@dataclass(frozen=True)
class MultibeamSpec:
    """The echosounder: its fan and its noise."""

    beams: int = 41
    """Beams in the fan, spread evenly over the swath angle."""
    half_angle_deg: float = 65.0
    """The outermost beams' angle from the vertical (a 130 degree swath: about 4.3 times the altitude wide)."""
    max_range_m: float = 60.0
    """Slant range beyond which a beam returns nothing."""
    range_noise_m: float = 0.05
    """Range noise at zero range (standard deviation)."""
    range_noise_frac: float = 0.002
    """Range noise growing with range (fraction of the range, standard deviation)."""


@dataclass(frozen=True, eq=False)
class MultibeamPing:
    """One ping: the beams' angles from the vertical (rad, + toward port, i.e. left of the heading), their
    slant ranges (m; NaN where a beam met nothing within its reach), and how far below the vehicle's
    reference point (the depth sensor's) the transducer sits (m): the lever arm a real install measures."""

    angles: np.ndarray
    ranges: np.ndarray
    below_m: float = 0.0


def ping(
    client: int,
    x: float,
    y: float,
    z: float,
    heading: float,
    spec: MultibeamSpec,
    rng: np.random.Generator,
    below_m: float = 0.0,
) -> MultibeamPing:
    """Cast the fan from `below_m` under (x, y, z) across `heading` (ENU, rad); what the beams met."""
    z -= below_m
    angles = np.linspace(-math.radians(spec.half_angle_deg), math.radians(spec.half_angle_deg), spec.beams)
    sin, cos = np.sin(angles), np.cos(angles)
    reach = np.minimum(spec.max_range_m, REACH_M / np.maximum(np.abs(sin), 1e-9))
    port = (-math.sin(heading), math.cos(heading))  # left of the heading, horizontal
    ends = np.stack([x + reach * sin * port[0], y + reach * sin * port[1], z - reach * cos], axis=1)
    starts = np.repeat([[x, y, z]], spec.beams, axis=0)
    hits = p.rayTestBatch(starts.tolist(), ends.tolist(), physicsClientId=client)
    frac = np.array([h[2] if h[0] >= 0 else np.nan for h in hits])
    ranges = frac * reach
    noise = rng.normal(0.0, 1.0, spec.beams) * (spec.range_noise_m + spec.range_noise_frac * np.nan_to_num(ranges))
    return MultibeamPing(angles, np.maximum(ranges + noise, 0.0), below_m)
