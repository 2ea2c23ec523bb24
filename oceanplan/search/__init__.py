"""Where to look next when the target is not in view: the belief map's places, or a baseline pattern.

    strategy = make_strategy(config.search, start, budget_s)
    places = strategy.places(SearchState(belief_map, x, y, heading, time_s))   # best first

Every strategy runs on the same sensors and the same map (which records coverage for all of them);
only the choice of the next place differs. `STRATEGIES` maps config names to factories; `find_strategy`
checks a name.
"""

from oceanplan.search.strategies import (
    STRATEGIES,
    SearchSetup,
    SearchState,
    SearchStrategy,
    find_strategy,
    make_strategy,
)

__all__ = ["STRATEGIES", "SearchSetup", "SearchState", "SearchStrategy", "find_strategy", "make_strategy"]
