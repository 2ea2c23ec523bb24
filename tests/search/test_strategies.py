"""Search strategies on a bare belief map: patterns fly their geometry, the belief search trades mass
against distance and keeps its place unless another is clearly better."""

import itertools
import math

import numpy as np
import pytest

from oceanplan.config import SearchConfig
from oceanplan.errors import InputError
from oceanplan.map.belief import BeliefMap
from oceanplan.search import STRATEGIES, SearchSetup, SearchState, make_strategy


def _setup(strategy: str, **kw) -> SearchSetup:
    return SearchSetup(SearchConfig(strategy=strategy), (1000.0, 1000.0), 0.0, 7200.0, 40.0, 36.0, 1.5, 3, **kw)


def _fly(strategy, belief: BeliefMap, n: int = 400) -> list[tuple[float, float]]:
    """Go straight to each offered place (perfect motion) and sweep there; the places visited."""
    x, y, visited = 1000.0, 1000.0, []
    for _ in range(n):
        p = strategy.places(SearchState(belief, x, y, 0.0, 0.0))[0]
        x, y = p.x, p.y
        visited.append((x, y))
        belief.look(x, y, 0.0, 360.0, 20.0)
    return visited


def test_every_strategy_is_registered_and_an_unknown_one_is_refused():
    assert set(STRATEGIES) == {"belief", "lawnmower", "expanding-square", "random", "oracle"}
    with pytest.raises(InputError, match="unknown search strategy 'spiral'; expected one of: belief, lawnmower"):
        make_strategy(_setup("spiral"))


def test_lawnmower_covers_a_box_centred_on_the_start_lane_by_lane():
    strategy = make_strategy(_setup("lawnmower"))
    xs, ys = np.array(strategy.waypoints).T
    side = math.sqrt(7200.0 * 1.5 * 40.0)  # the box its track can cover in the budget
    assert xs.min() == pytest.approx(1000 - side / 2) and xs.max() == pytest.approx(1000 + side / 2)
    levels, counts = np.unique(np.round(ys, 6), return_counts=True)
    lanes = levels[counts > 2]  # the crossings between lanes hold a point or two
    assert np.allclose(np.diff(lanes), 40.0)  # lane spacing = the swath
    visited = _fly(strategy, BeliefMap(3000.0), 30)
    assert all(abs(b[1] - a[1]) < 1e-6 or abs(b[0] - a[0]) < 1e-6 for a, b in itertools.pairwise(visited))


def test_expanding_square_legs_grow_by_the_spacing():
    strategy = make_strategy(_setup("expanding-square"))

    def heading(a, b):
        return math.atan2(b[1] - a[1], b[0] - a[0])

    corners = [(1000.0, 1000.0)]
    for p in strategy.waypoints:  # keep the turning points only
        if len(corners) > 1 and abs(heading(corners[-1], p) - heading(corners[-2], corners[-1])) < 1e-6:
            corners[-1] = p
        else:
            corners.append(p)
    legs = [round(math.hypot(b[0] - a[0], b[1] - a[1])) for a, b in itertools.pairwise(corners)][:6]
    assert legs == [40, 40, 80, 80, 120, 120]


def test_oracle_heads_straight_for_the_target_and_needs_it():
    strategy = make_strategy(_setup("oracle", target=(1300.0, 1400.0)))
    x, y = strategy.waypoints[-1]
    assert (x, y) == (1300.0, 1400.0)
    with pytest.raises(ValueError):
        make_strategy(_setup("oracle"))


def test_random_direction_offers_one_leg_around_and_follows_its_seed():
    belief = BeliefMap(3000.0)
    state = SearchState(belief, 1000.0, 1000.0, 0.0, 0.0)
    first = [p.name for p in make_strategy(_setup("random")).places(state)]
    again = [p.name for p in make_strategy(_setup("random")).places(state)]
    assert first == again and 2 <= len(first) <= 4
    for p in make_strategy(_setup("random")).places(state):
        assert math.hypot(p.x - 1000.0, p.y - 1000.0) < 36.0 + 50.0


def test_belief_search_goes_where_the_prior_puts_the_target_and_keeps_its_place():
    belief = BeliefMap(3000.0)
    prior = np.full((belief.n, belief.n), 1.0)
    iy, ix = belief.cell(1400.0, 1000.0)
    prior[iy - 10 : iy + 10, ix - 10 : ix + 10] = 400.0  # a rich patch 400 m east
    belief.set_prior_cells(prior)
    strategy = make_strategy(_setup("belief"))
    first = strategy.places(SearchState(belief, 1000.0, 1000.0, 0.0, 0.0))
    assert first[0].x > 1200.0  # the rich far patch beats the empty ground next door
    again = strategy.places(SearchState(belief, 1036.0, 1000.0, 0.0, 30.0))
    assert again[0].name == first[0].name  # hysteresis: no dithering on the way there


def _contact(belief: BeliefMap, x: float, y: float) -> None:
    """A sonar contact confirmed by two pings."""
    for t in (0.0, 1.0):
        belief.contact(x, y, 4.0, t, gain=1000.0)


@pytest.mark.parametrize("name", ["lawnmower", "expanding-square", "random"])
def test_patterns_break_off_for_a_sonar_contact_then_fly_on(name):
    strategy = make_strategy(_setup(name))
    belief = BeliefMap(3000.0)
    planned = strategy.places(SearchState(belief, 1000.0, 1000.0, 0.0, 0.0))[0]
    _contact(belief, 1300.0, 900.0)
    first = strategy.places(SearchState(belief, 1000.0, 1000.0, 0.0, 2.0))[0]
    assert first.kind == "contact" and math.hypot(first.x - 1300.0, first.y - 900.0) < 1.0
    belief.look(1300.0, 900.0, 0.0, 360.0, 20.0, time_s=5.0)  # a camera looked: the contact is no lead now
    after = strategy.places(SearchState(belief, 1300.0, 900.0, 0.0, 6.0))[0]
    assert after.kind != "contact"
    if name != "random":
        assert after.name == planned.name  # the pattern goes on where it broke off


def test_the_oracle_ignores_contacts_and_the_belief_search_weighs_them():
    oracle = make_strategy(_setup("oracle", target=(1500.0, 1000.0)))
    belief = BeliefMap(3000.0)
    _contact(belief, 1025.0, 1325.0)
    assert oracle.places(SearchState(belief, 1000.0, 1000.0, 0.0, 2.0))[0].kind != "contact"
    best = make_strategy(_setup("belief")).places(SearchState(belief, 1000.0, 1000.0, 0.0, 2.0))[0]
    assert best.kind == "contact"  # a confirmed contact holds more probability than any patch of seabed
