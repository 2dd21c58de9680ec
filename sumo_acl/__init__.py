"""sumo-acl: reward-driven automated curriculum RL (RD-ACPPO) at unsignalized intersections.

Importing the package registers its Gymnasium env ids (and imports no simulator).
"""

from sumo_acl.envs import HIGHWAY_ENV_ID, SUMO_ENV_ID, register_envs

__version__ = "0.1.0"

register_envs()

__all__ = ["HIGHWAY_ENV_ID", "SUMO_ENV_ID", "__version__", "register_envs"]
