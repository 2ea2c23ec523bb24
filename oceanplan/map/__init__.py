"""The georeferenced belief map M_t (world coordinates, dead-reckoned) and the places it offers.

belief = BeliefMap(size_m, cell_m, kinds, pd)
belief.look(x, y, heading, fov_deg, range_m, landscape, time_s)    # each camera frame
belief.move(x0, y0, x1, y1, time_s); belief.sound(x, y, seabed_z)    # along the track
observe_ping(belief, ping, x, y, z, heading, time_s, settings)       # each multibeam ping
belief.set_prior(weights)                                            # each phase
places = candidates(belief, x, y, k=6)                               # best first
"""

from oceanplan.map.belief import DEPTH_TRENDS, LANDSCAPE_KINDS, BeliefMap, Contact, Sighting
from oceanplan.map.picture import Truth, save_picture
from oceanplan.map.places import BLOCK_M, Place, candidates, explored_blocks, place, place_at

__all__ = [
    "BLOCK_M",
    "DEPTH_TRENDS",
    "LANDSCAPE_KINDS",
    "BeliefMap",
    "Contact",
    "Place",
    "Sighting",
    "Truth",
    "candidates",
    "explored_blocks",
    "place",
    "place_at",
    "save_picture",
]
