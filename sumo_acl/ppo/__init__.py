"""The paper's PPO learner (in progress: advantage estimation)."""

from sumo_acl.ppo.gae import gae

__all__ = ["gae"]
