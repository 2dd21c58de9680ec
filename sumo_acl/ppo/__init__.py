"""The paper's PPO learner: actor and critic, GAE, the clipped update, policy files."""

from sumo_acl.ppo.gae import gae
from sumo_acl.ppo.learner import PPO, UpdateStats
from sumo_acl.ppo.policy import Actor, Critic, PolicyShape, load_policy, save_policy
from sumo_acl.ppo.rollout import Rollout

__all__ = [
    "PPO",
    "Actor",
    "Critic",
    "PolicyShape",
    "Rollout",
    "UpdateStats",
    "gae",
    "load_policy",
    "save_policy",
]
