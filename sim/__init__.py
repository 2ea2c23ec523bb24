"""An open PyBullet ocean for AUV planning: seabed, objects, EcoMapper-like vehicle, sensors, faults.

``import sim`` registers the Gymnasium environments (``OceanNavigate-v0``). ``sim`` never imports the
planner (``oceanplan``) or the policies.
"""

from sim.vehicle import Control
from sim.world import OceanWorld

__all__ = ["Control", "OceanWorld"]

from sim.envs import register_envs

register_envs()
