"""Search strategies: the knowledge-guided belief search and the patterns an AUV operator would fly.

* ``belief`` — the map's candidate places (frontiers, remembered landscape patches, the richest blocks,
  sonar contacts), ranked by target probability per unit of travel time (Koopman/Stone); the place being
  searched is kept until another is worth ``switch_ratio`` times more, so the vehicle does not dither
  between two far ones; a contact goes first when its own spot holds more than a visit to any patch finds.
  With ``prior = "uniform"`` the same map runs without knowledge.
* ``lawnmower`` — boustrophedon lanes over a box centred on the start, lane spacing the sweep's swath.
* ``expanding-square`` — the IAMSAR pattern from the start: legs S, S, 2S, 2S, 3S, ... turning 90 degrees.
* ``random`` — the paper's no-LLM ablation: a place one leg away in a random direction.
* ``oracle`` — straight to the true target (ground truth): the lower bound, never a planner.

With the multibeam on, every strategy but the oracle breaks off for each sonar contact no camera has
looked at (the patterns and the random walk nearest first, as an operator would), then flies on.
"""

from __future__ import annotations

import itertools
import math
import random
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

from oceanplan.config import SearchConfig
from oceanplan.errors import InputError
from oceanplan.map.belief import BeliefMap
from oceanplan.map.places import Place, block_rate, candidates, contact_places, place_at

REACHED_M = 20.0
"""A waypoint counts as reached (the pattern moves on) this close to it."""
ARRIVE_M = 30.0
"""Pattern waypoints are searched this finely: the vehicle senses at least every leg."""
KEEP_M = 75.0
"""A candidate this close to the place being searched continues that search (its visit point moves as
the block's unseen probability shrinks)."""
DIRECTIONS = (("ahead", 0.0), ("to the left", math.pi / 2), ("to the right", -math.pi / 2), ("behind", math.pi))


@dataclass(frozen=True)
class SearchState:
    """Where the search stands when the next place is chosen (dead-reckoned, as the vehicle knows it)."""

    belief: BeliefMap
    x: float
    y: float
    heading: float
    time_s: float


@dataclass(frozen=True)
class SearchSetup:
    """What every strategy is built from: the launch point, the budget, the sweep's swath and a seed."""

    config: SearchConfig
    start: tuple[float, float]
    heading: float
    budget_s: float
    swath_m: float
    leg_m: float
    speed_mps: float
    seed: int
    target: tuple[float, float] | None = None
    """The true target position: given to the oracle only."""


class SearchStrategy(Protocol):
    name: str

    def places(self, state: SearchState) -> tuple[Place, ...]:
        """Places to offer the LLM planner, best first (at least one)."""
        ...


class BeliefSearch:
    """The map's places, most probability per unit of travel time first, with hysteresis."""

    name = "belief"

    def __init__(self, setup: SearchSetup) -> None:
        self.k = setup.config.candidates
        self.ratio = setup.config.switch_ratio
        self.speed = setup.speed_mps
        self.current: tuple[float, float] | None = None

    def places(self, state: SearchState) -> tuple[Place, ...]:
        found = list(candidates(state.belief, state.x, state.y, k=self.k, speed_mps=self.speed))
        if not found:  # everything covered: look again where the target is still most probable
            found = list(candidates(state.belief, state.x, state.y, k=self.k, speed_mps=self.speed, revisit=True))
        if self.current is not None:  # the place being searched, or the candidate that took over its ground
            cx, cy = self.current
            near = [p for p in found if math.hypot(p.x - cx, p.y - cy) <= KEEP_M]
            kept = max(near, key=lambda p: p.score, default=None)
            if kept is not None and kept.score * self.ratio >= found[0].score:
                found.remove(kept)
                found.insert(0, kept)
        leads = [p for p in found if p.kind == "contact"]
        if leads:  # a contact worth more than a visit to any patch is looked at first
            lead, pd = leads[0], state.belief.pd
            if lead.score >= max((block_rate(p, pd, self.speed) for p in found if p.kind != "contact"), default=0.0):
                found.remove(lead)
                found.insert(0, lead)
        self.current = (found[0].x, found[0].y)
        return tuple(found)


class PatternSearch:
    """Fly a fixed list of waypoints in order; each one reached (or passed) moves the pattern on."""

    def __init__(
        self, name: str, waypoints: list[tuple[float, float]], describe: Callable[[int], str], inspect: bool = True
    ) -> None:
        self.name = name
        self.inspect = inspect
        """Break off for the sonar's contacts (not the oracle: it knows where to go)."""
        self.waypoints = waypoints
        self.describe = describe
        self.index = 0

    def places(self, state: SearchState) -> tuple[Place, ...]:
        if self.inspect:
            contact = contact_places(state.belief, state.x, state.y)
            if contact:  # an operator looks at each sonar contact, then flies on with the pattern
                return (min(contact, key=lambda p: p.distance_m),)
        while self.index < len(self.waypoints) - 1:
            wx, wy = self.waypoints[self.index]
            if math.hypot(wx - state.x, wy - state.y) > REACHED_M:
                break
            self.index += 1
        wx, wy = self.waypoints[self.index]
        return (place_at(state.belief, wx, wy, state.x, state.y, "waypoint", self.describe(self.index)),)


def _densify(corners: list[tuple[float, float]], step: float) -> list[tuple[float, float]]:
    """Waypoints at most `step` apart along the polyline through `corners` (the vehicle senses at each)."""
    out = [corners[0]]
    for (x0, y0), (x1, y1) in itertools.pairwise(corners):
        n = max(1, math.ceil(math.hypot(x1 - x0, y1 - y0) / step))
        out += [(x0 + (x1 - x0) * k / n, y0 + (y1 - y0) * k / n) for k in range(1, n + 1)]
    return out


def lawnmower(setup: SearchSetup) -> PatternSearch:
    """Lanes across a box centred on the start, starting at its nearest corner; the box is the one the
    budget can cover at the swath's spacing unless `box_m` says otherwise."""
    lane = setup.config.lane_m or setup.swath_m
    side = setup.config.box_m or math.sqrt(setup.budget_s * setup.speed_mps * lane)
    x0, y0 = setup.start[0] - side / 2, setup.start[1] - side / 2
    lanes = max(1, int(side // lane) + 1)
    corners = []
    for k in range(lanes):
        y = y0 + lane / 2 + k * lane
        xs = (x0, x0 + side) if k % 2 == 0 else (x0 + side, x0)
        corners += [(xs[0], y), (xs[1], y)]
    points = _densify(corners, ARRIVE_M)
    return PatternSearch(
        "lawnmower",
        points,
        lambda i: (
            f"the next point of the lawnmower over a {side:.0f} m box "
            f"(lane {min(lanes, 1 + i * lanes // max(1, len(points))):d} of {lanes})"
        ),
    )


def expanding_square(setup: SearchSetup) -> PatternSearch:
    """IAMSAR expanding square from the start, first leg along the launch heading."""
    spacing = setup.config.lane_m or setup.swath_m
    x, y, heading = setup.start[0], setup.start[1], setup.heading
    corners = [(x, y)]
    reach = math.sqrt(setup.budget_s * setup.speed_mps * spacing)  # the square the budget can fly
    k = 1
    while (k // 2) * spacing < reach:
        length = ((k + 1) // 2) * spacing
        x, y = x + length * math.cos(heading), y + length * math.sin(heading)
        corners.append((x, y))
        heading += math.pi / 2
        k += 1
    points = _densify(corners, ARRIVE_M)
    return PatternSearch(
        "expanding-square", points[1:], lambda i: f"the next point of the expanding square ({spacing:.0f} m legs)"
    )


def oracle(setup: SearchSetup) -> PatternSearch:
    """The lower bound: the true target position, in leg-sized steps on the straight line."""
    if setup.target is None:
        raise ValueError("the oracle strategy needs the true target position")
    points = _densify([setup.start, setup.target], ARRIVE_M)
    return PatternSearch("oracle", points[1:], lambda i: "the true target position (oracle)", inspect=False)


class RandomDirection:
    """One leg in a direction drawn at random each phase, among those not covered yet (the no-LLM ablation)."""

    name = "random"

    def __init__(self, setup: SearchSetup) -> None:
        self.rng = random.Random(setup.seed)
        self.leg = setup.leg_m

    def places(self, state: SearchState) -> tuple[Place, ...]:
        contact = contact_places(state.belief, state.x, state.y)
        if contact:  # a sonar contact is looked at whatever direction the draw would give
            return (min(contact, key=lambda p: p.distance_m),)
        options = []
        for words, offset in DIRECTIONS:
            a = state.heading + offset
            x, y = state.x + self.leg * math.cos(a), state.y + self.leg * math.sin(a)
            options.append(place_at(state.belief, x, y, state.x, state.y, "direction", f"the area {words}"))
        options = list({p.name: p for p in options}.values())  # two directions may end in one block
        fresh = [p for p in options if not state.belief.explored(p.x, p.y, self.leg / 2)] or options
        self.rng.shuffle(fresh)
        return tuple(fresh)


STRATEGIES: dict[str, Callable[[SearchSetup], SearchStrategy]] = {
    "belief": BeliefSearch,
    "lawnmower": lawnmower,
    "expanding-square": expanding_square,
    "random": RandomDirection,
    "oracle": oracle,
}


def find_strategy(name: str, where: str = "search.strategy") -> Callable[[SearchSetup], SearchStrategy]:
    """The factory registered under `name`; an unknown name is an InputError listing the known ones."""
    try:
        return STRATEGIES[name]
    except KeyError:
        raise InputError(
            f"unknown search strategy {name!r}; expected one of: {', '.join(STRATEGIES)}", where=where
        ) from None


def make_strategy(setup: SearchSetup) -> SearchStrategy:
    return find_strategy(setup.config.strategy)(setup)
